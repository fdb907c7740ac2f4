#!/usr/bin/python3
"""Seed paper, Sec. 3.3: "The higher the density of the particles with respect to the fluid, the
sooner the cluster breaks into swirls", as a measured statement. The tall box of in.sediment64
(16 d x 16 d x 64 d, d = 8 dx) is run for each density ratio rho_p / rho_f and jitter seed, the
same spheres and fluid; the break-up is the measure of doc/scenes.md (s / s(0) >= 1.25 with
K = corr(r, w) >= 0.3, before the first sphere reaches the floor), reported as the fall of the
cluster's centroid in initial widths (in time, denser spheres win trivially). Printed: one line a
run, the mean and standard deviation over the seeds a ratio, and the statement True or False.

  sediment64_density.py [--ratios 4 7.0612 10] [--seeds 7061 7062 7063] [--np 2] [--lmp LMP]
                        [--res 8] [--time T] [--analyse] [--resolution]
Runs whose log ends are kept (the study resumes); --analyse runs nothing. --res 10 runs the same
at d = 10 dx (tags and tables with _r10; --time T adds _tT). --resolution is the resolution
check of doc/scenes.md: the paper's ratio at d = 8 dx (the study's runs) and at d = 10 dx to
0.62 s (the break-up at d = 8 dx is at 0.44 s, the landing at 0.7 s), three seeds each, compared
in sediment64_resolution.txt. Output (in
WETLB_OUTPUT_DIR/density, default examples/scenes/output/density): log.TAG, spheres.TAG.dump,
sediment64_density.txt, sediment64_density.png.

Per ratio the input's speed scales follow one isolated sphere's terminal speed U_t (Abraham's
drag law, as scripts/plan-scene): umax, the calibrated retraction's Reynolds number and the rest
threshold are the brass defaults of in.sediment64 times U_t / U_t(brass), so the lattice Mach
number is the same in every run, and so is the number of steps per fallen width; the run stops
once a sphere reaches the floor (-var landing 1), at the latest after 0.85 s x U_t(brass) / U_t."""
import argparse
import math
import os
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
os.environ.setdefault("WETLB_OUTPUT_DIR", os.path.join(HERE, "output"))
OUT = os.path.join(os.environ["WETLB_OUTPUT_DIR"], "density")
os.environ["WETLB_OUTPUT_DIR"] = OUT    # scene_tools reads it at import
from scene_tools import read_thermo, timestep  # noqa: E402
from sediment64 import (BREAKUP_CIRCULATION, BREAKUP_EXPANSION, breakup,  # noqa: E402
                        cluster_measures)

D, RHO_F, MU, G = 0.0127, 1208.0, 0.05748, 9.81    # in.sediment64's spheres and fluid
RHO_BRASS = 8530.0
# in.sediment64's defaults for brass: umax, the terminal Reynolds number, the rest threshold
UMAX_BRASS, RE_BRASS, UREST_BRASS, TIME_BRASS = 1.6, 330.5544, 0.0124, 0.85
RESOLUTION_TIME = 0.62    # the resolution check's d = 10 dx runs end here (s)


def terminal_velocity(rho_p):
    """Abraham (1970): C_d = (24 / 9.06^2) (1 + 9.06 / sqrt(Re))^2, the buoyant weight balanced
    by the drag (the same as scripts/plan-scene's)"""
    u = (rho_p - RHO_F) * G * D * D / (18 * MU)
    for _ in range(400):
        re = max(RHO_F * u * D / MU, 1e-12)
        cd = 24.0 / 9.06 ** 2 * (1.0 + 9.06 / math.sqrt(re)) ** 2
        u_new = math.sqrt(4.0 / 3.0 * (rho_p - RHO_F) / RHO_F * G * D / cd)
        if abs(u_new - u) < 1e-13 * u_new:
            break
        u = 0.5 * (u + u_new)
    return u_new


def settings(ratio):
    """in.sediment64 variables of one density ratio"""
    rho_p = ratio * RHO_F
    scale = terminal_velocity(rho_p) / terminal_velocity(RHO_BRASS)
    return {"rho_p": f"{rho_p:.10g}", "umax": f"{UMAX_BRASS * scale:.10g}",
            "reynolds": f"{RE_BRASS * scale:.10g}", "urest": f"{UREST_BRASS * scale:.10g}",
            "time": f"{TIME_BRASS / scale:.4g}"}


