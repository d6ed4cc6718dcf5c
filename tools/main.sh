#!/usr/bin/env bash
# Builds (tools/build.sh) and runs the main job: the finger impulse demo, written to
# out/impulse, then its plots when tools/plot_impulse.py exists.
# COSIM_BUILD_DIR overrides the build directory (default: build).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/build.sh
build_dir=${COSIM_BUILD_DIR:-build}

"$build_dir/cosim" impulse --out out/impulse
if [[ -f tools/plot_impulse.py ]]; then
  /usr/bin/python3 tools/plot_impulse.py out/impulse
fi
