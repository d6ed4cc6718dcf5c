#!/usr/bin/env bash
# Installs what is missing (tools/setup.sh), configures a Release build in build/ and
# builds every target on all cores. Quiet unless something fails; then the tail of the
# log (build/build.log) is shown and the exit code is non-zero.
# COSIM_BUILD_DIR overrides the build directory (default: build).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/setup.sh

build_dir=${COSIM_BUILD_DIR:-build}
mkdir -p "$build_dir"
log="$build_dir/build.log"
: >"$log"

# step NAME COMMAND...: runs COMMAND with its output appended to the log.
step() {
  local name=$1
  shift
  if ! "$@" >>"$log" 2>&1; then
    echo "build: $name failed: $*" >&2
    echo "build: last 60 lines of $log:" >&2
    tail -n 60 "$log" >&2
    exit 1
  fi
}

step configure cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DCOSIM_NATIVE=ON
step build cmake --build "$build_dir" -j "$(nproc)"
