#!/usr/bin/python3
"""Validation of the immersed-boundary coupling of fix lb/ibm through the built lmp, against
published or analytic numbers, with stated tolerances. Prints every measured figure.

  ib_validation.py --lmp build/lmp zick_homsy [--full]   drag of a simple cubic array (Zick & Homsy
                                                       1982, Table 2) at phi 0.064 and 0.216;
                                                       d/dx 8 and 12 (--full: 8, 12, 16); TRT at
                                                       tau 1 unless --op and --tau
  --retraction calibrated: fix lb/ibm's calibrated retraction in zick_homsy, torque and settling
  ib_validation.py --lmp build/lmp torque [--full]       rotating sphere vs 8 pi mu R^3 Omega, box
                                                       sizes L/R 4 and 6 (--full: 4, 5.33, 8),
                                                       extrapolated to L -> infinity
  ib_validation.py --lmp build/lmp shear [--full]        free neutrally buoyant sphere in simple
                                                       shear: Omega / (gamma / 2), H/d 3 (--full: 3, 4)
  ib_validation.py --lmp build/lmp stability             light spheres (d = 8 dx, density ratio 1
                                                       and 2) with virtual-mass coefficients 0 to 2:
                                                       each stable or diverging as documented (the
                                                       default 2 stable); a crash fails
  ib_validation.py --lmp build/lmp settling [--full]     terminal velocity of the Table 1 PVC sphere
                                                       (d = 12 dx) against Abraham's drag law, in a
                                                       periodic box of width 6 d (--full: 6 and 8 d,
                                                       extrapolated in 1/W, and nevery 4)
  ib_validation.py --lmp build/lmp rising                a light sphere (density ratio 0.3, d = 8 dx,
                                                       virtual mass by density ratio) rising at
                                                       Re 30 to the lid of a closed box: stable, its
                                                       terminal velocity against Abraham's law, at
                                                       rest under the lid
All inputs are in unittest/lammps/inputs/in.ib_*.
"""
import argparse
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
INPUTS = os.path.join(HERE, "inputs")
# the markers' retraction (--retraction) of zick_homsy, torque and settling: 0.3 dx (the uncalibrated
# interface, whose convergence in d/dx these cases measure) or calibrated (fix lb/ibm's default)
RETRACTION = {"rd": "0.3"}
SETTLING_OPERATOR = ["trt"]    # --op (settling): the run is at tau 0.55
ZH_FLOW = {"op": "trt", "tau": 1.0}    # --op and --tau of zick_homsy
# Zick & Homsy (1982), Table 2 (as in ../shared/reference/README.md)
ZICK_HOMSY = {0.064: 2.810, 0.216: 7.442}


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from regress import mpirun_command as mpirun  # noqa: E402  (the one mpirun command line)


def zick_homsy_case(phi, diameter, nu=(1.0 - 0.5) / 3.0):
    """the -var settings of in.ib_zick_homsy for a simple cubic array at solid fraction phi of
    spheres about `diameter` dx across, lattice viscosity nu: the cube side a whole number of dx
    and the radius that gives phi exactly, about 1.7 viscous times L^2 / nu (steady within 1e-4),
    and the body force scaled with nu^2 so that the flow is Stokes flow at any tau (Re = U d / nu
    about 0.006 at d = 8 dx; with G fixed, tau = 0.52 ran at Re ~ 3.5 and inertia raised the drag).
    Also returns the exact diameter."""
    ratio = (4.0 * math.pi / (3.0 * phi)) ** (1.0 / 3.0) / 2.0    # L / d
    side = round(ratio * diameter)
    a = side * (3.0 * phi / (4.0 * math.pi)) ** (1.0 / 3.0)
    steps = round(10 * side * side / (6.0 * nu))
    return {"L": side, "a": repr(a), "steps": steps, "nu": repr(nu),
            "G": repr(1e-6 * (6.0 * nu) ** 2)}, 2.0 * a


