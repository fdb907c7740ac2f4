#!/usr/bin/env bash
# Fresh Debian 12 machine -> the whole test suite: set up, build, run every test with ctest
# (unit tests of the pure physics, the plugin, and the LAMMPS regression and bad-input cases).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/build.sh"
cd "$here/build"
ctest --output-on-failure -j "$(nproc)"
