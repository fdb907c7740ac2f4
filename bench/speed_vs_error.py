#!/usr/bin/python3
"""Speed against error of fix lb/ibm's settings, through the built lmp on NP ranks (default 2).

Each knob is varied around a base setting (the scenes' own: d = 8 dx, regularized operator,
double precision, nevery 1, 2 direct-forcing passes, Roma3 kernel), plus a few combinations:
  d/dx 6, 8, 10, 12 (--mode full: and 16); nevery 1, 2, 4; precision double, single; operator
  trt, bgk, regularized; iterations 1, 2, 3; kernel roma3, peskin4.
Observables and their references:
  settling  terminal velocity of the Table 1 PVC sphere in glycerine (unittest/lammps/inputs/
            in.ib_settling: periodic box 6 d x 6 d x 24 d, lattice velocity 0.04 at Abraham's
            terminal velocity, tau 0.53-0.56 over d = 6-16 dx): against the finest base run in the
            same box (d = 12 dx, --mode full: 16 dx), so that the box's hindrance cancels; the
            distance from Abraham's law (box effect included) is printed beside it;
  drag      drag of a simple cubic array at phi 0.064 (in.ib_zick_homsy, tau = 1, steady Stokes
            flow) against Zick & Homsy (1982), K = 2.810; nevery does not apply (a held sphere).
Scene: the 64-sphere scene (examples/scenes/in.sediment64) for its first 0.2 s at d = 6, 8, 10 dx
(full: and 12): the cluster's mean height against the finest run, and its costs per node update
and per sphere and step (the cost model of scripts/plan-scene).
Cost: wall time per simulated second of the settling run (loop time / simulated time), split by
the timing line fix lb/ibm prints into the fluid (lattice steps without the coupling), the
coupling and the rest (collisions, integration, LAMMPS's communication), and memory per rank
(LAMMPS's allocation line). The base run is repeated to state the machine's noise.
Writes bench/results/speed_vs_error.json (read by scripts/plan-scene), doc/speed_vs_error.md
and doc/img/speed_vs_error_*.png.
  bench/speed_vs_error.py [--lmp build/lmp] [--mode quick|full] [--np 2]
                          [--report-only]   (rewrite the report and plots from the JSON)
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
RESULTS = os.path.join(HERE, "results", "speed_vs_error.json")
REPORT = os.path.join(ROOT, "doc", "speed_vs_error.md")
IMG = os.path.join(ROOT, "doc", "img")

BASE = {"d": 8, "nevery": 1, "prec": "double", "op": "regularized", "it": 2, "kernel": "roma3",
        "rd": "0.3"}
PVC = {"Re": 31.4648, "mu": 0.05748, "rho": 1208.0, "d": 0.0127}
U_ABRAHAM = PVC["Re"] * PVC["mu"] / (PVC["rho"] * PVC["d"])
ZH_0064 = 2.810
ZH = {0.064: 2.810, 0.216: 7.442}    # Zick & Homsy (1982), Table 2


def variants(mode):
    """(name, settings) around BASE: each knob alone, then combinations"""
    out = [("base", dict(BASE))]
    ds = [6, 10, 12] + ([16] if mode == "full" else [])
    for d in ds:
        out.append((f"d{d}", dict(BASE, d=d)))
    for n in (2, 4):
        out.append((f"nevery{n}", dict(BASE, nevery=n)))
    out.append(("single", dict(BASE, prec="single")))
    for op in ("trt", "bgk"):
        out.append((op, dict(BASE, op=op)))
    for it in (1, 3):
        out.append((f"it{it}", dict(BASE, it=it)))
    out.append(("peskin4", dict(BASE, kernel="peskin4")))
    # combinations: the cheap end (one pass, single precision) at two resolutions
    out.append(("d8_cheap", dict(BASE, it=1, prec="single")))
    out.append(("d10_cheap", dict(BASE, d=10, it=1, prec="single")))
    out.append(("d12_it1", dict(BASE, d=12, it=1)))
    # the retraction calibrated by d/dx and tau (fix lb/ibm retraction calibrated): the diffuse
    # interface's error taken out; the finest of them is the settling reference
    for d in [6, 8, 10, 12] + ([16] if mode == "full" else []):
        out.append((f"cal_d{d}", dict(BASE, d=d, rd="calibrated")))
    out.append(("cal_d8_cheap", dict(BASE, it=1, prec="single", rd="calibrated")))
    return out


sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                "unittest", "lammps"))
from regress import mpirun_command as mpirun  # noqa: E402  (the one mpirun command line)
from ib_validation import zick_homsy_case  # noqa: E402  (the array's geometry and forcing)


def run(lmp, name, variables, np_):
    """run an input of unittest/lammps/inputs; the thermo rows, the loop time, the fix's timing
    split and the memory line"""
    with tempfile.TemporaryDirectory() as work:
        cmd = mpirun(np_) + [lmp, "-in", os.path.join(INPUTS, name), "-log", "none"]
        for key, value in variables.items():
            cmd += ["-var", key, str(value)]
        start = time.time()
        out = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
        wall = time.time() - start
    text = out.stdout
    if out.returncode != 0 or "ERROR" in text:
        return {"error": (text[-1500:] + out.stderr[-500:]).strip()}
    lines = text.splitlines()
    head = max(i for i, l in enumerate(lines) if l.split()[:1] == ["Step"])
    names = lines[head].split()
    rows = []
    for line in lines[head + 1:]:
        parts = line.split()
        if len(parts) != len(names):
            break
        try:
            rows.append([float(p) for p in parts])
        except ValueError:
            break
    res = {"names": names, "rows": rows, "wall": wall}
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on", text)
    res["loop"] = float(loops[-1]) if loops else wall
    m = re.findall(r"Fix lb/ibm: ([0-9.eE+-]+) s in lattice steps, of which ([0-9.eE+-]+) s in the "
                   r"immersed-boundary coupling", text)
    if m:
        res["lattice"], res["coupling"] = float(m[-1][0]), float(m[-1][1])
    mem = re.findall(r"Per MPI rank memory allocation \(min/avg/max\) = [0-9.]+ \| ([0-9.]+) \|", text)
    res["memory_mb"] = float(mem[-1]) if mem else None
    return res


def settling(lmp, s, np_, sim_time):
    """terminal velocity and cost of the PVC sphere with settings s"""
    var = {"ND": s["d"], "WD": 6, "nevery": s["nevery"], "time": sim_time, "op": s["op"],
           "prec": s["prec"], "it": s["it"], "kernel": s["kernel"], "rd": s.get("rd", "0.3")}
    r = run(lmp, "in.ib_settling", var, np_)
    if "error" in r:
        return r
    k = r["names"].index("v_vz")
    u_end = -r["rows"][-1][k]
    u_before = -r["rows"][int(0.8 * (len(r["rows"]) - 1))][k]
    out = {"U": u_end, "drift": (u_end - u_before) / u_end, "wall_per_s": r["loop"] / sim_time,
           "memory_mb": r["memory_mb"]}
    if "lattice" in r:
        out["fluid_per_s"] = (r["lattice"] - r["coupling"]) / sim_time
        out["coupling_per_s"] = r["coupling"] / sim_time
        out["other_per_s"] = (r["loop"] - r["lattice"]) / sim_time
    return out


def drag(lmp, s, np_, phi=0.064):
    """K of the simple cubic array at phi (0.064 or 0.216) with settings s (nevery does not
    apply)"""
    case, d_exact = zick_homsy_case(phi, s["d"])    # tau = 1
    r = run(lmp, "in.ib_zick_homsy", {**case, "it": s["it"], "kernel": s["kernel"], "op": s["op"],
                                      "prec": s["prec"], "rd": s.get("rd", "0.3")}, np_)
    if "error" in r:
        return r
    k = r["names"].index("v_K")
    return {"K": r["rows"][-1][k], "error": r["rows"][-1][k] / ZH[phi] - 1.0, "d_exact": d_exact}


def scene64(lmp, res, np_, sim_time):
    """the 64-sphere scene (examples/scenes/in.sediment64) at d = res dx for its first sim_time:
    the cluster's mean height at the end, and the cost per node update and per sphere and step"""
    with tempfile.TemporaryDirectory() as work:
        cmd = mpirun(np_) + [lmp, "-in", os.path.join(ROOT, "examples", "scenes", "in.sediment64"),
                             "-log", "none", "-var", "res", str(res), "-var", "time", str(sim_time)]
        start = time.time()
        out = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
        wall = time.time() - start
    text = out.stdout
    if out.returncode != 0 and "Loop time" not in text:
        return {"error": text[-1500:]}
    rows = [l.split() for l in text.splitlines() if re.match(r"^\s+\d+ ", l)]
    zmean = float(rows[-1][2])
    loop = float(re.findall(r"Loop time of ([0-9.eE+-]+) on", text)[-1])
    m = re.findall(r"Fix lb/ibm: ([0-9.eE+-]+) s in lattice steps, of which ([0-9.eE+-]+) s in the "
                   r"immersed-boundary coupling \((\d+) lattice steps", text)[-1]
    lattice, coupling, steps = float(m[0]), float(m[1]), int(m[2])
    n = re.findall(r"D3Q19 lattice (\d+) x (\d+) x (\d+) nodes", text)[-1]
    nodes = int(n[0]) * int(n[1]) * int(n[2])
    return {"res": res, "zmean": zmean, "wall": wall, "loop": loop, "steps": steps, "nodes": nodes,
            "fluid_per_update": (lattice - coupling) / (steps * nodes),
            "sphere_per_step": (loop - (lattice - coupling)) / (steps * 64),
            "coupling_per_sphere_step": coupling / (steps * 64)}