def run(lmp, name, variables, np_=1):
    """run inputs/in.NAME with -var settings; the columns of the last thermo row by name"""
    with tempfile.TemporaryDirectory() as work:
        cmd = mpirun(np_) + [lmp, "-in", os.path.join(INPUTS, name), "-log", "none"]
        for key, value in variables.items():
            cmd += ["-var", key, str(value)]
        out = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
    if out.returncode != 0 or "ERROR" in out.stdout:
        sys.exit("lmp failed:\n" + out.stdout[-2000:] + out.stderr[-2000:])
    lines = out.stdout.splitlines()
    head = max(i for i, l in enumerate(lines) if l.split()[:1] == ["Step"])
    names = lines[head].split()
    history = []
    for line in lines[head + 1:]:
        parts = line.split()
        if len(parts) != len(names):
            break
        try:
            history.append([float(p) for p in parts])
        except ValueError:
            break
    result = dict(zip(names, history[-1]))
    result["_history"] = history
    return result


def zick_homsy(lmp, full):
    failures = []
    resolutions = [8, 12, 16] if full else [8, 12]
    op, tau = ZH_FLOW["op"], ZH_FLOW["tau"]
    nu = (tau - 0.5) / 3.0
    print(f"Zick & Homsy drag, K = F / (6 pi mu a U); {op} tau = {tau:g}, Roma3 kernel, 2 passes, "
          f"retraction {RETRACTION['rd']}" + (" dx" if RETRACTION['rd'] != "calibrated" else ""))
    print(f"{'phi':>6} {'d/dx':>7} {'L':>4} {'K':>9} {'K_ZH':>7} {'error':>8} {'F/(G L^3)-1':>12}")
    for phi, reference in ZICK_HOMSY.items():
        if ZH_FLOW.get("phi") and phi != ZH_FLOW["phi"]:
            continue
        errors = []
        for nominal in ZH_FLOW.get("d") or resolutions:
            case, diameter = zick_homsy_case(phi, nominal, nu)
            side, a = case["L"], diameter / 2.0
            row = run(lmp, "in.ib_zick_homsy", {**case, "op": op, **RETRACTION}, np_=2)
            k = row["v_K"]
            err = k / reference - 1.0
            errors.append((2 * a, err))
            print(f"{phi:6.3f} {2 * a:7.3f} {side:4d} {k:9.4f} {reference:7.3f} {100 * err:7.2f}% "
                  f"{row['v_balance']:12.2e}")
            if abs(row["v_balance"]) > 1e-6:
                failures.append(f"phi {phi} d {2 * a:.2f}: force balance {row['v_balance']:.2e}")
        if RETRACTION["rd"] == "calibrated":
            # the calibrated retraction (fitted on phi 0.064 alone, bench/calibrate_radius.py):
            # within 2 % at every resolution, the denser array included
            for d, e in errors:
                if abs(e) > 0.02:
                    failures.append(f"phi {phi} d {d:.2f}: error {100 * e:+.2f} % with the "
                                    "calibrated retraction above 2 %")
            continue
        for (d0, e0), (d1, e1) in zip(errors, errors[1:]):
            order = math.log(abs(e0) / abs(e1)) / math.log(d1 / d0)
            print(f"  phi {phi}: observed order {order:.2f} between d/dx {d0:.1f} and {d1:.1f}")
            # a diffuse interface is at least first order in dx / d
            if order < 1.0:
                failures.append(f"phi {phi}: order {order:.2f} < 1 between d/dx {d0:.1f}, {d1:.1f}")
        # tolerance: 10 % at d/dx ~ 12, the resolution the paper's scenes use
        at12 = [e for d, e in errors if 11 < d < 13]
        if at12 and abs(at12[0]) > 0.10:
            failures.append(f"phi {phi}: error {100 * at12[0]:.1f} % at d/dx 12 above 10 %")
    return failures


