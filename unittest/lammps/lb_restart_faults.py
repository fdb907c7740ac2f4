#!/usr/bin/python3
"""fix lb/ibm's restart companion files (FILE.lb.ID.RANK) under faults, through the built lmp:
  - faults: a companion file missing, truncated (in its header, in the populations, on one rank of
    two), longer than its content, of another layout, or read with another precision, streaming,
    lattice, number of ranks or processor grid than the run that wrote it must stop the run with an
    ERROR that names the file and what differs;
  - kill: a coupled run (in.ib_coupled: two spheres, one crossing ranks) killed with SIGKILL after
    its write_restart, then resumed from the restart, must end with the same dump bitwise as the
    uninterrupted run.
  lb_restart_faults.py --lmp build/lmp [--only faults|kill]
"""
import argparse
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regress  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--lmp", required=True)
parser.add_argument("--only", choices=("faults", "kill"))
args = parser.parse_args()

WRITE = """
units lj
boundary p p f
atom_style sphere
processors {grid}
region box block 0 6 0 6 0 10
create_box 1 box
timestep 1.0
fix fluid all lb/ibm 1.0 0.1 {dx} bodyforce 1e-5 2e-6 0 precision {precision} streaming {streaming}
run 11
write_restart half.restart
"""
READ = """
processors {grid}
read_restart half.restart
fix fluid all lb/ibm 1.0 0.1 {dx} bodyforce 1e-5 2e-6 0 read_fluid half.restart precision {precision} streaming {streaming}
run 10
"""
DEFAULTS = {"grid": "* * *", "np": 1, "precision": "double", "streaming": "aa", "dx": 1.0}
FILE0 = "half.restart.lb.fluid.0"
FILE1 = "half.restart.lb.fluid.1"


def truncate(name, size):
    def fault(work):
        with open(os.path.join(work, name), "r+b") as fh:
            fh.truncate(size)
    return fault


def append(name, data):
    def fault(work):
        with open(os.path.join(work, name), "ab") as fh:
            fh.write(data)
    return fault


def remove(name):
    return lambda work: os.remove(os.path.join(work, name))


def old_layout(name):
    """a version 1 file: the header began with the number of ranks"""
    def fault(work):
        path = os.path.join(work, name)
        data = open(path, "rb").read()
        open(path, "wb").write((1).to_bytes(4, "little") + data[8:])
    return fault


# name: (settings of the writing run, fault applied to the files, settings of the reading run,
#        strings the ERROR line must contain)
CASES = {
    "missing": ({}, remove(FILE0), {}, [f"cannot open the fluid state {FILE0}: No such file"]),
    "missing_rank": ({"np": 2}, remove(FILE1), {"np": 2},
                     [f"cannot open the fluid state {FILE1}"]),
    "truncated_header": ({}, truncate(FILE0, 20), {},
                         [f"{FILE0} is truncated: it ends in its header (20 bytes)"]),
    "truncated_populations": ({}, truncate(FILE0, 5000), {},
                              [f"{FILE0} is truncated: it ends in the populations (5000 bytes)"]),
    "truncated_rank": ({"np": 2, "grid": "2 1 1"}, truncate(FILE1, 3000),
                       {"np": 2, "grid": "2 1 1"},
                       [f"{FILE1} is truncated: it ends in the populations (3000 bytes)"]),
    "longer": ({}, append(FILE0, b"\0" * 60), {},
               [f"{FILE0} has 60 bytes after its content"]),
    "old_layout": ({}, old_layout(FILE0), {}, [f"{FILE0} is not a fluid state of fix lb/ibm"]),
    "precision": ({}, None, {"precision": "single"},
                  [f"{FILE0} has precision double (this run: precision single)"]),
    "streaming": ({"streaming": "ab"}, None, {},
                  [f"{FILE0} has streaming ab (this run: streaming aa)"]),
    "precision_streaming": ({"precision": "single"}, None, {"streaming": "ab"},
                            ["has precision single (this run: precision double) and has "
                             "streaming aa (this run: streaming ab)"]),
    "lattice": ({}, None, {"dx": 0.5},
                [f"{FILE0} holds a lattice of 6 x 6 x 10 (this run: 12 x 12 x 20)"]),
    "ranks_fewer": ({"np": 2}, None, {}, [f"{FILE0} was written on 2 rank(s) (this run: 1)"]),
    "ranks_more": ({}, None, {"np": 2}, [f"{FILE0} was written on 1 rank(s) (this run: 2)"]),
    "processor_grid": ({"np": 2, "grid": "2 1 1"}, None, {"np": 2, "grid": "1 2 1"},
                       [f"{FILE0} was written on the processor grid 2 x 1 x 1 (this run: "
                        "1 x 2 x 1)"]),
}


