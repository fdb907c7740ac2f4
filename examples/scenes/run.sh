#!/usr/bin/env bash
# The seed paper's three scenes, one command each, on NP ranks (default 2), with the resolved fluid
# and the wet collision law; each run is followed by its analysis (printed table, plots, frames).
#   examples/scenes/run.sh settling [material ...]   Sec. 3.1: pvc teflon steel brass (default: all)
#   examples/scenes/run.sh dkt                       Sec. 3.2: drafting, kissing, tumbling
#   examples/scenes/run.sh sediment64                Sec. 3.3: 64 spheres settling in a closed box
#   examples/scenes/run.sh sediment64-tall           the same in a box of 16 d x 16 d x 64 d: room for the
#                                                    expansion and break-up (doc/scenes.md; 19 min)
#   examples/scenes/run.sh sediment64-density        the study of density ratios (4, 7.06, 10) in the tall
#                                                    box, three jitter seeds each (doc/scenes.md; ~2 h)
#   examples/scenes/run.sh sediment64-tall-resolution  the break-up of the paper's case at d = 8 and
#                                                    10 dx, three seeds each (doc/scenes.md; ~1.4 h more)
#   examples/scenes/run.sh sediment64-resolution     the 64-sphere scene's first 0.2 s at d = 6, 8, 10 dx
#   examples/scenes/run.sh report                    doc/scenes.md from the outputs (scene table, texts,
#                                                    plots and frames copied to doc/img/scenes/)
#   examples/scenes/run.sh all                       every scene above, then the report
# Environment: NP (ranks, default 2), LMP (default build/lmp), WETLB_OUTPUT_DIR (default
# examples/scenes/output), FRAMES (seconds between fluid VTK frames; 0: none).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
np=${NP:-2}
lmp=${LMP:-$here/../../build/lmp}
lmp=$(cd "$(dirname "$lmp")" && pwd)/$(basename "$lmp")
scene=${1:-settling}
shift || true
mpirun_flags=()
[ "$(id -u)" -eq 0 ] && mpirun_flags+=(--allow-run-as-root)
[ "$np" -gt "$(nproc)" ] && mpirun_flags+=(--oversubscribe)
out=${WETLB_OUTPUT_DIR:-$here/output}
export WETLB_OUTPUT_DIR=$out
mkdir -p "$out"
cd "$out"
run() {    # run LOG INPUT [lmp args ...]: mpirun, its wall time appended to walltimes.txt
  local log=$1 input=$2
  shift 2
  local t0=$SECONDS
  mpirun "${mpirun_flags[@]}" -np "$np" "$lmp" -in "$here/$input" -log "$log" "$@"
  echo "$log $np $((SECONDS - t0))" >> walltimes.txt
}
case "$scene" in
  settling)
    materials=("$@")
    [ ${#materials[@]} -eq 0 ] && materials=(pvc teflon steel brass)
    for m in "${materials[@]}"; do
      run "log.settling_neutral.$m" in.settling_neutral -var material "$m" -var frames "${FRAMES:-0.1}"
    done
    /usr/bin/python3 "$here/settling_neutral.py" "${materials[@]}"
    /usr/bin/python3 "$here/frames.py" settling "${materials[@]}" || echo "frames: skipped (see above)"
    echo "table: $out/settling_neutral.txt; plot: $out/settling_neutral.png; frames: $out/frames/;"
    echo "fluid for ParaView: $out/flow.MATERIAL.*.pvti; spheres: $out/spheres.MATERIAL.dump"
    ;;
  dkt)
    run log.dkt in.dkt -var frames "${FRAMES:-0.25}"
    /usr/bin/python3 "$here/dkt.py"
    /usr/bin/python3 "$here/frames.py" dkt || echo "frames: skipped (see above)"
    echo "plot: $out/dkt.png; frames: $out/frames/; fluid for ParaView: $out/dkt.*.pvti"
    ;;
  sediment64)
    run log.sediment64 in.sediment64 -var frames "${FRAMES:-0.1}" "$@"
    /usr/bin/python3 "$here/sediment64.py" log.sediment64
    /usr/bin/python3 "$here/frames.py" sediment64 || echo "frames: skipped (see above)"
    echo "table: $out/sediment64.txt; plot: $out/sediment64.png; frames: $out/frames/;"
    echo "fluid for ParaView: $out/sediment64.*.pvti; spheres: $out/spheres.sediment64.dump"
    ;;
  sediment64-tall)
    # the cluster breaks up after a fall of about 4.7 of its initial widths (doc/scenes.md): the
    # lowest layer starts 56 d above the floor, and the walls are 4.5 d from the outer spheres
    run log.sediment64-tall in.sediment64 -var height 64 -var width 16 -var time 0.85 \
      -var tag tall "$@"
    /usr/bin/python3 "$here/sediment64.py" --measures log.sediment64-tall spheres.tall.dump |
      tee "$out/sediment64_tall.txt"
    ;;
  sediment64-density)
    /usr/bin/python3 "$here/sediment64_density.py" --np "$np" --lmp "$lmp" "$@"
    ;;
  sediment64-tall-resolution)
    # the break-up of the paper's case at d = 8 and 10 dx, three seeds each (doc/scenes.md)
    /usr/bin/python3 "$here/sediment64_density.py" --resolution --np "$np" --lmp "$lmp" "$@"
    ;;
  sediment64-resolution)
    for r in 6 8 10; do
      run "log.sediment64.res$r" in.sediment64 -var res "$r" -var time 0.2 -var tag "res$r"
    done
    /usr/bin/python3 "$here/sediment64.py" --resolution log.sediment64.res6 log.sediment64.res8 \
      log.sediment64.res10
    ;;
  report)
    /usr/bin/python3 "$here/report.py"
    ;;
  all)
    for s in settling dkt sediment64 sediment64-resolution report; do "$here/run.sh" "$s"; done
    ;;
  *)
    echo "run.sh: unknown scene $scene (settling, dkt, sediment64, sediment64-tall, sediment64-density, sediment64-tall-resolution, sediment64-resolution, report, all)" >&2
    exit 2
    ;;
esac
