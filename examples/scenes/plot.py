#!/usr/bin/python3
"""Trajectories of the settling and the neutrally buoyant sphere (x-z plane, and z against time)
from the dumps of in.settling_neutral, as in the seed paper's Fig. 4; with the argument dkt, the
two spheres of in.dkt (drafting, kissing, tumbling: heights and vertical velocities, Fig. 6).
  plot.py [material ...]   (reads output/spheres.MATERIAL.dump)
  plot.py dkt              (reads output/spheres.dkt.dump, writes output/dkt.png)"""
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.environ.get("WETLB_OUTPUT_DIR", os.path.join(HERE, "output"))


def read_dump(path):
    """{timestep: array of rows (id type radius x y z vx vy vz ...)} of a LAMMPS custom dump"""
    frames, lines = {}, open(path).read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            rows = [list(map(float, lines[k + 9 + i].split())) for i in range(n)]
            frames[step] = np.array(rows)
            k += 9 + n
        else:
            k += 1
    return frames


# time steps of the inputs: a lattice Mach number of 0.09 at umax (in.settling_neutral: dx = 1 mm,
# umax by material; in.dkt: dx = d/8, umax = 0.2 m/s)
UMAX = {"pvc": 0.15, "teflon": 0.35, "steel": 1.2, "brass": 1.3}


def timestep(dx, umax):
    return 0.09 / np.sqrt(3) * dx / umax


def plot_dkt():
    frames = read_dump(os.path.join(OUT, "spheres.dkt.dump"))
    steps = sorted(frames)
    tdt = timestep(0.0127 / 8, 0.2)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.5))
    for k, label in ((0, "sphere 1 (lower at start)"), (1, "sphere 2 (upper)")):
        s = np.array([frames[t][k] for t in steps])
        ax.plot(100 * s[:, 3], 100 * s[:, 5], label=label)
        bx.plot(np.array(steps) * tdt, -100 * s[:, 8], label=label)
    ax.set_xlim(0, 5.08)
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("z (cm)")
    ax.set_title("drafting, kissing, tumbling: trajectories")
    ax.legend(fontsize=7)
    bx.set_xlabel("t (s)")
    bx.set_ylabel("settling velocity (cm/s)")
    bx.set_title("vertical velocities")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "dkt.png"), dpi=120)
    # in.dkt's defaults: d = 1.27 cm = 8 dx, lattice Mach 0.09 at umax = 0.2 m/s
    d, dx = 0.0127, 0.0127 / 8
    dt = 0.09 / np.sqrt(3) * dx / 0.2
    a = np.array([frames[t][0] for t in steps])
    b = np.array([frames[t][1] for t in steps])
    gap = np.linalg.norm(a[:, 3:6] - b[:, 3:6], axis=1) - d
    kiss = next((steps[k] for k in range(len(steps)) if gap[k] < 2 * dx), None)
    land = [next((steps[k] for k in range(len(steps)) if s[k, 5] - 0.5 * d < 2 * dx), None)
            for s in (a, b)]
    print(f"dkt: largest settling speed {-100 * a[:, 8].min():.1f} (lower) and "
          f"{-100 * b[:, 8].min():.1f} cm/s (upper, drafting)")
    if kiss is not None:
        print(f"dkt: kiss (gap < 2 dx) at t = {kiss * dt:.2f} s")
    for name, t in zip(("lower", "upper"), land):
        if t is not None:
            print(f"dkt: {name} sphere within 2 dx of the bottom at t = {t * dt:.2f} s")


def main():
    if sys.argv[1:] == ["dkt"]:
        plot_dkt()
        return
    materials = sys.argv[1:] or ["pvc"]
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.5))
    for m in materials:
        frames = read_dump(os.path.join(OUT, f"spheres.{m}.dump"))
        steps = sorted(frames)
        s1 = np.array([frames[s][0] for s in steps])
        s2 = np.array([frames[s][1] for s in steps])
        line, = ax.plot(100 * s1[:, 3], 100 * s1[:, 5], label=f"{m}: settling")
        ax.plot(100 * s2[:, 3], 100 * s2[:, 5], "--", color=line.get_color(),
                label=f"{m}: neutrally buoyant")
        t = np.array(steps) * timestep(0.001, UMAX[m])
        bx.plot(t, 100 * s1[:, 5], color=line.get_color(), label=f"{m}: settling")
        bx.plot(t, 100 * s2[:, 5], "--", color=line.get_color())
    for r, (x, z) in ((0.635, (4.40, 5.00)), (1.27, (4.05, 2.50))):
        ax.add_patch(plt.Circle((x, z), r, fill=False, color="gray", lw=0.8))
    ax.set_xlim(0, 8.1)
    ax.set_ylim(0, 6.1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("z (cm)")
    ax.set_title("trajectories (circles: initial positions)")
    ax.legend(fontsize=7)
    bx.set_xlabel("t (s)")
    bx.set_ylabel("z (cm)")
    bx.set_title("height of the centres")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "settling_neutral.png"), dpi=120)


if __name__ == "__main__":
    main()
