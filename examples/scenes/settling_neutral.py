#!/usr/bin/python3
"""Seed paper, Sec. 3.1, from the output of in.settling_neutral (run.sh settling): per material the
time in contact with the neutrally buoyant sphere, its displacement, the impacts and the largest
rebound at the bottom wall, which of the paper's statements hold (printed and written to
settling_neutral.txt), and a plot like the paper's Fig. 4 (settling_neutral.png).
  settling_neutral.py [material ...]      (default: pvc teflon steel brass, those with a log)"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from scene_tools import out_path, read_dump, read_log_value, read_thermo, timestep, walltime

DX = 0.001                 # in.settling_neutral's lattice spacing (m)
R1, R2 = 0.00635, 0.0127   # settling and neutrally buoyant radii (m)
START = {1: (0.0440, 0.0500), 2: (0.0405, 0.0250)}    # initial x, z (m)
RHO = {"pvc": 1410.0, "teflon": 2160.0, "steel": 7830.0, "brass": 8530.0}
STYLE = {"pvc": "-", "teflon": "--", "steel": "-.", "brass": ":"}    # as the paper's Fig. 4
CONTACT = 2 * DX           # "in contact": a surface gap below 2 dx


def intervals(mask, t):
    """(start, end) times of the runs of True in mask"""
    out, start = [], None
    for k, m in enumerate(mask):
        if m and start is None:
            start = t[k]
        if not m and start is not None:
            out.append((start, t[k]))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def analyse(m):
    log = f"log.settling_neutral.{m}"
    th = read_thermo(log)
    dt = timestep(log)
    t = th["v_t"]
    gap = th["v_gap"]
    floor = th["v_z1"] - R1
    res = {"material": m, "rho_p": RHO[m], "t": t, "th": th, "dt": dt}
    touching = intervals(gap < CONTACT, t)
    res["contacts"] = touching
    res["first_contact"] = touching[0][0] if touching else np.nan
    res["leave"] = touching[-1][1] if touching else np.nan
    res["contact_time"] = sum(b - a for a, b in touching)
    d2 = np.hypot(th["v_x2"] - th["v_x2"][0], th["v_z2"] - th["v_z2"][0])
    res["nb_disp_end"] = np.sqrt((th["v_x2"][-1] - th["v_x2"][0]) ** 2 +
                                 (th["v_y2"][-1] - th["v_y2"][0]) ** 2 +
                                 (th["v_z2"][-1] - th["v_z2"][0]) ** 2)
    res["nb_disp_max"] = d2.max()
    # impacts of the settling sphere, from the local dump: with the neutral sphere and the floor
    imp = read_dump(f"impacts.{m}.dump")
    steps = np.array(sorted(imp))
    rows = [(s, r) for s in steps for r in imp[s] if len(r)]
    floor_at = np.interp([s * dt for s, _ in rows], t, floor) if rows else []
    pair = [(s, r) for s, r in rows if r[0] == 1 and r[1] == 2]
    wall = [(s, r, z) for (s, r), z in zip(rows, floor_at)
            if r[0] == 1 and r[1] == 0 and z < 3 * DX]
    res["pair_impacts"] = len(pair)
    res["pair_St"] = max((r[2] for _, r in pair), default=np.nan)
    res["floor_impacts"] = len(wall)
    res["floor_rebounding"] = sum(1 for _, r, _ in wall if r[3] > 0)
    res["floor_St_first"] = wall[0][1][2] if wall else np.nan
    res["floor_e_first"] = wall[0][1][3] if wall else np.nan
    res["floor_first"] = wall[0][0] * dt if wall else np.nan
    if wall:
        # largest rise of the floor gap after a floor impact, before the next one
        times = [s * dt for s, _, _ in wall] + [t[-1] + 1]
        best = 0.0
        for a, b in zip(times[:-1], times[1:]):
            sel = (t >= a) & (t < b)
            if sel.any():
                best = max(best, floor[sel].max() - np.interp(a, t, floor))
        res["rebound"] = best
    else:
        res["rebound"] = np.nan
    res["end"] = t[-1]
    res["rest"] = bool(floor[-1] < 2 * DX and abs(th["v_vz1"][-1]) < 0.05)
    res["overlap"] = th["c_wet[10]"].max()
    res["wall"] = walltime(log)
    return res


def table(results):
    head = ("material  rho_p  first contact  left contact  in contact  NB displ. (end/max)  pair imp."
            "  pair St  floor imp. (rebounding)  first floor St, e  largest rebound  end    at rest"
            "  max overlap  wall time")
    lines = [head, " " * 10 + "kg/m3      s             s            s          mm"
             + " " * 46 + "mm" + " " * 15 + "s"]
    for r in results:
        w = f"{r['wall'][1]} s on {r['wall'][0]}" if r["wall"] else "-"
        lines.append(
            f"{r['material']:8s} {r['rho_p']:6.0f}  {r['first_contact']:8.3f}  {r['leave']:12.3f}"
            f"  {r['contact_time']:10.3f}   {1e3 * r['nb_disp_end']:7.2f} / {1e3 * r['nb_disp_max']:5.2f}"
            f"  {r['pair_impacts']:9d}  {r['pair_St']:8.1f}  {r['floor_impacts']:8d} ({r['floor_rebounding']})"
            f"  {r['floor_St_first']:14.1f}, {r['floor_e_first']:.2f}  {1e3 * r['rebound']:12.3f}"
            f"  {r['end']:6.3f}  {'yes' if r['rest'] else 'no':6s}  {r['overlap']:.1e}  {w}")
    return lines


def statements(results):
    """The paper's two statements of Sec. 3.1, checked on the runs"""
    out = []
    by = sorted(results, key=lambda r: r["rho_p"])
    if len(by) > 1:
        dur = [r["leave"] - r["first_contact"] for r in by]
        ok = all(a > b for a, b in zip(dur[:-1], dur[1:]))
        out.append("'The denser settling particles leave contact sooner': "
                   + ("holds" if ok else "does not hold") + " (first contact to leaving contact: "
                   + ", ".join(f"{r['material']} {d:.3f} s" for r, d in zip(by, dur)) + ")")
    brass = [r for r in results if r["material"] == "brass"]
    if brass:
        b = brass[0]
        bounce = b["floor_rebounding"] > 0 and b["rebound"] > CONTACT
        others = [r for r in results if r["material"] != "brass"]
        out.append("'The brass particle can be seen to bounce at the bottom wall': "
                   + ("holds" if bounce else "does not hold")
                   + f" (brass: {b['floor_rebounding']} rebounding floor impacts, largest rebound "
                   f"{1e3 * b['rebound']:.2f} mm = {b['rebound'] / DX:.1f} dx; "
                   + ", ".join(f"{r['material']} {1e3 * r['rebound']:.2f} mm" for r in others) + ")")
    return out


