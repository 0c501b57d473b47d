#!/usr/bin/env bash
# Install the Debian 12 packages pcl_simplex needs (idempotent; fast when all are present).
set -euo pipefail
packages=(cmake g++ make pkg-config libpcl-dev libflann-dev libeigen3-dev libboost-dev libgtest-dev
          libbenchmark-dev pcl-tools clang libclang-rt-14-dev bc python3 xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
