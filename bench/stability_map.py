#!/usr/bin/python3
"""Stability map of fix lb/ibm: where each collision operator (trt, bgk, regularized) and the
immersed-boundary coupling stay stable, measured through the built lmp on one rank.

Flows (lattice units, dx = dt_lb = 1, rho_f = 1, tau = 3 nu + 1/2; Mach = u / c_s, c_s = 1/sqrt 3):

  tg      a 2D Taylor-Green vortex u = U sin(kx) cos(ky), v = -U cos(kx) sin(ky) in a periodic
          N x N x 2 box (unittest/lammps/inputs/in.lb_spectrum, the initial fluid written by
          lb_spectrum.write_state), U = Ma c_s, grid Reynolds number U dx / nu. Its kinetic energy
          decays as E0 exp(-4 nu k^2 t), k = 2 pi / N; error = the largest |E(t)/E(0) /
          exp(-4 nu k^2 t) - 1| over the run (thermo every ~1/20 of it). Steps: until E falls to
          e^-6 of E0 or 20 turnovers N / U (full: 100), at least 100, at most 20000 (250000).
  sphere  one sphere of density ratio r (0.3, 0.5: rising; 1.17, 8, 20: settling; 1: started at
          u_t, gravity and buoyancy cancel) and diameter d in a periodic box 3 d x 3 d x 6 d whose
          fluid carries the counter body force (inputs/in.ib_terminal, closed 0), default virtual
          mass (virtual_mass auto). The terminal velocity u_t = Ma c_s and the Reynolds number
          Re_t = u_t d / nu set the gravity from Abraham's drag law, C_D = (24/9.06^2)(1 + 9.06/sqrt(Re))^2 (as
          /work/shared/reference/README.md): g = 3 C_D u_t^2 / (4 |r - 1| d). Measured: the
          velocity at the end against u_t (the periodic array's hindrance included: the PVC sphere
          at W = 6 d is at 0.93 of it, ib_validation.py settling), and its change over the last
          20 % of the run (terminal when below 1 %). Steps: the longer of 4 d / u_t and 4 response
          times 4 (r + 1/2) d / (3 C_D u_t), at least 300, at most --budget node updates.

Every run ends in one of: stable (finished, every thermo value finite), error (an ERROR: line,
recorded), diverged (a NaN or inf in the output without an ERROR, a crash or signal, or no end
within the timeout: a hang). The count of diverged runs must be 0; the script exits 1 otherwise.

  stability_map.py [--lmp build/lmp] [--mode quick|full] [--only tg|sphere] [--sp-taus T,..]
                   [--merge] [--report]

--mode quick (10.4 min measured on one shared core, 288 runs): tg over tau - 1/2 in 5e-5 .. 1 and
Ma 0.05 .. 0.29, N = 32;
spheres at Ma 0.1 over tau - 1/2 1e-4, 1e-2, 1, d 4, 6, 8, 12, every density ratio, at most 2e7
node updates a run. --mode full: tg also at N = 64 and tau - 1/2 3e-4, spheres also at tau - 1/2
1e-3 and 0.1 and Ma 0.05 and 0.29, at most 2e8 node updates a run. The top Mach number is 0.29:
fix lb/ibm's guard stops every run above 0.3. Writes bench/results/stability_map_MODE.json,
doc/img/stability_OPERATOR.png and, with --report (or after a run), doc/stability.md. --only and
--sp-taus with --merge add runs to the mode's JSON (replacing the same cases).
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
INPUTS = os.path.join(ROOT, "unittest", "lammps", "inputs")
sys.path.insert(0, os.path.join(ROOT, "unittest", "lammps"))
import lb_spectrum  # noqa: E402  (write_state: the Taylor-Green initial fluid)
import regress      # noqa: E402  (parse_thermo)

CS = 1.0 / math.sqrt(3.0)
OPERATORS = ["trt", "bgk", "regularized"]
RATIOS = [0.3, 0.5, 1.0, 1.17, 8.0, 20.0]
DIAMETERS = [4, 6, 8, 12]
SPHERE_BOX = (3, 6)          # box width and height in diameters
DRIFT_TERMINAL = 0.01        # relative change of the velocity over the last 20 % of the run
MODES = {
    "quick": {"tg_n": [32], "tg_taus": [5e-5, 1e-4, 1e-3, 1e-2, 1e-1, 1.0],
              "tg_mach": [0.05, 0.1, 0.2, 0.29], "tg_turnovers": 20, "tg_cap": 20000,
              "sp_taus": [1e-4, 1e-2, 1.0], "sp_mach": [0.1], "budget": 2e7},
    "full": {"tg_n": [32, 64], "tg_taus": [5e-5, 1e-4, 3e-4, 1e-3, 1e-2, 1e-1, 1.0],
             "tg_mach": [0.05, 0.1, 0.2, 0.29], "tg_turnovers": 100, "tg_cap": 250000,
             "sp_taus": [1e-4, 1e-3, 1e-2, 1e-1, 1.0], "sp_mach": [0.05, 0.1, 0.29],
             "budget": 2e8},
}


def abraham_cd(re):
    """Abraham (1970): C_D = (24 / 9.06^2) (1 + 9.06 / sqrt(Re))^2"""
    return 24.0 / 9.06 ** 2 * (1.0 + 9.06 / math.sqrt(re)) ** 2


def classify(rc, screen, timed_out, rows):
    """(status, message): stable, error (the ERROR line) or diverged (crash, NaN, hang)"""
    errors = [l.strip() for l in screen.splitlines() if l.startswith("ERROR")]
    if errors:
        return "error", re.sub(r" \([^()]*\.cpp:\d+\)$", "", errors[0])
    if timed_out:
        return "diverged", "hang: no end within the timeout"
    if rc != 0:
        return "diverged", f"crash: exit code {rc} without an ERROR"
    if "Total wall time" not in screen:
        return "diverged", "the run did not finish"
    if not all(math.isfinite(x) for row in rows for x in row):
        return "diverged", "NaN or inf in the thermo output without an ERROR"
    return "stable", ""


def run_lmp(lmp, input_name, variables, timeout, state=None):
    """lmp -in INPUT on one rank (no mpirun) in a scratch directory; thermo rows, status"""
    with tempfile.TemporaryDirectory(prefix="wetlb-stab-") as work:
        if state is not None:
            lb_spectrum.write_state(os.path.join(work, "tg.lb.fluid"), state["nu"],
                                    amplitude=state["U"], nodes=state["n"])
        cmd = [lmp, "-in", os.path.join(INPUTS, input_name), "-log", "none"]
        for key, value in variables.items():
            cmd += ["-var", key, str(value)]
        # one rank without mpirun: an isolated MPI singleton starts in 0.1-0.6 s instead of 1-2 s
        env = dict(os.environ, OMPI_MCA_ess_singleton_isolated="1")
        start = time.time()
        timed_out = False
        try:
            proc = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  timeout=timeout, env=env)
            rc, screen = proc.returncode, proc.stdout.decode(errors="replace")
        except subprocess.TimeoutExpired as exc:
            rc, timed_out = None, True
            screen = (exc.stdout or b"").decode(errors="replace")
        wall = time.time() - start
    blocks = regress.parse_thermo(screen)
    header, rows = blocks[-1] if blocks else ([], [])
    status, message = classify(rc, screen, timed_out, rows)
    warnings = sorted({re.sub(r" \([^()]*\.cpp:\d+\)$", "", l.strip())
                       for l in screen.splitlines() if l.startswith("WARNING")})
    notes = [l.strip() for l in screen.splitlines() if "stability map" in l]
    return {"status": status, "message": message, "wall": round(wall, 2), "header": header,
            "rows": rows, "warnings": warnings, "notes": notes}


def tg_case(lmp, op, n, tau_m, mach, turnovers, cap):
    nu = tau_m / 3.0
    u = mach * CS
    k = 2.0 * math.pi / n
    decay = 4.0 * nu * k * k
    steps = int(min(max(min(6.0 / decay, turnovers * n / u), 100), cap))
    every = max(1, steps // 20)
    steps = every * (steps // every)
    variables = {"n": n, "nu": repr(nu), "op": op, "state": "tg", "U": repr(u), "steps": steps,
                 "every": every, "pileup": 0.01}
    timeout = 120 + steps * n * n * 2 / 2e5
    out = run_lmp(lmp, "in.lb_spectrum", variables, timeout, state={"nu": nu, "U": u, "n": n})
    result = {"flow": "tg", "op": op, "n": n, "tau_minus_half": tau_m, "mach": mach,
              "grid_re": u / nu, "steps": steps, "status": out["status"],
              "message": out["message"], "wall": out["wall"], "warnings": out["warnings"]}
    rows, header = out["rows"], out["header"]
    if rows and "f_fluid[5]" in header:
        ie, ip = header.index("f_fluid[5]"), header.index("c_spec")
        e0 = rows[0][ie]
        worst, pile = 0.0, 0.0
        for r in rows:
            if not all(math.isfinite(x) for x in r):
                break
            worst = max(worst, abs(r[ie] / e0 / math.exp(-decay * r[0]) - 1.0))
            pile = max(pile, r[ip])
        result.update({"error": worst, "pileup_max": pile, "last_step": int(rows[-1][0])})
    return result


def sphere_case(lmp, op, d, ratio, tau_m, mach, budget):
    nu = tau_m / 3.0
    u_t = mach * CS
    re_t = u_t * d / nu
    cd = abraham_cd(re_t)
    wd, hd = SPHERE_BOX
    nodes = round(wd * d) ** 2 * round(hd * d)
    if ratio == 1.0:
        g, u0 = 1e-4, -u_t
        response = 0.0
    else:
        g, u0 = 3.0 * cd * u_t * u_t / (4.0 * abs(ratio - 1.0) * d), 0.0
        response = 4.0 * (ratio + 0.5) * d / (3.0 * cd * u_t)
    steps = int(min(max(4.0 * d / u_t, 4.0 * response, 300), max(300, budget / nodes), 30000))
    every = max(1, steps // 50)
    steps = every * (steps // every)
    variables = {"d": d, "ratio": ratio, "nu": repr(nu), "g": repr(g), "op": op, "WD": wd,
                 "HD": hd, "closed": 0, "z0": 0.5, "u0": repr(u0), "umax": repr(u_t),
                 "steps": steps, "every": every}
    timeout = 120 + steps * nodes / 2e5
    out = run_lmp(lmp, "in.ib_terminal", variables, timeout)
    result = {"flow": "sphere", "op": op, "d": d, "ratio": ratio, "tau_minus_half": tau_m,
              "mach": mach, "re_t": re_t, "grid_re": u_t / nu, "steps": steps,
              "status": out["status"], "message": out["message"], "wall": out["wall"],
              "warnings": out["warnings"], "notes": out["notes"]}
    rows, header = out["rows"], out["header"]
    if rows and "v_vz" in header and out["status"] == "stable":
        iv = header.index("v_vz")
        sign = 1.0 if ratio < 1.0 else -1.0
        v_end = sign * rows[-1][iv]
        v_before = sign * rows[int(0.8 * (len(rows) - 1))][iv]
        result.update({"u_end_over_ut": v_end / u_t,
                       "drift": (v_end - v_before) / v_end if v_end != 0 else float("inf"),
                       "mach_max": max(r[header.index("f_fluid[7]")] for r in rows)})
        if ratio == 1.0:
            result["u_end_over_ut"] = -rows[-1][iv] / u_t
    return result


def sphere_cases(mode, taus=None):
    cfg = MODES[mode]
    cases = []
    for mach in cfg["sp_mach"]:
        for tau_m in ([float(t) for t in taus.split(",")] if taus else cfg["sp_taus"]):
            for d in DIAMETERS:
                for ratio in RATIOS:
                    cases.append((d, ratio, tau_m, mach))
    return cases


def case_key(r):
    return (r["flow"], r["op"], r.get("n"), r.get("d"), r.get("ratio"), r["tau_minus_half"],
            r["mach"])


def label(r):
    if r["status"] == "error":
        m = r["message"]
        if "Mach" in m:
            return "ERROR Mach"
        if "NaN" in m or "nan" in m:
            return "ERROR NaN"
        return "ERROR"
    if r["status"] == "diverged":
        return "DIVERGED"
    if r["flow"] == "tg":
        return f"{r.get('error', float('nan')):.1e}"
    if "u_end_over_ut" in r:
        flag = "" if abs(r["drift"]) < DRIFT_TERMINAL else "*"
        return f"{r['u_end_over_ut']:.2f}{flag}"
    return "ok"


def plot(results, path_pattern):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colours = {"stable": "tab:green", "error": "tab:orange", "diverged": "tab:red"}
    markers = {4: "v", 6: "s", 8: "o", 12: "D"}
    for op in OPERATORS:
        fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 5.6))
        for r in results:
            if r["op"] != op:
                continue
            if r["flow"] == "tg":
                x = r["tau_minus_half"] * (1.0 if r["n"] == 32 else 1.25)
                c = colours[r["status"]]
                if r["status"] == "stable" and r.get("error", 0) > 0.05:
                    c = "gold"
                ax1.scatter(x, r["mach"], c=c, s=120 if r["n"] == 32 else 50,
                            edgecolors="k", zorder=3)
                ax1.annotate(label(r) if r["status"] == "stable" else "ERR" if r["status"] == "error"
                             else "DIV",
                             (x, r["mach"]), textcoords="offset points", xytext=(0, 9),
                             ha="center", fontsize=6)
            else:
                y = RATIOS.index(r["ratio"]) + {0.05: -0.25, 0.1: 0.0, 0.29: 0.25}.get(r["mach"], 0)
                x = r["tau_minus_half"] * 1.45 ** (DIAMETERS.index(r["d"]) - 1.5)
                ax2.scatter(x, y, c=colours[r["status"]], marker=markers[r["d"]], s=45,
                            edgecolors="k", zorder=3)
        ax1.set_xscale("log")
        ax1.set_xlabel("tau - 1/2")
        ax1.set_ylabel("lattice Mach number of U")
        ax1.set_title(f"{op}: Taylor-Green vortex (N = 32; small: 64), error of the decay")
        ax1.grid(alpha=0.3)
        ax2.set_xscale("log")
        ax2.set_yticks(range(len(RATIOS)))
        ax2.set_yticklabels([f"{r:g}" for r in RATIOS])
        ax2.set_xlabel("tau - 1/2 (markers of one cell: d = 4, 6, 8, 12 dx left to right)")
        ax2.set_ylabel("density ratio (offset: Ma 0.05 below, 0.3 above Ma 0.1)")
        ax2.set_title(f"{op}: one sphere settling / rising, virtual_mass auto")
        ax2.grid(alpha=0.3)
        for status, c in list(colours.items()) + [("stable, error > 5 %", "gold")]:
            ax1.scatter([], [], c=c, edgecolors="k", label=status)
        for d, m in markers.items():
            ax2.scatter([], [], c="w", edgecolors="k", marker=m, label=f"d = {d} dx")
        ax1.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=4)
        ax2.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=4)
        fig.tight_layout()
        fig.savefig(path_pattern.format(op=op), dpi=110)
        plt.close(fig)


def summary(results):
    """per operator: the stable region as measured"""
    out = {}
    for op in OPERATORS:
        tg = [r for r in results if r["flow"] == "tg" and r["op"] == op]
        sp = [r for r in results if r["flow"] == "sphere" and r["op"] == op]
        stable_re = [r["grid_re"] for r in tg if r["status"] == "stable"]
        bad_re = [r["grid_re"] for r in tg if r["status"] != "stable"]
        out[op] = {
            "tg_largest_stable_grid_re": max(stable_re) if stable_re else None,
            "tg_smallest_unstable_grid_re": min(bad_re) if bad_re else None,
            "sphere_stable": sum(r["status"] == "stable" for r in sp),
            "sphere_error": sum(r["status"] == "error" for r in sp),
            "sphere_diverged": sum(r["status"] == "diverged" for r in sp),
            "sphere_unstable_cases": sorted({(r["d"], r["ratio"], r["tau_minus_half"], r["mach"])
                                             for r in sp if r["status"] != "stable"}),
        }
    return out


def report(data, path):
    results = data["results"]
    lines = ["# Stability map of fix lb/ibm", "",
             f"Written by `bench/stability_map.py --mode {data['mode']}` from "
             f"`bench/results/stability_map_{data['mode']}.json` ({len(results)} runs, "
             f"{data['wall_minutes']:.1f} min on one rank of the shared 2-core machine, "
             "`nice -n 19`). Lattice units; grid Reynolds number U dx / nu = 3 U / (tau - 1/2). "
             "The flows, the steps and the measured quantities are described in the script's "
             "header.", "",
             "Outcomes: a number = stable (Taylor-Green: the largest relative error of the "
             "energy decay; sphere: the final velocity over u_t of Abraham's law in the periodic "
             "3 d x 3 d x 6 d array, `*` = not terminal yet, its velocity still changing by more "
             "than 1 % over the last 20 % of the run); `ERROR Mach` = stopped by fix lb/ibm's "
             "guard (`ERROR: Fix lb/ibm: lattice Mach number ... above 0.3 at step ...`); "
             "`DIVERGED` = NaN, crash or hang without an ERROR.", "",
             f"Runs ending without an ERROR in a NaN, a crash or a hang: "
             f"**{sum(r['status'] == 'diverged' for r in results)}**.", "",
             "## Stable region as measured", ""]
    for op in OPERATORS:
        tg = [r for r in results if r["flow"] == "tg" and r["op"] == op and r["n"] == 32]
        parts = []
        for t in sorted({r["tau_minus_half"] for r in tg}):
            row = [r for r in tg if r["tau_minus_half"] == t]
            ok = [r["grid_re"] for r in row if r["status"] == "stable"]
            bad = [r["grid_re"] for r in row if r["status"] != "stable"]
            parts.append(f"{t:g}: " + (f"stable to {max(ok):.3g}" if ok else "none stable")
                         + (f", unstable from {min(bad):.3g}" if bad else ""))
        sp = [r for r in results if r["flow"] == "sphere" and r["op"] == op]
        bad = [r for r in sp if r["status"] != "stable"]
        lines.append(f"- **{op}**: Taylor-Green vortex (32^2, grid Re by tau - 1/2) "
                     + "; ".join(parts) + f". Spheres: {len(sp) - len(bad)} of {len(sp)} stable"
                     + ("" if not bad else "; unstable: " + ", ".join(
                         f"d {r['d']} r {r['ratio']:g} tau-1/2 {r['tau_minus_half']:g}"
                         for r in sorted(bad, key=lambda r: (r["tau_minus_half"], r["d"],
                                                             r["ratio"])))) + ".")
    lines.append("")
    for op in OPERATORS:
        lines += [f"## {op}", "", f"![{op}](img/stability_{op}.png)", ""]
        for n in sorted({r["n"] for r in results if r["flow"] == "tg"}):
            tg = [r for r in results if r["flow"] == "tg" and r["op"] == op and r["n"] == n]
            if not tg:
                continue
            machs = sorted({r["mach"] for r in tg})
            taus = sorted({r["tau_minus_half"] for r in tg})
            lines += [f"Taylor-Green vortex, {n} x {n} x 2 (columns: lattice Mach number of U; "
                      "in brackets the grid Reynolds number):", "",
                      "| tau - 1/2 | " + " | ".join(f"Ma {m:g}" for m in machs) + " |",
                      "|---|" + "---|" * len(machs)]
            for t in taus:
                cells = []
                for m in machs:
                    r = next((r for r in tg if r["tau_minus_half"] == t and r["mach"] == m), None)
                    cells.append(f"{label(r)} ({r['grid_re']:.3g})" if r else "")
                lines.append(f"| {t:g} | " + " | ".join(cells) + " |")
            lines.append("")
        sp = [r for r in results if r["flow"] == "sphere" and r["op"] == op]
        for mach in sorted({r["mach"] for r in sp}):
            rows = [r for r in sp if r["mach"] == mach]
            taus = sorted({r["tau_minus_half"] for r in rows})
            lines += [f"Sphere, Ma {mach:g} (u_t = {mach * CS:.4f}); columns tau - 1/2 "
                      "(in brackets Re_t):", "",
                      "| density ratio | d/dx | " + " | ".join(f"{t:g}" for t in taus) + " |",
                      "|---|---|" + "---|" * len(taus)]
            for ratio in RATIOS:
                for d in DIAMETERS:
                    cells = []
                    for t in taus:
                        r = next((r for r in rows if r["tau_minus_half"] == t and r["d"] == d
                                  and r["ratio"] == ratio), None)
                        cells.append(f"{label(r)} ({r['re_t']:.3g})" if r else "")
                    if any(cells):
                        lines.append(f"| {ratio:g} | {d} | " + " | ".join(cells) + " |")
            lines.append("")
    msgs = sorted({re.sub(r" [0-9.]+ above", " ... above",
                          re.sub(r" at step [0-9]+.*", " at step ...", r["message"]))
                   for r in results if r["status"] == "error"})
    lines += ["## ERROR messages seen", ""] + [f"- `{m}`" for m in msgs] + [""]
    open(path, "w").write("\n".join(lines))


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    parser.add_argument("--mode", choices=list(MODES), default="quick")
    parser.add_argument("--only", choices=["tg", "sphere"])
    parser.add_argument("--sp-taus", help="comma-separated tau - 1/2 of the sphere runs (instead "
                        "of the mode's)")
    parser.add_argument("--merge", action="store_true",
                        help="merge the runs into the mode's JSON (replacing the same cases) "
                        "instead of writing it anew")
    parser.add_argument("--report", action="store_true",
                        help="only write the doc page and the plots from the JSON")
    args = parser.parse_args()
    json_path = os.path.join(HERE, "results", f"stability_map_{args.mode}.json")
    if not args.report:
        lmp = os.path.abspath(args.lmp)
        cfg = MODES[args.mode]
        start = time.time()
        results = []
        if args.only in (None, "tg"):
            for op in OPERATORS:
                for n in cfg["tg_n"]:
                    for tau_m in cfg["tg_taus"]:
                        for mach in cfg["tg_mach"]:
                            r = tg_case(lmp, op, n, tau_m, mach, cfg["tg_turnovers"],
                                        cfg["tg_cap"])
                            results.append(r)
                            print(f"tg {op:11s} N {n:3d} tau-1/2 {tau_m:8.1e} Ma {mach:4.2f} "
                                  f"Re {r['grid_re']:8.3g} {r['steps']:6d} steps: "
                                  f"{r['status']:8s} {label(r):>10s} {r['wall']:6.1f} s "
                                  f"{r['message'][:90]}", flush=True)
        if args.only in (None, "sphere"):
            for op in OPERATORS:
                for d, ratio, tau_m, mach in sphere_cases(args.mode, args.sp_taus):
                    r = sphere_case(lmp, op, d, ratio, tau_m, mach, cfg["budget"])
                    results.append(r)
                    print(f"sphere {op:11s} d {d:2d} r {ratio:5.2f} tau-1/2 {tau_m:8.1e} "
                          f"Ma {mach:4.2f} Re_t {r['re_t']:8.3g} {r['steps']:6d} steps: "
                          f"{r['status']:8s} {label(r):>7s} {r['wall']:6.1f} s "
                          f"{r['message'][:90]}", flush=True)
        wall = (time.time() - start) / 60.0
        if args.merge and os.path.exists(json_path):
            old = json.load(open(json_path))
            fresh = {case_key(r) for r in results}
            results = [r for r in old["results"] if case_key(r) not in fresh] + results
            wall += old["wall_minutes"]
        data = {"mode": args.mode, "lmp": lmp, "wall_minutes": wall, "results": results}
        data["summary"] = summary(results)
        os.makedirs(os.path.dirname(json_path), exist_ok=True)
        with open(json_path, "w") as fh:
            json.dump(data, fh, indent=1)
    data = json.load(open(json_path))
    plot(data["results"], os.path.join(ROOT, "doc", "img", "stability_{op}.png"))
    report(data, os.path.join(ROOT, "doc", "stability.md"))
    diverged = [r for r in data["results"] if r["status"] == "diverged"]
    print(f"{len(data['results'])} runs, {len(diverged)} diverged without an ERROR; "
          f"{data['wall_minutes']:.1f} min")
    for r in diverged:
        print("  DIVERGED:", {k: r[k] for k in r if k not in ("warnings", "notes")})
    sys.exit(1 if diverged else 0)


if __name__ == "__main__":
    main()
