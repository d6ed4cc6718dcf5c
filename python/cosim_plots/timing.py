"""Plots of `cosim timing`.

Usage: python3 -m cosim_plots.timing DIR
  DIR/timing.csv      -> DIR/timing.png: step and wall-time ratios of the finger models
                         beside the paper's Table 5 step ratios, and dt per model
  DIR/sweep_KEY.csv   -> DIR/sweep_KEY.png: the solver's dt against the swept parameter
                         with the Table 1 prediction dt ~ Le_min / c_d
Exits 3 when numpy or matplotlib is missing."""
import csv
import glob
import os
import sys

from ._deps import np, plt


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    return float(text) if text not in ("", None) else float("nan")


def plot_models(directory):
    rows = read_rows(os.path.join(directory, "timing.csv"))
    models = [r["model"] for r in rows]
    x = np.arange(len(models))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    w = 0.27
    ax1.bar(x - w, [number(r["step_ratio"]) for r in rows], w, label="steps, ours")
    ax1.bar(x, [number(r["wall_ratio"]) for r in rows], w, label="wall time, ours")
    ax1.bar(x + w, [number(r["paper_step_ratio"]) for r in rows], w, label="steps, paper Table 5")
    ax1.set_xticks(x, models)
    ax1.set_ylabel("ratio to SM-A")
    ax1.set_yscale("log")
    ax1.set_title("Cost to the simulated time")
    ax1.legend(fontsize=8)
    ax2.bar(x - w / 2, [number(r["dt_us"]) for r in rows], w, label="ours")
    ax2.bar(x + w / 2, [number(r["paper_dt_us"]) for r in rows], w, label="paper Table 5")
    ax2.set_xticks(x, models)
    ax2.set_ylabel("stable time step (us)")
    ax2.set_title("Time step")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "timing.png"), dpi=120)
    plt.close(fig)


def plot_sweep(path):
    rows = read_rows(path)
    key = list(rows[0].keys())[0]
    v = np.array([number(r[key]) for r in rows])
    ratio = np.array([number(r["dt_ratio"]) for r in rows])
    predicted = np.array([number(r["predicted_ratio"]) for r in rows])
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(v, ratio, "o", label="solver dt / dt(first)")
    ax.plot(v, predicted, "-", label="Table 1: (Le_min / c_d) ratio")
    if key in ("E", "rho", "scale", "refine"):
        ax.set_xscale("log")
        ax.set_yscale("log")
    ax.set_xlabel(key)
    ax.set_ylabel("dt ratio")
    ax.set_title("Stable step against " + key)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.splitext(path)[0] + ".png", dpi=120)
    plt.close(fig)


def main(directory):
    if os.path.exists(os.path.join(directory, "timing.csv")):
        plot_models(directory)
    for path in sorted(glob.glob(os.path.join(directory, "sweep_*.csv"))):
        plot_sweep(path)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.stderr.write(__doc__)
        sys.exit(2)
    main(sys.argv[1])
