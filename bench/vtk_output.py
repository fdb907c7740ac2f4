#!/usr/bin/python3
"""What the VTK output of fix lb/ibm costs, printed (never asserted):
  1. the default example (scripts/run-example.sh: examples/scenes/in.settling_neutral, PVC, frames
     every 0.1 s, on 2 ranks): the time the writer itself reports (the slowest rank) against the
     run's loop time, and the bytes per frame on disk;
  2. a 64 x 32 x 32 fluid on one rank: the bytes of one frame with float32 and float64 values, and
     the bytes the same frame takes in the ASCII format fix lb/ibm wrote before (17 significant
     digits, one node a line), rebuilt here from the float64 values.
Beside them, the disk's sequential write speed measured in the same run (dd, fdatasync).
  bench/vtk_output.py [--lmp build/lmp] [--np 2] [--time 1.22]
"""
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "unittest", "lammps"))
import regress  # noqa: E402
from vtk_io import read_fluid  # noqa: E402

FLUID = """
units lj
boundary p p f
atom_style sphere
region box block 0 64 0 32 0 32
create_box 1 box
timestep 1.0
fix fluid all lb/ibm 1.0 0.05 1.0 bodyforce 1e-6 0 0 vtk 100 flow {precision}
run 100
"""


def disk_write_speed(folder):
    """MB/s of a 256 MB sequential write synced to disk (dd conv=fdatasync)"""
    target = os.path.join(folder, "dd.bin")
    out = subprocess.run(["dd", "if=/dev/zero", f"of={target}", "bs=1M", "count=256",
                          "conv=fdatasync"], stderr=subprocess.PIPE, text=True).stderr
    os.remove(target)
    m = re.search(r"([\d.,]+) s, ([\d.,]+) ([MG])B/s", out)
    if not m:
        return float("nan")
    speed = float(m.group(2).replace(",", "."))
    return speed * (1000.0 if m.group(3) == "G" else 1.0)


def ascii_bytes(pvti):
    """bytes of the frame in the former ASCII writer's format, from its float64 values"""
    dims, _, _, vel, rho = read_fluid(pvti)
    with open(pvti) as fh:
        pieces = re.findall(r'Source="([^"]+)"', fh.read())
    header = 0
    for piece in pieces:
        text = open(os.path.join(os.path.dirname(pvti), piece), "rb").read()
        xml = text[:text.index(b"<AppendedData")]
        # the former header: the same elements with format="ascii" and no offsets
        header += len(xml) + len("</DataArray>\n") * 2 + len("</CellData>\n</Piece>\n"
                                                              "</ImageData>\n</VTKFile>\n")
    values = sum(len(f"{r:.17g}\n") for r in rho.astype(float).ravel())
    values += sum(len(f"{u[0]:.17g} {u[1]:.17g} {u[2]:.17g}\n")
                  for u in vel.astype(float).reshape(-1, 3))
    return header + values


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    parser.add_argument("--np", type=int, default=2)
    parser.add_argument("--time", default="1.22", help="simulated seconds of the example")
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="wetlb-vtkbench-")
    try:
        print(f"disk: {disk_write_speed(work):.0f} MB/s sequential write (dd, fdatasync)")

        # 1. the default example
        rc, log, screen = regress.run_lammps(
            args.lmp, os.path.join(ROOT, "examples", "scenes", "in.settling_neutral"), args.np,
            work, ["-var", "material", "pvc", "-var", "frames", "0.1", "-var", "time", args.time])
        if rc != 0:
            sys.exit(f"the example failed:\n{screen[-2000:]}")
        loop = sum(float(t) for t in re.findall(r"Loop time of ([\d.eE+-]+)", log))
        m = re.search(r"([\d.eE+-]+) s writing (\d+) VTK frames \((float\d+), ([\d.eE+-]+) MB", log)
        if not m:
            sys.exit("the example's log has no VTK report")
        write, frames = float(m.group(1)), int(m.group(2))
        files = glob.glob(os.path.join(work, "flow.pvc.*.vti")) + \
            glob.glob(os.path.join(work, "flow.pvc.*.pvti"))
        disk = sum(os.path.getsize(f) for f in files)
        print(f"default example (Sec. 3.1 PVC, {args.time} s, {args.np} ranks): {frames} frames "
              f"({m.group(3)}), {disk / frames / 1e6:.2f} MB per frame on disk ({disk / 1e6:.1f} MB "
              f"in all); writing {write:.3f} s of a {loop:.1f} s loop ({100 * write / loop:.1f} %)")

        # 2. one 64 x 32 x 32 frame on one rank
        sizes = {}
        for precision in ("float", "double"):
            sub = os.path.join(work, precision)
            os.makedirs(sub)
            path = os.path.join(sub, "in.fluid")
            with open(path, "w") as fh:
                fh.write(FLUID.format(precision=f"vtk_precision {precision}"))
            rc, _, screen = regress.run_lammps(args.lmp, path, 1, sub)
            if rc != 0:
                sys.exit(f"the fluid case failed:\n{screen[-2000:]}")
            sizes[precision] = os.path.getsize(os.path.join(sub, "flow.100.0.vti"))
        ascii_size = ascii_bytes(os.path.join(work, "double", "flow.100.pvti"))
        print(f"64 x 32 x 32 on one rank, one frame: float32 {sizes['float']} bytes, float64 "
              f"{sizes['double']}, the former ASCII {ascii_size} ({ascii_size / sizes['float']:.2f} "
              f"and {ascii_size / sizes['double']:.2f} times the binary)")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
