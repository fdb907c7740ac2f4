#!/usr/bin/python3
"""Seed paper, Sec. 3.3, from the output of in.sediment64 (run.sh sediment64): the cluster's mean
height and horizontal spread, the largest sphere speed, impacts per second and spheres on the floor
over time (sediment64.png), and a summary against the paper's account (printed, sediment64.txt).
  sediment64.py [log.sediment64] [--dump spheres.sediment64.dump]
  sediment64.py --measures LOG DUMP
      the expansion, circulation and break-up measures (doc/scenes.md) every 0.03 s until the
      landing, and the break-up line
  sediment64.py --resolution LOG_COARSE LOG_DEFAULT LOG_FINE
      the first 0.2 s at three resolutions: the differences of the default and the coarse run
      from the fine one (printed, sediment64_resolution.txt)"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from scene_tools import out_path, read_dump, read_log_value, read_thermo, timestep, walltime

D = 0.0127
UT = 330.5544 * 0.05748 / (1208.0 * D)    # terminal speed of one brass sphere, Table 1's Re


def central_and_outer(dump):
    """Mean vertical velocity of the 16 spheres nearest the cluster's vertical axis and of the
    others, and the mean radial velocity of the others, per dump frame"""
    frames = read_dump(dump)
    steps = sorted(frames)
    ids = frames[steps[0]][:, 0]
    a0 = frames[steps[0]]
    r0 = np.hypot(a0[:, 3] - a0[:, 3].mean(), a0[:, 4] - a0[:, 4].mean())
    inner = set(ids[np.argsort(r0)[:16]])    # the 2 x 2 central columns
    top = set(ids[np.argsort(-a0[:, 5])[:16]])    # the upper and the lower layer
    bottom = set(ids[np.argsort(a0[:, 5])[:16]])
    out = []
    for s in steps:
        a = frames[s]
        cx, cy = a[:, 3].mean(), a[:, 4].mean()
        m = np.array([i in inner for i in a[:, 0]])
        rx, ry = a[:, 3] - cx, a[:, 4] - cy
        r = np.hypot(rx, ry) + 1e-300
        vr = (rx * a[:, 6] + ry * a[:, 7]) / r
        mt = np.array([i in top for i in a[:, 0]])
        mb = np.array([i in bottom for i in a[:, 0]])
        out.append((s, a[m, 8].mean(), a[~m, 8].mean(), vr[~m].mean(), np.abs(a[:, 6:8]).max(),
                    a[mt, 8].mean(), a[mb, 8].mean()))
    return np.array(out)


# break-up (doc/scenes.md, Sec. 3.3, "Expansion, swirls and break-up"): the cluster is wider by
# this factor than at the start while its spheres circulate (K at least this) before any lands
BREAKUP_EXPANSION = 1.25
BREAKUP_CIRCULATION = 0.3


def cluster_measures(dump):
    """Per dump frame: the step, the centroid's fall Z(0) - Z(t), the rms horizontal distance s(t)
    of the centres from the cluster's vertical axis, the circulation K = corr(r_i, w_i) (spheres
    near the axis falling faster, w more negative, than those far from it: K > 0) and the expansion correlation
    corr(r_i, u_r,i) (spheres far from the axis moving outwards: > 0)"""
    frames = read_dump(dump)
    out = []
    z0 = None
    for step in sorted(frames):
        a = frames[step]
        cx, cy, cz = a[:, 3].mean(), a[:, 4].mean(), a[:, 5].mean()
        z0 = cz if z0 is None else z0
        rx, ry = a[:, 3] - cx, a[:, 4] - cy
        r = np.hypot(rx, ry)
        ur = (rx * a[:, 6] + ry * a[:, 7]) / (r + 1e-300)
        w = a[:, 8]

        def corr(p, q):
            sp, sq = p.std(), q.std()
            return float(((p - p.mean()) * (q - q.mean())).mean() / (sp * sq)) if sp > 0 and sq > 0 \
                else 0.0

        out.append((step, z0 - cz, np.sqrt((r * r).mean()), corr(r, w), corr(r, ur)))
    return np.array(out)


def breakup(measures, dt, land):
    """(break-up time, its fall per initial width 2 s(0), the fall per width at the landing): the
    first frame before the landing with s / s(0) >= BREAKUP_EXPANSION and K >= BREAKUP_CIRCULATION;
    nan for a break-up that did not come before the landing"""
    t = measures[:, 0] * dt
    width = 2.0 * measures[0, 2]
    before = t < land if np.isfinite(land) else np.ones(len(t), bool)
    hit = before & (measures[:, 2] >= BREAKUP_EXPANSION * measures[0, 2]) & \
        (measures[:, 3] >= BREAKUP_CIRCULATION)
    k_land = np.argmax(~before) - 1 if (~before).any() else len(t) - 1
    fall_land = measures[max(k_land, 0), 1] / width
    if not hit.any():
        return np.nan, np.nan, fall_land
    k = np.argmax(hit)
    return t[k], measures[k, 1] / width, fall_land


def main_run(log, dump):
    th = read_thermo(log)
    dt = timestep(log)
    t = th["v_t"]
    nimp = th["c_wet[2]"]
    rate = np.diff(nimp) / np.diff(t)
    per = central_and_outer(dump)
    tp = per[:, 0] * dt
    fig, axs = plt.subplots(3, 2, figsize=(11, 10), sharex=True)
    axs[0, 0].plot(t, 100 * th["v_zmean"])
    axs[0, 0].set_ylabel("mean height (cm)")
    axs[0, 1].plot(t, 100 * th["v_spread"])
    axs[0, 1].set_ylabel("horizontal spread, rms (cm)")
    axs[1, 0].plot(t, th["c_vmax"] / UT)
    axs[1, 0].set_ylabel("largest speed / U_t (one sphere)")
    axs[1, 1].plot(0.5 * (t[1:] + t[:-1]), rate)
    axs[1, 1].set_ylabel("impacts per second")
    axs[1, 1].set_yscale("symlog", linthresh=100)
    axs[2, 0].plot(t, th["c_nfloor"])
    axs[2, 0].set_ylabel("spheres within 2 dx of the floor")
    axs[2, 1].plot(tp, -per[:, 1] / UT, label="16 central spheres: settling speed")
    axs[2, 1].plot(tp, -per[:, 2] / UT, label="48 outer spheres: settling speed")
    axs[2, 1].plot(tp, per[:, 3] / UT, label="outer spheres: radial velocity")
    axs[2, 1].axhline(0, color="gray", lw=0.5)
    axs[2, 1].set_ylabel("velocity / U_t")
    axs[2, 1].legend(fontsize=7)
    for ax in axs[2]:
        ax.set_xlabel("t (s)")
    fig.suptitle("Sec. 3.3: 64 brass spheres in glycerine (density ratio 7.06)")
    fig.tight_layout()
    fig.savefig(out_path("sediment64.png"), dpi=110)

    land = t[np.argmax(th["c_nfloor"] > 0)] if (th["c_nfloor"] > 0).any() else np.nan
    k_spread = np.argmax(th["v_spread"])

    inflow = per[per[:, 0] * dt < land] if np.isfinite(land) else per
    k_in = np.argmin(inflow[:, 3])
    k_land = np.argmax(t >= land) if np.isfinite(land) else len(t) - 1
    spread_land = th["v_spread"][k_land]
    falling = per[per[:, 0] * dt < land - 0.01] if np.isfinite(land) else per
    kf = len(falling) - 1
    drafting = falling[kf, 5] / falling[kf, 6] if len(falling) else np.nan
    swirl_fall = falling[:, 4].max() / UT if len(falling) else np.nan
    ahead = falling[:, 1] < falling[:, 2]    # vz more negative: the central spheres faster
    lead = falling[np.argmax(ahead)] if ahead.any() else None
    w = walltime(log)
    lines = [
        f"sediment64: {len(t)} thermo rows, t = 0 to {t[-1]:.3f} s, time step {dt:.4g} s",
        f"  wall time: {w[1]} s on {w[0]} ranks" if w else "  wall time: not recorded",
        f"  mean height {100 * th['v_zmean'][0]:.2f} -> {100 * th['v_zmean'][-1]:.2f} cm; "
        f"horizontal spread {100 * th['v_spread'][0]:.2f} cm at the start, largest "
        f"{100 * th['v_spread'][k_spread]:.2f} cm at t = {t[k_spread]:.3f} s, "
        f"{100 * th['v_spread'][-1]:.2f} cm at the end",
        f"  largest sphere speed {th['c_vmax'].max():.3f} m/s = {th['c_vmax'].max() / UT:.2f} U_t "
        f"(one brass sphere: U_t = {UT:.3f} m/s); at the end {th['c_vmax'][-1]:.2e} m/s",
        f"  first sphere on the floor at t = {land:.3f} s; at the end {th['c_nfloor'][-1]:.0f} of 64 "
        f"within 2 dx of the floor",
        f"  impulses (impacts, and every step one per resting contact): {nimp[-1]:.0f} in all, at "
        f"most {rate.max():.0f} per second; largest overlap "
        f"{th['c_wet[10]'].max():.2e} of R*",
        (f"  fluid mass drift {th['f_fluid[1]'][-1]:.2e}; " if "f_fluid[1]" in th else "  ")
        + f"largest lattice Mach number {th['f_fluid[7]'].max():.3f}",
        "  against the paper's account:",
        f"  - expansion of the cluster: horizontal spread {100 * th['v_spread'][0]:.2f} cm at the "
        f"start, {100 * spread_land:.2f} cm when the first sphere lands "
        f"({spread_land / th['v_spread'][0]:.3f} x), largest {100 * th['v_spread'][k_spread]:.2f} cm "
        f"at t = {t[k_spread]:.3f} s (on the floor)",
        f"  - wakes: just before the landing the upper layer settles at {drafting:.3f} x the speed "
        f"of the lower one (the spheres behind draft in the wakes of those ahead)",
        "  - central spheres accelerate ahead: "
        + (f"before the landing, the 16 central spheres settle faster than the 48 outer ones "
           f"from t = {lead[0] * dt:.3f} s; largest lead "
           f"{np.max(falling[:, 2] - falling[:, 1]) / UT:.3f} U_t" if lead is not None
           else "not seen before the landing (the central spheres never settle faster)"),
        "  - others drawn into their wake: "
        + (f"the outer spheres move towards the axis (mean radial velocity "
           f"{inflow[k_in, 3] / UT:.3f} U_t at t = {inflow[k_in, 0] * dt:.3f} s)"
           if inflow[k_in, 3] < 0 else "not seen (the outer spheres only move outwards)"),
        f"  - swirls: largest horizontal sphere velocity {swirl_fall:.3f} U_t before the landing, "
        f"{per[:, 4].max() / UT:.2f} U_t in the whole run",
        breakup_line(dump, dt, land),
    ]
    text = "\n".join(line for line in lines if line)
    print(text)
    open(out_path("sediment64.txt"), "w").write(text + "\n")


def breakup_line(dump, dt, land):
    m = cluster_measures(dump)
    t_b, fall_b, fall_land = breakup(m, dt, land)
    before = m[:, 0] * dt < land if np.isfinite(land) else np.ones(len(m), bool)
    e_max = (m[before, 2] / m[0, 2]).max() if before.any() else np.nan
    k_max = m[before, 3].max() if before.any() else np.nan
    head = (f"  - break-up (s / s(0) >= {BREAKUP_EXPANSION} with K >= {BREAKUP_CIRCULATION}, "
            f"doc/scenes.md): ")
    if np.isfinite(t_b):
        return head + (f"at t = {t_b:.3f} s after a fall of {fall_b:.2f} initial widths "
                       f"(2 s(0) = {200 * m[0, 2]:.2f} cm)")
    return head + (f"not before the landing (fall {fall_land:.2f} initial widths; largest "
                   f"s / s(0) {e_max:.3f}, largest K {k_max:.2f} before it)")


def resolution(logs):
    runs = []
    for log in logs:
        th = read_thermo(log)
        res = read_log_value(log, "sphere diameters")
        w = walltime(log)
        if w is None:    # not run by run.sh: the loop time of its log
            with open(out_path(log)) as fp:
                loops = [l.split() for l in fp if l.startswith("Loop time of")]
            w = (int(loops[-1][5]), round(float(loops[-1][3]))) if loops else None
        runs.append((log, th, res, w))
    fine = runs[-1][1]
    lines = ["sediment64, first 0.2 s: differences from the finest run (" + runs[-1][0] + ")",
             "run                        d/dx  t (s)  mean height (cm)  diff (% of fall)  "
             "spread (cm)  diff (%)  largest speed (m/s)  diff (%)  wall time"]
    fall0 = fine["v_zmean"][0]
    for log, th, res, w in runs:
        for tt in (0.1, 0.2):
            z = np.interp(tt, th["v_t"], th["v_zmean"])
            zf = np.interp(tt, fine["v_t"], fine["v_zmean"])
            s = np.interp(tt, th["v_t"], th["v_spread"])
            sf = np.interp(tt, fine["v_t"], fine["v_spread"])
            v = np.interp(tt, th["v_t"], th["c_vmax"])
            vf = np.interp(tt, fine["v_t"], fine["c_vmax"])
            lines.append(
                f"{log:26s} {res if res else 0:5.0f}  {tt:4.2f}  {100 * z:16.3f}  "
                f"{100 * (z - zf) / (fall0 - zf):16.1f}  {100 * s:11.3f}  {100 * (s - sf) / sf:8.1f}"
                f"  {v:19.3f}  {100 * (v - vf) / vf:8.1f}  " + (f"{w[1]} s" if w else "-"))
    text = "\n".join(lines)
    print(text)
    open(out_path("sediment64_resolution.txt"), "w").write(text + "\n")


def measures(log, dump):
    th = read_thermo(log)
    dt = timestep(log)
    t = th["v_t"]
    land = t[np.argmax(th["c_nfloor"] > 0)] if (th["c_nfloor"] > 0).any() else np.nan
    m = cluster_measures(dump)
    print(f"first sphere within 2 dx of the floor at t = {land:.3f} s; initial width 2 s(0) = "
          f"{200 * m[0, 2]:.2f} cm")
    print("| t (s) | fall (initial widths) | s / s(0) | K = corr(r, w) | corr(r, u_r) |")
    print("|---|---|---|---|---|")
    for row in m[::3]:
        if np.isfinite(land) and row[0] * dt > land:
            break
        print(f"| {row[0] * dt:.3f} | {row[1] / (2 * m[0, 2]):.2f} | {row[2] / m[0, 2]:.3f} | "
              f"{row[3]:.2f} | {row[4]:.2f} |")
    print(breakup_line(dump, dt, land).strip())


def main():
    args = sys.argv[1:]
    if args and args[0] == "--measures":
        # names as given where they exist (a run outside run.sh's output directory)
        measures(*[os.path.abspath(a) if os.path.exists(a) else a for a in args[1:3]])
        return
    if args and args[0] == "--resolution":
        resolution(args[1:])
        return
    dump = "spheres.sediment64.dump"
    if "--dump" in args:
        k = args.index("--dump")
        dump = args[k + 1]
        del args[k:k + 2]
    main_run(args[0] if args else "log.sediment64", dump)


if __name__ == "__main__":
    main()
