"""Plots of a `cosim run` time history (the HDF5 file it wrote).

Usage: python3 -m cosim_plots.run FILE.h5   (writes FILE_<plot>.png beside it). Exits 3 when numpy,
h5py or matplotlib is missing. What is drawn depends on the probes the scene has:

  bodies    body_center probes: the lift body's rise above its resting height
            (analysis.lift, the paper's Fig. 10a) and its x relative to the other
            bodies' centres (Fig. 10b: the football relative to the pallet), with the
            lift body's max von Mises stress when it is an FE body
  fingers   finger_tip / point probes: displacement magnitude; max_stress probes:
            max von Mises stress (Fig. 11b-c)
  contacts  contact_force probes: normal force per pair
  energies  kinetic, internal, hourglass, damping, external work, balance error
"""
import os
import sys

from ._deps import np, plt, require_h5py, text

h5py = require_h5py()


def kinds_of(f):
    """Probe name -> kind, from the dataset's column names (probes on /time only)."""
    out = {}
    if "probes" not in f:
        return out
    for name, ds in f["probes"].items():
        if "time" in ds.attrs:  # a sensor on its own time axis (/probe_times/NAME), not on /time
            continue
        columns = [text({"c": c}, "c") for c in ds.attrs.get("columns", [])]
        if columns[:3] == ["x", "y", "z"]:
            out[name] = "body_center"
        elif columns[:3] == ["ux", "uy", "uz"]:
            out[name] = "point"
        elif columns[:1] == ["normal"]:
            out[name] = "contact_force"
        elif columns[:1] == ["von_mises"]:
            out[name] = "max_stress"
        elif "kinetic" in columns:
            out[name] = "energies"
    return out


def main(path):
    stem = os.path.splitext(path)[0]
    with h5py.File(path, "r") as f:
        t = f["time"][:]
        kinds = kinds_of(f)
        probes = {name: f["probes"][name][:] for name in kinds}
        lift_body = text(f.attrs, "analysis_lift_body")
        rest = float(f.attrs.get("lift_rest_m", np.nan))
    by_kind = lambda k: [n for n, kind in kinds.items() if kind == k]
    written = []

    centres = by_kind("body_center")
    if centres:
        body = lift_body if lift_body in centres else centres[0]
        c = probes[body]
        others = [n for n in centres if n != body]
        stress = probes.get("stress_" + body)
        rows = 2 + (stress is not None)
        fig, axes = plt.subplots(rows, 1, figsize=(8, 2.6 * rows), sharex=True)
        base = rest if np.isfinite(rest) and rest != 0.0 else c[0, 1]
        axes[0].plot(t, (c[:, 1] - base) * 1e3, color="C0")
        axes[0].axhline(5.0, color="0.6", lw=0.8, ls="--")
        axes[0].set_ylabel(body + " rise y (mm)")
        axes[0].set_title("Lift of the " + body + " above its resting height (cf. the paper's Fig. 10a)")
        for k, other in enumerate(others):
            axes[1].plot(t, (c[:, 0] - probes[other][:, 0]) * 1e3 - (c[0, 0] - probes[other][0, 0]) * 1e3,
                         color="C%d" % (k + 1), label="relative to " + other)
        if not others:
            axes[1].plot(t, (c[:, 0] - c[0, 0]) * 1e3, color="C1", label="x - x(0)")
        axes[1].set_ylabel("x displacement (mm)")
        axes[1].legend(loc="best", fontsize=8)
        if stress is not None:
            axes[2].plot(t, stress[:, 0] * 1e-3, color="C3")
            axes[2].set_ylabel(body + " max von Mises (kPa)")
        axes[-1].set_xlabel("time (s)")
        fig.tight_layout()
        fig.savefig(stem + "_bodies.png", dpi=120)
        plt.close(fig)
        written.append(stem + "_bodies.png")

    tips, stresses = by_kind("point"), [n for n in by_kind("max_stress") if n != "stress_" + lift_body]
    if tips or stresses:
        fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
        for k, n in enumerate(tips):
            axes[0].plot(t, np.linalg.norm(probes[n][:, :3], axis=1) * 1e3, color="C%d" % k, label=n)
        axes[0].set_ylabel("tip displacement (mm)")
        axes[0].set_title("Finger tips and stresses (cf. the paper's Fig. 11)")
        for k, n in enumerate(stresses):
            axes[1].plot(t, probes[n][:, 0] * 1e-3, color="C%d" % k, label=n)
        axes[1].set_ylabel("max von Mises (kPa)")
        axes[1].set_xlabel("time (s)")
        for ax in axes:
            if ax.lines:
                ax.legend(loc="best", fontsize=8, ncol=3)
        fig.tight_layout()
        fig.savefig(stem + "_fingers.png", dpi=120)
        plt.close(fig)
        written.append(stem + "_fingers.png")

    def single_panel(name, curves, ylabel, title):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for k, (label, values) in enumerate(curves):
            ax.plot(t, values, color="C%d" % k, label=label)
        ax.set_ylabel(ylabel)
        ax.set_xlabel("time (s)")
        ax.set_title(title)
        ax.legend(loc="best", fontsize=8, ncol=3)
        fig.tight_layout()
        fig.savefig(stem + "_" + name + ".png", dpi=120)
        plt.close(fig)
        written.append(stem + "_" + name + ".png")

    contacts = by_kind("contact_force")
    if contacts:
        single_panel("contacts", [(n, probes[n][:, 0]) for n in contacts], "normal contact force (N)",
                     "Contact force per pair")
    energies = by_kind("energies")
    if energies:
        e = probes[energies[0]]
        labels = ["kinetic", "internal", "hourglass", "damping", "external work", "balance error"]
        single_panel("energies", [(labels[k], e[:, k]) for k in range(min(len(labels), e.shape[1]))], "energy (J)",
                     "Energies (FE + rigid + contact)")
    for w in written:
        print("wrote " + w)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.stderr.write(__doc__)
        sys.exit(2)
    main(sys.argv[1])
