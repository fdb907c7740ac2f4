#!/usr/bin/env bash
# Seed paper, Sec. 3.1: a settling sphere hits a neutrally buoyant one in glycerine, resolved fluid
# and wet collisions, on NP ranks (default 2); plots the trajectories (output/settling_neutral.png).
# With the scene name dkt instead of materials: Sec. 3.2, drafting-kissing-tumbling (output/dkt.png).
#   examples/scenes/run.sh [NP] [path/to/lmp] [material ... | dkt]   (default material: pvc)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
np=${1:-2}
lmp=${2:-$here/../../build/lmp}
lmp=$(cd "$(dirname "$lmp")" && pwd)/$(basename "$lmp")
shift $(( $# > 2 ? 2 : $# ))
materials=("$@")
[ ${#materials[@]} -eq 0 ] && materials=(pvc)
mpirun_flags=()
[ "$(id -u)" -eq 0 ] && mpirun_flags+=(--allow-run-as-root)
[ "$np" -gt "$(nproc)" ] && mpirun_flags+=(--oversubscribe)
out=${WETLB_OUTPUT_DIR:-$here/output}
mkdir -p "$out"
cd "$out"
if [ "${materials[*]}" = dkt ]; then
  mpirun "${mpirun_flags[@]}" -np "$np" "$lmp" -in "$here/in.dkt" -var vtk 500 -log log.dkt
  /usr/bin/python3 "$here/plot.py" dkt
  echo "plot: $out/dkt.png; fluid for ParaView: $out/dkt.*.pvti; spheres: $out/spheres.dkt.dump"
  exit 0
fi
for m in "${materials[@]}"; do
  mpirun "${mpirun_flags[@]}" -np "$np" "$lmp" -in "$here/in.settling_neutral" -var material "$m" \
    -var vtk 100 -log "log.settling_neutral.$m"
done
/usr/bin/python3 "$here/plot.py" "${materials[@]}"
echo "plot: $out/settling_neutral.png; fluid for ParaView: $out/flow.*.pvti; spheres: $out/spheres.*.dump"
