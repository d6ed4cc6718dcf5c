#!/usr/bin/python3
"""What each rig effect does to the real beam's ring-down: marker m0's vertical
displacement against time, measured and simulated with and without the effect.

Usage: plot_effects.py [--cosim BINARY] [--load KG] OUTDIR

Runs `cosim run` on scenes/realbeam.yaml (the baseline, alpha as given by --alpha,
default 6.54 1/s: the README's fit), scenes/realbeam_viscoelastic.yaml,
scenes/realbeam_frequency_range.yaml, and with the baseline's alpha
scenes/realbeam_release.yaml (drawn from its release at 0.05 s) and
scenes/realbeam_compliant_clamp.yaml, a marker low-pass of 5 Hz (probes[m0].sensor)
and, with a load, scenes/realbeam_load_offset.yaml (the weight as a rigid body with
offset and inertia) (each with the load --load, default 0: the self-weight case), reads OUTDIR/<case>/<scene>.h5 (/time, /probes/m0: ux, uy, uz), and
writes OUTDIR/realbeam_effects.png and OUTDIR/realbeam_effects.csv (with a load:
realbeam_effects_load.png / .csv) (t_s, then m0's
z displacement in m per case), with the measured record (data/realbeam/gravity_a.csv or
load52_a.csv: m0's capture-frame x, the vertical to within 0.7%) drawn for reference.
Prints one JSON line per case: the static deflection (mean of the last second), the
first peak and the log-decrement damping ratio of the ring-down. Exits 3 when numpy,
matplotlib or h5py is missing."""
import argparse
import json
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
CASES = [  # label, scene, extra --set, release time (s; the plot's t = 0)
    ("mass-proportional (alpha)", "realbeam.yaml", ["fe_bodies.0.damping.alpha={alpha}"], 0.0),
    ("Prony series (creep + loss)", "realbeam_viscoelastic.yaml", [], 0.0),
    ("frequency range (zeta 0.05, 2-40 Hz)", "realbeam_frequency_range.yaml", [], 0.0),
    # The rig's boundary effects, with the baseline's alpha: a support let go over 50 ms
    # (held until 0.05 s) and a clamp on a rotational spring of 10 EI / L.
    ("alpha + release over 50 ms", "realbeam_release.yaml", ["fe_bodies.0.damping.alpha={alpha}"], 0.05),
    ("alpha + compliant clamp (k_rot 1.78 N m/rad)", "realbeam_compliant_clamp.yaml",
     ["fe_bodies.0.damping.alpha={alpha}"], 0.0),
    # The sensor, not the beam: the capture's smoothing as a first-order low-pass at
    # 5 Hz on marker m0 (probes[].sensor), with the baseline's alpha.
    ("alpha + marker low-pass 5 Hz (sensor)", "realbeam.yaml",
     ["fe_bodies.0.damping.alpha={alpha}", "probes[m0].sensor.low_pass_hz=5"], 0.0),
    # Loaded only (--load > 0): the weight as a rigid body on the end's top edge with
    # its offset and rotary inertia instead of an equal split over the end face.
    ("alpha + weight on the top edge (offset, inertia)", "realbeam_load_offset.yaml",
     ["fe_bodies.0.damping.alpha={alpha}"], 0.0),
]
LOADED_ONLY = {"realbeam_load_offset.yaml"}


def run(cosim, scene, sets, out):
    cmd = [cosim, "run", os.path.join(ROOT, "scenes", scene), "--set", "output.fields.every_s=0", "--set",
           "output.plots=false", "--out", out, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with h5py.File(os.path.join(out, os.path.splitext(scene)[0] + ".h5"), "r") as f:
        return np.array(f["time"]), np.array(f["probes/m0"])[:, 2]


def ring_down(t, z):
    """Static deflection (mean of the last second), first peak, log-decrement zeta."""
    static = float(np.mean(z[t > t[-1] - 1.0]))
    d = z - static
    peaks = [i for i in range(1, len(d) - 1) if d[i] > d[i - 1] and d[i] >= d[i + 1] and d[i] > 0]
    # Overshoots below the static deflection (z falls under gravity): minima of d.
    lows = [i for i in range(1, len(d) - 1) if d[i] < d[i - 1] and d[i] <= d[i + 1] and d[i] < 0]
    zeta = None
    if len(lows) >= 4:
        a = [-d[i] for i in lows[1:4]]
        delta = np.log(a[0] / a[-1]) / (len(a) - 1)
        zeta = float(delta / np.sqrt(4 * np.pi ** 2 + delta ** 2))
    first = float(-d[lows[0]]) if lows else None
    return {"static_m": static, "first_overshoot_m": first, "zeta": zeta}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cosim", default=os.path.join(ROOT, "build", "cosim"))
    parser.add_argument("--load", type=float, default=0.0, help="load.mass_kg (0 or 0.052)")
    parser.add_argument("--alpha", type=float, default=6.54, help="the baseline's alpha (1/s)")
    parser.add_argument("outdir")
    args = parser.parse_args()
    os.makedirs(args.outdir, exist_ok=True)
    curves = []
    for i, (label, scene, sets, released) in enumerate(CASES):
        if scene in LOADED_ONLY and args.load <= 0:
            continue
        sets = [s.format(alpha=args.alpha) for s in sets] + ["load.mass_kg=%g" % args.load]
        t, z = run(args.cosim, scene, sets, os.path.join(args.outdir, "case_%d" % i))
        curves.append((label, t - released, z))
        print(json.dumps({"case": label, **ring_down(t, z)}))
    t = curves[0][1]
    np.savetxt(os.path.join(args.outdir, "realbeam_effects.csv" if args.load <= 0 else "realbeam_effects_load.csv"),
               np.column_stack([t] + [np.interp(t, c[1], c[2]) for c in curves]), delimiter=",",
               header="t_s," + ",".join("m0_z_case_%d_m" % i for i in range(len(curves))), comments="")
    fig, ax = plt.subplots(figsize=(8, 4.5))
    record = os.path.join(ROOT, "data", "realbeam", "load52_a.csv" if args.load > 0 else "gravity_a.csv")
    if os.path.exists(record):
        # The capture frame has gravity along -x (data/realbeam/map.yaml): m0's x less
        # its first sample is its vertical displacement to within the frame's 6.7 deg
        # tilt (cos = 0.993); the rigid frame fit of `cosim damping fit` does it exactly.
        data = np.genfromtxt(record, delimiter=",", names=True)
        d = data["m0_x_m"] - data["m0_x_m"][0]
        # The record starts with the beam held: its release is where m0 has moved 0.3 mm,
        # less one 10 ms sample (the simulation releases at t = 0).
        moved = np.nonzero(np.abs(d) > 3e-4)[0]
        t_release = data["t_s"][max(moved[0] - 1, 0)] if len(moved) else data["t_s"][0]
        ax.plot(data["t_s"] - t_release, d * 1e3, color="k", lw=1.0,
                label="measured m0 (%s, capture x, release at t = 0)" % os.path.basename(record))
    for label, tt, z in curves:
        ax.plot(tt, z * 1e3, lw=1.0, label=label)
    ax.set_xlim(left=-0.1)
    ax.set_xlabel("time from release (s)")
    ax.set_ylabel("m0 vertical displacement (mm)")
    ax.set_title("Real beam released under gravity%s: ring-down with each rig effect" %
                 (", 52 g load" if args.load > 0 else ""))
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(args.outdir, "realbeam_effects.png" if args.load <= 0 else "realbeam_effects_load.png"),
                dpi=120)


if __name__ == "__main__":
    main()
