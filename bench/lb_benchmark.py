#!/usr/bin/python3
"""Fluid-only throughput of fix lb/ibm through the built lmp, on 1 and 2 ranks, for 64^3,
128x64x64 and 256x128x128 nodes, beside the STREAM-triad bandwidth measured in the same run (one
process, and two at once for two cores) and the fraction of the D3Q19 bandwidth limit.
Memory traffic of a cell update: A/B reads 19 values and writes 19 into the second grid, whose
lines the cache first reads (write-allocate): 3 x 19 values, 456 bytes in double precision; AA
(in place) reads and writes the same 19 values: 2 x 19, 304 bytes. Storage: 2 x 19 values per node
for A/B, 19 for AA.
  bench/lb_benchmark.py [--build build] [--steps N] [--operator trt|bgk|regularized[,...]]
                        [--precision double|single] [--streaming aa|ab] [--grids 128x64x64,...]
                        [--repeat N] [--peer]
The defaults are those of the fix (operator trt, precision double, streaming aa). A comma-separated
--operator (e.g. trt,regularized) runs the operators one after the other on each grid and rank
count and prints them side by side with the ratio of each to the first, from the same run.
--peer also builds LAMMPS's own fix lb/fluid (LATBOLTZ) from the Debian source package (about 5
minutes, bench/build_lammps_peer.sh) and prints its figure on the same grids (D3Q19, fluid only).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

VALUE_BYTES = {"double": 8, "single": 4}
# values moved per cell update (with the write-allocate of A/B's second grid) and stored per node
TRAFFIC_VALUES = {"ab": 3 * 19, "aa": 2 * 19}
STORED_VALUES = {"ab": 2 * 19, "aa": 19}
GRIDS = [(64, 64, 64), (128, 64, 64), (256, 128, 128)]
OPERATORS = ["trt", "bgk", "regularized"]


sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "unittest", "lammps"))
from regress import mpirun_command as mpirun  # noqa: E402  (the one mpirun command line)


def stream(build, copies):
    exe = os.path.join(build, "lb_kernel_bench")
    procs = [subprocess.Popen([exe, "--stream"], stdout=subprocess.PIPE) for _ in range(copies)]
    return sum(float(p.communicate()[0]) for p in procs)


def loop_mlups(lmp, script, np_, updates):
    """run the script with lmp on np_ ranks; million updates per second of its last run"""
    with tempfile.TemporaryDirectory() as work:
        path = os.path.join(work, "in.bench")
        with open(path, "w") as fh:
            fh.write(script)
        subprocess.run(mpirun(np_) + [lmp, "-in", path, "-screen", "none", "-log", "log.bench"],
                       cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, check=True)
        log = open(os.path.join(work, "log.bench")).read()
    times = re.findall(r"Loop time of ([0-9.eE+-]+) on", log)
    return updates / float(times[-1]) / 1e6


def mlups(build, grid, np_, steps, operator, precision, streaming):
    nx, ny, nz = grid
    script = f"""units lj
boundary p p p
atom_style sphere
region box block 0 {nx} 0 {ny} 0 {nz}
create_box 1 box
timestep 1.0
fix fluid all lb/ibm 1.0 0.03333333333 1.0 operator {operator} precision {precision} streaming {streaming} check 1000000
run 2
run {steps}
"""
    return loop_mlups(os.path.join(build, "lmp"), script, np_, nx * ny * nz * steps)


def peer_mlups(lmp, grid, np_, steps):
    nx, ny, nz = grid
    script = f"""units lj
boundary p p p
atom_style atomic
region box block 0 {nx} 0 {ny} 0 {nz}
create_box 1 box
create_atoms 1 single 1.5 1.5 1.5
mass 1 1.0
timestep 1.0
fix fluid all lb/fluid 1 1 0.03333333333 1.0 D3Q19 dx 1.0 dm 1.0
run 2
run {steps}
"""
    return loop_mlups(lmp, script, np_, nx * ny * nz * steps)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "build"))
    parser.add_argument("--steps", type=int, default=0, help="lattice steps (default by grid size)")
    parser.add_argument("--operator", default="trt",
                        help="trt, bgk, regularized or a comma-separated list (default trt)")
    parser.add_argument("--precision", default="double", choices=["double", "single"])
    parser.add_argument("--streaming", default="aa", choices=["aa", "ab"])
    parser.add_argument("--grids", default="", help="e.g. 128x64x64,64x64x64 (default: three)")
    parser.add_argument("--repeat", type=int, default=1, help="runs of each case (all printed)")
    parser.add_argument("--peer", action="store_true", help="also LAMMPS's fix lb/fluid")
    args = parser.parse_args()
    args.build = os.path.abspath(args.build)
    ops = [o.strip() for o in args.operator.split(",") if o.strip()]
    for o in ops:
        if o not in OPERATORS:
            parser.error(f"operator must be one of {', '.join(OPERATORS)} (got {o})")
    bw = {1: stream(args.build, 1), 2: stream(args.build, 2)}
    print(f"STREAM triad: {bw[1]:.1f} GB/s on 1 core, {bw[2]:.1f} GB/s on 2 cores")
    size = VALUE_BYTES[args.precision]
    per_update = TRAFFIC_VALUES[args.streaming] * size
    per_node = STORED_VALUES[args.streaming] * size
    print(f"D3Q19 {args.precision} precision, streaming {args.streaming}: {per_update} bytes moved per "
          f"cell update, {per_node} bytes stored per node; limit {bw[1] * 1e3 / per_update:.0f} MLUPS "
          f"(1 core), {bw[2] * 1e3 / per_update:.0f} MLUPS (2 cores)")
    head = "".join(f" {o + ' MLUPS':>17} {'of limit':>9}" for o in ops)
    head += "".join(f" {o + '/' + ops[0]:>24}" for o in ops[1:])
    print(f"{'grid':>16} {'ranks':>5}{head}   (fix lb/ibm, {args.streaming}, {args.precision})")
    grids = GRIDS
    if args.grids:
        grids = [tuple(int(v) for v in g.split("x")) for g in args.grids.split(",")]
    for grid in grids:
        nodes = grid[0] * grid[1] * grid[2]
        # about a second per case at 100 MLUPS: shorter runs read low and scatter on this machine
        steps = args.steps or max(10, int(1.5e8 / nodes))
        for np_ in (1, 2):
            for _ in range(args.repeat):
                # the operators back to back, so that their ratio sees the same machine load
                m = [mlups(args.build, grid, np_, steps, o, args.precision, args.streaming)
                     for o in ops]
                row = "".join(f" {v:17.1f} {100 * v * per_update / (bw[np_] * 1e3):8.1f} %" for v in m)
                row += "".join(f" {v / m[0]:24.3f}" for v in m[1:])
                print(f"{grid[0]:>5}x{grid[1]}x{grid[2]:<5} {np_:>5}{row}", flush=True)
    if args.peer:
        here = os.path.dirname(os.path.abspath(__file__))
        lmp = subprocess.run([os.path.join(here, "build_lammps_peer.sh")], check=True,
                             stdout=subprocess.PIPE).stdout.decode().strip().splitlines()[-1]
        print(f"peer: LAMMPS fix lb/fluid (D3Q19, fluid only), {lmp}")
        for grid in GRIDS[:2]:
            nodes = grid[0] * grid[1] * grid[2]
            steps = max(3, int(2e6 / nodes))
            for np_ in (1, 2):
                m = peer_mlups(lmp, grid, np_, steps)
                print(f"{grid[0]:>5}x{grid[1]}x{grid[2]:<5} {np_:>5} {m:8.2f}   (fix lb/fluid)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
