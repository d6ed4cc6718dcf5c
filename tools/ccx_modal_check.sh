#!/usr/bin/env bash
# Cross-check of `cosim modal` against CalculiX (ccx, Debian package calculix-ccx):
# runs `cosim modal ARGS --json --export-inp DIR/check.inp`, runs ccx on the deck in
# DIR, and prints both frequency lists with their relative differences.
#
#   tools/ccx_modal_check.sh --box 0.1,0.01,0.01,20,3,3 --E 6.1e6 --nu 0.3 --rho 1000 \
#       --fix "x<=0" --material linear-elastic --element-formulation constant-strain --modes 5
#   tools/ccx_modal_check.sh --scene scenes/finger_modal_8in.yaml --modes 10 --inp-hex-type C3D8I
#
# With tets, constant-strain formulation and the default --inp-mass lumped, both codes
# solve the same discrete problem (C3D4 stiffness, our diagonal mass as MASS elements).
# Environment: COSIM_BIN (default build/cosim), CCX_CHECK_DIR (default a temporary
# directory, kept and printed).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

cosim="${COSIM_BIN:-build/cosim}"
command -v ccx > /dev/null || { echo "ccx not found: apt-get install -y calculix-ccx (or COSIM_WITH_PEERS=1 tools/setup.sh)" >&2; exit 1; }
[ -x "$cosim" ] || { echo "$cosim not built (tools/build.sh, or set COSIM_BIN)" >&2; exit 1; }
dir="${CCX_CHECK_DIR:-$(mktemp -d -t ccx-modal-XXXXXX)}"
mkdir -p "$dir"

"$cosim" modal "$@" --json --export-inp "$dir/check.inp" > "$dir/cosim.json"
(cd "$dir" && ccx -i check > ccx.log 2>&1) || { echo "ccx failed; see $dir/ccx.log" >&2; exit 1; }

/usr/bin/python3 - "$dir" <<'EOF'
import json, sys
d = sys.argv[1]
ours = json.load(open(d + "/cosim.json"))
ccx, inside = [], False
for line in open(d + "/check.dat"):
    if "E I G E N V A L U E   O U T P U T" in line:
        inside = True
        continue
    if inside:
        parts = line.split()
        if len(parts) >= 4 and parts[0].isdigit():
            ccx.append(float(parts[3]))
        elif ccx and not parts:
            break
print("mode  cosim (Hz)    ccx (Hz)      cosim/ccx - 1  kind")
for k, (a, b) in enumerate(zip(ours["frequencies_hz"], ccx)):
    print("%4d  %-12.6g  %-12.6g  %+.3e     %s" % (k + 1, a, b, a / b - 1.0, ours["kinds"][k]))
print("files in " + d)
EOF