def torque(lmp, full):
    failures = []
    radius, omega = 6.0, 1e-3
    sides = [24, 32, 48] if full else [24, 36]
    print(f"Torque on a sphere of R = {radius:g} dx rotating at Omega = {omega:g} (lattice units), "
          "T / (8 pi mu R^3 Omega)")
    data = []
    for side in sides:
        row = run(lmp, "in.ib_torque", {"L": side, "R": radius, "W": omega, "steps": 3000,
                                        **RETRACTION}, np_=2)
        data.append(((radius / side) ** 3, row["v_ratio"]))
        print(f"  L = {side:3d} (L/R {side / radius:5.2f}): {row['v_ratio']:.5f}")
    # T(L) = T_inf (1 + c (R/L)^3): the two largest boxes give T_inf and c
    (x0, t0), (x1, t1) = data[-2], data[-1]
    c_over = (t0 - t1) / (x0 - x1)
    t_inf = t1 - c_over * x1
    print(f"  extrapolated to an unbounded fluid: {t_inf:.5f} (error {100 * (t_inf - 1):.2f} %), "
          f"periodic coefficient c = {c_over / t_inf:.2f}")
    # tolerance: 5 % (the drag of the same spheres is within 5 % at this resolution)
    if abs(t_inf - 1.0) > 0.05:
        failures.append(f"extrapolated torque {t_inf:.4f} off by more than 5 %")
    if not c_over > 0:
        failures.append("the periodic images must raise the torque")
    return failures


def shear(lmp, full):
    failures = []
    heights = [36, 48] if full else [36]
    print("Free neutrally buoyant sphere (d = 12 dx) in simple shear: Omega_y / (gamma / 2)")
    for height in heights:
        row = run(lmp, "in.ib_shear", {"H": height, "steps": 3000}, np_=2)
        print(f"  H/d = {height / 12:.1f}: {row['v_ratio']:.5f}; |v|/U = {row['v_speed']:.2e}, "
              f"drift {row['v_drift']:.2e} R")
        # tolerance: 3 % (wall confinement at H/d = 3 lowers the rate by a little)
        if abs(row["v_ratio"] - 1.0) > 0.03:
            failures.append(f"H/d {height / 12:.1f}: rotation rate {row['v_ratio']:.4f} of gamma/2")
        if row["v_speed"] > 1e-3 or row["v_drift"] > 1e-3:
            failures.append(f"H/d {height / 12:.1f}: the sphere left the centre")
    return failures


# Verdicts of the explicit coupling for in.ib_stability (doc/fix_lb_ibm.rst, "Motion and
# stability"): True = runs its 300 steps, False = the Mach guard stops it. Measured with 0.3 dx:
# without the virtual mass both densities diverge within 14 steps; neutrally buoyant spheres
# diverge with C_v 0.5 and 1 (steps 12, 37) and need the default 2; density ratio 2 diverges with
# 0.5 (step 42) and is stable from 1. With the default, calibrated retraction (0.457 dx here: a
# smaller shell of dragged fluid) one step less is needed: ratio 1 stable from C_v 1, ratio 2 from
# 0.5 (both also over 3000 steps), and without it they diverge at steps 7 and 22.
STABLE = {
    "retraction 0.3": {(2.0, 0.0): False, (2.0, 0.5): False, (2.0, 1.0): True, (2.0, 2.0): True,
                       (1.0, 0.0): False, (1.0, 0.5): False, (1.0, 1.0): False, (1.0, 2.0): True},
    "": {(2.0, 0.0): False, (2.0, 0.5): True, (2.0, 1.0): True, (2.0, 2.0): True,
         (1.0, 0.0): False, (1.0, 0.5): False, (1.0, 1.0): True, (1.0, 2.0): True}}
MACH_GUARD = "lattice Mach number"


def stability(lmp, full):
    failures = []
    for rdarg, table in STABLE.items():
        print("Two light spheres, d = 8 dx, set moving in fluid at rest (in.ib_stability), 300 "
              f"steps, {rdarg or 'the default retraction (calibrated)'}:")
        failures += stability_cases(lmp, rdarg, table)
    return failures