def plot(results):
    fig = plt.figure(figsize=(12, 7.5))
    ax = fig.add_axes([0.06, 0.08, 0.5, 0.86])
    bx = fig.add_axes([0.64, 0.58, 0.34, 0.36])
    cx = fig.add_axes([0.64, 0.08, 0.34, 0.38])
    for r in results:
        th, ls, m = r["th"], STYLE[r["material"]], r["material"]
        line, = ax.plot(100 * th["v_x1"], 100 * th["v_z1"], ls, lw=1.4, label=f"{m} (settling)")
        ax.plot(100 * th["v_x2"], 100 * th["v_z2"], ls, lw=0.8, color=line.get_color())
        bx.plot(1e3 * (th["v_x2"] - th["v_x2"][0]), 1e3 * (th["v_z2"] - th["v_z2"][0]), ls,
                color=line.get_color(), label=m)
        t0 = r["floor_first"] if np.isfinite(r["floor_first"]) else r["t"][-1]
        sel = r["t"] > t0 - 0.05
        cx.plot(r["t"][sel] - t0, 1e3 * (th["v_z1"][sel] - R1), ls, color=line.get_color(), label=m)
    for k, rad in ((1, R1), (2, R2)):
        x, z = START[k]
        ax.add_patch(plt.Circle((100 * x, 100 * z), 100 * rad, fill=False, color="gray", lw=0.8))
    ax.set_xlim(0, 8.1)
    ax.set_ylim(0, 6.1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("z (cm)")
    ax.set_title("Sec. 3.1: centre trajectories (thin: neutrally buoyant sphere; circles: start)")
    ax.legend(fontsize=8, loc="upper left")
    bx.plot(0, 0, "o", color="gray")
    bx.set_xlabel("x - x0 (mm)")
    bx.set_ylabel("z - z0 (mm)")
    bx.set_title("neutrally buoyant sphere (enlarged)")
    bx.set_aspect("equal", adjustable="datalim")
    bx.legend(fontsize=7)
    cx.axhline(DX, color="gray", lw=0.5)
    cx.set_xlabel("t - t(first floor impact) (s)")
    cx.set_ylabel("gap to the floor (mm)")
    cx.set_title("settling sphere at the bottom wall (line: 1 dx)")
    cx.set_ylim(0, 8)
    fig.savefig(out_path("settling_neutral.png"), dpi=110)


def main():
    materials = sys.argv[1:] or [m for m in ("pvc", "teflon", "steel", "brass")
                                 if os.path.exists(out_path(f"log.settling_neutral.{m}"))]
    results = [analyse(m) for m in materials]
    lines = table(results) + [""] + statements(results)
    text = "\n".join(lines)
    print(text)
    with open(out_path("settling_neutral.txt"), "w") as fp:
        fp.write(text + "\n")
    plot(results)


if __name__ == "__main__":
    main()
