#!/usr/bin/env bash
# Wall-time benchmark of the full grasp (scenes/lbts.yaml, 3 s simulated): builds,
# runs it without field output or plots, and prints one JSON line with the machine,
# threads, steps, wall time, wall time per step and per element-cycle (all elements
# of all FE bodies, all-in: contact, rigid bodies and output included).
# Usage: tools/bench_grasp.sh [THREADS] [cosim run arguments...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

tools/build.sh
build_dir=${COSIM_BUILD_DIR:-build}
threads=${1:-1}
shift || true
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
summary=$("$build_dir/cosim" run scenes/lbts.yaml --out "$out" --quiet --json \
  --set simulation.threads="$threads" --set output.plots=false --set output.fields.every_s=0 "$@")
cpu=$(grep -m1 "model name" /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
/usr/bin/python3 - "$threads" "$cpu" "$(nproc)" <<PY
import json, sys
s = json.loads('''$summary''')
threads, cpu, cores = int(sys.argv[1]), sys.argv[2], int(sys.argv[3])
elements = s.get("elements", None)
out = {"scene": "scenes/lbts.yaml", "machine": cpu, "cores": cores, "threads": threads,
       "steps": s["steps"], "wall_s": s["wall_s"], "sim_time_s": s["sim_time_s"],
       "us_per_step": 1e6 * s["wall_s"] / s["steps"]}
if elements:
    out["elements"] = elements
    out["ns_per_element_cycle"] = 1e9 * s["wall_s"] / (s["steps"] * elements)
for k in ("energy_error", "hourglass_ratio", "lift_max_mm", "lift_duration_s", "release_time_s"):
    out[k] = s.get(k)
print(json.dumps(out))
PY
