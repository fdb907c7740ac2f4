#!/usr/bin/python3
"""Cost of the immersed-boundary coupling of fix lb/ibm through the built lmp: a closed box of
96^3 nodes with 64 spheres of d = 12 dx (4 x 4 x 4, the size of the paper's sedimentation scene)
against the same lattice without spheres, on 1 and 2 ranks. Prints the throughput of both (million
lattice updates per second), the coupling's share, the time per sphere per lattice step, and the
fluid's own part of a coupled lattice step against a plain one (the kernel reads the force field on
the rows the spheres touch), from the timing lines fix lb/ibm prints after each run; and the time
per marker per direct-forcing pass (interpolation and spreading, rank 0) against a bound from the
bytes a pass must move at the machine's copy bandwidth (measured here, indicative):
  compulsory: each node of a sphere's window ball once (its 64-byte window record, u*, 1 / 2 rho,
              the spread force and rho, read and written: 128 B) plus the marker data (the Marker
              record, 320 B, read once: an isolated sphere's markers interpolate and spread while
              they are in cache; force and slip written: about 370 B),
  no reuse:   every stencil node's record read or written from memory for each marker (27 nodes:
              32 B to interpolate, 128 B to spread) plus the marker data.
  bench/ib_benchmark.py [--build build] [--steps N] [--diameter D]
"""
import argparse
import os
import re
import subprocess
import sys
import math
import tempfile
import time

SCRIPT = """
units           lj
atom_style      sphere
atom_modify     map array
boundary        f f f
region          box block 0 {n} 0 {n} 0 {n}
create_box      1 box
{atoms}
timestep        1.0
group           coupled {group}
fix             fluid coupled lb/ibm 1.0 $(1/6) 1.0 retraction 0.3    # as bytes_per_marker_pass counts
fix             grav all gravity 1e-5 vector 0 0 -1
fix             integ all nve/sphere
thermo          0
run             10
run             {steps}
"""


sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "unittest", "lammps"))
from regress import mpirun_command as mpirun  # noqa: E402  (the one mpirun command line)


def run_script(lmp, np_, script):
    """lmp's screen output for an input script run on np_ ranks (exits with it on failure)"""
    with tempfile.TemporaryDirectory() as work:
        path = os.path.join(work, "in.bench")
        with open(path, "w") as fh:
            fh.write(script)
        out = subprocess.run(mpirun(np_) + [lmp, "-in", path, "-log", "none"], cwd=work,
                             capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(out.stdout[-3000:] + out.stderr[-2000:])
    return out.stdout


def loop_time(lmp, np_, script):
    """loop time of the last run, and the fix's split of it: (loop, lattice steps, coupling)"""
    text = run_script(lmp, np_, script)
    times = re.findall(r"Loop time of ([0-9.eE+-]+) on", text)
    split = re.findall(r"([0-9.eE+-]+) s in lattice steps, of which ([0-9.eE+-]+) s in the",
                       text)
    lattice, coupling = map(float, split[-1])
    passes = re.findall(r"([0-9.eE+-]+) s in ([0-9]+) marker passes", text)
    pass_time, marker_passes = (float(passes[-1][0]), int(passes[-1][1])) if passes else (0.0, 0)
    return float(times[-1]), lattice, coupling, pass_time, marker_passes


def copy_bandwidth():
    """bytes per second of a 256 MB memory copy (read + write), best of 3"""
    a = bytearray(b"\x01") * (1 << 28)    # touched pages: no page faults in the timing
    b = bytearray(a)
    best = math.inf
    for _ in range(3):
        t = time.perf_counter()
        b[:] = a
        best = min(best, time.perf_counter() - t)
    return 2 * len(a) / best


def bytes_per_marker_pass(diameter, retraction=0.3, support=1.5):
    """(compulsory, no reuse) bytes a direct-forcing pass moves per marker (Roma3, doubles)"""
    r = diameter / 2
    rm = r - retraction
    markers = max(1, round(4 * math.pi * rm * rm))
    ball = max(rm + support * math.sqrt(3), r + math.sqrt(3) / 2)
    marker_data = 320 + 48
    compulsory = 4 / 3 * math.pi * ball ** 3 * 128 / markers + marker_data
    no_reuse = 27 * (32 + 128) + marker_data
    return compulsory, no_reuse


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--build", default=os.path.join(here, "..", "build"))
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--diameter", type=float, default=12.0)
    args = parser.parse_args()
    lmp = os.path.abspath(os.path.join(args.build, "lmp"))
    spacing = 2 * args.diameter
    n = int(4 * spacing)
    atoms = []
    for k in range(4):
        for j in range(4):
            for i in range(4):
                # slightly off the lattice symmetry, ids in creation order on any processor grid
                atoms.append(f"create_atoms 1 single {(i + 0.5) * spacing + 0.13 * j:.3f} "
                             f"{(j + 0.5) * spacing + 0.11 * k:.3f} {(k + 0.5) * spacing:.3f}")
    atoms.append(f"set type 1 diameter {args.diameter} density 7.06")
    nodes = n ** 3
    print(f"lattice {n}^3 = {nodes} nodes, 64 spheres of d = {args.diameter:g} dx, "
          f"{args.steps} lattice steps")
    bandwidth = copy_bandwidth()
    compulsory, no_reuse = bytes_per_marker_pass(args.diameter)
    print(f"a direct-forcing pass moves per marker {compulsory:.0f} B (compulsory) to "
          f"{no_reuse:.0f} B (no reuse); copy bandwidth {bandwidth / 1e9:.1f} GB/s: bound "
          f"{1e6 * compulsory / bandwidth:.3f} to {1e6 * no_reuse / bandwidth:.3f} us per marker "
          f"per pass")
    print(f"{'ranks':>5} {'fluid MLUPS':>12} {'coupled MLUPS':>14} {'coupling share':>15} "
          f"{'us/sphere/step':>15} {'forced/plain LB step':>21} {'us/marker/pass':>15}")
    for np_ in (1, 2):
        fluid, plain, *_ = loop_time(lmp, np_, SCRIPT.format(n=n, atoms="\n".join(atoms),
                                                             group="empty", steps=args.steps))
        coupled, lattice, coupling, pass_time, marker_passes = loop_time(lmp, np_, SCRIPT.format(
            n=n, atoms="\n".join(atoms), group="type 1", steps=args.steps))
        # the fluid's own part of a coupled step (the kernel reads the force field on forced rows)
        forced = (lattice - coupling) / plain
        mf = nodes * args.steps / fluid / 1e6
        mc = nodes * args.steps / coupled / 1e6
        per_sphere = (coupled - fluid) / (64 * args.steps) * 1e6
        per_marker = 1e6 * pass_time / marker_passes if marker_passes else float("nan")
        print(f"{np_:5d} {mf:12.1f} {mc:14.1f} {100 * (1 - fluid / coupled):14.1f}% "
              f"{per_sphere:15.1f} {forced:21.2f} {per_marker:15.3f}")


if __name__ == "__main__":
    main()
