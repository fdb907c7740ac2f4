#!/usr/bin/env bash
# Build LAMMPS itself (core + LATBOLTZ, the package of fix lb/fluid) from the Debian source package
# in .deps/lammps-src, for the peer figure of bench/lb_benchmark.py --peer. About 5 minutes on 2
# cores. Prints the path of the lmp it built.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
src=${LAMMPS_SOURCE_DIR:-$here/.deps/lammps-src}
out=${WETLB_PEER_BUILD:-$here/.deps/lammps-peer}
if [ ! -x "$out/lmp" ]; then
  cmake -S "$src/cmake" -B "$out" -D CMAKE_BUILD_TYPE=Release -D PKG_LATBOLTZ=on -D BUILD_MPI=on \
    -D LAMMPS_EXCEPTIONS=off -D BUILD_OMP=off -D PKG_GRANULAR=off >"$out.cmake.log" 2>&1 || {
    tail -20 "$out.cmake.log" >&2
    exit 1
  }
  cmake --build "$out" -j "$(nproc)" >"$out.build.log" 2>&1 || {
    tail -20 "$out.build.log" >&2
    exit 1
  }
fi
echo "$out/lmp"
