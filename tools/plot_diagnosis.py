#!/usr/bin/python3
"""Plots of a `cosim diagnose` result: for every diagnosed and held-out record, the
measured displacement against the calibrated baseline and the corrected model (the
baseline plus the best effect, or the first-ranked one when the verdict is not
`explained`), and the residuals of both; a bar chart of the gap each fitted effect
leaves on the diagnosed and held-out records.

Usage: plot_diagnosis.py [--cosim BINARY] DIAGNOSIS_DIR [OUT.png]

Reads DIAGNOSIS_DIR/diagnosis.json, runs `cosim diagnose evaluate RECORDS --role
diagnose --role heldout --set ...` once with `calibrated_set` and once with the
corrected model's overrides (their compared series go to DIAGNOSIS_DIR/plot_baseline
and DIAGNOSIS_DIR/plot_corrected), and writes OUT.png (default
DIAGNOSIS_DIR/diagnosis.png). Exits 3 when numpy or matplotlib is missing."""
import argparse
import csv
import json
import os
import subprocess
import sys

try:
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def evaluate(cosim, records, overrides, out):
    args = [cosim, "diagnose", "evaluate", records, "--role", "diagnose", "--role", "heldout", "--out", out, "--json"]
    for o in overrides:
        args += ["--set", o]
    result = subprocess.run(args, capture_output=True, text=True)
    if result.returncode != 0:
        sys.exit("plot_diagnosis: " + (result.stderr.strip().splitlines() or ["cosim failed"])[-1])
    return json.loads(result.stdout)


def series(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return data[:, 0], data[:, 1:4], data[:, 4:7]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cosim", default=os.path.join(ROOT, "build", "cosim"))
    parser.add_argument("dir")
    parser.add_argument("out", nargs="?")
    a = parser.parse_args()
    with open(os.path.join(a.dir, "diagnosis.json")) as f:
        d = json.load(f)
    ranking = d["ranking"]
    corrected = d["corrected_set"] if d["best"] else (ranking[0]["set"] if ranking else d["calibrated_set"])
    label = d["best"] or (ranking[0]["effect"] + " (not explained)" if ranking else "baseline")
    base = evaluate(a.cosim, d["records"], d["calibrated_set"], os.path.join(a.dir, "plot_baseline"))
    corr = evaluate(a.cosim, d["records"], corrected, os.path.join(a.dir, "plot_corrected"))
    records = base["records"]
    fig, axes = plt.subplots(len(records) + 1, 2, figsize=(12, 3.2 * (len(records) + 1)), squeeze=False)
    index = {}
    for r, (rb, rc) in enumerate(zip(records, corr["records"])):
        role = rb["role"]
        i = index.get(role, 0)
        index[role] = i + 1
        t, meas, sim_b = series(os.path.join(a.dir, "plot_baseline", "%s_%d.csv" % (role, i)))
        _, _, sim_c = series(os.path.join(a.dir, "plot_corrected", "%s_%d.csv" % (role, i)))
        c = int(np.argmax(np.abs(meas).max(axis=0)))  # the compared component
        ax = axes[r][0]
        ax.plot(t, meas[:, c] * 1e3, "k", lw=1.2, label="measured")
        ax.plot(t, sim_b[:, c] * 1e3, "C0", lw=1, label="calibrated baseline (%.2f mm RMS)" % (rb["rms_m"] * 1e3))
        ax.plot(t, sim_c[:, c] * 1e3, "C3", lw=1, label="%s (%.2f mm RMS)" % (label, rc["rms_m"] * 1e3))
        ax.set_title("%s: %s" % (role, os.path.basename(rb["file"])))
        ax.set_ylabel("displacement %s (mm)" % "xyz"[c])
        ax.legend(fontsize=8)
        ax = axes[r][1]
        ax.plot(t, (sim_b[:, c] - meas[:, c]) * 1e3, "C0", lw=1, label="baseline - measured")
        ax.plot(t, (sim_c[:, c] - meas[:, c]) * 1e3, "C3", lw=1, label="corrected - measured")
        gap = rb["gap"]
        for w in gap["windows"]:
            if w["name"] != "before":
                ax.axvline(w["end_s"], color="0.7", lw=0.8)
        ax.set_title("residual (windows: release, ring-down, settled)")
        ax.set_ylabel("mm")
        ax.legend(fontsize=8)
    for ax in axes[-2]:
        ax.set_xlabel("time from the release (s)")
    ax = axes[-1][0]
    names = [e["effect"] for e in ranking]
    x = np.arange(len(names))
    before = d["gap_before"]
    ax.bar(x - 0.2, [100 * e["shrinkage"] for e in ranking], 0.4, label="diagnosed")
    ax.bar(x + 0.2, [100 * (e["heldout_shrinkage"] or 0) for e in ranking], 0.4, label="held out")
    ax.set_xticks(x)
    ax.set_xticklabels(names)
    ax.set_ylabel("gap closed (%)")
    ax.set_title("verdict: %s; gap before %.2f / %.2f mm (diagnosed / held out)" % (
        d["verdict"], (before["diagnose_rms_m"] or 0) * 1e3, (before["heldout_rms_m"] or 0) * 1e3))
    ax.legend(fontsize=8)
    axes[-1][1].axis("off")
    fig.tight_layout()
    out = a.out or os.path.join(a.dir, "diagnosis.png")
    fig.savefig(out, dpi=90)
    print(out)


if __name__ == "__main__":
    main()
