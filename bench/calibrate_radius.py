#!/usr/bin/python3
"""The marker retraction that gives a simple cubic array of spheres the drag of Zick & Homsy (1982).

The diffuse interface makes an immersed-boundary sphere look larger than its radius: with the
markers retracted by 0.3 dx (Breugem 2012) the drag of a simple cubic array at phi = 0.064 is
+8.5 % of Zick & Homsy's at d = 8 dx (regularized operator, tau = 1), and more as tau approaches
1/2. This script measures the drag K at a few retractions r_d (--points, then further ones 0.15 dx
apart until K falls below K_ZH) for each diameter d/dx, operator and relaxation time tau,
interpolates the r_d at which K = K_ZH (K is smooth and monotone in r_d), and fits
r_d = r_inf + c dx/d at each operator and tau (the error of the diffuse interface goes as dx/d).
The runs are merged into the results file (a new run replaces the one of the same operator, tau
and d), so that the table can be extended one case at a time. fix lb/ibm's `retraction
calibrated` uses the fits (lb_coupling/ib/retraction.h); unittest/lammps/ib_validation.py
--retraction calibrated checks them on cases not used here (phi = 0.216, torque, terminal
velocity). Default sweep: regularized and trt, tau 1 and 0.6 at d = 8, 12, 16 dx, tau 0.52 at 8.
Steady Stokes flow needs about 10 L^2 / (6 nu) steps: at tau = 0.503 (nu = 0.001) and d = 8 dx
(L = 16) 4.3e5 steps, a few minutes per point on one core.
  bench/calibrate_radius.py [--lmp build/lmp] [--np 1] [--quick] [--op OP ...] [--tau T ...]
                            [--d D ...] [--points R ...] [--out FILE]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "unittest", "lammps"))
from regress import mpirun_command as mpirun  # noqa: E402
from ib_validation import zick_homsy_case  # noqa: E402  (geometry, steps, Stokes forcing)
INPUT = os.path.join(ROOT, "unittest", "lammps", "inputs", "in.ib_zick_homsy")
RESULTS = os.path.join(HERE, "results", "calibrate_radius.json")
ZH_0064 = 2.810
PHI = 0.064


def drag(lmp, np_, d, rd, op, nu):
    """K of the simple cubic array at PHI with sphere diameter d (lattice units)"""
    case, d_exact = zick_homsy_case(PHI, d, nu)
    cmd = mpirun(np_) + [lmp, "-in", INPUT, "-log", "none", "-var", "rd", str(rd), "-var", "op", op]
    for key, value in case.items():
        cmd += ["-var", key, str(value)]
    steps = case["steps"]
    with tempfile.TemporaryDirectory() as work:
        out = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
    if out.returncode != 0 or "ERROR" in out.stdout:
        raise SystemExit(out.stdout[-2000:] + out.stderr[-1000:])
    rows = [l.split() for l in out.stdout.splitlines()]
    last = [r for r in rows if r and r[0] == str(steps)][-1]
    # the Reynolds number of the superficial velocity U (column 2) over the sphere diameter
    reynolds = float(last[1]) * d_exact / nu
    if reynolds > 0.05:
        raise SystemExit(f"d {d_exact:.2f}, nu {nu:g}: Re = {reynolds:.3g}, not Stokes flow")
    return float(last[3]), d_exact


def crossing(points):
    """the r_d where K = K_ZH, linear interpolation between the bracketing points"""
    points = sorted(points)
    for (r0, k0), (r1, k1) in zip(points, points[1:]):
        if (k0 - ZH_0064) * (k1 - ZH_0064) <= 0.0:
            return r0 + (ZH_0064 - k0) * (r1 - r0) / (k1 - k0)
    return float("nan")


def fit(rows):
    """least squares r_d = r_inf + c / (d/dx)"""
    xs = [1.0 / r["d"] for r in rows if not math.isnan(r["rd"])]
    ys = [r["rd"] for r in rows if not math.isnan(r["rd"])]
    n = len(xs)
    if n < 2:
        return float("nan"), float("nan")
    mx, my = sum(xs) / n, sum(ys) / n
    c = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return my - c * mx, c


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--quick", action="store_true", help="tau = 1 only")
    p.add_argument("--op", nargs="+", default=["regularized", "trt"])
    p.add_argument("--tau", nargs="+", type=float, default=None,
                   help="default 1, 0.6, 0.52 (--quick: 1)")
    p.add_argument("--d", nargs="+", type=int, default=None,
                   help="default 8 12 16 (tau >= 0.6), 8 below")
    p.add_argument("--out", default=RESULTS, help="results file, merged into")
    p.add_argument("--points", nargs="+", type=float, default=[0.3, 0.45, 0.6],
                   help="the retractions (dx) measured first (more follow until K < K_ZH)")
    args = p.parse_args()
    taus = args.tau or ([1.0] if args.quick else [1.0, 0.6, 0.52])
    # runs already measured (bench/results) are kept and replaced only by a new run of the same
    # operator, tau and d, so that a sweep can be extended one case at a time
    results = []
    if os.path.exists(args.out):
        with open(args.out) as f:
            results = json.load(f)["runs"]
    print(f"{'op':<12} {'tau':>5} {'d/dx':>5} {'r_d*':>7}  K(r_d) measured", flush=True)
    for op in args.op:
        for tau in taus:
            nu = (tau - 0.5) / 3.0
            ds = args.d or ((8, 12, 16) if tau >= 0.6 else (8,))    # tau 0.52: 250 L^2 steps
            for d in ds:
                pts = []
                for rd in args.points:
                    k, d_exact = drag(args.lmp, args.np, d, rd, op, nu)
                    pts.append((rd, k))
                # near tau = 1/2 the crossing lies beyond 0.6 dx: further points until K < K_ZH
                while math.isnan(crossing(pts)) and pts[-1][0] < 1.0 and pts[-1][1] > ZH_0064:
                    rd = pts[-1][0] + 0.15
                    k, d_exact = drag(args.lmp, args.np, d, rd, op, nu)
                    pts.append((rd, k))
                row = {"op": op, "tau": tau, "d": d_exact, "points": pts, "rd": crossing(pts)}
                results = [r for r in results if not (r["op"] == op and r["tau"] == tau and
                                                      abs(r["d"] - d_exact) < 0.5)]
                results.append(row)
                print(f"{op:<12} {tau:5.3f} {d_exact:5.2f} " +
                      f"{row['rd']:7.4f}  " + " ".join(f"K({r:g}) {k:.4f}" for r, k in pts),
                      flush=True)
                save(results, args.out)
    save(results, args.out)


def save(results, path):
    """all runs and, per operator and tau with two diameters or more, the fit in dx / d"""
    fits = {}
    for op, tau in sorted({(r["op"], r["tau"]) for r in results}):
        rows = [r for r in results if r["op"] == op and r["tau"] == tau]
        if len(rows) < 2:
            continue
        r_inf, c = fit(rows)
        if math.isnan(r_inf):
            continue
        fits[f"{op} tau {tau:g}"] = {"op": op, "tau": tau, "r_inf": r_inf, "c": c}
        print(f"fit {op} tau {tau:g}: r_d = {r_inf:.4f} + {c:.4f} dx/d")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    results.sort(key=lambda r: (r["op"], -r["tau"], r["d"]))
    with open(path, "w") as f:
        json.dump({"K_ZH": ZH_0064, "phi": PHI, "runs": results, "fits": fits}, f, indent=1)


if __name__ == "__main__":
    main()
