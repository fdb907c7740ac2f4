#!/usr/bin/python3
"""fix lb/ibm writes VTK XML image data that VTK's own reader (as ParaView) opens: a Poiseuille flow
on 2 ranks is read back with vtkXMLPImageDataReader and checked node by node against the analytic
profile (TRT with the magic parameter is exact).
  lb_vtk.py --lmp build/lmp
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

script = """
units lj
boundary p p f
atom_style sphere
region box block 0 4 0 3 0 16
create_box 1 box
timestep 1.0
fix fluid all lb/ibm 2.0 0.3333333333333333 1.0 bodyforce 2e-5 0 0 vtk 12000 flow
run 12000
"""
work = regress.tempfile.mkdtemp(prefix="wetlb-vtk-")
with open(os.path.join(work, "in.vtk"), "w") as fh:
    fh.write(script)
rc, log, screen = regress.run_lammps(args.lmp, os.path.join(work, "in.vtk"), 2, work)
if rc != 0:
    print(screen[-2000:])
    print("FAIL lb_vtk: lmp failed")
    sys.exit(1)
dims, origin, spacing, vel, rho = read_fluid(os.path.join(work, "flow.12000.pvti"))
failures = []
if tuple(dims) != (4, 3, 16):
    failures.append(f"dimensions {dims}, expected (4, 3, 16)")
if abs(origin[2]) > 1e-12 or abs(spacing[0] - 1.0) > 1e-12:
    failures.append(f"origin {origin} spacing {spacing}")
mu, force, height = 1.0 / 3.0, 2e-5, 16.0
worst = 0.0
for k in range(dims[2]):
    z = origin[2] + (k + 0.5) * spacing[2]
    exact = force * z * (height - z) / (2 * mu)
    worst = max(worst, float(abs(vel[k, :, :, 0] - exact).max()) / (force * height**2 / (8 * mu)))
density_error = float(abs(rho - 2.0).max())
print(f"  read {dims[0]} x {dims[1]} x {dims[2]} nodes from 2 pieces; largest error of u_x / u_max "
      f"{worst:.3e}; largest |rho - rho_f| {density_error:.3e}")
if worst > 1e-9:
    failures.append(f"velocity profile off by {worst:.3g} of u_max")
if density_error > 1e-9:
    failures.append(f"density off by {density_error:.3g}")
regress.shutil.rmtree(work, ignore_errors=True)
for f in failures:
    print("  " + f)
print("FAIL lb_vtk" if failures else "PASS lb_vtk")
sys.exit(1 if failures else 0)
