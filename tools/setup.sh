#!/usr/bin/env bash
# Installs every Debian package cosim needs to build, test and plot.
# Idempotent: packages already present are skipped, and nothing is printed when
# everything is installed. Needs root (or sudo) only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libbullet-dev libfcl-dev libccd-dev libhdf5-dev
  libyaml-cpp-dev libcli11-dev libspectra-dev libgtest-dev libbenchmark-dev
  openmpi-bin libopenmpi-dev
  python3 python3-numpy python3-scipy python3-matplotlib python3-h5py
)
# Peer codes used only by the labelled long verification runs.
if [[ "${COSIM_WITH_PEERS:-0}" == 1 ]]; then
  packages+=(calculix-ccx gmsh)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
((${#missing[@]} == 0)) && exit 0

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup: need root to install: ${missing[*]}" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
echo "setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq >/dev/null
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
