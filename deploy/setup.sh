#!/usr/bin/env bash
# Installs the Debian 12 packages aftc needs (only those missing), then configures and builds.
# Usage: deploy/setup.sh [build-dir]   (default: build). Run as root on a fresh machine.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"

packages=(
  cmake make g++ gfortran pkg-config
  libeigen3-dev libsundials-dev libslicot-dev libdsdp-dev liblapack-dev libblas-dev
  libyaml-cpp-dev libcli11-dev libspdlog-dev nlohmann-json3-dev libgtest-dev libmatio-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  cyclonedds-dev cyclonedds-tools libcjson-dev
  python3 python3-matplotlib
  octave octave-control
  clang libclang-rt-14-dev
  openssl libssl-dev iproute2 util-linux gdb systemd
  libcpp-httplib-dev libjs-dygraphs chromium chromium-driver python3-selenium
  slurm-wlm munge
  stress-ng rt-tests
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "aftc setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then
    echo "aftc setup: missing packages and not root; run: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"
