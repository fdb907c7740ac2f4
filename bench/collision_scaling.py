#!/usr/bin/python3
"""MPI traffic of the collision styles per rank and step at a fixed load per rank (weak scaling).

Issue 28's measure of the contact solver's parallel design: 1000 brass spheres per rank (d = 12.7
mm, 8500 kg/m^3, SI units), pair_style wet/stereo (mu = 1 Pa s, St_c = 10) and fix wall/wet/stereo
(e_dry 0.97, f 0.2), fix nve/sphere, dt = 1e-4 s, no fluid, on P = 1, 2, 4 (, 8) ranks side by side
along x (processors P 1 1). Two scenes:

  bed   a resting bed: bench/bed_profile.py's staggered 10 x 10 x 10 bed, periodic along x (its
        period 10 spacings, walls in y and z), settled once on one rank (--settle steps, gravity
        9.81, written with write_data), then `replicate P 1 1`: P copies side by side, each the
        periodic image of the others, so that the wide bed is as settled as the one it was made
        of (with walls between the copies removed instead, the interfaces slump for some 1000
        steps); the contact history starts empty.
  gas   a collision-rich dry box: 10 x 10 x 10 spheres per rank on a cubic lattice of spacing
        1.3 d (solid fraction 0.24), velocities up to 2 m/s per component from sines of the
        position (the same on any number of ranks), no gravity: impacts every step.

The traffic comes from ../shared/tools/mpicount (PMPI interposition, LD_PRELOAD): point-to-point
bytes sent, collective bytes received, messages, partners. Per step: each case run for two step
counts (--steps for the gas, --bed-steps for the bed), the difference divided by the steps between
(set-up cancels). The bed's counts start at step 300: over its first 200 steps the resting
impulses build up again from the empty history (up to 200 passes a step), then it needs 2. Ranks
beyond the cores are oversubscribed: the counts do not depend on the cores, timings would, and
none is taken.

Targets of issue 28 (item 6), printed as PASS or FAIL: collective bytes per rank and step
constant within 10 % from 1 to P ranks; point-to-point bytes per rank constant within 10 % from 4
ranks on; at most 26 partners per rank.

  bench/collision_scaling.py [--lmp build/lmp] [--mpicount DIR/mpicount.so] [--ranks 1 2 4]
                             [--scene bed|gas|both] [--steps 20 40] [--bed-steps 300 400]
                             [--settle 2500] [--passes]

--passes: for the bed, also an uncounted run per rank count that prints the passes over the
contacts per step (compute wet/stereo's 5th value) and the gathered rounds of the run (its 13th),
every 10 steps of the counted window: the steps whose passes the whole system makes.
"""
import argparse
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import bed_profile  # noqa: E402  (the staggered bed, its fixes)
import mpicount_runs  # noqa: E402

N_SIDE = 10
GAS_SPACING = 1.3    # d
GAS_SPEED = 2.0      # m/s


def header(boundary="f f f"):
    return f"""units           si
atom_style      sphere
atom_modify     map array
boundary        {boundary}
comm_modify     vel yes
"""


def styles(box, gravity):
    fixes = bed_profile.common_fixes(box)
    if gravity:    # the bed: periodic along x
        walls = f"xplane 0 {box[0]!r} "
        assert walls in fixes, "bed_profile.common_fixes no longer has the x walls"
        fixes = fixes.replace(walls, "")
    if not gravity:
        line = f"fix             grav all gravity {bed_profile.G} vector 0 0 -1\n"
        assert line in fixes, "bed_profile.common_fixes no longer has the gravity line"
        fixes = fixes.replace(line, "")
    return f"""pair_style      wet/stereo {bed_profile.MU} {bed_profile.STC}
pair_coeff      1 1 {bed_profile.E_DRY} {bed_profile.FRICTION}
{fixes}"""


def settle(work, lmp, steps):
    """the 1000-sphere bed settled on one rank: bed.settled (a data file) in work"""
    pos, box = bed_profile.scene("staggered")
    box = (N_SIDE * bed_profile.SPACING * bed_profile.D, box[1], box[2])
    pos = [(x % box[0], y, z) for x, y, z in pos]
    bed_profile.write_data(os.path.join(work, "bed.data"), pos, box)
    text = header("p f f") + "read_data       bed.data\n" + styles(box, True) + f"""thermo          500
run             {steps}
write_data      bed.settled
"""
    run(work, lmp, 1, "in.settle", text)
    return box


def bed_input(box, P, steps):
    wide = (box[0] * P, box[1], box[2])
    return header("p f f") + f"""processors      {P} 1 1
read_data       bed.settled
replicate       {P} 1 1
{styles(wide, True)}thermo          0
run             {steps}
"""


def gas_input(P, steps):
    d = bed_profile.D
    a = GAS_SPACING * d
    box = (N_SIDE * P * a, N_SIDE * a, N_SIDE * a)
    return header() + f"""processors      {P} 1 1
lattice         sc {a!r}
region          box block 0 {N_SIDE * P} 0 {N_SIDE} 0 {N_SIDE}
create_box      1 box
create_atoms    1 box
displace_atoms  all move 0.5 0.5 0.5 units lattice
set             type 1 diameter {d!r} density {bed_profile.RHO!r}
variable        vx atom {GAS_SPEED}*sin(7.31*x/{a!r}+1.17*y/{a!r}+2.35*z/{a!r})
variable        vy atom {GAS_SPEED}*sin(1.93*x/{a!r}+5.41*y/{a!r}+0.77*z/{a!r}+1.0)
variable        vz atom {GAS_SPEED}*sin(3.67*x/{a!r}+2.29*y/{a!r}+6.13*z/{a!r}+2.0)
velocity        all set v_vx v_vy v_vz
""" + styles(box, False) + f"""thermo          0
run             {steps}
"""