def measure_scene(args, results):
    """the scene observable: the 64-sphere cluster's mean height at t = 0.2 s against the finest
    run, with its costs (what scripts/plan-scene's cost model uses)"""
    resolutions = [6, 8, 10] + ([12] if args.mode == "full" else [])
    out = {}
    for res in resolutions:
        start = time.time()
        r = scene64(args.lmp, res, args.np, 0.2)
        out[str(res)] = r
        print(f"scene64 d{res:<3d} " + (f"mean height {100 * r['zmean']:.3f} cm at 0.2 s, "
                                         f"{r['loop']:.0f} s" if "zmean" in r else "ERROR")
              + f"  [{time.time() - start:.0f} s]", flush=True)
    results["scene64"] = out
    return results


def measure(args):
    results = {"mode": args.mode, "np": args.np, "base": BASE, "runs": {}}
    sim_time = 1.2 if args.mode == "quick" else 2.0
    results["sim_time"] = sim_time
    todo = variants(args.mode)
    todo.insert(1, ("base_repeat", dict(BASE)))
    for name, s in todo:
        start = time.time()
        entry = {"settings": s, "settling": settling(args.lmp, s, args.np, sim_time)}
        if name not in ("base_repeat",) and s["nevery"] == 1:
            entry["drag"] = drag(args.lmp, s, args.np)
            # the denser array: not used to calibrate the retraction
            entry["drag216"] = drag(args.lmp, s, args.np, 0.216)
        results["runs"][name] = entry
        st = entry["settling"]
        msg = (f"U = {st['U']:.5f} m/s, {st['wall_per_s']:.1f} s per simulated s"
               if "U" in st else "ERROR: " + st["error"].splitlines()[-1])
        if "drag" in entry and "K" in entry["drag"]:
            msg += f", drag K = {entry['drag']['K']:.4f} ({100 * entry['drag']['error']:+.2f} %)"
        if "drag216" in entry and "K" in entry["drag216"]:
            msg += f", phi 0.216: {100 * entry['drag216']['error']:+.2f} %"
        print(f"{name:12s} {msg}  [{time.time() - start:.0f} s]", flush=True)
    measure_scene(args, results)
    finest = max((e["settings"]["d"] for n, e in results["runs"].items()
                  if n.startswith("cal_d") and n[5:].isdigit() and "U" in e["settling"]),
                 default=None)
    results["reference"] = f"cal_d{finest}"
    os.makedirs(os.path.dirname(RESULTS), exist_ok=True)
    with open(RESULTS, "w") as fp:
        json.dump(results, fp, indent=1)
    return results


