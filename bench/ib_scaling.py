#!/usr/bin/python3
"""Scaling of the immersed-boundary coupling of fix lb/ibm with the number of spheres, through the
built lmp: spheres on a cubic array in a closed box, each case run coupled and with the same
lattice alone (an empty group), on 1 and 2 ranks. Prints per case the time per lattice step of
both, the coupling's part of it (from the split fix lb/ibm prints), the coupling per marker and
step (constant if the cost grows linearly with the markers), and LAMMPS's memory per rank of the
coupled run (fix lb/ibm counts the populations, the force field, the velocity window and the
markers).

  case        spheres  d (dx)  box     solid fraction
  one            1      12     80x80x128  0.05 %   (a single sphere: no fixed cost per step)
  8              8      12     96^3       0.8 %
  64            64      12     96^3       6.5 %    (bench/ib_benchmark.py's case)
  512          512      10     96^3      30 %      (gaps of 2 dx: the spheres' windows overlap)
  1000        1000       6     128^3      5.4 %

  bench/ib_scaling.py [--build build] [--steps N] [--ranks 1 2] [--cases one 8 64 512 1000]
"""
import argparse
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ib_benchmark import run_script  # noqa: E402

SCRIPT = """
units           lj
atom_style      sphere
atom_modify     map array
boundary        f f f
region          box block 0 {nx} 0 {ny} 0 {nz}
create_box      2 box
{atoms}
set             type 1 diameter {d} density 7.06
set             type 2 diameter {d} density 7.06
timestep        1.0
group           coupled type {coupled}
fix             fluid coupled lb/ibm 1.0 $(1/6) 1.0 retraction 0.3    # the markers of the figures in doc/performance.md
fix             grav all gravity 1e-5 vector 0 0 -1
fix             integ all nve/sphere
thermo          0
run             3
run             {steps}
"""

# name: (spheres per dimension, diameter, box)
CASES = {
    "one": (1, 12.0, (80, 80, 128)),
    "8": (2, 12.0, (96, 96, 96)),
    "64": (4, 12.0, (96, 96, 96)),
    "512": (8, 10.0, (96, 96, 96)),
    "1000": (10, 6.0, (128, 128, 128)),
}


def run(lmp, np_, script):
    """(lattice s, coupling s, marker passes, memory MB per rank max) of the last run"""
    text = run_script(lmp, np_, script)
    lattice, coupling = map(float, re.findall(
        r"([0-9.eE+-]+) s in lattice steps, of which ([0-9.eE+-]+) s in the", text)[-1])
    passes = re.findall(r"s in ([0-9]+) marker passes", text)
    memory = re.findall(r"memory allocation \(min/avg/max\) = \S+ \| \S+ \| (\S+) Mbytes", text)
    return lattice, coupling, int(passes[-1]) if passes else 0, float(memory[-1])


def atoms(per_dim, box):
    """a cubic array, slightly off the lattice symmetry, ids in creation order"""
    lines = []
    spacing = [b / per_dim for b in box]
    for k in range(per_dim):
        for j in range(per_dim):
            for i in range(per_dim):
                x = (i + 0.5) * spacing[0] + 0.13 * (j % 4)
                y = (j + 0.5) * spacing[1] + 0.11 * (k % 4)
                z = (k + 0.5) * spacing[2]
                lines.append(f"create_atoms 1 single {x:.3f} {y:.3f} {z:.3f}")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--build", default=os.path.join(here, "..", "build"))
    parser.add_argument("--steps", type=int, default=40)
    parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    args = parser.parse_args()
    lmp = os.path.abspath(os.path.join(args.build, "lmp"))
    iterations = 2    # direct-forcing passes per lattice step (the fix's default)
    print(f"{args.steps} lattice steps per run; times per lattice step")
    print(f"{'case':>5} {'ranks':>5} {'spheres':>7} {'d':>4} {'box':>11} {'phi':>6} "
          f"{'markers':>8} {'fluid ms':>9} {'coupled ms':>11} {'coupling ms':>12} "
          f"{'share':>6} {'ns/marker':>10} {'MB/rank':>8}")
    for name in args.cases:
        per_dim, d, box = CASES[name]
        count = per_dim ** 3
        nodes = box[0] * box[1] * box[2]
        phi = count * math.pi / 6 * d ** 3 / nodes
        text = atoms(per_dim, box)
        for np_ in args.ranks:
            fmt = dict(nx=box[0], ny=box[1], nz=box[2], atoms=text, d=d, steps=args.steps)
            fluid, *_ = run(lmp, np_, SCRIPT.format(coupled=2, **fmt))
            lattice, coupling, passes, memory = run(lmp, np_, SCRIPT.format(coupled=1, **fmt))
            # markers on rank 0 (all of them on one rank)
            markers = passes / (iterations * args.steps)
            step = 1e3 / args.steps
            per_marker = 1e9 * coupling / (args.steps * markers) if markers else float("nan")
            print(f"{name:>5} {np_:5d} {count:7d} {d:4g} {'x'.join(map(str, box)):>11} "
                  f"{100 * phi:5.1f}% {markers:8.0f} {fluid * step:9.2f} {lattice * step:11.2f} "
                  f"{coupling * step:12.2f} {100 * coupling / lattice:5.1f}% {per_marker:10.1f} "
                  f"{memory:8.1f}")


if __name__ == "__main__":
    main()
