#!/usr/bin/python3
"""The collision hand-off inside the resolved fluid: a sphere sent towards a wall (in.wall_rebound)
for a range of viscosities, i.e. Stokes numbers. For each run it prints
  St_app  Stokes number (Eq. 4) with the velocity one diameter before contact (what an experiment
          such as Joseph et al. 2001 would call the impact velocity)
  St_imp  Stokes number with the velocity at the moment the gap falls below dx (what Eq. 2 uses)
  e_law   e_dry (1 - St_c / St_imp), the velocity ratio of the impulse of fix wall/wet/stereo
  e_10    mean departure speed over the 10 lattice steps after the impulse / impact speed: what is
          left of the rebound once the lattice has resolved the fluid refilling the gap
  gap_max largest gap after the impact (dx)
and plots them against St_app (rebound.png). Velocities come from the displacement per step (the
velocity printed at the end of a step in contact is not the drift velocity the contact solver uses).
  rebound.py [--lmp LMP] [--np N] [--out DIR]
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
E_DRY, ST_C, RATIO, D, V0 = 0.97, 10.0, 8.0, 12.0, 0.05
VISCOSITIES = [0.03, 0.02, 0.012, 0.008, 0.005, 0.003]


def run(lmp, np_, nu, work):
    cmd = ["mpirun", "-np", str(np_)]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    cmd += [lmp, "-in", os.path.join(HERE, "in.wall_rebound"), "-log", "none", "-var", "nu",
            str(nu)]
    out = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(out.stdout[-3000:] + out.stderr[-2000:])
    rows = []
    started = False
    for line in out.stdout.splitlines():
        parts = line.split()
        if parts[:1] == ["Step"]:
            started = True
            continue
        if started:
            try:
                rows.append([float(p) for p in parts])
            except ValueError:
                started = False
    return rows


def analyse(rows, nu):
    """None if the sphere never reached the wall"""
    stokes = lambda v: RATIO * abs(v) * D / (9.0 * nu)    # Eq. 4, wall (M = 0)
    speed = [rows[k + 1][1] - rows[k][1] for k in range(len(rows) - 1)]    # d gap / dt, dt = 1
    approach = next(speed[k] for k in range(len(speed)) if rows[k][1] <= D)
    events = [k for k in range(1, len(rows)) if rows[k][3] > rows[k - 1][3]]
    if not events or events[0] + 11 > len(rows):
        return None
    event = events[0]
    impact = speed[event - 1]    # the step before the impulse
    e_10 = (rows[event + 10][1] - rows[event][1]) / 10.0 / abs(impact)
    gap_max = max(row[1] for row in rows[event:])
    st_imp = stokes(impact)
    e_law = E_DRY * (1.0 - ST_C / st_imp) if st_imp > ST_C else 0.0
    return stokes(approach), st_imp, e_law, e_10, gap_max


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", default=os.path.join(HERE, "..", "..", "build", "lmp"))
    parser.add_argument("--np", type=int, default=2)
    parser.add_argument("--out", default=os.path.join(HERE, "output"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    print(f"{'nu':>7} {'St_app':>7} {'St_imp':>7} {'e_law':>7} {'e_10':>7} {'gap_max':>8}")
    results = []
    for nu in VISCOSITIES:
        result = analyse(run(os.path.abspath(args.lmp), args.np, nu, args.out), nu)
        if result is None:
            print(f"{nu:7.3f}  no impact within the run")
            continue
        st_app, st_imp, e_law, e_10, gap_max = result
        results.append((st_app, st_imp, e_law, e_10))
        print(f"{nu:7.3f} {st_app:7.2f} {st_imp:7.2f} {e_law:7.4f} {e_10:7.4f} {gap_max:8.3f}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(5.5, 4))
    st = [r[0] for r in results]
    ax.plot(st, [r[3] for r in results], "o-", label="mean departure speed, 10 steps after / impact")
    ax.plot(st, [E_DRY * max(0.0, 1 - ST_C / s) for s in st], "k--",
            label="Eq. 2 with St of the approach velocity")
    ax.plot(st, [r[2] for r in results], "s:", label="Eq. 2 at the hand-off (gap = dx)")
    ax.set_xscale("log")
    ax.set_xlabel("St (approach, Eq. 4)")
    ax.set_ylabel("e")
    ax.set_title("sphere-wall rebound in the resolved fluid (d = 12 dx)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "rebound.png"), dpi=120)


if __name__ == "__main__":
    main()