def settings(over):
    s = dict(DEFAULTS)
    s.update(over)
    return s


def write_input(work, name, template, s):
    path = os.path.join(work, name)
    with open(path, "w") as fh:
        fh.write(template.format(**s))
    return path


def run_fault(name, case):
    write, fault, read, expect = case
    work = regress.tempfile.mkdtemp(prefix=f"wetlb-restart-{name}-")
    try:
        w = settings(write)
        rc, _, screen = regress.run_lammps(args.lmp, write_input(work, "in.write", WRITE, w),
                                           w["np"], work, timeout=300)
        if rc != 0:
            return [f"the writing run failed ({rc}):\n{screen[-2000:]}"], ""
        if fault:
            fault(work)
        r = settings(read)
        # the lattice must come from the restart file's box: the reading input defines none
        rc, log, screen = regress.run_lammps(args.lmp, write_input(work, "in.read", READ, r),
                                             r["np"], work, timeout=300)
        text = screen + log
        errors = [line for line in text.splitlines() if "ERROR" in line]
        failures = []
        if rc == 0:
            failures.append("lmp finished normally; an ERROR was expected")
        if not errors:
            failures.append(f"no ERROR line (exit code {rc}):\n{text[-2000:]}")
        else:
            failures += [f"the ERROR does not say {e!r}: {errors[0]}" for e in expect
                         if e not in errors[0]]
        if regress.re.search(r"Segmentation|signal \d+|core dumped", text):
            failures.append("lmp crashed")
        return failures, errors[0] if errors else ""
    finally:
        regress.shutil.rmtree(work, ignore_errors=True)


def run_kill(np_):
    """2N steps straight; N steps, write_restart, SIGKILL while running on; resume, N steps"""
    source = open(os.path.join(regress.HERE, "inputs", "in.ib_coupled")).read()
    marker = "RESTART_WRITTEN_NOW_KILL"
    killed = source.replace('"write_restart half.restart" "jump SELF end"',
                            f'"write_restart half.restart" "print {marker}" "run 1000000"')
    if killed == source:
        return ["in.ib_coupled no longer has the write_restart line this test rewrites"]
    work = regress.tempfile.mkdtemp(prefix=f"wetlb-restart-kill-{np_}-")
    failures = []
    try:
        path = os.path.join(work, "in.killed")
        with open(path, "w") as fh:
            fh.write(killed)
        full = os.path.join(work, "full")
        os.makedirs(full)
        rc, _, screen = regress.run_lammps(args.lmp, path, np_, full, ["-var", "mode", "full"])
        if rc != 0:
            return [f"the straight run failed ({rc}):\n{screen[-2000:]}"]
        cmd = regress.mpirun_command(np_) + [os.path.abspath(args.lmp), "-in", path, "-log",
                                             "log.first", "-var", "mode", "first"]
        env = dict(os.environ)
        env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
        proc = subprocess.Popen(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                env=env, start_new_session=True)
        seen, start = False, time.time()
        for line in proc.stdout:
            if line.decode(errors="replace").strip() == marker:
                seen = True
                time.sleep(0.5)    # well into the run that follows
                break
            if time.time() - start > 600:
                break
        os.killpg(proc.pid, signal.SIGKILL)    # the session this test started: mpirun and lmp
        proc.wait()
        if not seen:
            return [f"the first run never reached its write_restart (exit {proc.returncode})"]
        rc, _, screen = regress.run_lammps(args.lmp, path, np_, work, ["-var", "mode", "second"])
        if rc != 0:
            return [f"the resumed run failed ({rc}):\n{screen[-2000:]}"]
        diff, where = regress.compare_dumps(os.path.join(full, "final.dump"),
                                            os.path.join(work, "final.dump"))
        print(f"  kill on {np_} rank(s): killed after write_restart (signal {-proc.returncode}), "
              f"resumed; largest difference from the straight run {diff:.3g} ({where or 'none'})")
        if diff != 0.0:
            failures.append(f"the resumed run differs from the straight run by {diff!r} at {where}")
        return failures
    finally:
        regress.shutil.rmtree(work, ignore_errors=True)


failed = False
if args.only in (None, "faults"):
    for name, case in CASES.items():
        failures, line = run_fault(name, case)
        print(f"  {'FAIL' if failures else 'ok  '} {name}: {line}")
        for f in failures:
            print(f"      {f}")
        failed = failed or bool(failures)
if args.only in (None, "kill"):
    for np_ in (1, 2):
        failures = run_kill(np_)
        for f in failures:
            print(f"  FAIL kill on {np_} rank(s): {f}")
        failed = failed or bool(failures)
print("FAIL lb_restart_faults" if failed else "PASS lb_restart_faults")
sys.exit(1 if failed else 0)
