#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-3.0-or-later
# Installs the Debian 12 packages tomodem needs, skipping those already present.
# Idempotent; never prompts (CI=true or not); explains what to do when it cannot install.
set -euo pipefail

packages=(
    build-essential cmake pkg-config
    libopencv-dev libtiff-dev libcgal-dev libeigen3-dev libhdf5-dev hdf5-tools
    libopenvdb-dev libopenvdb-tools libtbb-dev libboost-dev libboost-iostreams-dev libblosc-dev
    libcli11-dev nlohmann-json3-dev libtoml11-dev libssl-dev libfmt-dev zlib1g-dev
    libgtest-dev libbenchmark-dev gnuplot-nox time jq help2man
    # Tests only: clang and its libFuzzer and sanitizer runtimes for the harnesses of tests/fuzz/.
    clang libclang-rt-14-dev
    # Tests only: the peer codes that read import-packing's files, and h5py for the Python
    # example. YADE is tested when present but not installed here (about 900 MB).
    liggghts lammps python3-h5py
    # Tests only: teem's unu, the NRRD format's reference implementation (about 3 MB).
    teem-apps
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all ${#packages[@]} Debian packages present"
    exit 0
fi

echo "install-deps: missing: ${missing[*]}"
if [ "$(id -u)" -eq 0 ]; then
    sudo=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    sudo=(sudo -n)
else
    echo "install-deps: error: not root and no password-less sudo; run as root:" >&2
    echo "  apt-get update && apt-get install -y ${missing[*]}" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${#missing[@]} packages"
