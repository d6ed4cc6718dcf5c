#!/usr/bin/env bash
# Builds with the peer codes installed (CalculiX ccx, Gmsh; COSIM_WITH_PEERS=1 for
# tools/setup.sh) and runs the long verification runs (ctest label `long`).
# COSIM_BUILD_DIR overrides the build directory (default: build).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

COSIM_WITH_PEERS=1 tools/build.sh
ctest --test-dir "${COSIM_BUILD_DIR:-build}" -L long --output-on-failure
