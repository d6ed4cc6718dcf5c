#!/usr/bin/python3
"""The paper's Fig. 8(c): tip response of the 4.5-in finger for alpha = 70, 120, 160,
180, 200 1/s, in one plot.

Usage: plot_fig8c.py [--cosim BINARY] [--scene SCENE] OUTDIR

Runs `cosim run SCENE --set fe_bodies.0.damping.alpha=A` for each alpha (the impulse
scene, scenes/finger_impulse_4p5in.yaml by default, struck by an initial velocity
of -0.15 m/s), reads OUTDIR/alpha_A/<scene>.h5 (/time, /probes/tip: ux, uy, uz) and
writes OUTDIR/fig8c_tip_response.png and OUTDIR/fig8c_tip_response.csv (t_s, then the
tip's y displacement in m for each alpha). Exits 3 when numpy, matplotlib or h5py is
missing."""
import argparse
import os
import subprocess
import sys

try:
    import numpy as np
    import h5py
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ALPHAS = [70, 120, 160, 180, 200]  # 1/s, the paper's Fig. 8(c)


def run(cosim, scene, alpha, out):
    # The impulse scenes' velocity strike (their parameters strike.*), when the scene has them.
    strike = []
    if "strike.velocity_m_s" in open(scene).read():
        strike = ["--set", "strike.velocity_m_s=0.15", "--set", "strike.impulse_N_s=0"]
    subprocess.run([cosim, "run", scene, "--set", "fe_bodies.0.damping.alpha=%g" % alpha,
                    "--set", "output.fields.every_s=0", "--set", "output.plots=false"] + strike +
                   ["--out", out, "--quiet"], check=True, stdout=subprocess.DEVNULL)
    stem = os.path.splitext(os.path.basename(scene))[0]
    with h5py.File(os.path.join(out, stem + ".h5"), "r") as f:
        return np.array(f["time"]), np.array(f["probes/tip"])[:, 1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cosim", default=os.path.join(ROOT, "build", "cosim"))
    parser.add_argument("--scene", default=os.path.join(ROOT, "scenes", "finger_impulse_4p5in.yaml"))
    parser.add_argument("outdir")
    args = parser.parse_args()
    os.makedirs(args.outdir, exist_ok=True)
    curves = [(a,) + run(args.cosim, args.scene, a, os.path.join(args.outdir, "alpha_%g" % a)) for a in ALPHAS]
    t = curves[0][1]
    np.savetxt(os.path.join(args.outdir, "fig8c_tip_response.csv"),
               np.column_stack([t] + [np.interp(t, c[1], c[2]) for c in curves]), delimiter=",",
               header="t_s," + ",".join("uy_alpha_%g_m" % a for a in ALPHAS), comments="")
    fig, ax = plt.subplots(figsize=(7, 4))
    for a, tt, uy in curves:
        ax.plot(tt * 1e3, uy * 1e3, label="alpha = %g 1/s" % a)
    ax.axhline(0, color="0.6", lw=0.8)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("tip displacement y (mm)")
    ax.set_title("4.5-in SM-A finger, impulse response (cf. paper Fig. 8c)")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.outdir, "fig8c_tip_response.png"), dpi=120)


if __name__ == "__main__":
    main()
