#!/usr/bin/env bash
# Run the fluid example on NP ranks (default 2) with the built lmp and plot it.
#   examples/fluid/run.sh [NP] [path/to/lmp]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
np=${1:-2}
lmp=${2:-$here/../../build/lmp}
lmp=$(cd "$(dirname "$lmp")" && pwd)/$(basename "$lmp")
flags=()
[ "$(id -u)" -eq 0 ] && flags+=(--allow-run-as-root)
[ "$np" -gt "$(nproc)" ] && flags+=(--oversubscribe)
out=${WETLB_OUTPUT_DIR:-$here/output}
mkdir -p "$out"
cd "$out"
mpirun "${flags[@]}" -np "$np" "$lmp" -in "$here/in.channel" -log log.channel
/usr/bin/python3 "$here/plot.py" "${@:3}"
echo "plot: $out/channel.png; ParaView: $out/channel.*.pvti"