def stability_cases(lmp, rdarg, table):
    failures = []
    for (ratio, cv), expected in table.items():
        with tempfile.TemporaryDirectory() as work:
            cmd = mpirun(1) + [lmp, "-in", os.path.join(INPUTS, "in.ib_stability"), "-log",
                               "none", "-var", "ratio", str(ratio), "-var", "cv", str(cv)]
            if rdarg:
                cmd += ["-var", "rdarg", rdarg]
            out = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=300)
        error = [line for line in out.stdout.splitlines() if line.startswith("ERROR")]
        finished = "Total wall time" in out.stdout
        if out.returncode == 0 and finished and not error:
            stable, verdict = True, "stable"
        elif error and MACH_GUARD in error[0]:
            step = error[0].split(" at step ")[1].split()[0] if " at step " in error[0] else "?"
            stable, verdict = False, f"diverges (Mach guard at step {step})"
        else:
            # a crash, a signal or any other error is not a verdict on the coupling's stability
            print(f"  density ratio {ratio:g}, C_v = {cv:g}: lmp failed (exit {out.returncode})")
            failures.append(f"density ratio {ratio:g}, C_v = {cv:g}: lmp exited "
                            f"{out.returncode} without the Mach guard:\n"
                            + (error[0] if error else (out.stdout[-1500:] + out.stderr[-1500:])))
            continue
        print(f"  density ratio {ratio:g}, C_v = {cv:g}: {verdict}")
        if stable != expected:
            failures.append(f"density ratio {ratio:g}, C_v = {cv:g}, {rdarg or 'default'}: "
                            f"{verdict}, documented as " + ("stable" if expected else "diverging"))
    return failures


# Table 1 (seed paper) via ../shared/reference: PVC, unbounded terminal Re from Abraham's law
PVC_RE, GLYCERINE = 31.4648, {"rho": 1208.0, "mu": 0.05748, "d": 0.0127}


def settling(lmp, full):
    failures = []
    u_abraham = PVC_RE * GLYCERINE["mu"] / (GLYCERINE["rho"] * GLYCERINE["d"])
    print(f"PVC sphere settling in glycerine, d = 12 dx, box W x W x 24 d periodic, operator "
          f"{SETTLING_OPERATOR[0]}, retraction {RETRACTION['rd']}; Abraham: "
          f"Re = {PVC_RE}, U = {u_abraham:.5f} m/s")
    runs = [(6, 1), (8, 1), (6, 4)] if full else [(6, 1)]
    results = {}
    for width, nevery in runs:
        row = run(lmp, "in.ib_settling", {"WD": width, "nevery": nevery, "time": 2.0,
                                          "op": SETTLING_OPERATOR[0], **RETRACTION}, np_=2)
        history = row["_history"]
        u_end = -history[-1][2]
        u_before = -history[int(0.8 * (len(history) - 1))][2]
        drift = (u_end - u_before) / u_end
        results[(width, nevery)] = u_end
        print(f"  W = {width} d, nevery {nevery}: U = {u_end:.5f} m/s, Re = {row['v_Re']:.2f}, "
              f"U / U_Abraham = {u_end / u_abraham:.4f} (change over the last 20 %: "
              f"{100 * drift:.2f} %)")
        if abs(drift) > 0.01:
            failures.append(f"W {width} d: not terminal (velocity still changing {100 * drift:.1f} %)")
    if (8, 1) in results:
        # hindrance ~ 1/W (phi^(1/3)): extrapolate to an unbounded fluid
        u6, u8 = results[(6, 1)], results[(8, 1)]
        u_inf = (8 * u8 - 6 * u6) / 2.0
        print(f"  extrapolated (U linear in d/W): U = {u_inf:.5f} m/s, "
              f"{100 * (u_inf / u_abraham - 1):.2f} % from Abraham")
        if abs(u_inf / u_abraham - 1.0) > 0.05:
            failures.append(f"extrapolated terminal velocity {100 * (u_inf / u_abraham - 1):.1f} % "
                            "from Abraham's law (tolerance 5 %)")
    if (6, 4) in results:
        diff = results[(6, 4)] / results[(6, 1)] - 1.0
        print(f"  nevery 4 (particles on a 4x finer clock) vs nevery 1: {100 * diff:.3f} %")
        if abs(diff) > 0.01:
            failures.append(f"nevery 4 differs from nevery 1 by {100 * diff:.2f} %")
    # tolerance at W = 6 d: within 15 % of the unbounded value (hindrance of the periodic array
    # and the diffuse interface both slow it down)
    ratio = results[(6, 1)] / u_abraham
    if not 0.85 < ratio < 1.02:
        failures.append(f"W 6 d: U / U_Abraham = {ratio:.3f} outside (0.85, 1.02)")
    return failures


