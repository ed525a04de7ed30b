#!/usr/bin/env bash
# Installs irslam's build and run dependencies from Debian 12 packages (SPEC §2).
# Idempotent: installs nothing when every package is already present; uses sudo only
# when not run as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libbox2d-dev libeigen3-dev libosmesa6-dev libstb-dev nlohmann-json3-dev
  libcli11-dev libboost-dev libgtest-dev libgmock-dev libbenchmark-dev ffmpeg
  libssl-dev python3-matplotlib parallel
)
# `setup.sh fuzz`: also clang and its runtime libraries (libFuzzer, ASan, UBSan: clang only
# recommends them, and recommendations are not installed), for the fuzz targets (make fuzz).
if [ "${1:-}" = fuzz ]; then
  packages+=(clang libclang-rt-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  sudo="sudo"
fi
echo "irslam setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
