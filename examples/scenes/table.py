#!/usr/bin/python3
"""The README's scene table from the runs in the output directory: scene, command, lattice, steps,
simulated time, wall time on the ranks it ran on (from the logs and run.sh's walltimes.txt).
  table.py"""
import os
import re

from scene_tools import out_path, read_thermo, walltime

SCENES = [
    ("log.settling_neutral.pvc", "Sec. 3.1, PVC", "run.sh settling pvc",
     "Figs. 3-4: slides around the neutrally buoyant sphere, rests on the floor"),
    ("log.settling_neutral.teflon", "Sec. 3.1, Teflon", "run.sh settling teflon",
     "Figs. 3-4: leaves contact sooner than PVC"),
    ("log.settling_neutral.steel", "Sec. 3.1, steel", "run.sh settling steel",
     "Figs. 3-4: leaves contact sooner still, bounces on the floor"),
    ("log.settling_neutral.brass", "Sec. 3.1, brass", "run.sh settling brass",
     "Figs. 3-4: the brass sphere bounces at the bottom wall"),
    ("log.dkt", "Sec. 3.2, drafting-kissing-tumbling", "run.sh dkt",
     "Figs. 5-6: drafting, kiss, tumble, both land"),
    ("log.sediment64", "Sec. 3.3, 64 spheres", "run.sh sediment64",
     "Fig. 7: a 4 x 4 x 4 array of brass spheres settles to rest"),
]


def lattice(log):
    with open(out_path(log)) as fp:
        for line in fp:
            m = re.search(r"D3Q19 lattice (\d+) x (\d+) x (\d+) nodes", line)
            if m:
                return "x".join(m.groups())
    return "-"


def loop_time(log):
    total, ranks = 0.0, None
    with open(out_path(log)) as fp:
        for line in fp:
            m = re.match(r"Loop time of ([0-9.eE+-]+) on (\d+) procs", line)
            if m:
                total += float(m.group(1))
                ranks = int(m.group(2))
    return total, ranks


def main():
    rows = ["| scene | command (in `examples/scenes/`) | lattice | steps | simulated | wall time | "
            "reproduces |",
            "|---|---|---|---|---|---|---|"]
    for log, name, command, what in SCENES:
        if not os.path.exists(out_path(log)):
            continue
        th = read_thermo(log)
        w = walltime(log)
        loop, ranks = loop_time(log)
        wall = f"{w[1] / 60:.1f} min on {w[0]} ranks" if w else f"{loop / 60:.1f} min (loop) on {ranks}"
        rows.append(f"| {name} | `{command}` | {lattice(log)} | {th['Step'][-1]:.0f} | "
                    f"{th['v_t'][-1]:.2f} s | {wall} | {what} |")
    text = "\n".join(rows)
    print(text)
    open(out_path("scenes_table.md"), "w").write(text + "\n")


if __name__ == "__main__":
    main()
