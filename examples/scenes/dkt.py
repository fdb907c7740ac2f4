#!/usr/bin/python3
"""Seed paper, Sec. 3.2, from the output of in.dkt (run.sh dkt): drafting, kissing and tumbling of
two PVC spheres: trajectories in the x-z plane and vertical velocities against time (as the
paper's Fig. 6, dkt.png), and the drafting speed, the kiss and the landing times (printed)."""
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from scene_tools import out_path, read_dump, timestep

D = 0.0127
DX = D / 8    # in.dkt's default resolution


def main():
    dt = timestep("log.dkt")
    frames = read_dump("spheres.dkt.dump")
    steps = sorted(frames)
    t = np.array(steps) * dt
    a = np.array([frames[s][0] for s in steps])
    b = np.array([frames[s][1] for s in steps])
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.5))
    for s, label in ((a, "sphere 1 (lower at start)"), (b, "sphere 2 (upper)")):
        ax.plot(100 * s[:, 3], 100 * s[:, 5], label=label)
        bx.plot(t, -100 * s[:, 8], label=label)
    ax.set_xlim(0, 5.08)
    ax.set_xlabel("x (cm)")
    ax.set_ylabel("z (cm)")
    ax.set_title("drafting, kissing, tumbling: trajectories")
    ax.legend(fontsize=7)
    bx.set_xlabel("t (s)")
    bx.set_ylabel("settling velocity (cm/s)")
    bx.set_title("vertical velocities")
    bx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_path("dkt.png"), dpi=120)
    gap = np.linalg.norm(a[:, 3:6] - b[:, 3:6], axis=1) - D
    kiss = next((t[k] for k in range(len(t)) if gap[k] < 2 * DX), None)
    land = [next((t[k] for k in range(len(t)) if s[k, 5] - 0.5 * D < 2 * DX), None) for s in (a, b)]
    lines = [f"dkt: largest settling speed {-100 * a[:, 8].min():.1f} (lower) and "
             f"{-100 * b[:, 8].min():.1f} cm/s (upper, drafting)"]
    if kiss is not None:
        lines.append(f"dkt: kiss (gap < 2 dx) at t = {kiss:.2f} s")
    for name, tl in zip(("lower", "upper"), land):
        if tl is not None:
            lines.append(f"dkt: {name} sphere within 2 dx of the bottom at t = {tl:.2f} s")
    print("\n".join(lines))
    open(out_path("dkt.txt"), "w").write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
