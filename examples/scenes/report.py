#!/usr/bin/python3
"""doc/scenes.md from the outputs of run.sh (settling, dkt, sediment64, sediment64-resolution) in
the output directory: the scene table, each analysis's printed text, and the plots and frame
sequences copied to doc/img/scenes/. Nothing in it is typed in by hand.
  report.py"""
import os
import shutil
import subprocess
import sys

from scene_tools import HERE, out_path

ROOT = os.path.dirname(os.path.dirname(HERE))
DOC = os.path.join(ROOT, "doc", "scenes.md")
IMG = os.path.join(ROOT, "doc", "img", "scenes")


def text(name):
    path = out_path(name)
    return open(path).read().rstrip() if os.path.exists(path) else None


def image(name, alt):
    src = out_path(name)
    if not os.path.exists(src):
        return []
    os.makedirs(IMG, exist_ok=True)
    base = name.replace("/", "_")    # frames/dkt.png -> frames_dkt.png, apart from dkt.png
    dst = os.path.join(IMG, base)
    shutil.copyfile(src, dst)
    return [f"![{alt}](img/scenes/{base})", ""]


def main():
    table = subprocess.run([sys.executable, os.path.join(HERE, "table.py")], capture_output=True,
                           text=True, check=True).stdout.rstrip()
    lines = ["# The seed paper's scenes", "",
             "Written by `examples/scenes/report.py` from the output of `examples/scenes/run.sh` "
             "(`settling`, `dkt`, `sediment64`, `sediment64-resolution`); every number below is "
             "printed by the scene's own analysis script from its run. Wall times on the 2-core "
             "machine the runs were made on (other jobs may have run beside them).", "",
             table, ""]
    s = text("settling_neutral.txt")
    if s:
        lines += ["## Sec. 3.1: a settling sphere onto a neutrally buoyant one", "",
                  "`run.sh settling` (`in.settling_neutral`, `settling_neutral.py`): per Table 1 "
                  "material, the time in contact (surface gap below 2 dx) with the neutrally "
                  "buoyant sphere, its displacement, the impacts with it and with the floor (the "
                  "floor impacts include the impulses that hold the sphere at rest, one per step), "
                  "the largest rebound, and the paper's two statements checked:", "",
                  "```", s, "```", ""]
        lines += image("settling_neutral.png", "Sec. 3.1 trajectories")
        for m in ("pvc", "teflon", "steel", "brass"):
            lines += image(f"frames/settling_neutral.{m}.png", f"Sec. 3.1 {m} frames")
    s = text("dkt.txt")
    if s:
        lines += ["## Sec. 3.2: drafting, kissing, tumbling", "", "`run.sh dkt` (`in.dkt`, `dkt.py`):",
                  "", "```", s, "```", ""]
        lines += image("dkt.png", "Sec. 3.2 trajectories and velocities")
        lines += image("frames/dkt.png", "Sec. 3.2 frames")
    s = text("sediment64.txt")
    if s:
        lines += ["## Sec. 3.3: 64 spheres", "",
                  "`run.sh sediment64` (`in.sediment64`, `sediment64.py`; the box and spacing are "
                  "chosen and explained in the input's header):", "", "```", s, "```", ""]
        lines += image("sediment64.png", "Sec. 3.3 cluster statistics")
        lines += image("frames/sediment64.png", "Sec. 3.3 frames")
    s = text("sediment64_resolution.txt")
    if s:
        lines += ["### Its error at the default resolution", "",
                  "`run.sh sediment64-resolution`: the first 0.2 s at d = 6, 8 and 10 dx (the "
                  "finest affordable here), compared at t = 0.1 and 0.2 s:", "",
                  "```", s, "```", ""]
    with open(DOC, "w") as fp:
        fp.write("\n".join(lines) + "\n")
    print(f"report: {DOC}")


if __name__ == "__main__":
    main()