def pareto(points):
    """indices of the points (cost, error) no other point beats in both"""
    front = []
    for i, (c, e) in enumerate(points):
        if not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for c2, e2 in points):
            front.append(i)
    return sorted(front, key=lambda i: points[i][0])


def report(results):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs = results["runs"]
    ref = runs[results["reference"]]["settling"]["U"]
    base = runs["base"]["settling"]
    rep = runs.get("base_repeat", {}).get("settling", {})
    noise = (abs(rep["wall_per_s"] / base["wall_per_s"] - 1.0) if "wall_per_s" in rep else None)
    rows, pts_s, pts_d, pts_d2, names = [], [], [], [], []
    for name, e in runs.items():
        if name == "base_repeat" or "U" not in e["settling"]:
            continue
        st, s = e["settling"], e["settings"]
        err_s = abs(st["U"] / ref - 1.0) if name != results["reference"] else None
        dr = e.get("drag", {})
        err_d = abs(dr["error"]) if "error" in dr and isinstance(dr["error"], float) else None
        d2 = e.get("drag216", {})
        if "error" in d2 and isinstance(d2["error"], float):
            dr = dict(dr, error216=d2["error"])
        rows.append((name, s, st, err_s, dr, err_d))
        names.append(name)
        if err_s is not None:
            pts_s.append((st["wall_per_s"], max(err_s, 1e-5), name))
        if err_d is not None:
            pts_d.append((st["wall_per_s"], err_d, name))
        if "error216" in dr:
            pts_d2.append((st["wall_per_s"], abs(dr["error216"]), name))
    os.makedirs(IMG, exist_ok=True)
    figs = {}
    for key, pts, label in (("settling", pts_s, "|U / U_ref - 1| (PVC terminal velocity)"),
                            ("drag", pts_d, "|K / K_ZH - 1| (simple cubic array, phi 0.064)"),
                            ("drag216", pts_d2, "|K / K_ZH - 1| (simple cubic array, phi 0.216)")):
        if not pts:
            continue
        front = pareto([(c, e) for c, e, _ in pts])
        fig, ax = plt.subplots(figsize=(7, 5))
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o", color="tab:blue")
        for c, e, n in pts:
            ax.annotate(n, (c, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.loglog([pts[i][0] for i in front], [pts[i][1] for i in front], "-", color="tab:red",
                  label="Pareto front")
        ax.set_xlabel(f"wall time per simulated second (s, {results['np']} ranks, settling run)")
        ax.set_ylabel(label)
        ax.legend()
        ax.grid(True, which="both", lw=0.3)
        fig.tight_layout()
        path = os.path.join(IMG, f"speed_vs_error_{key}.png")
        fig.savefig(path, dpi=110)
        plt.close(fig)
        figs[key] = ([pts[i][2] for i in front], os.path.relpath(path, os.path.dirname(REPORT)))
    lines = [
        "# Speed against error of fix lb/ibm",
        "",
        "Written by `bench/speed_vs_error.py --mode " + results["mode"] + "` (the figures below are "
        "that run's; rerun it to reproduce them on your machine). Every knob is varied around the "
        "scenes' base setting (d = 8 dx, regularized, double precision, nevery 1, 2 direct-forcing "
        "passes, Roma3, markers retracted by 0.3 dx), plus a few combinations; the runs named "
        "cal_* retract the markers by the calibrated r_d(d/dx, tau) (fix lb/ibm *retraction "
        "calibrated*, bench/calibrate_radius.py: fitted on the drag of the array at phi 0.064, "
        "so that column is no test of it; phi 0.216 and the settling sphere are).",
        "",
        f"- Settling: the Table 1 PVC sphere in glycerine, periodic box 6 d x 6 d x 24 d, "
        f"{results['sim_time']} s simulated, lattice velocity 0.04 at the terminal velocity. "
        f"Error against the finest calibrated run in the same box ({results['reference']}: "
        f"U_ref = {ref:.5f} m/s; Abraham's law {U_ABRAHAM:.5f} m/s, "
        f"U_ref / U_Abraham = {ref / U_ABRAHAM:.4f}, the box's hindrance included).",
        "- Drag: simple cubic array at phi 0.064 and 0.216, tau = 1, against Zick & Homsy's K = "
        "2.810 and 7.442.",
        f"- Cost: wall time per simulated second of the settling run on {results['np']} ranks, "
        "split into the fluid (lattice steps without the coupling), the coupling and the rest "
        "(integration, LAMMPS communication; no collisions in this run); memory per rank.",
        "- Machine noise: the base run repeated: "
        + (f"{100 * noise:.1f} % apart in wall time" if noise is not None else "not measured")
        + " (the machine is shared; compare costs within one run of the script).",
        "",
        "| run | d/dx | nevery | precision | operator | passes | kernel | retraction | U (m/s) | "
        "error vs ref | drag K | drag error | phi 0.216 | s / sim. s | fluid | coupling | other | "
        "MB / rank |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for name, s, st, err_s, dr, err_d in rows:
        lines.append(
            f"| {name} | {s['d']} | {s['nevery']} | {s['prec']} | {s['op']} | {s['it']} | "
            f"{s['kernel']} | {s.get('rd', '0.3')} | {st['U']:.5f} | "
            + (f"{100 * err_s:.2f} %" if err_s is not None else "(reference)") + " | "
            + (f"{dr['K']:.4f} | {100 * dr['error']:+.2f} %" if err_d is not None else "- | -")
            + (f" | {100 * dr['error216']:+.2f} %" if "error216" in dr else " | -")
            + f" | {st['wall_per_s']:.1f} | {st.get('fluid_per_s', float('nan')):.1f} | "
            f"{st.get('coupling_per_s', float('nan')):.1f} | {st.get('other_per_s', float('nan')):.1f}"
            f" | {st['memory_mb'] or 0:.0f} |")
    for key, (front, path) in figs.items():
        lines += ["", f"## {key.capitalize()}: error against cost", "",
                  f"![{key}]({path})", "",
                  "On the Pareto front (cheapest first): " + ", ".join(front) + "."]
    sc = results.get("scene64")
    if sc:
        finest = max(sc, key=int)
        z0 = 0.19050644    # the cluster's mean height at t = 0 (default box)
        zf = sc[finest]["zmean"]
        lines += ["", "## Scene: the 64-sphere cluster (Sec. 3.3) at t = 0.2 s", "",
                  f"`examples/scenes/in.sediment64`, first 0.2 s, against the finest run (d = "
                  f"{finest} dx): the mean height, its error as a share of the distance fallen, and "
                  "the cost per lattice node update (the fluid) and per sphere and step (coupling, "
                  "collisions, integration), which `scripts/plan-scene` uses.", "",
                  "| d/dx | nodes | steps | mean height (cm) | error (% of the fall) | wall (s) | "
                  "fluid (ns / node update) | per sphere and step (us) | of it coupling (us) |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for res in sorted(sc, key=int):
            r = sc[res]
            if "zmean" not in r:
                continue
            err = (r["zmean"] - zf) / (z0 - zf)
            lines.append(f"| {res} | {r['nodes']} | {r['steps']} | {100 * r['zmean']:.3f} | "
                         + ("(reference)" if res == finest else f"{100 * err:+.2f}")
                         + f" | {r['loop']:.0f} | {1e9 * r['fluid_per_update']:.2f} | "
                         f"{1e6 * r['sphere_per_step']:.0f} | {1e6 * r['coupling_per_sphere_step']:.0f} |")
    lines += ["", "## What it shows", ""] + findings(rows, ref)
    with open(REPORT, "w") as fp:
        fp.write("\n".join(lines) + "\n")
    print(f"report: {REPORT}")


def findings(rows, ref):
    """plain statements computed from the table (no typed-in numbers)"""
    by = {name: (s, st, err_s, dr, err_d) for name, s, st, err_s, dr, err_d in rows}
    out = []
    b = by["base"]

    def cmp(name, what):
        if name not in by:
            return
        s, st, err_s, dr, err_d = by[name]
        cost = st["wall_per_s"] / b[1]["wall_per_s"]
        dU = st["U"] / b[1]["U"] - 1.0
        out.append(f"- {what}: {cost:.2f} x the base's cost, U {100 * dU:+.2f} % from the base's"
                   + (f", drag error {100 * dr['error']:+.2f} % (base {100 * b[3]['error']:+.2f} %)"
                      if err_d is not None and b[4] is not None else "")
                   + (f", at phi 0.216 {100 * dr['error216']:+.2f} % (base "
                      f"{100 * b[3]['error216']:+.2f} %)"
                      if "error216" in dr and "error216" in b[3] else "")
                   + (f", settling error {100 * err_s:.2f} % (base {100 * b[2]:.2f} %)"
                      if err_s is not None and b[2] is not None else "") + ".")

    cmp("nevery2", "nevery 2 (the particles on a 2x finer clock than the fluid)")
    cmp("nevery4", "nevery 4")
    cmp("single", "single-precision populations")
    cmp("it1", "one direct-forcing pass instead of two")
    cmp("it3", "three passes")
    cmp("trt", "TRT instead of regularized")
    cmp("bgk", "BGK instead of regularized")
    cmp("peskin4", "Peskin's 4-point kernel instead of Roma3")
    for d in (6, 10, 12, 16):
        cmp(f"d{d}", f"d = {d} dx")
    cmp("d8_cheap", "d = 8 dx with one pass and single precision")
    cmp("d10_cheap", "d = 10 dx with one pass and single precision")
    for d in (6, 8, 10, 12, 16):
        cmp(f"cal_d{d}", f"d = {d} dx with the calibrated retraction")
    cmp("cal_d8_cheap", "d = 8 dx, calibrated retraction, one pass and single precision")
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    parser.add_argument("--mode", choices=["quick", "full"], default="quick")
    parser.add_argument("--np", type=int, default=2)
    parser.add_argument("--report-only", action="store_true")
    parser.add_argument("--scene-only", action="store_true",
                        help="rerun only the 64-sphere scene part, into the existing JSON")
    args = parser.parse_args()
    if args.report_only:
        results = json.load(open(RESULTS))
    elif args.scene_only:
        results = measure_scene(args, json.load(open(RESULTS)))
        with open(RESULTS, "w") as fp:
            json.dump(results, fp, indent=1)
    else:
        results = measure(args)
    report(results)


if __name__ == "__main__":
    main()
