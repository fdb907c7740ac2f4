#!/usr/bin/python3
"""fix lb/ibm: second-order convergence of body-force Poiseuille flow under refinement.

BGK at tau = 1 (its wall slip error is O(dx^2)) for dx = 2, 1, 1/2 with diffusive time steps
(dt = dx^2), through the built lmp. Prints the error of the mean velocity at each resolution and the
observed orders; fails if an order falls outside [1.8, 2.2].
  lb_convergence.py --lmp build/lmp
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regress  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--lmp", required=True)
args = parser.parse_args()
errors = []
for dx, steps in ((2.0, 3000), (1.0, 12000), (0.5, 48000)):
    work = regress.tempfile.mkdtemp(prefix="wetlb-lbconv-")
    rc, log, screen = regress.run_lammps(
        args.lmp, os.path.join(regress.HERE, "inputs", "in.lb_poiseuille"), 1, work,
        ["-var", "op", "bgk", "-var", "dx", str(dx), "-var", "nsteps", str(steps)])
    regress.shutil.rmtree(work, ignore_errors=True)
    if rc != 0:
        print(screen[-2000:])
        print("FAIL lb_poiseuille_convergence: lmp failed")
        sys.exit(1)
    header, rows = regress.parse_thermo(log)[-1]
    err = rows[-1][header.index("v_errmean")]
    errors.append(err)
    print(f"  dx = {dx}: relative error of the mean velocity {err:.4e}")
orders = [math.log2(errors[i] / errors[i + 1]) for i in range(len(errors) - 1)]
print("  observed orders: " + ", ".join(f"{o:.3f}" for o in orders))
if all(1.8 <= o <= 2.2 for o in orders):
    print("PASS lb_poiseuille_convergence")
    sys.exit(0)
print("FAIL lb_poiseuille_convergence: order outside [1.8, 2.2]")
sys.exit(1)
