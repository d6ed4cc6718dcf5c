"""Plots the Table 3 time-step sweeps like the paper's Fig. 2.

Usage: python3 -m cosim_plots.timestep_study DIR

Reads DIR/table3_{E,rho,Le,nu}.csv, written by `cosim timestep --study table3 --out DIR`
(columns E_Pa, rho_kg_m3, Le_over_L1, nu, Le_m, c_m_s, dt_c_us, steps_1ms), and writes
DIR/fig2_timestep_study.png: dt_c against each swept parameter, one panel each, with the
nominal point (E 70 GPa, rho 2700 kg/m^3, Le/L1 1, nu 0.3; quad 1 shell, L1 = 10 mm)
marked. dt_c = Le / c with c = sqrt(E / rho) / sqrt(1 - nu^2) (paper Table 1).

Exit codes: 0 written; 2 bad usage or data; 3 numpy/matplotlib not installed (the
cosim command then skips the plots with a warning).
"""
import csv
import os
import sys

from ._deps import np, plt

# (file suffix, x column, x scale, x label, nominal x in plotted units)
PANELS = [
    ("E", "E_Pa", 1e-9, "Young's modulus E (GPa)", 70.0),
    ("rho", "rho_kg_m3", 1.0, r"density $\rho$ (kg/m$^3$)", 2700.0),
    ("Le", "Le_over_L1", 1.0, r"characteristic length $L_e/L_1$ (-)", 1.0),
    ("nu", "nu", 1.0, r"Poisson's ratio $\nu$ (-)", 0.3),
]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no data rows")
    return {key: np.array([float(r[key]) for r in rows]) for key in rows[0]}


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    out_dir = argv[1]
    try:
        data = {name: read_csv(os.path.join(out_dir, f"table3_{name}.csv")) for name, *_ in PANELS}
        for name, xcol, *_ in PANELS:
            for col in (xcol, "dt_c_us"):
                if col not in data[name]:
                    raise ValueError(f"table3_{name}.csv: missing column {col}")
    except (OSError, ValueError, KeyError) as exc:
        print(f"python3 -m cosim_plots.timestep_study: {exc}", file=sys.stderr)
        return 2

    fig, axes = plt.subplots(2, 2, figsize=(9, 7), constrained_layout=True)
    for ax, (name, xcol, scale, label, nominal) in zip(axes.flat, PANELS):
        d = data[name]
        x = d[xcol] * scale
        ax.plot(x, d["dt_c_us"], "-", color="tab:blue", lw=1.8)
        # The nominal point on each curve, interpolated (the grids include it).
        ax.plot([nominal], [np.interp(nominal, x, d["dt_c_us"])], "o", color="tab:red", ms=5,
                label="nominal")
        ax.set_xlabel(label)
        ax.set_ylabel(r"$\Delta t_c$ ($\mu$s)")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    fig.suptitle(r"Critical time step of a square shell (quad 1, $L_1$ = 10 mm), "
                 r"others at E = 70 GPa, $\rho$ = 2700, $L_e/L_1$ = 1, $\nu$ = 0.3", fontsize=10)

    # Temp name + rename: no half-written PNG is ever left under the final name.
    target = os.path.join(out_dir, "fig2_timestep_study.png")
    tmp = os.path.join(out_dir, f".fig2_timestep_study.png.tmp.{os.getpid()}")
    try:
        fig.savefig(tmp, dpi=120, format="png")
        os.replace(tmp, target)
    except OSError as exc:
        print(f"python3 -m cosim_plots.timestep_study: cannot write {target}: {exc}", file=sys.stderr)
        if os.path.exists(tmp):
            os.remove(tmp)
        return 2
    finally:
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
