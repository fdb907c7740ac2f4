#!/usr/bin/python3
"""fix lb/ibm's restart companion file (FILE.lb.ID) under faults, through the built lmp:
  - faults: a companion file missing, left in the per-rank layout of older versions, truncated (in
    its header, in the populations, read on two ranks), longer than its content, not a fluid state,
    of another layout version, from another step (a stale companion of another restart), or read
    with another precision, streaming or lattice than the run that wrote it must stop the run with
    an ERROR that names the file and what differs;
  - kill: a coupled run (in.ib_coupled: two spheres, one crossing ranks) killed with SIGKILL after
    its write_restart, then resumed from the restart, must end with the same dump bitwise as the
    uninterrupted run;
  - write_kill: a run killed by the kernel while it writes the companion of its second
    write_restart to the same name (its file size limit lowered under it: SIGXFSZ in the middle of
    the fluid's write) must leave the previous companion byte for byte as it was, and reading the
    restart then must stop with the ERROR of a companion from another step.
  lb_restart_faults.py --lmp build/lmp [--only faults|kill|write_kill]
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
parser.add_argument("--only", choices=("faults", "kill", "write_kill"))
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
run 5
write_restart early.restart
run 6
write_restart half.restart
"""
READ = """
processors {grid}
read_restart half.restart
fix fluid all lb/ibm 1.0 0.1 {dx} bodyforce 1e-5 2e-6 0 read_fluid half.restart precision {precision} streaming {streaming}
run 10
"""
DEFAULTS = {"grid": "* * *", "np": 1, "precision": "double", "streaming": "aa", "dx": 1.0}
FILE0 = "half.restart.lb.fluid"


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


def overwrite(name, position, value):
    """the int64 at position (in int64s) of the header set to value"""
    def fault(work):
        with open(os.path.join(work, name), "r+b") as fh:
            fh.seek(8 * position)
            fh.write(int(value).to_bytes(8, "little", signed=True))
    return fault


def legacy(name):
    """only a file of the older per-rank layout (FILE.lb.ID.0) beside the restart"""
    def fault(work):
        os.rename(os.path.join(work, name), os.path.join(work, name + ".0"))
    return fault


def stale(name, other):
    """the companion replaced by that of another write_restart of the same run"""
    def fault(work):
        os.replace(os.path.join(work, other), os.path.join(work, name))
    return fault


