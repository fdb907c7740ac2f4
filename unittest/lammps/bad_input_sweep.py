#!/usr/bin/python3
"""Bad-input sweep of every WETLB style through the built lmp.

Each argument and keyword value of pair_style wet/stereo (and its pair_coeff), fix wall/wet/stereo,
compute wet/stereo, compute wet/stereo/atom and fix lb/ibm, from the table SLOTS below, is replaced
in turn by a negative number, zero, nan, inf, a number that overflows to inf (1e999), nothing
(missing) and the value followed by one more word (extra). Every such input must stop with an
ERROR: lmp exits nonzero with "ERROR" in its output, within TIMEOUT seconds, and not by a signal.
The variants a slot legitimately accepts (zero for a gap, a negative body force, ...) are listed
with it; those must run (exit 0, no ERROR). The good input of every style runs first.

  bad_input_sweep.py --lmp build/lmp [--jobs N] [--only STYLE] [--verbose]
"""
import argparse
import concurrent.futures
import os
import subprocess
import sys
import tempfile

TIMEOUT = 60    # seconds: every case here runs in under a second on a quiet machine

# the bad values; "missing" drops the value, "extra" appends one more word after it
BAD = {"negative": "-1", "zero": "0", "nan": "nan", "inf": "inf", "overflow": "1e999"}
VARIANTS = list(BAD) + ["missing", "extra"]

DRY = """units si
atom_style sphere
atom_modify map array
boundary p p f
region box block 0 0.1 0 0.1 0 0.1
create_box 1 box
create_atoms 1 single 0.05 0.05 0.05
set atom 1 diameter 0.0127 density 7830 vz -0.5
{pair}
{coeff}
{wall}
fix integ all nve/sphere
{compute}
timestep 1e-5
run 0
"""

FLUID = """units lj
atom_style sphere
atom_modify map array
boundary p p f
region box block 0 16 0 16 0 16
create_box 1 box
create_atoms 1 single 8.1 8.2 8.3
set atom 1 diameter 6.0 density 2.0
comm_modify cutoff 10.0
{fluid}
fix integ all nve/sphere
timestep 1.0
run 0
"""


def slot(style, words, index, ok=(), template=DRY, field=None, **fixed):
    """One value to spoil: words[index] of the command of `style` in `template`'s field."""
    return {"style": style, "words": words, "index": index, "ok": set(ok), "template": template,
            "field": field or style, "fixed": fixed}


PAIR = "pair_style wet/stereo 0.05748 10.0".split()
COEFF = "pair_coeff 1 1 0.97 0.1".split()
WALL = "fix wall all wall/wet/stereo 0.97 0.1 zplane 0.0 NULL".split()
DRY_FIELDS = {"pair": " ".join(PAIR), "coeff": " ".join(COEFF), "wall": " ".join(WALL),
              "compute": "compute wet all wet/stereo"}
LB = "fix fluid all lb/ibm 1.0 0.1667 1.0".split()


def with_keyword(base, *words):
    return base + list(words)


SLOTS = []
# pair_style wet/stereo mu St_c [keywords] and pair_coeff I J e_dry f
SLOTS += [slot("pair", PAIR, 2), slot("pair", PAIR, 3, ok={"zero"})]
for words, ok in [(["gap", "0.001"], {"zero"}), (["approach", "0.001"], set()),
                  (["rebound", "0.05"], {"zero"}), (["iterations", "10"], set()),
                  (["restitution", "exponential", "35"], {"missing"})]:    # k is optional
    SLOTS.append(slot("pair", with_keyword(PAIR, *words), len(PAIR) + len(words) - 1, ok=ok))
# the same on the wall, and its own arguments: e_dry f wallstyle lo hi, mu, stc
SLOTS += [slot("coeff", COEFF, 3, ok={"zero"}), slot("coeff", COEFF, 4, ok={"zero"})]
SLOTS += [slot("wall", WALL, 4, ok={"zero"}), slot("wall", WALL, 5, ok={"zero"}),
          slot("wall", WALL, 7, ok={"zero"})]
for words, ok in [(["gap", "0.001"], {"zero"}), (["approach", "0.001"], set()),
                  (["rebound", "0.05"], {"zero"}), (["iterations", "10"], set()),
                  (["restitution", "exponential", "35"], {"missing"}),
                  (["mu", "0.05748"], set()), (["stc", "10"], {"zero"})]:
    SLOTS.append(slot("wall", with_keyword(WALL, *words), len(WALL) + len(words) - 1, ok=ok))
# the computes take no argument: only "extra" applies
for name in ("wet/stereo", "wet/stereo/atom"):
    SLOTS.append(slot("compute", f"compute wet all {name}".split(), None))

