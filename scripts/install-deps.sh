#!/usr/bin/env bash
# Installs the Debian packages densus needs, skipping those already present.
# Run as root on Debian 12 (bookworm) or later. Called by `make deps` (and so by `make test`).
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libhdf5-dev hdf5-tools libgsl-dev
  libgtest-dev googletest libtomlplusplus-dev libfmt-dev
  gnuplot-nox python3
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing Debian packages: ${missing[*]}" >&2
  echo "install-deps: run as root (or: sudo apt-get install ${missing[*]})" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
apt-get update
DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${missing[@]}"