# name: (settings of the writing run, fault applied to the files, settings of the reading run,
#        strings the ERROR line must contain)
CASES = {
    "missing": ({}, remove(FILE0), {}, [f"cannot open the fluid state {FILE0}: No such file"]),
    "legacy": ({}, legacy(FILE0), {},
               [f"cannot open the fluid state {FILE0}", f"{FILE0}.0 is a fluid state in the "
                "layout of older versions (one file per rank)"]),
    "truncated_header": ({}, truncate(FILE0, 20), {},
                         [f"{FILE0} is truncated: it ends in its header (20 bytes)"]),
    "truncated_populations": ({}, truncate(FILE0, 5000), {},
                              [f"{FILE0} is truncated: it ends in the populations (5000 bytes)"]),
    "truncated_two_ranks": ({"np": 2, "grid": "2 1 1"}, truncate(FILE0, 3000),
                            {"np": 2, "grid": "1 2 1"},
                            [f"{FILE0} is truncated: it ends in the populations (3000 bytes)"]),
    "longer": ({}, append(FILE0, b"\0" * 60), {},
               [f"{FILE0} has 60 bytes after its content"]),
    "not_fluid": ({}, overwrite(FILE0, 0, 1), {}, [f"{FILE0} is not a fluid state of fix lb/ibm"]),
    "version": ({}, overwrite(FILE0, 1, 2), {},
                [f"{FILE0} has layout version 2, this build reads version 3"]),
    "stale": ({}, stale(FILE0, "early.restart.lb.fluid"), {},
              [f"{FILE0} was written at step 5, but this run starts at step 11"]),
    "precision": ({}, None, {"precision": "single"},
                  [f"{FILE0} has precision double (this run: precision single)"]),
    "streaming": ({"streaming": "ab"}, None, {},
                  [f"{FILE0} has streaming ab (this run: streaming aa)"]),
    "precision_streaming": ({"precision": "single"}, None, {"streaming": "ab"},
                            ["has precision single (this run: precision double) and has "
                             "streaming aa (this run: streaming ab)"]),
    "lattice": ({}, None, {"dx": 0.5},
                [f"{FILE0} holds a lattice of 6 x 6 x 10 (this run: 12 x 12 x 20)"]),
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


WRITE_KILL = """
units lj
boundary p p f
atom_style sphere
region box block 0 24 0 24 0 24
create_box 1 box
timestep 1.0
fix fluid all lb/ibm 1.0 0.1 1.0 bodyforce 1e-5 2e-6 0
run 5
write_restart state.restart
print {marker}
shell "while [ ! -f go ]; do sleep 0.05; done"
run 5
write_restart state.restart
print NOT_REACHED
"""
WRITE_KILL_READ = """
read_restart state.restart
fix fluid all lb/ibm 1.0 0.1 1.0 bodyforce 1e-5 2e-6 0 read_fluid state.restart
run 5
"""


def lmp_pids(work):
    """the lmp processes running in work (their cwd)"""
    lmp = os.path.realpath(args.lmp)
    pids = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            if (os.path.realpath(f"/proc/{entry}/exe") == lmp
                    and os.path.realpath(f"/proc/{entry}/cwd") == os.path.realpath(work)):
                pids.append(int(entry))
        except OSError:
            pass
    return pids


def run_write_kill():
    """SIGXFSZ in the middle of the companion's write: the previous companion stays intact"""
    import resource
    marker = "FIRST_RESTART_WRITTEN"
    work = regress.tempfile.mkdtemp(prefix="wetlb-restart-write-kill-")
    companion = os.path.join(work, "state.restart.lb.fluid")
    try:
        path = write_input(work, "in.write_kill", WRITE_KILL, {"marker": marker})
        cmd = regress.mpirun_command(1) + [os.path.abspath(args.lmp), "-in", path, "-log",
                                           "log.lammps"]
        env = dict(os.environ)
        env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
        proc = subprocess.Popen(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                env=env, start_new_session=True)
        seen, lines = False, []
        for line in proc.stdout:
            text = line.decode(errors="replace")
            lines.append(text)
            if text.strip() == marker:
                seen = True
                break
        if not seen:
            proc.wait()
            return [f"the run never reached its first write_restart:\n{''.join(lines)[-2000:]}"]
        before = open(companion, "rb").read()
        # files may grow to half the companion: the log and LAMMPS's own restart stay below
        limit = len(before) // 2
        pids = lmp_pids(work)
        if not pids:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            return ["no lmp process found to lower the file size limit of"]
        for pid in pids:
            resource.prlimit(pid, resource.RLIMIT_FSIZE, (limit, limit))
        open(os.path.join(work, "go"), "w").close()
        rest = proc.stdout.read().decode(errors="replace")
        proc.wait()
        failures = []
        if "NOT_REACHED" in rest:
            failures.append("the run was not killed by its file size limit")
        after = open(companion, "rb").read() if os.path.exists(companion) else b""
        part = os.path.join(work, "state.restart.lb.fluid.part")
        part_size = os.path.getsize(part) if os.path.exists(part) else -1
        print(f"  write_kill: the second write died (exit {proc.returncode}) with "
              f"{part_size} of {len(before)} bytes in the .part file; the previous companion "
              f"{'intact' if after == before else 'CHANGED'}")
        if not 0 < part_size < len(before):
            failures.append("the run was not killed in the middle of the companion's write")
        if after != before:
            failures.append("the companion of the first write_restart changed")
        rc, log, screen = regress.run_lammps(
            args.lmp, write_input(work, "in.read", WRITE_KILL_READ, {}), 1, work, timeout=300)
        errors = [line for line in (screen + log).splitlines() if "ERROR" in line]
        expect = "state.restart.lb.fluid was written at step 5, but this run starts at step 10"
        if rc == 0 or not errors or expect not in errors[0]:
            failures.append(f"reading the restart of the killed write: expected an ERROR saying "
                            f"{expect!r}, got exit {rc}: {errors[:1]}")
        else:
            print(f"  write_kill: reading it: {errors[0].strip()}")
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
if args.only in (None, "write_kill"):
    failures = run_write_kill()
    for f in failures:
        print(f"  FAIL write_kill: {f}")
    failed = failed or bool(failures)
print("FAIL lb_restart_faults" if failed else "PASS lb_restart_faults")
sys.exit(1 if failed else 0)
