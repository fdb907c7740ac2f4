#!/usr/bin/python3
"""Restart on another number of ranks and processor grid, through the built lmp: N steps on 2
ranks, write_restart, then N more on 1, 3 and 4 ranks with other grids, each bitwise equal to 2N
steps straight on 1 rank. Compared: the spheres' final dump (positions, velocities, spins, written
with %.17g) and the fluid's companion file of a write_restart at the end (every population of every
node in global order, the force field and the coupling state), byte for byte, but for the initial
fluid mass in its header: like the thermo sums, a sum over the ranks of the run that made the fluid,
whose rounding depends on the decomposition.
  lb_restart_ranks.py --lmp build/lmp [--only CASE]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regress  # noqa: E402

parser = argparse.ArgumentParser()
parser.add_argument("--lmp", required=True)
parser.add_argument("--only")
args = parser.parse_args()

# name: (input, extra variables, has spheres (a final dump))
CASES = {
    # a developing Poiseuille flow, AA streaming restarted after an odd number of steps (parity 1)
    "fluid_aa_odd": ("in.lb_restart", ["-var", "streaming", "aa", "-var", "half", "301"], False),
    # A/B streaming in single precision
    "fluid_ab_single": ("in.lb_restart", ["-var", "streaming", "ab", "-var", "precision",
                                          "single", "-var", "half", "200"], False),
    "fluid_ab_double": ("in.lb_restart", ["-var", "streaming", "ab", "-var", "half", "200"], False),
    "fluid_aa_single": ("in.lb_restart", ["-var", "streaming", "aa", "-var", "precision",
                                          "single", "-var", "half", "201"], False),
    # two spheres colliding head-on in the fluid, the contact on the processor boundary of the
    # writing run, restarted between the approach gap and the impact
    "pair_collision": ("in.ib_pair_collision", [], True),
    # a sphere crossing the periodic boundary and the ranks; restarted at step 151 with a lattice
    # step every 2 MD steps (the held loads carry the step between)
    "coupled_nevery": ("in.ib_coupled", ["-var", "nevery", "2", "-var", "half", "151"], True),
}
WRITER = (2, "2 1 1")
READERS = [(1, "1 1 1"), (3, "3 1 1"), (4, "2 2 1")]
# in.lb_restart's box is 6 x 5 x 10 nodes: split it along z on 3 ranks, y and z on 4
GRIDS = {"in.lb_restart": {3: "1 1 3", 4: "1 2 2"}, "in.ib_coupled": {3: "1 1 3", 4: "2 1 2"}}
COMPANION = "final.restart.lb.fluid"
HEADER_BYTES = 128     # 16 int64 values (lb_coupling/fix_lb_ibm_restart.cpp)
MASS0 = 12             # the header's initial-mass value


def same_fluid(a, b):
    """the companion files a and b hold the same fluid (all but the initial mass bitwise)"""
    with open(a, "rb") as fa, open(b, "rb") as fb:
        da, db = fa.read(), fb.read()
    if len(da) != len(db) or len(da) < HEADER_BYTES:
        return False
    skip = slice(8 * MASS0, 8 * MASS0 + 8)
    return (da[:skip.start] == db[:skip.start] and da[skip.stop:] == db[skip.stop:])


def run(work, input_path, np_, grid, extra):
    rc, log, screen = regress.run_lammps(args.lmp, input_path, np_, work,
                                         extra + ["-var", "grid", grid], timeout=900)
    return rc, screen + log


def check_case(name, case):
    source, extra, spheres = case
    input_path = os.path.join(regress.HERE, "inputs", source)
    work = regress.tempfile.mkdtemp(prefix=f"wetlb-restart-ranks-{name}-")
    failures, notes = [], []
    try:
        straight = os.path.join(work, "straight")
        os.makedirs(straight)
        rc, text = run(straight, input_path, 1, "1 1 1", extra + ["-var", "mode", "full"])
        if rc != 0:
            return [f"the straight run on 1 rank failed ({rc}):\n{text[-2000:]}"], notes
        first = os.path.join(work, "first")
        os.makedirs(first)
        rc, text = run(first, input_path, WRITER[0], WRITER[1], extra + ["-var", "mode", "first"])
        if rc != 0:
            return [f"the first run on {WRITER[0]} ranks failed ({rc}):\n{text[-2000:]}"], notes
        for np_, grid in READERS:
            grid = GRIDS.get(source, {}).get(np_, grid)
            second = os.path.join(work, f"second{np_}")
            os.makedirs(second)
            for f in os.listdir(first):
                if f.startswith("half.restart"):
                    os.link(os.path.join(first, f), os.path.join(second, f))
            rc, text = run(second, input_path, np_, grid, extra + ["-var", "mode", "second"])
            if rc != 0:
                failures.append(f"the second run on {np_} rank(s), grid {grid}, failed "
                                f"({rc}):\n{text[-2000:]}")
                continue
            same = same_fluid(os.path.join(straight, COMPANION), os.path.join(second, COMPANION))
            what = [f"fluid {'identical' if same else 'DIFFERS'}"]
            if not same:
                failures.append(f"read on {np_} rank(s), grid {grid}: the fluid at the end differs "
                                "from the straight run's")
            if spheres:
                diff, where = regress.compare_dumps(os.path.join(straight, "final.dump"),
                                                    os.path.join(second, "final.dump"))
                what.append(f"spheres: largest difference {diff:.3g} ({where or 'none'})")
                if diff != 0.0:
                    failures.append(f"read on {np_} rank(s), grid {grid}: the spheres differ from "
                                    f"the straight run's by {diff!r} at {where}")
            notes.append(f"written on {WRITER[0]} ranks ({WRITER[1]}), read on {np_} ({grid}): "
                         + "; ".join(what))
        return failures, notes
    finally:
        regress.shutil.rmtree(work, ignore_errors=True)


failed = False
for name, case in CASES.items():
    if args.only and name != args.only:
        continue
    failures, notes = check_case(name, case)
    print(f"  {'FAIL' if failures else 'ok  '} {name}")
    for n in notes:
        print(f"      {n}")
    for f in failures:
        print(f"      {f}")
    failed = failed or bool(failures)
print("FAIL lb_restart_ranks" if failed else "PASS lb_restart_ranks")
sys.exit(1 if failed else 0)
