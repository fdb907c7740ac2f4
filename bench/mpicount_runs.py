"""MPI traffic per rank of an lmp run, counted by ../shared/tools/mpicount (PMPI interposition,
LD_PRELOAD): the library built once, a run under it, and the per-step figures of two runs of
different lengths (their difference: set-up and settling cancel). Shared by the weak-scaling
benchmarks (bench/ib_weak_scaling.py, bench/collision_scaling.py)."""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "unittest", "lammps"))
import regress  # noqa: E402  (mpirun_command)

# the columns of a line of mpicount's output after "rank R P": see its README
P2P_BYTES, COLL_BYTES, P2P_MSGS, COLL_CALLS, PARTNERS = range(5)


def library(given=None):
    """the path of mpicount.so: given, else built from ../shared/tools/mpicount"""
    if given:
        return given
    tool = os.path.join(os.path.dirname(ROOT), "shared", "tools", "mpicount")
    built = os.path.join(tempfile.gettempdir(), "wetlb-mpicount")
    return subprocess.run([os.path.join(tool, "build.sh"), built], check=True,
                          stdout=subprocess.PIPE).stdout.decode().strip().splitlines()[-1]


def run_counted(lmp, P, input_path, out, so, cwd):
    """lmp -in input_path on P ranks under mpicount; {rank: [p2p bytes, collective bytes,
    p2p messages, collective calls, partners]}"""
    if os.path.exists(out):
        os.remove(out)
    cmd = regress.mpirun_command(P) + ["-x", f"LD_PRELOAD={so}", "-x", "MPICOUNT_OUT",
                                       os.path.abspath(lmp), "-in", input_path, "-log", "none",
                                       "-screen", "none"]
    env = dict(os.environ, MPICOUNT_OUT=out)
    env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
    proc = subprocess.run(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT)
    if proc.returncode != 0:
        sys.exit(f"lmp ({os.path.basename(input_path)}) on {P} ranks failed:\n"
                 f"{proc.stdout.decode(errors='replace')[-3000:]}")
    rows = {}
    for line in open(out):
        f = line.split()
        rows[int(f[1])] = [float(v) for v in f[3:8]]
    return rows


def per_step(a, b, steps):
    """rank by rank, (b - a) / steps for the counts and b's partners; the largest over the ranks"""
    per = [[(b[r][c] - a[r][c]) / steps for c in range(4)] + [b[r][PARTNERS]] for r in sorted(b)]
    return [max(row[c] for row in per) for c in range(5)]
