#!/usr/bin/env bash
# Fresh Debian 12 machine -> the default example: set up, build, and run the seed paper's Sec. 3.1
# scene (a PVC sphere settling onto a neutrally buoyant one in glycerine: resolved fluid and wet
# collisions) on 2 ranks with mpirun; plot in examples/scenes/output/settling_neutral.png, the fluid
# for ParaView in examples/scenes/output/flow.*.pvti.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/build.sh"
NP=${1:-2} LMP="$here/build/lmp" "$here/examples/scenes/run.sh" settling pvc
