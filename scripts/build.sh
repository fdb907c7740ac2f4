#!/usr/bin/env bash
# Set up a Debian 12 machine (packages and the matching LAMMPS source headers) and build WETLB;
# arguments go to cmake (e.g. -DWETLB_NATIVE=OFF).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup-debian.sh"
cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$here/build" -j "$(nproc)"
