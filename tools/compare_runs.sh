#!/usr/bin/env bash
# Runs the reference scenes (block_drop, finger_impulse_4p5in, realbeam) with two cosim
# binaries at 1 and 2 threads and checks that every HDF5 dataset they write (probes,
# energies, field snapshots) is identical to the last bit: the check of a change that
# must not move results (a refactor, a speed-up).
#   tools/compare_runs.sh BASE_COSIM NEW_COSIM [OUTDIR]     (about 15 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
(($# >= 2)) || { echo "usage: tools/compare_runs.sh BASE_COSIM NEW_COSIM [OUTDIR]" >&2; exit 2; }
base=$(realpath "$1"); new=$(realpath "$2"); out=${3:-$(mktemp -d)}
for which in base new; do
  cosim=$base; [[ $which == new ]] && cosim=$new
  mkdir -p "$out/$which"
  for scene in block_drop finger_impulse_4p5in realbeam; do
    for threads in 1 2; do
      "$cosim" run "scenes/$scene.yaml" --set simulation.threads=$threads --set output.plots=false \
        --out "$out/$which/${scene}_t$threads.h5" --json --quiet >"$out/$which/${scene}_t$threads.json"
    done
  done
done
/usr/bin/python3 tools/compare_h5.py "$out/base" "$out/new"
