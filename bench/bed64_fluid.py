#!/usr/bin/python3
"""64 steel spheres settling into a bed inside the fluid of fix lb/ibm
(unittest/lammps/inputs/in.bed64_fluid: d = 6 dx, closed box 4.5 d x 4.5 d x 5 d, glycerine, the
wet collision law), on one rank (--np, --res to change). Prints and (with --json) writes what the run measured:

  overlap   the largest overlap ever seen, as a fraction of the reduced radius (c_wet[10])
  fluid KE  the fluid's kinetic energy (f_fluid[5], J): its peak, its value at the half and at the
            end, and the e-folding time of its decay over the last half
  creep     the largest displacement of a sphere since the half of the run (c_creep), at 3/4 and at
            the end: a bed that has stopped moving keeps it constant
  impacts   sphere-sphere and sphere-wall impacts (c_wet[2]), the largest sphere speed at the end
  residual  the largest drift speed and surface speed of spin R |omega| the spheres move with in
            the next step (c_vdmax, c_wdmax): what a bed at rest still gives the fluid

  --friction F, --spacing S (d, within a layer; 1: touching) and --nevery N vary the input
  (doc/fix_lb_ibm.rst, "Many contacts", for what they showed).

  bed64_fluid.py [--lmp build/lmp] [--steps 100000] [--check] [--json FILE] [--friction F]
                 [--spacing S] [--nevery N] [--res 6] [--np 1] [--umax U]

--check applies the resting-bed bounds (overlap < 1e-3 R*, no creep over the last quarter beyond
1e-6 d, the fluid's kinetic energy at the end below 1e-6 of its peak, the mass drift below 1e-9);
with --short (the ctest case lammps.bed64_fluid, 20000 steps = 0.92 s) the fluid's energy must only
fall over the second half. The bounds are printed with the measured values. Measured (22 Dec,
native build), 20000 steps (bench/results/bed64_fluid_20000.txt): overlap 4.4e-15 R*, fluid KE
1.3e-7 of its peak and falling with an e-folding time of 0.10 s, creep 9e-10 d over the last
quarter, mass drift 1.4e-13; 1e5 steps (bench/results/bed64_fluid.txt): fluid KE 6.8e-11 of its
peak, e-folding 0.59 s, creep 1.3e-10 d; 3e5 steps (bench/results/bed64_fluid_300000.txt): creep
7.4e-13 d, fluid KE 2.8e-19 J at the end (round-off), all bounds met. (The peak is the largest of
the sampled rows: every steps/100.) Before the shock-propagation pass projected each sphere's own
velocity a sphere slid from some 1.5e5 steps on (doc/fix_lb_ibm.rst, "Many contacts").
"""
import argparse
import json
import math
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "unittest", "lammps"))
import regress  # noqa: E402

INPUT = os.path.join(ROOT, "unittest", "lammps", "inputs", "in.bed64_fluid")
D = 0.0127
OVERLAP_MAX = 1e-3          # of the reduced radius
CREEP_MAX = 1e-6            # of d, over the last quarter of the run
KE_FRACTION_MAX = 1e-6      # fluid kinetic energy at the end / its peak
MASS_DRIFT_MAX = 1e-9


