#!/usr/bin/env bash
# Installs every Debian package ambc needs to build, test and benchmark.
# Idempotent: skips apt entirely when all packages are already present.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libginac-dev libcln-dev libeigen3-dev libsundials-dev libfmt-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libkainjow-mustache-dev
  libnlopt-cxx-dev coinor-libipopt-dev liblapack-dev
  libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox
  clang libclang-rt-14-dev chromium octave gmsh getdp
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
