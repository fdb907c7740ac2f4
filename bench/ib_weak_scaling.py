#!/usr/bin/python3
"""MPI traffic of fix lb/ibm per rank and lattice step at a fixed load per rank (weak scaling).

Each rank holds one 48 x 48 x 96 block of the lattice (a column of P blocks along z: box 48 x 48 x
96 P dx, walls in z, periodic in x and y) and 8 spheres of d = 8 dx (a 2 x 2 x 2 array in its
block, density ratio 2, falling under gravity), P = 1, 2, 4, 8, 16 ranks. Ranks beyond the cores
are oversubscribed: the counts do not depend on the cores, timings would, and none is taken. The
traffic comes from ../shared/tools/mpicount (PMPI interposition, LD_PRELOAD): point-to-point bytes
sent, collective bytes received, messages, partners. Per lattice step: the same case run for two
step counts, the difference divided by the steps between (the set-up cancels).

  dense: the spheres straddle every block face instead (a 2 x 2 x 2 array centred on the block's
  corner, so that each sphere's kernel and impulse flow reach the neighbouring blocks).

Targets (printed as PASS or FAIL): collective bytes per rank and lattice step constant within
10 % + 1 kB from 1 to 16 ranks; point-to-point bytes per rank constant within 10 % from 4 ranks on;
at most 26 partners per rank.

  bench/ib_weak_scaling.py --lmp build/lmp [--mpicount DIR/mpicount.so] [--ranks 1 2 4 8 16]
                           [--layout spread|dense|both] [--steps 10 30]
"""
import argparse
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import mpicount_runs  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--lmp", required=True)
parser.add_argument("--mpicount", help="mpicount.so (default: built from ../shared/tools/mpicount)")
parser.add_argument("--ranks", type=int, nargs="+", default=[1, 2, 4, 8, 16])
parser.add_argument("--layout", choices=("spread", "dense", "both"), default="both")
parser.add_argument("--steps", type=int, nargs=2, default=[10, 30])
args = parser.parse_args()

BLOCK = (48, 48, 96)
D = 8.0

INPUT = """
units lj
atom_style sphere
atom_modify map array
boundary p p f
processors 1 1 {P}
region box block 0 {lx} 0 {ly} 0 {lz}
create_box 1 box
{atoms}
set type 1 diameter {d} density 2.0
timestep 1.0
fix fluid all lb/ibm 1.0 0.1 1.0
fix grav all gravity 1e-5 vector 0 0 -1
fix integ all nve/sphere
neigh_modify every 1 delay 0 check no
thermo 0
run {steps}
"""


def positions(P, layout):
    """8 spheres per block: a 2 x 2 x 2 array inside it (spread) or across its corner (dense)"""
    out = []
    for p in range(P):
        z0 = p * BLOCK[2]
        for i in range(2):
            for j in range(2):
                for k in range(2):
                    if layout == "spread":
                        x = BLOCK[0] * (0.25 + 0.5 * i)
                        y = BLOCK[1] * (0.25 + 0.5 * j)
                        z = z0 + BLOCK[2] * (0.25 + 0.5 * k)
                    else:
                        # across the block's lower corner (periodic in x and y); in z across the
                        # face with the block below, or near the floor for the lowest block
                        x = (i - 0.5) * 1.2 * D % BLOCK[0]
                        y = (j - 0.5) * 1.2 * D % BLOCK[1]
                        z = z0 + (k - 0.5) * 1.2 * D if p > 0 else z0 + D + k * 1.2 * D
                    out.append((x + 0.1, y + 0.2, z + 0.3))
    return out


def counts(work, P, layout, steps, so):
    atoms = "\n".join(f"create_atoms 1 single {x:.4f} {y:.4f} {z:.4f}"
                      for x, y, z in positions(P, layout))
    path = os.path.join(work, "in.weak")
    with open(path, "w") as fh:
        fh.write(INPUT.format(P=P, lx=BLOCK[0], ly=BLOCK[1], lz=BLOCK[2] * P, atoms=atoms, d=D,
                              steps=steps))
    out = os.path.join(work, f"counts.{P}.{layout}.{steps}.txt")
    return mpicount_runs.run_counted(args.lmp, P, path, out, so, work)


def main():
    so = mpicount_runs.library(args.mpicount)
    layouts = ["spread", "dense"] if args.layout == "both" else [args.layout]
    ok = True
    n1, n2 = args.steps
    with tempfile.TemporaryDirectory(prefix="wetlb-weak-") as work:
        for layout in layouts:
            print(f"{layout}: {BLOCK[0]} x {BLOCK[1]} x {BLOCK[2]} nodes and 8 spheres of d = "
                  f"{D:g} dx per rank; per rank and lattice step (steps {n1} -> {n2}), the "
                  "largest over the ranks")
            print("| ranks | spheres | point-to-point bytes | collective bytes | messages | "
                  "partners |")
            print("|---|---|---|---|---|---|")
            table = []
            for P in args.ranks:
                a = counts(work, P, layout, n1, so)
                b = counts(work, P, layout, n2, so)
                worst = mpicount_runs.per_step(a, b, n2 - n1)
                table.append((P, worst))
                print(f"| {P} | {8 * P} | {worst[0]:,.0f} | {worst[1]:,.0f} | "
                      f"{worst[2] + worst[3]:,.1f} | {worst[4]:.0f} |")
            coll = [w[1] for _, w in table]
            p2p = [w[0] for P, w in table if P >= 4]
            coll_ok = max(coll) <= 1.1 * min(coll) + 1000.0
            p2p_ok = not p2p or max(p2p) <= 1.1 * min(p2p)
            partners_ok = all(w[4] <= 26 for _, w in table)
            for name, good in (("collective bytes constant within 10 % + 1 kB", coll_ok),
                               ("point-to-point bytes constant within 10 % from 4 ranks",
                                p2p_ok),
                               ("at most 26 partners per rank", partners_ok)):
                print(f"{'PASS' if good else 'FAIL'} {layout}: {name}")
                ok = ok and good
    return 0 if ok else 1


sys.exit(main())