RES = 8      # d / dx; --res
TIME = None  # --time: a run stopped earlier than the study's (its tag says so)


def suffix():
    """of the tags and tables of runs at another resolution or stopped earlier"""
    return ("" if RES == 8 else f"_r{RES}") + ("" if TIME is None else f"_t{TIME:g}")


def tag(ratio, seed):
    return f"density{ratio:g}_s{seed}" + suffix()


def finished(log):
    return os.path.exists(log) and any(l.startswith("sediment64: end at") for l in open(log))


def run(ratio, seed, np_, lmp):
    t = tag(ratio, seed)
    log = os.path.join(OUT, f"log.{t}")
    if finished(log):
        return
    args = ["-var", "height", "64", "-var", "width", "16", "-var", "seed", str(seed),
            "-var", "landing", "1", "-var", "tag", t, "-var", "res", str(RES)]
    opts = settings(ratio)
    if TIME is not None:
        opts["time"] = f"{TIME:.4g}"
    for k, v in opts.items():
        args += ["-var", k, v]
    cmd = ["mpirun"] + (["--allow-run-as-root"] if os.getuid() == 0 else []) + \
        ["-np", str(np_), lmp, "-in", os.path.join(HERE, "in.sediment64"), "-log", log] + args
    print("sediment64_density:", " ".join(cmd[cmd.index("-np"):]), flush=True)
    t0 = time.time()
    with open(os.path.join(OUT, f"out.{t}"), "w") as fp:
        subprocess.run(cmd, cwd=OUT, stdout=fp, stderr=subprocess.STDOUT, check=True)
    with open(os.path.join(OUT, "walltimes.txt"), "a") as fp:
        fp.write(f"log.{t} {np_} {round(time.time() - t0)}\n")


def run_measures(ratio, seed):
    """(the cluster measures per dump frame, the time step, the landing time or nan)"""
    t = tag(ratio, seed)
    th = read_thermo(f"log.{t}")
    land = th["v_t"][np.argmax(th["c_nfloor"] > 0)] if (th["c_nfloor"] > 0).any() else np.nan
    return cluster_measures(f"spheres.{t}.dump"), timestep(f"log.{t}"), land


def analyse_run(ratio, seed):
    """(break-up time, its fall in initial widths, fall at the landing, landing time, wall s)"""
    log = f"log.{tag(ratio, seed)}"
    m, dt, land = run_measures(ratio, seed)
    t_b, fall_b, fall_land = breakup(m, dt, land)
    wall = None
    path = os.path.join(OUT, "walltimes.txt")
    if os.path.exists(path):
        for line in open(path):
            w = line.split()
            if w and w[0] == log:
                wall = int(w[2])
    return t_b, fall_b, fall_land, land, wall