def abraham_cd(re):
    """Abraham (1970): C_D = (24 / 9.06^2) (1 + 9.06 / sqrt(Re))^2 (/work/shared/reference)"""
    return 24.0 / 9.06 ** 2 * (1.0 + 9.06 / math.sqrt(re)) ** 2


def terminal_gravity(re, u, ratio, d):
    """lattice units (rho_f = 1): the gravity for which Abraham's law gives the terminal Reynolds
    number re at the speed u for a sphere of diameter d and density ratio ratio:
    |r - 1| g V = C_D (pi d^2 / 4) u^2 / 2"""
    return 3.0 * abraham_cd(re) * u * u / (4.0 * abs(ratio - 1.0) * d)


def rise_to_lid(lmp, d, ratio, re, u, width, height, np_=1, start=1.5, rest_steps=600):
    """inputs/in.ib_terminal closed: a light sphere from start diameters above the floor to the
    lid; the plateau speed, the travel over which it holds within 1 %, and the end at the lid"""
    nu = u * d / re
    steps_rise = int((height - start - 0.5) * d / (0.85 * u))
    every = 10
    steps = every * ((steps_rise + rest_steps) // every)
    row = run(lmp, "in.ib_terminal", {
        "d": d, "ratio": ratio, "nu": repr(nu), "g": repr(terminal_gravity(re, u, ratio, d)),
        "WD": width, "HD": height, "closed": 1, "z0": repr(start / height), "umax": repr(u),
        "steps": steps, "every": every}, np_=np_)
    names = ["Step", "v_vz", "v_z", "v_gap", "v_h", "v_v", "f_fluid[5]", "f_fluid[7]",
             "f_fluid[1]"]
    hist = [dict(zip(names, h)) for h in row["_history"]]
    vmax = max(h["v_vz"] for h in hist)
    plateau = [h for h in hist if h["v_vz"] > 0.99 * vmax]
    travel = (plateau[-1]["v_z"] - plateau[0]["v_z"]) / d
    at_lid = [h for h in hist if h["v_gap"] < 1.1]
    # at rest from positions: the velocity a resting sphere reports holds the step's push into the
    # wall (the contact solver's plastic impulse), so the change of the gap over the last quarter
    # of the time at the lid is the measure
    rest = [h for h in hist if h["Step"] >= steps - rest_steps // 4]
    creep = max(h["v_gap"] for h in rest) - min(h["v_gap"] for h in rest)
    return {"u_term": vmax, "u_abraham": u, "ratio_abraham": vmax / u, "plateau_d": travel,
            "lid_step": at_lid[0]["Step"] if at_lid else None, "end": hist[-1],
            "gap_change_last": creep, "rest_window": rest_steps // 4,
            "largest_mach": max(h["f_fluid[7]"] for h in hist), "history": hist}


# d = 8 dx, box 4 d x 4 d x 8 d, Re 30, u = 0.04: the terminal velocity measured in it, as a
# fraction of Abraham's, and the tolerance (see rising())
RISING = {"d": 8, "ratio": 0.3, "re": 30.0, "u": 0.04, "width": 4, "height": 8}
RISING_MEASURED, RISING_TOLERANCE = 0.9117, 0.01


def rising(lmp, full):
    failures = []
    c = RISING
    print(f"Light sphere, density ratio {c['ratio']}, d = {c['d']} dx, rising at Abraham's "
          f"Re {c['re']:g} (u = {c['u']}) in a {c['width']} d x {c['width']} d x {c['height']} d box "
          "(periodic sides, floor and lid), virtual mass by density ratio:")
    r = rise_to_lid(lmp, c["d"], c["ratio"], c["re"], c["u"], c["width"], c["height"])
    end = r["end"]
    print(f"  terminal (plateau) velocity {r['u_term']:.5f} = {r['ratio_abraham']:.4f} of "
          f"Abraham's, held within 1 % over {r['plateau_d']:.2f} d; at the lid (gap < 1.1 dx) "
          f"from step {r['lid_step']}; at the end (step {end['Step']:.0f}): gap {end['v_gap']:.4f} "
          f"dx, its change over the last {r['rest_window']} steps {r['gap_change_last']:.2e} dx; "
          f"largest Mach {r['largest_mach']:.3f}")
    # Measured 0.9117 here (Re 30, d = 8 dx, the default calibrated retraction; 0.861 with 0.3
    # dx): the box 4 d wide hinders more than the 6 d of the PVC case. bench/light_heavy.py at Re
    # 31.5 in the same box: density ratio 0.3 and 0.5 give 0.9165 and 0.9151 at d = 8, 0.9169 and
    # 0.9153 at d = 12 (0.3 dx: 0.868 / 0.867 and 0.893 / 0.891); the falling sphere of ratio 20
    # extrapolates to 0.913 (a drag law does not depend on the density). The tolerance, 0.01, is
    # larger than the spread over resolution and density (0.0018) and than the step from Re 30 to
    # 31.5 (0.005), and a fifth of what 0.3 dx would move (0.05).
    if abs(r["ratio_abraham"] - RISING_MEASURED) > RISING_TOLERANCE:
        failures.append(f"terminal velocity {r['ratio_abraham']:.4f} of Abraham's, outside "
                        f"{RISING_MEASURED} +- {RISING_TOLERANCE}")
    if r["plateau_d"] < 1.0:
        failures.append(f"no terminal plateau (within 1 % over {r['plateau_d']:.2f} d < 1 d)")
    if r["lid_step"] is None:
        failures.append("the sphere did not reach the lid")
    # at rest: within the collision law's film (gap ~ 1 dx) and still; a sphere creeping at 1e-3
    # of its rise speed would move 6e-3 dx in the window
    if not (0.9 < end["v_gap"] < 1.1 and r["gap_change_last"] < 1e-3 * c["u"] * r["rest_window"]):
        failures.append(f"not at rest under the lid: gap {end['v_gap']:.4f} dx, change "
                        f"{r['gap_change_last']:.2e} dx over {r['rest_window']} steps")
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", required=True)
    parser.add_argument("case", choices=["zick_homsy", "torque", "shear", "stability", "settling",
                                         "rising"])
    parser.add_argument("--full", action="store_true", help="the full resolution study")
    parser.add_argument("--retraction", default="0.3",
                        help="fix lb/ibm's retraction for zick_homsy, torque and settling: a "
                        "number (dx) or calibrated")
    parser.add_argument("--op", default="trt", choices=["trt", "bgk", "regularized"],
                        help="the operator of the settling and zick_homsy cases")
    parser.add_argument("--tau", type=float, default=1.0, help="tau of the zick_homsy case")
    parser.add_argument("--phi", type=float, choices=[0.064, 0.216],
                        help="zick_homsy: this solid fraction only")
    parser.add_argument("--d", type=int, nargs="+", help="zick_homsy: these d/dx only")
    args = parser.parse_args()
    RETRACTION["rd"] = args.retraction
    SETTLING_OPERATOR[0] = args.op
    ZH_FLOW.update(op=args.op, tau=args.tau, phi=args.phi, d=args.d)
    failures = {"zick_homsy": zick_homsy, "torque": torque, "shear": shear,
                "stability": stability, "settling": settling, "rising": rising}[args.case](
        os.path.abspath(args.lmp), args.full)
    for f in failures:
        print("FAIL:", f)
    print("PASS" if not failures else "FAIL")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
