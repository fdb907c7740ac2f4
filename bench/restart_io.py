#!/usr/bin/python3
"""Cost of fix lb/ibm's restart companion file against the disk it is written to.

A fluid of 256 x 128 x 128 nodes (AA streaming, double precision: 152 bytes per node) takes one
lattice step and is written with write_restart, then read back with read_restart and read_fluid on
another number of ranks. The write and read times are those the fix reports in the log (the write
includes its sync to the disk, as the restart's safety needs). Beside them, in the same run and the
same directory: dd writes a file of the same size with conv=fdatasync, and reads the companion
file itself. Before each read the file's pages are dropped from the page cache (posix_fadvise
DONTNEED on the synced file), so no figure is a page-cache one of this machine (on a virtual disk
the host's cache may still serve a read the guest evicted: the figures of a round then vary, and
both columns see the same disk). Repeated --repeat times alternately; the best of each is compared.
Target: within a factor of two of dd, for both write and read. Then the file is read on 3 ranks
(blocks of unequal size, untimed) and written again: it must come back byte for byte.

  bench/restart_io.py --lmp build/lmp [--np 2] [--read-np 1] [--n 256 128 128] [--dir DIR]
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "unittest", "lammps"))
import regress  # noqa: E402  (mpirun_command)

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--lmp", required=True)
parser.add_argument("--np", type=int, default=2, help="ranks of the writing run")
parser.add_argument("--read-np", type=int, default=1, help="ranks of the reading run")
parser.add_argument("--n", type=int, nargs=3, default=[256, 128, 128])
parser.add_argument("--repeat", type=int, default=5)
parser.add_argument("--dir", help="where to write (default: a directory under the current one)")
args = parser.parse_args()

WRITE = """
units lj
boundary p p f
atom_style sphere
region box block 0 {nx} 0 {ny} 0 {nz}
create_box 1 box
timestep 1.0
fix fluid all lb/ibm 1.0 0.1 1.0 bodyforce 1e-6 0 0
run 1
write_restart bench.restart
"""
READ = """
read_restart bench.restart
fix fluid all lb/ibm 1.0 0.1 1.0 bodyforce 1e-6 0 0 read_fluid bench.restart
run 0
{again}
"""


def drop_cache(path):
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
        os.posix_fadvise(fd, 0, 0, os.POSIX_FADV_DONTNEED)
    finally:
        os.close(fd)


def lmp(work, text, np_):
    path = os.path.join(work, "in.bench")
    with open(path, "w") as fh:
        fh.write(text)
    cmd = regress.mpirun_command(np_) + [os.path.abspath(args.lmp), "-in", path, "-log", "none"]
    env = dict(os.environ)
    env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
    proc = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          env=env)
    out = proc.stdout.decode(errors="replace")
    if proc.returncode != 0:
        sys.exit(f"lmp failed ({proc.returncode}):\n{out[-3000:]}")
    return out


def fix_figure(out, verb):
    m = re.search(rf"fluid state {verb} \S+ \((\d+) bytes, ([0-9.e+-]+) s\)", out)
    if not m:
        sys.exit(f"no 'fluid state {verb}' line in the output:\n{out[-2000:]}")
    return int(m.group(1)), float(m.group(2))


def dd_write(work, size):
    """seconds for dd to write size bytes (rounded up to its blocks) with conv=fdatasync"""
    path = os.path.join(work, "dd.bin")
    block = 8 << 20
    count = (size + block - 1) // block
    start = time.perf_counter()
    subprocess.run(["dd", "if=/dev/zero", f"of={path}", f"bs={block}", f"count={count}",
                    "conv=fdatasync"], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    seconds = time.perf_counter() - start
    os.remove(path)
    return count * block, seconds


def dd_read(path):
    """seconds for dd to read the file, its pages dropped from the cache first"""
    drop_cache(path)
    start = time.perf_counter()
    subprocess.run(["dd", f"if={path}", "of=/dev/null", f"bs={8 << 20}"], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main():
    base = args.dir or os.getcwd()
    work = tempfile.mkdtemp(prefix="wetlb-restart-io-", dir=base)
    nx, ny, nz = args.n
    rows, same = [], False
    try:
        for r in range(args.repeat):
            out = lmp(work, WRITE.format(nx=nx, ny=ny, nz=nz), args.np)
            size, write = fix_figure(out, "written to")
            companion = os.path.join(work, "bench.restart.lb.fluid")
            drop_cache(companion)
            out = lmp(work, READ.format(again=""), args.read_np)
            _, read = fix_figure(out, "read from")
            dd_read_s = dd_read(companion)
            dd_size, dd_write_s = dd_write(work, size)
            rows.append((size, write, read, dd_size, dd_write_s, dd_read_s))
            print(f"  round {r + 1}: restart {size / 1e6:.1f} MB written in {write:.3f} s "
                  f"({size / write / 1e6:.0f} MB/s, {args.np} ranks), read in {read:.3f} s "
                  f"({size / read / 1e6:.0f} MB/s, {args.read_np} rank(s)); dd: "
                  f"{dd_size / 1e6:.1f} MB written in {dd_write_s:.3f} s "
                  f"({dd_size / dd_write_s / 1e6:.0f} MB/s), the companion read in {dd_read_s:.3f} s ({size / dd_read_s / 1e6:.0f} MB/s)")
        # the chunked transfers, with blocks of unequal size: read on 3 ranks (not timed) and
        # written again, the file must come back byte for byte
        lmp(work, READ.format(again="write_restart again.restart"), 3)
        with open(os.path.join(work, "bench.restart.lb.fluid"), "rb") as a, \
                open(os.path.join(work, "again.restart.lb.fluid"), "rb") as b:
            same = a.read() == b.read()
        print(f"read on 3 ranks and written again: {'the same bytes' if same else 'DIFFERENT'}")
    finally:
        shutil.rmtree(work, ignore_errors=True)
    size = rows[0][0]
    best = lambda k: min(row[k] for row in rows)  # noqa: E731
    write_rate, read_rate = size / best(1), size / best(2)
    dd_write_rate = rows[0][3] / best(4)
    dd_read_rate = size / best(5)
    print(f"fluid {nx} x {ny} x {nz}, AA double: companion file {size} bytes "
          f"({size / (nx * ny * nz):.1f} per node)")
    print("| | restart | dd | restart / dd |")
    print("|---|---|---|---|")
    print(f"| write (synced) | {write_rate / 1e6:.0f} MB/s | {dd_write_rate / 1e6:.0f} MB/s | "
          f"{write_rate / dd_write_rate:.2f} |")
    print(f"| read (not cached) | {read_rate / 1e6:.0f} MB/s | {dd_read_rate / 1e6:.0f} MB/s | "
          f"{read_rate / dd_read_rate:.2f} |")
    ok = same and write_rate >= 0.5 * dd_write_rate and read_rate >= 0.5 * dd_read_rate
    print(f"{'PASS' if ok else 'FAIL'} within a factor of two of dd for write and read")
    return 0 if ok else 1


sys.exit(main())
