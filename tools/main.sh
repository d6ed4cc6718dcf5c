#!/usr/bin/env bash
# Builds (tools/build.sh) and runs the main job: the paper's live-bird transfer grasp
# (scenes/lbts.yaml, deformable football, 3 s simulated) into out/lbts, with its
# plots (out/lbts/lbts_*.png, drawn by python/cosim_plots/run.py) and the JSON summary in
# out/lbts/summary.json. Extra arguments go to `cosim run` (e.g. --set
# football.model=rigid). COSIM_BUILD_DIR overrides the build directory (default:
# build); COSIM_THREADS the element-loop threads (default: all cores, at most 8).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/build.sh
build_dir=${COSIM_BUILD_DIR:-build}
threads=${COSIM_THREADS:-$(nproc)}
(( threads > 8 )) && threads=8

mkdir -p out/lbts
"$build_dir/cosim" run scenes/lbts.yaml --out out/lbts --set simulation.threads="$threads" --json "$@" \
  >out/lbts/summary.json.tmp
mv out/lbts/summary.json.tmp out/lbts/summary.json
cat out/lbts/summary.json
