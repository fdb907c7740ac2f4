#!/usr/bin/python3
"""fix lb/ibm gives the same fluid on any processor grid: a flow with a body force, a moving wall and
an uneven lattice (7 x 5 x 9 nodes) run on 1 rank and on 2 and 4 ranks (processors 2 1 1, 1 2 1,
2 2 1, 1 1 2), its nodes read back from the VTK output and compared value by value; with A/B and
with AA streaming (every run against the 1-rank A/B run; 401 steps, so that AA ends after its push
step, at parity 1, where the state sits in the halos).
  lb_ranks.py --lmp build/lmp
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regress  # noqa: E402

from vtk_io import read_fluid  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--lmp", required=True)
args = parser.parse_args()

SCRIPT = """
units lj
boundary p f f
atom_style sphere
processors {grid}
region box block 0 7 0 5 0 9
create_box 1 box
timestep 1.0
fix fluid all lb/ibm 1.0 0.05 1.0 bodyforce 2e-5 -1e-5 0 wall_velocity zhi 0.01 0.005 0 wall_velocity ylo 0.003 0 -0.002 vtk 401 flow vtk_precision double streaming {streaming}
run 401
"""


def run(np_, grid, streaming):
    work = regress.tempfile.mkdtemp(prefix="wetlb-lbranks-")
    path = os.path.join(work, "in.ranks")
    with open(path, "w") as fh:
        fh.write(SCRIPT.format(grid=grid, streaming=streaming))
    rc, log, screen = regress.run_lammps(args.lmp, path, np_, work)
    if rc != 0:
        print(screen[-2000:])
        sys.exit(f"FAIL lb_ranks: lmp failed on {np_} ranks ({grid}, streaming {streaming})")
    _, _, _, velocity, density = read_fluid(os.path.join(work, "flow.401.pvti"))
    values = (velocity, density)
    regress.shutil.rmtree(work, ignore_errors=True)
    return values


reference = run(1, "1 1 1", "ab")
failed = False
GRIDS = ((2, "2 1 1"), (2, "1 2 1"), (4, "2 2 1"), (2, "1 1 2"))
for streaming, grids in (("ab", GRIDS), ("aa", ((1, "1 1 1"),) + GRIDS)):
    for np_, grid in grids:
        vel, rho = run(np_, grid, streaming)
        dv = float(abs(vel - reference[0]).max())
        dr = float(abs(rho - reference[1]).max())
        print(f"  streaming {streaming}, {np_} ranks, processors {grid}: largest difference "
              f"velocity {dv:.3g}, density {dr:.3g}")
        failed = failed or dv != 0.0 or dr != 0.0
print("FAIL lb_ranks: not bitwise identical" if failed else "PASS lb_ranks (bitwise)")
sys.exit(1 if failed else 0)
