#!/usr/bin/env bash
# Fresh Debian 12 machine -> the whole test suite: set up, build, run every test with ctest
# (unit tests of the pure physics, the plugin, and the LAMMPS regression and bad-input cases).
# The lattice kernels are built for baseline x86-64 (WETLB_NATIVE=OFF), not -march=native: the
# reference logs are compared at 1e-12, and -march=native lets the compiler fuse multiply-adds on
# CPUs that have FMA, which changes the last bits of the fluid from one CPU to another. Warnings
# of the project's code are errors here (WETLB_WERROR).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/build.sh" -DWETLB_NATIVE=OFF -DWETLB_WERROR=ON
cd "$here/build"
ctest --output-on-failure -j "$(nproc)"
