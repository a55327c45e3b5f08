#!/usr/bin/env bash
# Installs the Debian 12 packages the project needs that are not installed yet (run as root).
# Everything comes from Debian: no pip, no downloads.
set -euo pipefail

packages=(
  g++ make cmake                  # toolchain
  libeigen3-dev                   # dense and sparse linear algebra
  libceres-dev                    # static equilibrium solver
  libspectra-dev                  # sparse eigensolvers (modes, buckling; header-only)
  nlohmann-json3-dev              # scene files
  libgtest-dev                    # tests
  libbenchmark-dev                # benchmarks
  python3 python3-sympy           # code generator (generated/ comes from Debian's SymPy)
  python3-matplotlib              # plots (ancf.plot, the studies)
  pybind11-dev python3-pybind11   # the Python package's compiled module
  python3-numpy python3-pytest    # the Python package and its tests
  python3-mpi4py openmpi-bin      # parameter sweeps on MPI (ancf.sweep)
  python3-distributed             # parameter sweeps on Dask
  clang libclang-rt-14-dev        # the scene fuzzer (libFuzzer, ASan, UBSan: fuzz/README.md)
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if ((${#missing[@]} == 0)); then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "install_deps: must run as root to install packages" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
