#!/usr/bin/env bash
# Builds (tools/build.sh) and runs the quick test suite; ctest's exit code is ours.
# COSIM_BUILD_DIR overrides the build directory (default: build).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/build.sh
ctest --test-dir "${COSIM_BUILD_DIR:-build}" -L quick --output-on-failure -j2
