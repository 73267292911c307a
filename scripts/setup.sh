#!/usr/bin/env bash
# Installs quadtune's dependencies from Debian's packages, then configures and builds it (Release)
# into build/. Works as root (CI) and through sudo for an ordinary user; installs nothing that is
# already there. Usage: scripts/setup.sh   (numpy, matplotlib and cmaes, which the tests and
# studies/optbench_reference.py use, are installed with the rest, and chromium, in which a test
# renders the report pages)
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then sed -n '2,/^[^#]/s/^# \{0,1\}//p' "$0"; exit 0; fi
cd "$(dirname "$0")/.."

packages=(build-essential cmake git pkg-config libeigen3-dev libnlopt-dev libnlopt-cxx-dev
          libceres-dev libpagmo-dev libboost-program-options-dev libfmt-dev libgtest-dev libbenchmark-dev
          python3 python3-yaml python3-dev pybind11-dev python3-numpy python3-matplotlib
          python3-cmaes libopenmpi-dev openmpi-bin chromium)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if ((${#missing[@]} > 0)); then
  if [[ $(id -u) -eq 0 ]]; then
    as_root=()
  elif command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
  else
    echo "setup: need root or sudo to install: ${missing[*]}" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  "${as_root[@]}" apt-get update -qq
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
