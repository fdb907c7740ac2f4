#!/usr/bin/python3
"""Light and heavy spheres in fix lb/ibm with the default virtual mass (virtual_mass auto: C_v by
density ratio), terminal velocities against Abraham's drag law, lattice units
(unittest/lammps/inputs/in.ib_terminal):

  rising   density ratio 0.3 and 0.5, d = 8 and 12 dx, in a closed box W x W x 10 d (periodic
           sides, floor and lid; fix wall/wet/stereo), from 1.5 d above the floor to the lid, where
           it must come to rest (St = r Re / 9 < St_c: no rebound). Terminal velocity = the plateau
           of the rise (its largest upward speed; the travel over which it stays within 1 % is
           printed).
  falling  density ratio 20, d = 8 and 12 dx, in a periodic W x W x 16 d box whose fluid carries
           the counter body force (a periodic array, as in.ib_settling), started at 0.86 of
           Abraham's speed (the light sphere's plateau in the 4 d box at d = 8) because it would need
           ~60 d of fall from rest: its velocity after 15 d, and that extrapolated to t -> infinity
           from its velocity at 1/3, 2/3 and the end of the run (Aitken, exponential approach).

Abraham (1970): C_D = (24 / 9.06^2) (1 + 9.06 / sqrt(Re))^2; every case at Re_t = 31.4648 (the
Table 1 PVC sphere's; ib_validation.py settling measured 0.931 of the law for it at W = 6 d, d = 12
dx) and u_t = 0.04 (Ma 0.07): nu = u_t d / Re_t, g from the law. W = 4 d (--width), the box of the
ctest case ib.rising; at the same Re and box the terminal velocity must not depend on the density
ratio (a drag law has none), which compares the light spheres with the heavy one.

  light_heavy.py [--lmp build/lmp] [--width 6] [--only rising|falling] [--d 8,12]
Writes bench/results/light_heavy.json and prints the table doc/fix_lb_ibm.rst quotes.
"""
import argparse
import json
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "unittest", "lammps"))
import ib_validation as ib  # noqa: E402

RE_T = 31.4648      # Table 1, PVC in 80 % glycerine (Abraham's law)
U_T = 0.04


def falling(lmp, d, ratio, width, height=16, travel=15.0, start=0.86):
    nu = U_T * d / RE_T
    g = ib.terminal_gravity(RE_T, U_T, ratio, d)
    steps = int(travel * d / (start * U_T))
    every = max(1, steps // 60)
    steps = every * (steps // every)
    row = ib.run(lmp, "in.ib_terminal", {
        "d": d, "ratio": ratio, "nu": repr(nu), "g": repr(g), "WD": width, "HD": height,
        "closed": 0, "z0": 0.9, "u0": repr(-start * U_T), "umax": repr(U_T), "steps": steps,
        "every": every})
    hist = row["_history"]
    v = [-h[1] for h in hist]
    n = len(v) - 1
    v1, v2, v3 = v[n // 3], v[2 * n // 3], v[n]
    denom = (v3 - v2) - (v2 - v1)
    v_inf = v3 - (v3 - v2) ** 2 / denom if abs(denom) > 1e-15 else v3
    return {"case": "falling", "d": d, "ratio": ratio, "width": width, "steps": steps,
            "u_end": v3, "u_end_over_abraham": v3 / U_T, "u_inf_over_abraham": v_inf / U_T,
            "drift_last_third": (v3 - v2) / v3, "largest_mach": max(h[7] for h in hist)}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    parser.add_argument("--width", type=float, default=4)
    parser.add_argument("--only", choices=["rising", "falling"])
    parser.add_argument("--d", default="8,12")
    args = parser.parse_args()
    lmp = os.path.abspath(args.lmp)
    diameters = [int(x) for x in args.d.split(",")]
    results = []
    start = time.time()
    print(f"Abraham: Re_t = {RE_T}, C_D = {ib.abraham_cd(RE_T):.4f}, u_t = {U_T} (lattice), "
          f"box width {args.width:g} d; virtual mass auto")
    if args.only in (None, "rising"):
        for ratio in (0.3, 0.5):
            for d in diameters:
                t0 = time.time()
                r = ib.rise_to_lid(lmp, d, ratio, RE_T, U_T, args.width, 10)
                end = r.pop("end")
                r.pop("history")
                r.update({"case": "rising", "d": d, "ratio": ratio, "width": args.width,
                          "end_gap_dx": end["v_gap"], "end_speed": end["v_v"],
                          "end_step": end["Step"], "wall": time.time() - t0})
                results.append(r)
                print(f"rising  r {ratio:4.2f} d {d:2d}: U/U_Abraham {r['ratio_abraham']:.4f} "
                      f"(within 1 % over {r['plateau_d']:.2f} d), at the lid from step "
                      f"{r['lid_step']}, end gap {end['v_gap']:.4f} dx (change over the last "
                      f"{r['rest_window']} steps {r['gap_change_last']:.1e}), "
                      f"largest Mach {r['largest_mach']:.3f}, {r['wall']:.0f} s", flush=True)
    if args.only in (None, "falling"):
        for d in diameters:
            t0 = time.time()
            r = falling(lmp, d, 20.0, args.width)
            r["wall"] = time.time() - t0
            results.append(r)
            print(f"falling r 20   d {d:2d}: U/U_Abraham {r['u_end_over_abraham']:.4f} after 15 d "
                  f"(change over the last third {100 * r['drift_last_third']:.2f} %), "
                  f"extrapolated {r['u_inf_over_abraham']:.4f}, largest Mach "
                  f"{r['largest_mach']:.3f}, {r['wall']:.0f} s", flush=True)
    out = os.path.join(HERE, "results", "light_heavy.json")
    json.dump({"re_t": RE_T, "u_t": U_T, "wall_minutes": (time.time() - start) / 60,
               "results": results}, open(out, "w"), indent=1)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