def analyse(ratios, seeds):
    lines = [f"sediment64 density study: box 16 d x 16 d x 64 d, d = {RES} dx, "
             f"break-up = s / s(0) >= {BREAKUP_EXPANSION} with K >= {BREAKUP_CIRCULATION} "
             "before the landing (doc/scenes.md)",
             "ratio  U_t (m/s)  seed  break-up t (s)  fall (widths)  landing t (s)  "
             "fall at landing  wall (s)"]
    per_ratio, per_time = [], []
    curves = {}
    for r in ratios:
        u_t = terminal_velocity(r * RHO_F)
        falls, times = [], []
        for s in seeds:
            t_b, fall_b, fall_land, land, wall = analyse_run(r, s)
            falls.append(fall_b if np.isfinite(fall_b) else np.inf)
            times.append(t_b if np.isfinite(t_b) else np.inf)
            lines.append(f"{r:5.3g}  {u_t:9.4f}  {s}  " +
                         (f"{t_b:14.3f}  {fall_b:13.2f}" if np.isfinite(t_b)
                          else f"{'not before':>14s}  {'> ' + format(fall_land, '.2f'):>13s}") +
                         f"  {land:13.3f}  {fall_land:15.2f}  {wall if wall else '-':>8}")
            m = cluster_measures(f"spheres.{tag(r, s)}.dump")
            tt = m[:, 0] * timestep(f"log.{tag(r, s)}")
            keep = tt <= land if np.isfinite(land) else np.ones(len(tt), bool)
            curves[(r, s)] = (m[keep, 1] / (2 * m[0, 2]), m[keep, 2] / m[0, 2], m[keep, 3])
        f = np.array(falls)
        per_ratio.append((r, f.mean() if np.isfinite(f).all() else np.inf,
                          f.std(ddof=1) if np.isfinite(f).all() and len(f) > 1 else np.nan))
        per_time.append((r, float(np.mean(times))))
    lines.append("ratio  break-up fall, mean +- standard deviation over the seeds (initial widths)")
    for r, mean, sd in per_ratio:
        lines.append(f"{r:5.3g}  " + (f"{mean:.2f} +- {sd:.2f}" if np.isfinite(mean)
                                    else "not before the landing in every seed"))
    means = [m for _, m, _ in per_ratio]
    sooner = all(b < a for a, b in zip(means, means[1:]))
    apart = []
    for (r1, m1, s1), (r2, m2, s2) in zip(per_ratio, per_ratio[1:]):
        if np.isfinite(m1) and np.isfinite(m2):
            apart.append(f"{r1:.3g} -> {r2:.3g}: {m1 - m2:+.2f} widths sooner, "
                         f"{abs(m1 - m2) / math.hypot(s1, s2):.1f} x the seeds' combined spread")
    lines.append("the higher the density ratio, the sooner (in widths fallen) the cluster breaks "
                 f"into swirls: {sooner}" + (" (" + "; ".join(apart) + ")" if apart else ""))
    t_means = [t for _, t in per_time]
    lines.append("for comparison, in time (mean break-up time " +
                 ", ".join(f"{t:.3f} s at {r:.3g}" for r, t in per_time) + "): sooner for the higher "
                 f"ratio: {all(b < a for a, b in zip(t_means, t_means[1:]))}")
    text = "\n".join(lines)
    print(text)
    open(os.path.join(OUT, f"sediment64_density{suffix()}.txt"), "w").write(text + "\n")
    plot(ratios, seeds, per_ratio, curves)


def crossing_fall(ratio, seed):
    """the fall (initial widths) at which s / s(0) reaches BREAKUP_EXPANSION, interpolated
    linearly between the break-up frame and the one before (the frames are 0.01 s, about 0.3
    widths, apart); nan without a break-up"""
    m, dt, land = run_measures(ratio, seed)
    t_b, _, _ = breakup(m, dt, land)
    if not np.isfinite(t_b):
        return np.nan
    k = int(np.argmin(np.abs(m[:, 0] * dt - t_b)))
    width, e = 2.0 * m[0, 2], m[:, 2] / m[0, 2]
    # the crossing: the last frame below the threshold before the break-up frame and the next
    # (the expansion may have reached it before the circulation did)
    while k > 0 and e[k - 1] >= BREAKUP_EXPANSION:
        k -= 1
    if k == 0:
        return m[k, 1] / width
    a = (BREAKUP_EXPANSION - e[k - 1]) / (e[k] - e[k - 1])
    return (m[k - 1, 1] + a * (m[k, 1] - m[k - 1, 1])) / width


def analyse_resolution(seeds, resolutions=(8, 10)):
    """the paper's case (ratio 7.06) at d = 8 and 10 dx: the break-up fall per seed, its mean and
    spread, and the difference against the seeds' combined spread; the same for the fall at
    which the expansion crosses its threshold between frames"""
    global RES, TIME
    ratio = RHO_BRASS / RHO_F
    lines = ["sediment64 resolution check: ratio 7.06 (brass), box 16 d x 16 d x 64 d, break-up = "
             f"s / s(0) >= {BREAKUP_EXPANSION} with K >= {BREAKUP_CIRCULATION} (doc/scenes.md)",
             "d/dx  seed  break-up t (s)  fall (widths)  crossing, interpolated (widths)"]
    stats = {"break-up frame": [], "interpolated crossing": []}
    for res in resolutions:
        RES = res
        TIME = None if res == 8 else RESOLUTION_TIME
        falls, crossings = [], []
        for s in seeds:
            t_b, fall_b, fall_land, _, _ = analyse_run(ratio, s)
            falls.append(fall_b if np.isfinite(fall_b) else np.inf)
            crossings.append(crossing_fall(ratio, s))
            lines.append(f"{res:4d}  {s}  " + (f"{t_b:14.3f}  {fall_b:13.2f}" if np.isfinite(t_b)
                                              else f"{'not before':>14s}  > {fall_land:.2f}") +
                         f"  {crossings[-1]:31.2f}")
        for name, values in (("break-up frame", falls), ("interpolated crossing", crossings)):
            f = np.array(values)
            ok = np.isfinite(f).all()
            stats[name].append((res, f.mean() if ok else np.inf, f.std(ddof=1) if ok else np.nan))
    RES, TIME = 8, None
    for name, per_res in stats.items():
        for res, mean, sd in per_res:
            lines.append(f"{name}, d = {res} dx: {mean:.2f} +- {sd:.2f} initial widths")
        (r1, m1, s1), (r2, m2, s2) = per_res[0], per_res[-1]
        lines.append(f"{name}, d = {r2} dx against {r1} dx: {m2 - m1:+.2f} widths "
                     f"({(m2 - m1) / m1:+.1%}), {abs(m2 - m1) / math.hypot(s1, s2):.1f} x the "
                     "seeds' combined spread")
    text = "\n".join(lines)
    print(text)
    open(os.path.join(OUT, "sediment64_resolution.txt"), "w").write(text + "\n")


