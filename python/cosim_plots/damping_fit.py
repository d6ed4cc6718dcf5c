"""Plot of `cosim damping fit --out DIR`: measured vs simulated channel for the fitted
record and, when present, the validation record.

Usage: python3 -m cosim_plots.damping_fit DIR   (reads DIR/fit.csv, DIR/validation.csv if present and
DIR/fit.json; writes DIR/fit.png). Each panel shows the compared displacement
component(s) in the scene frame (mm) against time from the release. Exits 3 when
numpy or matplotlib is missing."""
import json
import os
import sys

from ._deps import np, plt


def panel(ax, data, title):
    for c, name in enumerate("xyz"):
        meas, sim = data["meas_%s_m" % name], data["sim_%s_m" % name]
        if not (np.any(meas != 0) or np.any(sim != 0)):
            continue  # a component the map does not compare
        ax.plot(data["t_s"], meas * 1e3, ".", ms=2.5, color="C%d" % c, label="measured %s" % name)
        ax.plot(data["t_s"], sim * 1e3, "-", lw=1.0, color="k", label="simulated %s" % name)
    ax.set_ylabel("displacement (mm)")
    ax.set_title(title, fontsize=10)
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)


def describe(summary, record):
    return ("rms %.2f mm; f %.2f / %.2f Hz, static %.2f / %.2f mm, zeta %.3f / %.3f (sim / meas)"
            % (record["rms_m"] * 1e3, record["freq_hz_sim"] or 0, record["freq_hz_meas"] or 0,
               record["static_m_sim"] * 1e3, record["static_m_meas"] * 1e3, record["zeta_sim"] or 0,
               record["zeta_meas"] or 0))


def main(directory):
    summary = json.load(open(os.path.join(directory, "fit.json")))
    files = [("fit.csv", "fit: %s (alpha %.3g 1/s, E %.4g Pa)" % (os.path.basename(summary["measured"]),
                                                                   summary["alpha"], summary["E"]),
              summary["fit_record"])]
    if os.path.exists(os.path.join(directory, "validation.csv")) and "validation" in summary:
        v = summary["validation"]
        files.append(("validation.csv", "prediction: %s (%s)" % (os.path.basename(v["measured"]),
                                                                   ", ".join(v["overrides"])), v))
    fig, axes = plt.subplots(len(files), 1, figsize=(8, 3.4 * len(files)), squeeze=False)
    for ax, (name, title, record) in zip(axes[:, 0], files):
        data = np.genfromtxt(os.path.join(directory, name), delimiter=",", names=True)
        panel(ax, data, title + "\n" + describe(summary, record))
    axes[-1, 0].set_xlabel("time from release (s)")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "fit.png"), dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python3 -m cosim_plots.damping_fit DIR")
    main(sys.argv[1])