def layer_gaps(dump, res=6):
    """the spheres of the final dump in layers (centres within 0.25 d of each other in height),
    per layer its mean height and, of each sphere's smallest surface gap to the floor or to a
    sphere of a lower layer, the smallest and the largest, in dx (the collision law's detection
    gap is 1 dx: a sphere whose gap is above it rests on no contact below)"""
    with open(dump) as fp:
        lines = fp.read().splitlines()
    start = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS"))) + 1
    xyz = sorted((tuple(float(v) for v in l.split()[1:4]) for l in lines[start:] if l.strip()),
                 key=lambda p: p[2])
    layers = []
    for p in xyz:
        if layers and p[2] - layers[-1][-1][2] < 0.25 * D:
            layers[-1].append(p)
        else:
            layers.append([p])
    dx = D / res
    out = []
    for k, layer in enumerate(layers):
        below = [q for lower in layers[:k] for q in lower]
        gaps = [min(p[2] - D / 2, min((math.dist(p, q) - D for q in below), default=math.inf))
                for p in layer]
        out.append((sum(p[2] for p in layer) / len(layer) / D, len(layer), min(gaps) / dx,
                    max(gaps) / dx))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    parser.add_argument("--steps", type=int, default=100000)
    parser.add_argument("--check", action="store_true")
    parser.add_argument("--short", action="store_true",
                        help="the ctest bounds (no fluid-energy bound: 1.8 s is too short)")
    parser.add_argument("--json")
    parser.add_argument("--friction", type=float, help="Coulomb f of the contacts (input: 0.1)")
    parser.add_argument("--spacing", type=float,
                        help="centre distance within a layer, d (input: 1, touching)")
    parser.add_argument("--nevery", type=int, help="MD steps per lattice step (input: 8; the "
                        "MD step is the lattice step / nevery, --steps counts MD steps)")
    parser.add_argument("--res", type=int, default=6,
                        help="d / dx (input: 6; the detection gap is one dx, the pores and gaps of "
                        "the bed are resolved by more nodes at a finer lattice)")
    parser.add_argument("--np", type=int, default=1, help="ranks (default 1)")
    parser.add_argument("--umax", type=float,
                        help="the largest fluid speed the time step is set for (m/s; input: 0.3, "
                        "Mach 0.09 there). The jets through the throats of a touching raft reach "
                        "0.92 m/s at d = 6 dx (lattice Mach 0.28) and stop a d = 12 dx run with "
                        "the input's 0.3 (Mach above 0.3 at step 1584)")
    args = parser.parse_args()
    start = time.time()
    variables = ["-var", "nsteps", str(args.steps)]
    if args.res != 6:
        variables += ["-var", "res", str(args.res)]
    for name in ("friction", "spacing", "nevery", "umax"):    # the input's defaults unless given
        if getattr(args, name) is not None:
            variables += ["-var", name, str(getattr(args, name))]
    with tempfile.TemporaryDirectory(prefix="wetlb-bed64f-") as work:
        rc, log, screen = regress.run_lammps(args.lmp, INPUT, args.np, work, variables,
                                              timeout=4 * 3600)
        dump = os.path.join(work, "final.dump")
        layers = layer_gaps(dump, args.res) if os.path.exists(dump) else []
    wall = time.time() - start
    errors = [l for l in screen.splitlines() if l.startswith("ERROR")]
    if rc != 0 or errors:
        print(screen[-3000:])
        sys.exit(f"FAIL bed64_fluid: lmp exited {rc} {errors[:1]}")
    blocks = regress.parse_thermo(log)
    (h1, rows1), (h2, rows2) = blocks[-2], blocks[-1]
    col1 = {n: i for i, n in enumerate(h1)}
    col2 = {n: i for i, n in enumerate(h2)}
    rows = rows1 + rows2[1:]
    ke = [r[col1["f_fluid[5]"]] for r in rows]
    steps = [r[0] for r in rows]
    dt_phys = rows[-1][col1["v_t"]] / rows[-1][0]
    peak = max(ke)
    ke_half, ke_end = rows2[0][col2["f_fluid[5]"]], rows2[-1][col2["f_fluid[5]"]]
    t_half, t_end = rows2[0][col2["v_t"]], rows2[-1][col2["v_t"]]
    efold = ((t_end - t_half) / math.log(ke_half / ke_end)
             if ke_end > 0 and ke_half > ke_end else float("inf"))
    quarter = rows2[len(rows2) // 2]
    creep_34, creep_end = quarter[col2["c_creep"]], rows2[-1][col2["c_creep"]]
    overlap = rows2[-1][col2["c_wet[10]"]]
    result = {
        "steps": args.steps, "res": args.res, "np": args.np, "dt": dt_phys, "simulated_s": t_end,
        "wall_s": wall,
        "largest_overlap_over_rstar": overlap,
        "impacts": rows2[-1][col2["c_wet[2]"]],
        "fluid_ke_peak": peak, "fluid_ke_peak_step": steps[ke.index(peak)],
        "fluid_ke_half": ke_half, "fluid_ke_end": ke_end, "fluid_ke_end_over_peak": ke_end / peak,
        "fluid_ke_efold_s_second_half": efold,
        "fluid_speed_end": rows2[-1][col2["f_fluid[6]"]],
        "mass_drift_end": rows2[-1][col2["f_fluid[1]"]],
        "sphere_ke_end": rows2[-1][col2["c_ke"]], "sphere_speed_end": rows2[-1][col2["c_vmax"]],
        "creep_since_half_at_3_4_over_d": creep_34 / D, "creep_since_half_end_over_d": creep_end / D,
        "creep_last_quarter_over_d": (creep_end - creep_34) / D,
        "drift_speed_end": rows2[-1][col2["c_vdmax"]],
        "spin_surface_speed_end": rows2[-1][col2["c_wdmax"]],
        "spin_surface_speed_3_4": quarter[col2["c_wdmax"]],
        "zmin": rows2[-1][col2["c_zmin"]], "zmax": rows2[-1][col2["c_zmax"]],
        "ke_history": [[s, k] for s, k in zip(steps, ke)],
    }
    print(f"bed64_fluid: {args.steps} steps (dt {dt_phys:.4g} s, {t_end:.3f} s simulated) in "
          f"{wall:.0f} s on {args.np} rank(s), d = {args.res} dx; {result['impacts']:.0f} impacts")
    print(f"  largest overlap {overlap:.3g} of R* (bound {OVERLAP_MAX})")
    print(f"  fluid KE: peak {peak:.3g} J at step {result['fluid_ke_peak_step']:.0f}, at the half "
          f"{ke_half:.3g}, at the end {ke_end:.3g} ({ke_end / peak:.3g} of the peak; e-folding "
          f"{efold:.3g} s over the second half); largest fluid speed at the end "
          f"{result['fluid_speed_end']:.3g} m/s; mass drift {result['mass_drift_end']:.3g}")
    print(f"  spheres at the end: KE {result['sphere_ke_end']:.3g} J, largest speed "
          f"{result['sphere_speed_end']:.3g} m/s; creep since the half: {creep_34 / D:.3g} d at 3/4, "
          f"{creep_end / D:.3g} d at the end (last quarter {result['creep_last_quarter_over_d']:.3g} d)")
    print(f"  what they move with in the next step: largest drift speed "
          f"{result['drift_speed_end']:.3g} m/s, largest surface speed of spin R |omega| "
          f"{result['spin_surface_speed_3_4']:.3g} m/s at 3/4, "
          f"{result['spin_surface_speed_end']:.3g} at the end")
    for k, (z, n, lo, hi) in enumerate(layers):
        print(f"  layer {k + 1}: {n} spheres at z = {z:.3f} d, gap to the floor or a lower layer "
              f"{lo:.4f} to {hi:.4f} dx (each sphere's smallest; detection gap 1 dx)")
    result["layers"] = [{"z_over_d": z, "spheres": n, "gap_below_min_dx": lo,
                         "gap_below_max_dx": hi} for z, n, lo, hi in layers]
    print(f"  bed from z = {result['zmin']:.5f} to {result['zmax']:.5f} m (centres)")
    if args.json:
        json.dump(result, open(args.json, "w"), indent=1)
    if args.check:
        checks = [(overlap < OVERLAP_MAX, f"overlap {overlap:.3g} < {OVERLAP_MAX} R*"),
                  (abs(result["creep_last_quarter_over_d"]) < CREEP_MAX,
                   f"creep over the last quarter {result['creep_last_quarter_over_d']:.3g} d < "
                   f"{CREEP_MAX} d"),
                  (abs(result["mass_drift_end"]) < MASS_DRIFT_MAX,
                   f"fluid mass drift {result['mass_drift_end']:.3g} < {MASS_DRIFT_MAX}")]
        if not args.short:
            checks.append((ke_end / peak < KE_FRACTION_MAX,
                           f"fluid KE at the end {ke_end / peak:.3g} of its peak < "
                           f"{KE_FRACTION_MAX}"))
        else:
            checks.append((ke_end < ke_half, f"fluid KE decaying over the second half "
                           f"({ke_end:.3g} < {ke_half:.3g} J)"))
        failed = False
        for ok, what in checks:
            print(("  ok    " if ok else "  FAIL  ") + what)
            failed |= not ok
        sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
