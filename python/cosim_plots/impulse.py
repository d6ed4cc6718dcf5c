"""Plots of `cosim impulse`: tip response (cf. the paper's Fig. 8) and energies.

Usage: python3 -m cosim_plots.impulse DIR   (reads DIR/tip.csv, writes DIR/tip_response.png and
DIR/energies.png). Exits 3 when numpy or matplotlib is missing."""
import os
import sys

from ._deps import np, plt


def main(directory):
    data = np.genfromtxt(os.path.join(directory, "tip.csv"), delimiter=",", names=True)
    t_ms = data["t_s"] * 1e3
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    ax1.plot(t_ms, data["tip_uy_m"] * 1e3, color="C0")
    ax1.axhline(0, color="0.6", lw=0.8)
    ax1.set_ylabel("tip displacement y (mm)")
    ax1.set_title("Finger impulse response")
    ax2.plot(t_ms, data["max_von_mises_Pa"] * 1e-3, color="C3")
    ax2.set_ylabel("max von Mises (kPa)")
    ax2.set_xlabel("time (ms)")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "tip_response.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(7, 4))
    for key, label in [("kinetic_J", "kinetic"), ("internal_J", "internal"), ("hourglass_J", "hourglass"),
                       ("damping_J", "damping"), ("external_work_J", "external work"),
                       ("balance_error_J", "balance error")]:
        ax.plot(t_ms, data[key] * 1e3, label=label)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("energy (mJ)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "energies.png"), dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.stderr.write(__doc__)
        sys.exit(2)
    main(sys.argv[1])