# fix lb/ibm rho_f mu dx [keywords]: numbers
SLOTS += [slot("lb", LB, i, template=FLUID, field="fluid") for i in (4, 5, 6)]
# (keyword and values, which value to spoil, variants it accepts)
LB_NUMBERS = [
    (["nevery", "1"], 1, set()),
    (["magic", "0.1875"], 1, set()),
    (["bodyforce", "1e-6", "0", "0"], 1, {"negative", "zero"}),
    (["wall_velocity", "zhi", "0.01", "0", "0"], 2, {"negative", "zero"}),
    (["umax", "0.05"], 1, {"zero"}),    # 0: no umax given (the default)
    (["check", "10"], 1, set()),
    (["initial", "shear_wave", "0.01"], 2, {"negative", "zero"}),
    (["vtk", "100", "flow"], 1, set()),
    (["iterations", "2"], 1, set()),
    (["retraction", "0.3"], 1, {"zero"}),
    (["retraction", "calibrated", "reynolds", "100"], 3, {"zero"}),    # 0: the Stokes fit
    (["virtual_mass", "2"], 1, {"zero"}),
    (["impulse_reach", "3"], 1, set()),
    (["impulse_shell", "1"], 1, {"zero"}),
    (["impulse_min", "0.001"], 1, {"zero"}),
]
for words, offset, ok in LB_NUMBERS:
    SLOTS.append(slot("lb", with_keyword(LB, *words), len(LB) + offset, ok=ok, template=FLUID,
                      field="fluid"))
# words: an unknown word instead of the choice (the numeric variants are unknown words too)
for words in (["operator", "trt"], ["precision", "double"], ["streaming", "aa"],
              ["vtk_precision", "float"],
              ["kernel", "roma3"], ["impulse_flow", "potential"], ["buoyancy", "yes"],
              ["wall_velocity", "zhi", "0.01", "0", "0"]):
    index = len(LB) + 1
    SLOTS.append(slot("lb", with_keyword(LB, *words), index, template=FLUID, field="fluid"))


def spoil(s, variant):
    """the input of slot s with its value replaced by variant (None: the good input)"""
    words = list(s["words"])
    if variant is not None:
        i = s["index"]
        if i is None:    # no argument to spoil: only extra applies
            words.append("1")
        elif variant == "missing":
            del words[i]
        elif variant == "extra":
            words.insert(i + 1, "1")
        else:
            words[i] = BAD[variant]
    if s["template"] is DRY:
        fields = dict(DRY_FIELDS)
        fields[s["field"]] = " ".join(words)
        return DRY.format(**fields)
    return FLUID.format(fluid=" ".join(words))


def run_case(lmp, text):
    """(returncode or None on a timeout, output)"""
    with tempfile.TemporaryDirectory() as work:
        with open(os.path.join(work, "in.case"), "w") as f:
            f.write(text)
        try:
            out = subprocess.run([lmp, "-in", "in.case", "-log", "none", "-nocite"], cwd=work,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 timeout=TIMEOUT)
        except subprocess.TimeoutExpired as e:
            return None, (e.output or b"").decode(errors="replace")
    return out.returncode, out.stdout.decode(errors="replace")


def judge(s, variant, rc, out):
    """None if the case behaved, else what went wrong"""
    error_lines = [l for l in out.splitlines() if "ERROR" in l]
    if rc is None:
        return f"hangs (no exit in {TIMEOUT} s)"
    if rc < 0 or rc > 128:
        return f"killed by a signal (exit {rc})"
    must_run = variant is None or variant in s["ok"]
    if must_run:
        if rc != 0 or error_lines:
            return f"valid input stops (exit {rc}): {error_lines[:1] or out[-400:]}"
        return None
    if rc == 0 or not error_lines:
        return f"accepted silently (exit {rc})"
    return None


def describe(s, variant):
    words = list(s["words"])
    if s["index"] is None:
        target = "(no argument)"
    else:
        target = words[s["index"]]
    return f"{' '.join(words)!r}, value {target!r} -> {variant or 'as given'}"


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", required=True)
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--only", choices=["pair", "coeff", "wall", "compute", "lb"])
    parser.add_argument("--verbose", action="store_true")
    args = parser.parse_args()
    lmp = os.path.abspath(args.lmp)
    cases = []
    for s in SLOTS:
        if args.only and s["style"] != args.only:
            continue
        cases.append((s, None))
        for v in (["extra"] if s["index"] is None else VARIANTS):
            cases.append((s, v))
    # the good inputs once each
    seen, unique = set(), []
    for s, v in cases:
        key = (spoil(s, v), v is None or v in s["ok"])
        if key not in seen:
            seen.add(key)
            unique.append((s, v))
    failures = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [(s, v, pool.submit(run_case, lmp, spoil(s, v))) for s, v in unique]
        for s, v, fut in futures:
            rc, out = fut.result()
            problem = judge(s, v, rc, out)
            if args.verbose or problem:
                first = next((l for l in out.splitlines() if "ERROR" in l), "")
                print(f"{'FAIL' if problem else 'ok  '} {describe(s, v)}: "
                      f"{problem or first[:150] or 'runs'}")
            if problem:
                failures.append(describe(s, v) + ": " + problem)
    print(f"{len(unique)} inputs, {len(failures)} failures")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
