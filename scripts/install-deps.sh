#!/usr/bin/env bash
# Installs every Debian 12 package heliwake needs to build, test, benchmark, draw figures and
# check the formatting (clang-format 14), and the Python module (pybind11, numpy, pytest,
# matplotlib, scipy for the examples' cross-checks).
# Idempotent: does nothing (and says nothing) when everything is already installed.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev coinor-libipopt-dev libsundials-dev
  nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev googletest libbenchmark-dev
  gnuplot-nox parallel python3 clang-format-14
  python3-dev python3-venv pybind11-dev python3-numpy python3-pytest python3-matplotlib python3-scipy
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}" >&2
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
