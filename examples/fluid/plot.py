#!/usr/bin/python3
"""Velocity profile of examples/fluid/in.channel read with VTK's reader (as ParaView does), against the
analytic Poiseuille profile u(z) = G z (H - z) / (2 mu) and its start-up (series solution). Writes
channel.png and prints the largest deviation from the start-up solution. With --check B it fails
if that deviation exceeds B times u_max (the test uses B = (dx/H)^2 = 6.25e-4, the order of the
scheme's error for 40 nodes across the channel).
"""
import glob
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "unittest",
                                "lammps"))
from vtk_io import read_fluid  # noqa: E402

RHO, MU, G, H, DT = 1208.0, 0.05748, 50.0, 0.02, 2e-4


def transient(z, t, terms=200):
    """start-up of plane Poiseuille flow from rest"""
    nu = MU / RHO
    u = G * z * (H - z) / (2 * MU)
    for n in range(1, 2 * terms, 2):
        k = n * math.pi / H
        u -= 4 * G * H**2 / (MU * (n * math.pi) ** 3) * np.sin(k * z) * math.exp(-nu * k * k * t)
    return u


def main():
    files = sorted(glob.glob("channel.*.pvti"), key=lambda f: int(f.split(".")[1]))
    fig, ax = plt.subplots(figsize=(6, 4.2))
    worst = 0.0
    for name in files:
        step = int(name.split(".")[1])
        nodes, origin, spacing, vel, _ = read_fluid(name)
        z = origin[2] + (np.arange(nodes[2]) + 0.5) * spacing[2]
        u = vel[:, :, :, 0].mean(axis=(1, 2))
        exact = transient(z, step * DT)
        worst = max(worst, float(np.max(np.abs(u - exact))) / (G * H * H / (8 * MU)))
        ax.plot(1e3 * u, 1e3 * z, "o", ms=3, mfc="none", label=f"t = {step * DT:.1f} s")
        zz = np.linspace(0, H, 200)
        ax.plot(1e3 * transient(zz, step * DT), 1e3 * zz, "k-", lw=0.8)
    ax.set_xlabel("u_x (mm/s)")
    ax.set_ylabel("z (mm)")
    ax.set_title("fix lb/ibm: start-up of Poiseuille flow (lines: series solution)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig("channel.png", dpi=120)
    print(f"largest deviation from the analytic start-up profile: {worst:.3g} of u_max")
    if "--check" in sys.argv:
        bound = float(sys.argv[sys.argv.index("--check") + 1])
        print("PASS" if worst <= bound else "FAIL", f"channel start-up (bound {bound:g})")
        return 0 if worst <= bound else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
