#!/usr/bin/python3
"""The marker retraction that gives a simple cubic array of spheres the drag of Zick & Homsy (1982).

The diffuse interface makes an immersed-boundary sphere look larger than its radius: with the
markers retracted by 0.3 dx (Breugem 2012) the drag of a simple cubic array at phi = 0.064 is
+8.5 % of Zick & Homsy's at d = 8 dx (regularized operator). This script measures the drag K at a
few retractions r_d for each diameter d/dx (8, 12, 16), operator (regularized, trt) and viscosity
(tau = 1 and 0.6 at d = 8-16 dx, tau = 0.52 at d = 8 dx), interpolates the r_d at which K = K_ZH (K is smooth and monotone in r_d over the
range), and fits r_d = r_inf + c dx/d to the results (the error of the diffuse interface goes as
dx/d). It writes bench/results/calibrate_radius.json; fix lb/ibm's `retraction calibrated` uses
the fitted coefficients (lb_coupling/ib/markers.h), and unittest/lammps/ib_validation.py checks
them on cases not used here (phi = 0.216, torque, terminal velocity).
  bench/calibrate_radius.py [--lmp build/lmp] [--np 1] [--quick]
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
INPUT = os.path.join(ROOT, "unittest", "lammps", "inputs", "in.ib_zick_homsy")
RESULTS = os.path.join(HERE, "results", "calibrate_radius.json")
ZH_0064 = 2.810
PHI = 0.064


def drag(lmp, np_, d, rd, op, nu):
    """K of the simple cubic array at PHI with sphere diameter d (lattice units)"""
    ratio = (4.0 * math.pi / (3.0 * PHI)) ** (1.0 / 3.0) / 2.0    # L / d
    side = round(ratio * d)
    a = side * (3.0 * PHI / (4.0 * math.pi)) ** (1.0 / 3.0)
    # about 1.7 viscous times L^2 / nu: steady within 1e-4 (checked against twice as many)
    steps = int(10 * side * side * (1.0 / 6.0) / nu)
    cmd = mpirun(np_) + [lmp, "-in", INPUT, "-log", "none", "-var", "L", str(side), "-var", "a", repr(a),
            "-var", "steps", str(steps), "-var", "rd", str(rd), "-var", "op", op,
            "-var", "nu", repr(nu)]
    with tempfile.TemporaryDirectory() as work:
        out = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
    if out.returncode != 0 or "ERROR" in out.stdout:
        raise SystemExit(out.stdout[-2000:] + out.stderr[-1000:])
    rows = [l.split() for l in out.stdout.splitlines()]
    last = [r for r in rows if r and r[0] == str(steps)][-1]
    return float(last[3]), 2.0 * a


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
    mx, my = sum(xs) / n, sum(ys) / n
    c = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return my - c * mx, c


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    p.add_argument("--np", type=int, default=1)
    p.add_argument("--quick", action="store_true", help="tau = 1 only")
    args = p.parse_args()
    taus = [1.0] if args.quick else [1.0, 0.6, 0.52]
    results = []
    print(f"{'op':<12} {'tau':>5} {'d/dx':>5} {'K(0.3)':>8} {'K(0.45)':>8} {'K(0.6)':>8} "
          f"{'r_d*':>7}", flush=True)
    for op in ("regularized", "trt"):
        for tau in taus:
            nu = (tau - 0.5) / 3.0
            for d in (8, 12, 16) if tau >= 0.6 else (8,):    # tau 0.52: 250 L^2 steps
                pts = []
                for rd in (0.3, 0.45, 0.6):
                    k, d_exact = drag(args.lmp, args.np, d, rd, op, nu)
                    pts.append((rd, k))
                row = {"op": op, "tau": tau, "d": d_exact, "points": pts, "rd": crossing(pts)}
                results.append(row)
                print(f"{op:<12} {tau:5.2f} {d_exact:5.2f} " +
                      " ".join(f"{k:8.4f}" for _, k in pts) + f" {row['rd']:7.4f}", flush=True)
    fits = {}
    for op in ("regularized", "trt"):
        for tau in taus:
            rows = [r for r in results if r["op"] == op and r["tau"] == tau]
            r_inf, c = fit(rows)
            fits[f"{op} tau {tau:g}"] = {"r_inf": r_inf, "c": c}
            print(f"fit {op} tau {tau:g}: r_d = {r_inf:.4f} + {c:.4f} dx/d")
    allrows = [r for r in results]
    r_inf, c = fit(allrows)
    fits["all"] = {"r_inf": r_inf, "c": c}
    print(f"fit over all: r_d = {r_inf:.4f} + {c:.4f} dx/d")
    os.makedirs(os.path.dirname(RESULTS), exist_ok=True)
    with open(RESULTS, "w") as f:
        json.dump({"K_ZH": ZH_0064, "phi": PHI, "runs": results, "fits": fits}, f, indent=1)


if __name__ == "__main__":
    main()
