#!/usr/bin/env bash
# Fresh Debian 12 machine -> the whole test suite on both LAMMPS hosts:
#  1. Debian 12's LAMMPS (29 Sep 2021) in build/: every test (unit tests of the pure physics, the
#     plugin, the LAMMPS and LIGGGHTS regression cases, the bad-input cases, the validation);
#  2. LAMMPS 4 Feb 2025, built from Debian 13's source package into .deps/ by
#     scripts/setup-lammps-current.sh (once; later runs reuse it), in build-lammps2025/: every case
#     that goes through LAMMPS (lammps.*, plugin.*, error.*, ib.*, examples.*), against the same
#     reference logs, and the plugin in that LAMMPS's own lmp (plugin load).
# The lattice kernels are built for baseline x86-64 (WETLB_NATIVE=OFF), not -march=native: the
# reference logs are compared at 1e-12, and -march=native lets the compiler fuse multiply-adds on
# CPUs that have FMA, which changes the last bits of the fluid from one CPU to another. Warnings
# of the project's code are errors here (WETLB_WERROR).
#
# Arguments go to ctest on both hosts, e.g. -L quick for the quick tier (unit tests and a short
# case of every style, the coupled path and the plugin).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=$(nproc)

"$here/scripts/build.sh" -DWETLB_NATIVE=OFF -DWETLB_WERROR=ON
(cd "$here/build" && ctest --output-on-failure -j "$jobs" "$@")

current=$("$here/scripts/setup-lammps-current.sh" | tail -n 1)
cmake -S "$here" -B "$here/build-lammps2025" -DCMAKE_BUILD_TYPE=Release -DWETLB_NATIVE=OFF \
  -DWETLB_WERROR=ON -DWETLB_LIGGGHTS=OFF -DLAMMPS_DIR="$current/lib/cmake/LAMMPS" \
  -DLAMMPS_SOURCE_DIR="$(dirname "$current")/lammps-4Feb2025" \
  -DWETLB_FOREIGN_PLUGIN="$here/build/wetlbplugin.so" >/dev/null
cmake --build "$here/build-lammps2025" -j "$jobs" --target lmp wetlbplugin test_plugin
(cd "$here/build-lammps2025" &&
  ctest --output-on-failure -j "$jobs" -R '^(lammps|plugin|error|ib|examples)\.' "$@")
