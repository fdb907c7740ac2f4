#!/usr/bin/env bash
# Run the collision examples on NP ranks (default 2) with the built lmp and plot them.
#   examples/collision/run.sh [NP] [path/to/lmp]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
np=${1:-2}
lmp=${2:-$here/../../build/lmp}
lmp=$(cd "$(dirname "$lmp")" && pwd)/$(basename "$lmp")
mpirun_flags=()
[ "$(id -u)" -eq 0 ] && mpirun_flags+=(--allow-run-as-root)
[ "$np" -gt "$(nproc)" ] && mpirun_flags+=(--oversubscribe)
out=${WETLB_OUTPUT_DIR:-$here/output}
mkdir -p "$out"
cd "$out"
mpirun "${mpirun_flags[@]}" -np "$np" "$lmp" -in "$here/in.rebound" -log log.rebound.linear
mpirun "${mpirun_flags[@]}" -np "$np" "$lmp" -in "$here/in.rebound" -var law exponential -log log.rebound.exponential
mpirun "${mpirun_flags[@]}" -np "$np" "$lmp" -in "$here/in.oblique" -log log.oblique
/usr/bin/python3 "$here/plot.py"
echo "plots: $out/rebound.png $out/oblique.png"
