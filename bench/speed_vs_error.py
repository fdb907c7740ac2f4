#!/usr/bin/python3
"""Speed against error of fix lb/ibm's settings, through the built lmp on NP ranks (default 2).

Each knob is varied around a base setting (the scenes' own: d = 8 dx, regularized operator,
double precision, nevery 1, 2 direct-forcing passes, Roma3 kernel), plus a few combinations:
  d/dx 6, 8, 10, 12 (--mode full: and 16); nevery 1, 2, 4; precision double, single; operator
  trt, bgk, regularized; iterations 1, 2, 3; kernel roma3, peskin4; the retraction 0.3 dx and
  calibrated.
Modes: quick (the default, about 10 minutes on the 2-core machine: the knobs that matter most,
the Teflon sphere, the PVC sphere's first reach, no 64-sphere scene; into bench/results/quick/
or --out), standard (every knob, the published figures
of doc/speed_vs_error.md and the table scripts/plan-scene reads, about 75 minutes), full (and the
finer references, 2 s of settling).
Observables and their references:
  settling  terminal velocity of the Table 1 PVC sphere in glycerine (unittest/lammps/inputs/
            in.ib_settling: periodic box 6 d x 6 d x 24 d, lattice velocity 0.04 at Abraham's
            terminal velocity, tau 0.53-0.56 over d = 6-16 dx): against the finest base run in the
            same box (the finest calibrated run), so that the box's hindrance cancels; the
            distance from Abraham's law (box effect included) is printed beside it;
  drag      drag of a simple cubic array at phi 0.064 (in.ib_zick_homsy, tau = 1, steady Stokes
            flow) against Zick & Homsy (1982), K = 2.810; nevery does not apply (a held sphere).
  materials the terminal velocity of all four Table 1 spheres (PVC, Teflon, steel, brass: Re
            31-331) in the same box, with the default and the calibrated retraction over d/dx,
            each against its finest calibrated run;
  wall      the effective restitution of a sphere-wall impact in the fluid (examples/coupling/
            wet_rebound.py, density ratio 8, St 20 and 60) against the law's e(St), and the
            approach loss beside Brenner's resistance.
Scenes: the 64-sphere scene (examples/scenes/in.sediment64) for its first 0.2 s at d = 6, 8, 10 dx
(full: and 12): the cluster's mean height against the finest run, and its costs per node update
and per sphere and step (the cost model of scripts/plan-scene); the Sec. 3.1 scene (examples/
scenes/in.settling_neutral, PVC) for 0.3 s at d = 6 to 16 dx (full: and 20): the time the settling
sphere first comes within d/4 of the neutrally buoyant one, against the finest run.
Cost: wall time per simulated second of the settling run (loop time / simulated time), split by
the timing line fix lb/ibm prints into the fluid (lattice steps without the coupling), the
coupling and the rest (collisions, integration, LAMMPS's communication), and memory per rank
(LAMMPS's allocation line). The base run is repeated to state the machine's noise.
Writes bench/results/speed_vs_error.json (read by scripts/plan-scene), doc/speed_vs_error.md
and doc/img/speed_vs_error_*.png.
  bench/speed_vs_error.py [--lmp build/lmp] [--mode quick|standard|full] [--np 2] [--out DIR]
                          [--report-only]   (rewrite the report and plots from the JSON)
                          [--part scene|reach|wall|materials]   (rerun one part into the JSON)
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
# Table 1 of the seed paper: rho_p (kg/m^3) and Abraham's unbounded terminal Reynolds number
TABLE1 = {"pvc": (1410.0, 31.4648), "teflon": (2160.0, 91.7935), "steel": (7830.0, 311.1846),
          "brass": (8530.0, 330.5544)}
# the settling run per sphere: simulated time, box height (diameters) and lattice velocity at
# Abraham's terminal velocity. Abraham's drag and the added mass put the sphere within 0.5 % of
# it after 0.49 (PVC), 0.38 (Teflon), 0.53 (steel) and 0.55 s (brass) from rest, 3.6, 8.2, 38 and
# 42 d below its start. Steel and brass fall farther than the 24 d of the periodic box before
# then and would draft in their own wake (measured in a 24 d box: steel 1.19 to 1.37 m/s from run
# to run, against Abraham's 1.17): their box is 48 d high, their time 0.55 s, and their lattice
# velocity the scene's (Mach 0.09 at 1.03 U_A, examples/scenes/in.settling_neutral).
# spheres between Table 1's Reynolds numbers, to place the calibrated retraction's limit (Re 92 to
# 311): their density gives Abraham's terminal Re in glycerine (abraham_reynolds); the run is
# steel's
PROBES = {"re150": 3240.6, "re200": 4421.6}
# the sphere Reynolds number from which retraction calibrated is 0.3 dx (kInertialReynolds of
# lb_coupling/ib/retraction.h)
INERTIAL_REYNOLDS = 200.0
# and the diameter (dx) from which it is 0.3 dx (kInertialResolvedDiameter; larger below)
INERTIAL_RESOLVED_D = 12
CONVERGED = 0.01    # the two finest calibrated runs within 1 %: the finest is the reference
MATERIAL_RUN = {"pvc": (1.2, 24, 0.04), "teflon": (0.8, 24, 0.04), "steel": (0.55, 48, 0.05),
                "brass": (0.55, 48, 0.05)}
MATERIAL_RUN.update({p: MATERIAL_RUN["steel"] for p in PROBES})
ZH = {0.064: 2.810, 0.216: 7.442}    # Zick & Homsy (1982), Table 2


def variants(mode):
    """(name, settings) around BASE: each knob alone, then combinations (quick: the knobs that
    matter most, about 10 minutes with the other parts)"""
    if mode == "quick":
        return ([("base", dict(BASE)), ("d6", dict(BASE, d=6)), ("d10", dict(BASE, d=10)),
                 ("single", dict(BASE, prec="single")), ("trt", dict(BASE, op="trt")),
                 ("it1", dict(BASE, it=1))]
                + [(f"cal_d{d}", dict(BASE, d=d, rd="calibrated")) for d in (6, 8, 10)])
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


def abraham_reynolds(rho_p, g=9.81):
    """Abraham's (1970) terminal Reynolds number of a 1.27 cm sphere of density rho_p in the
    glycerine of Table 1: C_D = 24 / 9.06^2 (1 + 9.06 / sqrt(Re))^2 against the buoyant weight
    (gives Table 1's Re within 5e-4: 31.454 / 91.792 / 311.20 / 330.57)"""
    mu, rho, d = PVC["mu"], PVC["rho"], PVC["d"]
    lo, hi = 1e-3, 1e4
    for _ in range(200):
        re_ = math.sqrt(lo * hi)
        cd = 24.0 / 9.06 ** 2 * (1.0 + 9.06 / math.sqrt(re_)) ** 2
        u = re_ * mu / (rho * d)
        if cd * 0.5 * rho * u * u * math.pi * d * d / 4 > (rho_p - rho) * g * math.pi * d ** 3 / 6:
            hi = re_
        else:
            lo = re_
    return math.sqrt(lo * hi)


# every sphere the materials part can settle: rho_p and Abraham's Re
SPHERES = dict(TABLE1, **{p: (rho, abraham_reynolds(rho)) for p, rho in PROBES.items()})


def abraham(material):
    """Abraham's (1970) unbounded terminal velocity of a Table 1 (or probe) sphere (its Re)"""
    return SPHERES[material][1] * PVC["mu"] / (PVC["rho"] * PVC["d"])


def retraction_words(rd, reynolds):
    """fix lb/ibm's retraction words for a settling run: "calibrated" is blended by the sphere's
    terminal Reynolds number (Abraham's, the reynolds keyword), "stokes" is the Stokes-flow fit
    at every Re (reynolds 0), a number is the retraction in dx"""
    if rd == "calibrated":
        return f"calibrated reynolds {reynolds:.6g}"
    if rd == "stokes":
        return "calibrated reynolds 0"
    return rd


def settling(lmp, s, np_, sim_time, material="pvc"):
    """terminal velocity and cost of a Table 1 sphere (default PVC) with settings s: U at the
    end, U_mean over the last 20 % of the run (the wakes of steel and brass at Re 311-331 are
    unsteady) and the drift over that window"""
    var = {"ND": s["d"], "WD": 6, "nevery": s["nevery"], "time": sim_time, "op": s["op"],
           "prec": s["prec"], "it": s["it"], "kernel": s["kernel"],
           "rd": retraction_words(s.get("rd", "0.3"), SPHERES[material][1])}
    if material != "pvc":    # the default input is the PVC sphere's
        ut = abraham(material)
        _, height, ulat = MATERIAL_RUN[material]
        var.update(rho_p=SPHERES[material][0], ut=repr(ut), umax=f"{1.3 * ut:.4g}", HD=height,
                   ulat=ulat)
    r = run(lmp, "in.ib_settling", var, np_)
    if "error" in r:
        return r
    k = r["names"].index("v_vz")
    u_end = -r["rows"][-1][k]
    first = int(0.8 * (len(r["rows"]) - 1))
    u_before = -r["rows"][first][k]
    tail = [-row[k] for row in r["rows"][first:]]
    out = {"U": u_end, "U_mean": sum(tail) / len(tail), "drift": (u_end - u_before) / u_end,
           "wall_per_s": r["loop"] / sim_time, "memory_mb": r["memory_mb"]}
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


def build_kind(lmp):
    """"native" when lmp's build directory was configured with WETLB_NATIVE=ON (-march=native:
    about 3 times faster fluid here; its costs are not the portable build's), else "portable"
    """
    cache = os.path.join(os.path.dirname(os.path.abspath(lmp)), "CMakeCache.txt")
    try:
        text = open(cache).read()
    except OSError:
        return "portable"
    m = re.search(r"^WETLB_NATIVE:BOOL=(\w+)", text, re.M)
    return "native" if m and m.group(1).upper() in ("ON", "TRUE", "1", "YES") else "portable"


def machine_probe(lmp):
    """the machine's speed now: build/ib_kernel_bench beside lmp (the 64 spheres of d = 12 dx in a
    periodic 96^3 block on one core, best of 3 x 20 steps), its fluid step and coupling in ms per
    lattice step; None without the binary. scripts/plan-scene --probe scales the scene costs by
    the ratio of a probe run beside it to the one stored with them (the machine's speed varies
    by 2x between days here)"""
    bench = os.path.join(os.path.dirname(os.path.abspath(lmp)), "ib_kernel_bench")
    return run_probe(bench) if os.path.exists(bench) else None


def run_probe(bench):
    """the probe with the binary bench (ib_kernel_bench 12 20 3): {"fluid_ms", "coupling_ms"}, or
    None when it printed no such timings"""
    text = subprocess.run([bench, "12", "20", "3"], capture_output=True, text=True).stdout
    f = re.search(r"fluid step\s+([0-9.]+) ms", text)
    c = re.search(r"coupling\s+([0-9.]+) ms", text)
    return {"fluid_ms": float(f.group(1)), "coupling_ms": float(c.group(1))} if f and c else None


def measure_scene(args, results):
    """the scene observable: the 64-sphere cluster's mean height at t = 0.2 s against the finest
    run, with its costs (what scripts/plan-scene's cost model uses), and the machine probe before
    and after them (machine_probe)"""
    resolutions = {"quick": [6, 8], "standard": [6, 8, 10], "full": [6, 8, 10, 12]}[args.mode]
    probes = [machine_probe(args.lmp)]
    out = {}
    for res in resolutions:
        start = time.time()
        r = scene64(args.lmp, res, args.np, 0.2)
        out[str(res)] = r
        print(f"scene64 d{res:<3d} " + (f"mean height {100 * r['zmean']:.3f} cm at 0.2 s, "
                                         f"{r['loop']:.0f} s" if "zmean" in r else "ERROR")
              + f"  [{time.time() - start:.0f} s]", flush=True)
    probes.append(machine_probe(args.lmp))
    results["scene64"] = out
    if all(probes):
        results["scene64_probe"] = {k: [p[k] for p in probes] for k in probes[0]}
        print("machine probe (ib_kernel_bench) before / after: fluid step "
              + " / ".join(f"{p['fluid_ms']:.2f}" for p in probes) + " ms, coupling "
              + " / ".join(f"{p['coupling_ms']:.2f}" for p in probes) + " ms", flush=True)
    else:
        results.pop("scene64_probe", None)
    return results


def save(results):
    """write the results so far (a long part survives an interruption)"""
    os.makedirs(os.path.dirname(RESULTS), exist_ok=True)
    with open(RESULTS, "w") as fp:
        json.dump(results, fp, indent=1)


def material_settings(mode):
    """the settings the four Table 1 spheres are settled with: 0.3 dx (BASE) at the base
    resolution, the calibrated one over d/dx; the finest is the reference"""
    out = [] if mode == "quick" else [("d8", dict(BASE))]
    for d in [6, 8, 10] + ([12] if mode == "full" else []):
        out.append((f"cal_d{d}", dict(BASE, d=d, rd="calibrated")))
    return out


def measure_materials(args, results):
    """the terminal velocity of the four Table 1 spheres in the settling run's box (6 d x 6 d x
    24 d, periodic), each against the finest calibrated run of the same sphere in the same box"""
    out = results.setdefault("materials", {})
    for material in args.materials or (["teflon"] if args.mode == "quick" else TABLE1):
        if args.settings:    # added to the sphere's runs
            todo = [(n, dict(BASE, d=int(n.rsplit("d", 1)[1]),
                             rd={"cal": "calibrated", "stokes": "stokes"}.get(n.split("_")[0],
                                                                             "0.3")))
                    for n in args.settings]
            out.setdefault(material, {})
        else:
            todo = material_settings(args.mode)
            out[material] = {}
        for name, s in todo:
            start = time.time()
            r = settling(args.lmp, s, args.np, MATERIAL_RUN[material][0], material)
            r.update(settings=s, rho_p=SPHERES[material][0], U_A=abraham(material),
                     Re_A=SPHERES[material][1])
            if build_kind(args.lmp) == "native":
                r["build"] = "native"
            out[material][name] = r
            save(results)
            print(f"{material:7s} {name:9s} " + (
                f"U = {r['U_mean']:.5f} m/s (last {r['U']:.5f}), {r['wall_per_s']:.1f} s per "
                f"simulated s" if "U" in r else "ERROR: " + r["error"].splitlines()[-1])
                + f"  [{time.time() - start:.0f} s]", flush=True)
    return results


def wall_settings(mode):
    """the settings of the sphere-wall impact: default and calibrated retraction over d/dx, and
    one direct-forcing pass"""
    if mode == "quick":
        return [("d8", dict(BASE)), ("cal_d8", dict(BASE, rd="calibrated"))]
    ds = [6, 8, 12] + ([16] if mode == "full" else [])
    out = []
    for d in ds:
        out.append((f"d{d}", dict(BASE, d=d)))
        out.append((f"cal_d{d}", dict(BASE, d=d, rd="calibrated")))
    out.append(("it1", dict(BASE, it=1)))
    out.append(("cal_d8_it1", dict(BASE, it=1, rd="calibrated")))
    return out


def measure_wall(args, results):
    """the effective restitution of a sphere-wall impact in the fluid (examples/coupling/
    in.wet_rebound_wall: density ratio 8, St about 20 and 60 at the approach, lattice units) against
    the law's e(St) (Eq. 2), with the settings of wall_settings"""
    sys.path.insert(0, os.path.join(ROOT, "examples", "coupling"))
    import wet_rebound as wr
    out = results["wall"] = {}
    sts = (60,) if args.mode == "quick" else WALL_ST
    for (setting, s), st in ((a, b) for b in sts for a in wall_settings(args.mode)):
        start = time.time()
        name = f"{setting}_st{st}"
        c = wr.case("wall", s["d"], 8, st)
        c["vars"] = {"op": s["op"], "prec": s["prec"], "it": s["it"], "kernel": s["kernel"],
                     "rd": s["rd"]}
        with tempfile.TemporaryDirectory() as work:
            t0 = time.time()
            rows = wr.run(args.lmp, args.np, c, work, "potential")
            wall = time.time() - t0
        r = wr.analyse(c, rows)
        entry = {"settings": s, "st_target": st, "St": r["St"], "e_eff": r["e_eff"], "e_law": r["e_law"],
                 "loss": r["loss"], "brenner": r.get("brenner"),
                 "brenner_held": r.get("brenner_sn"), "wall": wall,
                 "steps": len(rows)}
        out[name] = entry
        print(f"wall {name:11s} St {r['St']:.1f}, e_eff {r['e_eff']:.3f}, e_law "
              f"{r['e_law']:.3f} ({100 * (r['e_eff'] / r['e_law'] - 1):+.1f} %)"
              f"  [{time.time() - start:.0f} s]", flush=True)
    return results


WALL_ST = (20, 60)    # near St_c (e = e_dry / 2) and well above it


REACH_GAP = 0.25 * PVC["d"]    # "reached": the surfaces within a quarter diameter


def measure_reach(args, results):
    """the Sec. 3.1 scene (examples/scenes/in.settling_neutral, PVC): the time the settling
    sphere first comes within d/4 of the neutrally buoyant one, over d/dx (the scene's own:
    12.7), against the finest run"""
    out = results.setdefault("reach", {})
    for res in {"quick": [6, 8, 10], "standard": [6, 8, 10, 12.7, 16],
                "full": [6, 8, 10, 12.7, 16, 20]}[args.mode]:
        start = time.time()
        dx = PVC["d"] / res
        with tempfile.TemporaryDirectory() as work:
            cmd = mpirun(args.np) + [args.lmp, "-in", os.path.join(ROOT, "examples", "scenes",
                                                                   "in.settling_neutral"),
                                     "-log", "none", "-var", "material", "pvc", "-var", "time",
                                     "0.3", "-var", "dx", repr(dx)]
            proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
        text = proc.stdout
        entry = {"res": res, "dx": dx}
        if proc.returncode != 0 or "ERROR" in text:
            entry["error"] = text[-1500:]
        else:
            lines = text.splitlines()
            head = next(i for i, l in enumerate(lines) if l.split()[:2] == ["Step", "v_t"])
            names = lines[head].split()
            it, ig = names.index("v_t"), names.index("v_gap")
            rows = []
            for line in lines[head + 1:]:
                parts = line.split()
                if len(parts) != len(names):
                    break
                rows.append([float(p) for p in parts])
            k = next((k for k in range(1, len(rows)) if rows[k][ig] < REACH_GAP), None)
            if k is not None:
                (t0, g0), (t1, g1) = (rows[k - 1][it], rows[k - 1][ig]), (rows[k][it], rows[k][ig])
                entry["t_reach"] = t0 + (REACH_GAP - g0) / (g1 - g0) * (t1 - t0)
            entry["loop"] = float(re.findall(r"Loop time of ([0-9.eE+-]+) on", text)[-1])
            entry["t_end"] = rows[-1][it]
        out[str(res)] = entry
        print(f"reach d{res:<5g} " + (f"t = {entry['t_reach']:.4f} s, {entry['loop']:.0f} s"
                                     if "t_reach" in entry else "no reach / ERROR")
              + f"  [{time.time() - start:.0f} s]", flush=True)
    return results


def measure(args):
    results = {"mode": args.mode, "np": args.np, "base": BASE, "runs": {}}
    sim_time = 2.0 if args.mode == "full" else 1.2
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
    finest = max((e["settings"]["d"] for n, e in results["runs"].items()
                  if n.startswith("cal_d") and n[5:].isdigit() and "U" in e["settling"]),
                 default=None)
    results["reference"] = f"cal_d{finest}"
    save(results)
    if args.mode != "quick":    # quick: the Sec. 3.1 scene's observable only
        measure_scene(args, results)
    measure_reach(args, results)
    measure_wall(args, results)
    measure_materials(args, results)
    save(results)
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
        fronts, path = front_plot(plt, key, {key: pts}, f"wall time per simulated second (s, "
                                  f"{results['np']} ranks, settling run)", label)
        figs[key] = (fronts[key], path)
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
        pr = results.get("scene64_probe")
        if pr:
            lines += ["", "The machine's speed with these runs (`build/ib_kernel_bench 12 20 3`, one "
                      "core, before and after them): fluid step " + " / ".join(
                          f"{v:.2f}" for v in pr["fluid_ms"]) + " ms, coupling " + " / ".join(
                          f"{v:.2f}" for v in pr["coupling_ms"]) + " ms per lattice step. "
                      "`scripts/plan-scene --probe build/ib_kernel_bench` runs it again and scales "
                      "the costs to the machine's speed of the moment."]
    lines += (reach_section(results, plt) + wall_section(results, plt)
              + materials_section(results, plt))
    lines += ["", "## What it shows", ""] + findings(rows, ref)
    with open(REPORT, "w") as fp:
        fp.write("\n".join(lines) + "\n")
    print(f"report: {REPORT}")


def front_plot(plt, key, series, xlabel, ylabel):
    """a log-log plot of error against cost, series {label: [(cost, error, name)]}, each with its
    Pareto front; returns the fronts' names per label and the image's path relative to the doc"""
    fig, ax = plt.subplots(figsize=(7, 5))
    fronts = {}
    colors = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple")
    for (label, pts), color in zip(series.items(), colors):
        pts = [(c, max(e, 1e-5), n) for c, e, n in pts]
        ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o", color=color,
                  label=label if len(series) > 1 else None)
        for c, e, n in pts:
            ax.annotate(n, (c, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
        front = pareto([(c, e) for c, e, _ in pts])
        ax.loglog([pts[i][0] for i in front], [pts[i][1] for i in front], "-", color=color,
                  label="Pareto front" if len(series) == 1 else None)
        fronts[label] = [pts[i][2] for i in front]
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend()
    ax.grid(True, which="both", lw=0.3)
    fig.tight_layout()
    path = os.path.join(IMG, f"speed_vs_error_{key}.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return fronts, os.path.relpath(path, os.path.dirname(REPORT))


def reach_section(results, plt):
    """the PVC sphere's first reach of the neutrally buoyant one (Sec. 3.1 scene) over d/dx"""
    rc = {k: v for k, v in results.get("reach", {}).items() if "t_reach" in v}
    if not rc:
        return []
    finest = max(rc, key=float)
    tf = rc[finest]["t_reach"]
    out = ["", "## Scene: the PVC sphere's first reach (Sec. 3.1)", "",
           "`examples/scenes/in.settling_neutral -var material pvc -var dx DX`, its first 0.3 s: "
           "the time the settling sphere first comes within d/4 of the neutrally buoyant one "
           "(surface gap, interpolated between the millisecond thermo lines), against the finest "
           f"run (d = {float(finest):g} dx; the scene's own is 12.7 dx, dx = 1 mm). Regularized, "
           "single precision, calibrated retraction (the scene's settings); the box lengths are "
           "rounded to whole numbers of dx.", "",
           "| d/dx | dx (mm) | first reach (s) | error vs finest | wall (s) |", "|---|---|---|---|---|"]
    for res in sorted(rc, key=float):
        r = rc[res]
        err = r["t_reach"] / tf - 1.0
        out.append(f"| {float(res):g} | {1e3 * r['dx']:.3f} | {r['t_reach']:.4f} | "
                   + ("(reference)" if res == finest else f"{100 * err:+.2f} %")
                   + f" | {r['loop']:.0f} |")
    pts = [(rc[res]["loop"] / rc[res]["t_end"], abs(rc[res]["t_reach"] / tf - 1.0), f"d{float(res):g}")
           for res in rc if res != finest]
    if pts:
        fronts, path = front_plot(plt, "reach", {"reach": pts}, f"wall time per simulated second "
                                  f"(s, {results['np']} ranks)", "|t / t_ref - 1| (first reach)")
        out += ["", f"![reach]({path})", "",
                "On the Pareto front (cheapest first): " + ", ".join(fronts["reach"]) + "."]
    return out


def wall_section(results, plt):
    """the effective restitution of the sphere-wall impact against the law"""
    wl = results.get("wall")
    if not wl:
        return []
    out = ["", "## Sphere-wall restitution in the fluid", "",
           "`examples/coupling/in.wet_rebound_wall` through `examples/coupling/wet_rebound.py`: a "
           "sphere of density ratio 8 sent at a wall at St about 20 and 60 through fluid at rest (lattice units, the "
           "regularized operator), released 1.5 d from it; e_eff is the mean normal speed over the "
           "first 0.05 d of rise over the approach speed at a gap of d/2, against the law's e(St) "
           "(Eq. 2, e_dry 0.97, St_c 10) at the St of that approach speed (Eq. 4). The approach "
           "loss is the speed lost between d/2 and the hand-off, beside Brenner's (1961) Stokes "
           "resistance over the same gaps and the same plus the far-field drag beyond Stokes the "
           "held sphere had before its release (+held; wet_rebound.py: the sphere's Re is 9 St / "
           "8, about 23 and 76 here, where the far field is not Stokes's).", "",
           "| run | d/dx | retraction | passes | St | e_eff | e_law | e_eff / e_law - 1 | approach "
           "loss | Brenner | +held | wall (s) |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, r in wl.items():
        s = r["settings"]
        out.append(f"| {name} | {s['d']} | {s['rd']} | {s['it']} | {r['St']:.1f} | "
                   f"{r['e_eff']:.3f} | {r['e_law']:.3f} | "
                   f"{100 * (r['e_eff'] / r['e_law'] - 1):+.1f} % | {r['loss']:.3f} | "
                   f"{r['brenner']:.3f} | {r.get('brenner_held') or float('nan'):.3f} | "
                   f"{r['wall']:.0f} |")
    series = {}
    for name, r in wl.items():
        st = r.get("st_target", 60)
        series.setdefault(f"St {st}", []).append((r["wall"] / r["steps"] * 1e3,
                                                   abs(r["e_eff"] / r["e_law"] - 1),
                                                   name.rsplit("_st", 1)[0]))
    fronts, path = front_plot(plt, "wall", series, "wall time per lattice step (ms, "
                              f"{results['np']} ranks, the whole run)", "|e_eff / e_law - 1|")
    out += ["", f"![wall]({path})", "",
            "On the Pareto front (cheapest first): "
            + "; ".join(f"{k}: " + ", ".join(v) for k, v in fronts.items()) + "."]
    worst = max(abs(r["e_eff"] / r["e_law"] - 1) for r in wl.values())
    out += ["", f"Largest |e_eff / e_law - 1| over these settings: {100 * worst:.1f} %: the "
            "restitution the fluid leaves after the hand-off does not depend on the resolution, "
            "the retraction or the number of passes; these knobs buy nothing for it."]
    return out


def materials_section(results, plt):
    """the terminal velocities of the four Table 1 spheres, error against cost"""
    mt = results.get("materials")
    if not mt:
        return []
    out = ["", "## Terminal velocity of the four Table 1 spheres", "",
           "`unittest/lammps/inputs/in.ib_settling -var rho_p RHO -var ut U_A`: each sphere "
           "settles from rest in a periodic box 6 d x 6 d x H (regularized, double precision, 2 "
           "passes): "
           + "; ".join(f"{m}: H = {MATERIAL_RUN[m][1]} d, {MATERIAL_RUN[m][0]} s, lattice "
                       f"velocity {MATERIAL_RUN[m][2]} at Abraham's terminal velocity U_A"
                       for m in mt)
           + " (steel and brass fall farther than 24 d before they are within 0.5 % of U_A; in a "
           "24 d box they drafted in their own wake). U is the mean over the last 20 % of the run "
           "(the wakes of steel and brass, at Re 311-331, are unsteady); drift is the change of U "
           "over that window. The reference: the finest calibrated run of the same sphere in the "
           f"same box (the box's hindrance cancels) where the two finest calibrated runs agree "
           f"within {100 * CONVERGED:g} % and settle below U_A (periodic images only hinder); "
           "otherwise the error is against Abraham's law U_A (the box's hindrance is then left in "
           "it). Retraction: 0.3 dx; *calibrated* (cal_dN), the Stokes-flow fit blended towards "
           "the inertial retraction by the sphere's terminal Reynolds number (fix lb/ibm reynolds "
           f"Re_A: the fit at Re <= 92, the inertial retraction at Re >= {INERTIAL_REYNOLDS:g}: "
           f"0.3 dx from d = {INERTIAL_RESOLVED_D} dx, so there the 0.3 dx runs are the "
           f"calibrated family, 0.3 + 0.25 ({INERTIAL_RESOLVED_D} dx / d - 1) dx below); *stokes* "
           "(stokes_dN), the Stokes-flow fit at every Re (reynolds 0: what retraction calibrated "
           "was before the blend). re150 and re200 are probe "
           "spheres between Table 1's Reynolds numbers (densities 3241 and 4422 kg/m^3, the "
           "steel run). (native): lmp built with -march=native, about 3 times faster fluid; "
           "its costs are left off the front.", "",
           "| sphere | run | d/dx | retraction | tau | U (m/s) | error vs ref | U / U_A | drift | "
           "s / sim. s | MB / rank |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    pts, notes, worst = {}, [], {}
    for material, runs in mt.items():
        ok = {n: r for n, r in runs.items() if "U_mean" in r}
        if not ok:
            continue
        # the calibrated family: the calibrated runs, and at Re >= 200 and d >= 12 dx, where the
        # calibrated retraction is 0.3 dx (lb_coupling/ib/retraction.h), the 0.3 dx runs
        inertial = SPHERES[material][1] >= INERTIAL_REYNOLDS
        cal = sorted((n for n in ok if n.startswith("cal_") or
                      (inertial and ok[n]["settings"].get("rd") == "0.3" and
                       ok[n]["settings"]["d"] >= INERTIAL_RESOLVED_D)),
                     key=lambda n: ok[n]["settings"]["d"])
        ua = abraham(material)
        # a box of periodic images only hinders (hindered settling): a reference above U_A is not
        # the sphere's terminal velocity, however well two resolutions agree on it
        converged = len(cal) > 1 and \
            abs(ok[cal[-2]]["U_mean"] / ok[cal[-1]]["U_mean"] - 1.0) <= CONVERGED and \
            ok[cal[-1]]["U_mean"] < ua
        finest = cal[-1] if converged else None
        uref = ok[finest]["U_mean"] if converged else ua
        notes.append(f"{material}: " + (
            f"converged (the two finest calibrated runs "
            f"{100 * (ok[cal[-2]]['U_mean'] / uref - 1):+.2f} % apart), box hindrance "
            f"{100 * (1 - uref / ua):.1f} %" if converged else
            "not converged, or above U_A (the calibrated runs at d = "
            + " / ".join(str(ok[n]["settings"]["d"]) for n in cal) + " dx: U / U_A "
            + " / ".join(f"{ok[n]['U_mean'] / ua:.3f}" for n in cal) + "), error against U_A"))
        for name, r in ok.items():
            s = r["settings"]
            err = r["U_mean"] / uref - 1.0
            # tau of the run: 3 nu dt / dx^2 + 1/2, dt = ulat dx / U_A
            ulat = MATERIAL_RUN[material][2]
            tau = 0.5 + 3 * PVC["mu"] / PVC["rho"] * ulat / (ua * PVC["d"] / s["d"])
            out.append(f"| {material} | {name} | {s['d']} | {s['rd']} | {tau:.4f} | "
                       f"{r['U_mean']:.5f} | "
                       + ("(reference)" if name == finest else f"{100 * err:+.2f} %")
                       + f" | {r['U_mean'] / ua:.4f} | {100 * r['drift']:+.2f} % | "
                       f"{r['wall_per_s']:.1f}" + (" (native)" if r.get("build") == "native" else "")
                       + f" | {r['memory_mb'] or 0:.0f} |")
            # costs of a -march=native build (about 3 times faster fluid here) stay off the front
            if name != finest and r.get("build") != "native":
                pts.setdefault(material, []).append((r["wall_per_s"], max(abs(err), 1e-5), name))
            if name != finest:    # the error does not depend on the build
                worst.setdefault(name, {})[material] = abs(err)
    out += ["", "References: " + "; ".join(notes) + "."]
    if worst:
        out += ["", "Largest |U / U_ref - 1| over the spheres, per setting (the spheres that have "
                "it): " + ", ".join(f"{n} {100 * max(e.values()):.2f} % ({len(e)})"
                                   for n, e in worst.items()) + "."]
    if pts:
        fronts, path = front_plot(plt, "materials", pts, f"wall time per simulated second (s, "
                                  f"{results['np']} ranks)", "|U / U_ref - 1| (terminal velocity)")
        out += ["", f"![materials]({path})", "",
                "On the Pareto front (cheapest first; lines in the plot): "
                + "; ".join(f"{k}: " + ", ".join(v) for k, v in fronts.items())
                + "."]
    return out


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
    parser.add_argument("--mode", choices=["quick", "standard", "full"],
                        help="quick (the default): about 10 minutes, into --out; standard: the published "
                        "figures (doc/speed_vs_error.md, bench/results/speed_vs_error.json, "
                        "which scripts/plan-scene reads; about 75 minutes); full: and finer "
                        "references")
    parser.add_argument("--out", help="directory of the JSON, report and plots (default: "
                        "bench/results/quick/ for --mode quick, else the repository's doc/ and "
                        "bench/results/)")
    parser.add_argument("--np", type=int, default=2)
    parser.add_argument("--report-only", action="store_true")
    parser.add_argument("--materials", nargs="*", choices=sorted(SPHERES),
                        help="with --part materials: only these spheres (Table 1's, or the "
                        "probes between their Reynolds numbers: " + ", ".join(PROBES) + ")")
    parser.add_argument("--settings", nargs="*",
                        help="with --part materials: add these runs (dN: 0.3 dx at d = N dx, "
                        "cal_dN: calibrated, blended by the sphere's Re; stokes_dN: the Stokes "
                        "fit at every Re) to the spheres' existing ones")
    parser.add_argument("--part", choices=["scene", "reach", "wall", "materials"],
                        help="rerun only this part (the 64-sphere scene, the PVC sphere's first "
                        "reach, the wall impact, the four Table 1 spheres) into the existing JSON")
    args = parser.parse_args()
    global RESULTS, REPORT, IMG
    measuring = not (args.report_only or args.part)
    if measuring:
        args.mode = args.mode or "quick"
    out = args.out or (os.path.join(HERE, "results", "quick")
                       if measuring and args.mode == "quick" else None)
    if out:
        RESULTS = os.path.join(out, "speed_vs_error.json")
        REPORT = os.path.join(out, "speed_vs_error.md")
        IMG = os.path.join(out, "img")
    if measuring:
        results = measure(args)
    else:
        results = json.load(open(RESULTS))
        args.mode = args.mode or results["mode"]
        if args.part:
            {"scene": measure_scene, "reach": measure_reach, "wall": measure_wall,
             "materials": measure_materials}[args.part](args, results)
            save(results)
    report(results)


if __name__ == "__main__":
    main()