def plot(ratios, seeds, per_ratio, curves):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, 3, figsize=(14, 4.2))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, r in enumerate(ratios):
        for j, s in enumerate(seeds):
            fall, ex, circ = curves[(r, s)]
            lab = f"ratio {r:.3g}" if j == 0 else None
            axs[0].plot(fall, ex, color=colours[k], lw=1, label=lab)
            axs[1].plot(fall, circ, color=colours[k], lw=1, label=lab)
    axs[0].axhline(BREAKUP_EXPANSION, color="k", ls=":", lw=0.8)
    axs[1].axhline(BREAKUP_CIRCULATION, color="k", ls=":", lw=0.8)
    axs[0].set(xlabel="fall (initial widths)", ylabel="s / s(0)", title="expansion")
    axs[1].set(xlabel="fall (initial widths)", ylabel="K = corr(r, w)", title="circulation")
    fin = [(r, m, sd) for r, m, sd in per_ratio if np.isfinite(m)]
    if fin:
        axs[2].errorbar([f[0] for f in fin], [f[1] for f in fin],
                        yerr=[f[2] if np.isfinite(f[2]) else 0.0 for f in fin],
                        fmt="o-", capsize=4)
    axs[2].set(xlabel="density ratio rho_p / rho_f", ylabel="break-up fall (initial widths)",
               title="break-up (mean +- sd of the seeds)")
    axs[0].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, f"sediment64_density{suffix()}.png"), dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ratios", type=float, nargs="+", default=[4.0, RHO_BRASS / RHO_F, 10.0])
    p.add_argument("--seeds", type=int, nargs="+", default=[7061, 7062, 7063])
    p.add_argument("--np", type=int, default=2)
    p.add_argument("--lmp", default=os.environ.get("LMP", os.path.join(ROOT, "build", "lmp")))
    p.add_argument("--res", type=int, default=8, help="d / dx")
    p.add_argument("--time", type=float, default=None, help="stop at this time at the latest (s)")
    p.add_argument("--analyse", action="store_true", help="run nothing, analyse what is there")
    p.add_argument("--resolution", action="store_true",
                   help="the resolution check: ratio 7.06 at d = 10 dx to 0.62 s (three seeds), "
                   "against the d = 8 dx runs")
    a = p.parse_args()
    global RES, TIME
    RES, TIME = a.res, a.time
    if a.resolution:
        os.makedirs(OUT, exist_ok=True)
        if not a.analyse:
            RES, TIME = 8, None
            for sd in a.seeds:
                run(RHO_BRASS / RHO_F, sd, a.np, os.path.abspath(a.lmp))
            RES, TIME = 10, RESOLUTION_TIME
            for sd in a.seeds:
                run(RHO_BRASS / RHO_F, sd, a.np, os.path.abspath(a.lmp))
        analyse_resolution(a.seeds)
        return
    # 7.06 or 7.0612 on the command line is the brass ratio 8530 / 1208, exactly
    ratios = sorted(RHO_BRASS / RHO_F if abs(r - RHO_BRASS / RHO_F) < 2e-3 else r
                    for r in a.ratios)
    os.makedirs(OUT, exist_ok=True)
    if not a.analyse:
        for s in a.seeds:
            for r in ratios:
                run(r, s, a.np, os.path.abspath(a.lmp))
    analyse(ratios, a.seeds)


if __name__ == "__main__":
    main()