def run(work, lmp, P, name, text):
    """an uncounted run (the settling)"""
    path = os.path.join(work, name)
    with open(path, "w") as fh:
        fh.write(text)
    cmd = mpicount_runs.regress.mpirun_command(P) + [os.path.abspath(lmp), "-in", path, "-log",
                                                     "none", "-screen", "none"]
    proc = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if proc.returncode != 0:
        sys.exit(f"lmp ({name}) on {P} ranks failed:\n"
                 f"{proc.stdout.decode(errors='replace')[-3000:]}")


def passes(work, lmp, P, text):
    """(step, passes in the step, gathered rounds so far) every 10 steps, from an uncounted run"""
    text = text.replace("thermo          0\n", "thermo_style    custom step c_wet[5] c_wet[13]\n"
                        "thermo          10\n")
    path = os.path.join(work, f"in.passes.{P}")
    with open(path, "w") as fh:
        fh.write(text)
    cmd = mpicount_runs.regress.mpirun_command(P) + [os.path.abspath(lmp), "-in", path, "-log",
                                                     "none"]
    out = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         check=True).stdout.decode(errors="replace")
    rows, on = [], False
    for line in out.splitlines():
        words = line.split()
        if words[:1] == ["Step"]:
            on = True
        elif on and len(words) == 3:
            try:
                rows.append((int(words[0]), float(words[1]), float(words[2])))
            except ValueError:
                on = False
    return rows


def counts(work, lmp, P, text, tag, so):
    path = os.path.join(work, f"in.{tag}")
    with open(path, "w") as fh:
        fh.write(text)
    return mpicount_runs.run_counted(lmp, P, path, os.path.join(work, f"counts.{tag}.txt"), so,
                                     work)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    p.add_argument("--mpicount", help="mpicount.so (default: built from ../shared/tools/mpicount)")
    p.add_argument("--ranks", type=int, nargs="+", default=[1, 2, 4])
    p.add_argument("--scene", choices=("bed", "gas", "both"), default="both")
    p.add_argument("--steps", type=int, nargs=2, default=[20, 40])
    p.add_argument("--bed-steps", type=int, nargs=2, default=[300, 400])
    p.add_argument("--settle", type=int, default=2500)
    p.add_argument("--passes", action="store_true")
    args = p.parse_args()
    so = mpicount_runs.library(args.mpicount)
    scenes = ["bed", "gas"] if args.scene == "both" else [args.scene]
    ok = True
    with tempfile.TemporaryDirectory(prefix="wetlb-collide-weak-") as work:
        box = settle(work, args.lmp, args.settle) if "bed" in scenes else None
        for scene in scenes:
            n1, n2 = args.bed_steps if scene == "bed" else args.steps
            print(f"{scene}: {N_SIDE ** 3} spheres per rank; per rank and step (steps {n1} -> "
                  f"{n2}), the largest over the ranks")
            print("| ranks | spheres | point-to-point bytes | collective bytes | messages | "
                  "partners |")
            print("|---|---|---|---|---|---|")
            table = []
            for P in args.ranks:
                make = (lambda s: bed_input(box, P, s)) if scene == "bed" else \
                    (lambda s: gas_input(P, s))
                a = counts(work, args.lmp, P, make(n1), f"{scene}.{P}.{n1}", so)
                b = counts(work, args.lmp, P, make(n2), f"{scene}.{P}.{n2}", so)
                worst = mpicount_runs.per_step(a, b, n2 - n1)
                table.append((P, worst))
                print(f"| {P} | {N_SIDE ** 3 * P} | {worst[0]:,.0f} | {worst[1]:,.0f} | "
                      f"{worst[2] + worst[3]:,.1f} | {worst[4]:.0f} |", flush=True)
            if scene == "bed" and args.passes:
                for P in args.ranks:
                    rows = [r for r in passes(work, args.lmp, P, bed_input(box, P, n2))
                            if r[0] > n1]
                    print(f"passes a step, {P} rank(s), steps {n1 + 10}-{n2} every 10: "
                          f"{' '.join(f'{r[1]:.0f}' for r in rows)}; gathered rounds "
                          f"{rows[-1][2]:.0f}" if rows else f"{P} rank(s): no thermo rows")
            coll = [w[1] for _, w in table]
            p2p = [w[0] for P, w in table if P >= 4]
            checks = (("collective bytes constant within 10 %", max(coll) <= 1.1 * min(coll)),
                      ("point-to-point bytes constant within 10 % from 4 ranks",
                       not p2p or max(p2p) <= 1.1 * min(p2p)),
                      ("at most 26 partners per rank", all(w[4] <= 26 for _, w in table)))
            for name, good in checks:
                print(f"{'PASS' if good else 'FAIL'} {scene}: {name}")
                ok = ok and good
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
