#!/usr/bin/env bash
# Fresh Debian 12 machine -> the default example: set up, build, run examples/collision on 2 ranks
# with mpirun and plot it (examples/collision/output/*.png).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/build.sh"
"$here/examples/collision/run.sh" "${1:-2}" "$here/build/lmp"
