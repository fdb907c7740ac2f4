#!/usr/bin/python3
"""fix lb/ibm writes VTK XML image data that VTK's own reader (as ParaView) opens: a Poiseuille flow
on 2 ranks is read back with vtkXMLPImageDataReader and checked node by node against the analytic
profile (TRT with the magic parameter is exact): to 1e-9 of u_max with vtk_precision double, to
float32's rounding (2^-24 relative, bound 1e-6) with the default float; the float values take at
most 0.51 of the double ones' bytes.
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

SCRIPT = """
units lj
boundary p p f
atom_style sphere
region box block 0 4 0 3 0 16
create_box 1 box
timestep 1.0
fix fluid all lb/ibm 2.0 0.3333333333333333 1.0 bodyforce 2e-5 0 0 vtk 12000 flow {precision}
run 12000
"""


def appended_bytes(path):
    """bytes of the raw appended block of a .vti (the values and their byte counts)"""
    data = open(path, "rb").read()
    start = data.index(b'<AppendedData encoding="raw">\n_') + len(b'<AppendedData encoding="raw">\n_')
    return data.rindex(b"\n</AppendedData>") - start


def check(precision, bound):
    """the profile read back; (failures, bytes of the pieces)"""
    work = regress.tempfile.mkdtemp(prefix="wetlb-vtk-")
    with open(os.path.join(work, "in.vtk"), "w") as fh:
        fh.write(SCRIPT.format(precision=f"vtk_precision {precision}" if precision else ""))
    rc, log, screen = regress.run_lammps(args.lmp, os.path.join(work, "in.vtk"), 2, work)
    if rc != 0:
        print(screen[-2000:])
        return [f"lmp failed ({precision or 'default'})"], 0
    dims, origin, spacing, vel, rho = read_fluid(os.path.join(work, "flow.12000.pvti"))
    size = sum(appended_bytes(os.path.join(work, f"flow.12000.{r}.vti")) for r in range(2))
    vel, rho = vel.astype(float), rho.astype(float)    # errors in double, not in the file's type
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
    density_error = float(abs(rho - 2.0).max()) / 2.0
    print(f"  {precision or 'default (float)'}: read {dims[0]} x {dims[1]} x {dims[2]} nodes from "
          f"2 pieces, {size} bytes of values; largest error of u_x / u_max {worst:.3e}; largest "
          f"|rho - rho_f| / rho_f {density_error:.3e}")
    if worst > bound:
        failures.append(f"velocity profile off by {worst:.3g} of u_max (bound {bound:g})")
    if density_error > bound:
        failures.append(f"density off by {density_error:.3g} (bound {bound:g})")
    regress.shutil.rmtree(work, ignore_errors=True)
    return failures, size


failures, double_size = check("double", 1e-9)
f, float_size = check("", 1e-6)
failures += f
if not float_size <= 0.51 * double_size:
    failures.append(f"float32 values {float_size} bytes, not at most 0.51 of float64's {double_size}")
for f in failures:
    print("  " + f)
print("FAIL lb_vtk" if failures else "PASS lb_vtk")
sys.exit(1 if failures else 0)
