#!/usr/bin/python3
"""Plot the collision examples against the closed forms of the seed paper and print the deviations.

  rebound.png: rebound ratio against Stokes number (Eq. 2 and the exponential law of Legendre 2006)
  oblique.png: tangential restitution and spin against impact angle (stick-slide, Eq. 27)
Run in the directory where in.rebound and in.oblique wrote their dumps.
"""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

E_DRY_REBOUND, ST_C = 0.97, 10.0
E_DRY_OBLIQUE, F_OBLIQUE = 0.9, 0.15
ST_AT_1MS = 2160.0 * 1.0 * 0.0127 / (9.0 * 0.05748)    # Eq. 4 with U_n = 1: Teflon at 1 m/s


def read_dump(path):
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    names = lines[k].split()[2:]
    data = np.array([[float(x) for x in line.split()] for line in lines[k + 1:]])
    return {name: data[:, i] for i, name in enumerate(names)}


def linear_law(st):
    return np.where(st > ST_C, 1.0 - ST_C / np.maximum(st, 1e-300), 0.0)


def exponential_law(st, k=35.0):
    return np.exp(-k / st)


def main():
    fig, ax = plt.subplots(figsize=(6, 4.2))
    st_curve = np.logspace(0, 4, 400)
    ax.semilogx(st_curve, linear_law(st_curve), "k-", lw=1, label="Eq. 2, $St_c$ = 10")
    ax.semilogx(st_curve, exponential_law(st_curve), "k--", lw=1, label="exp(-35/St), Legendre 2006")
    worst = 0.0
    for law, marker, closed in (("linear", "o", linear_law), ("exponential", "s", exponential_law)):
        try:
            d = read_dump(f"rebound.{law}.dump")
        except FileNotFoundError:
            continue
        ratio = d["v_e"] / E_DRY_REBOUND
        worst = max(worst, float(np.max(np.abs(ratio - closed(d["v_St"])))))
        ax.semilogx(d["v_St"], ratio, marker, mfc="none", label=f"LAMMPS, {law} law")
    ax.set_xlabel("Stokes number St (Eq. 3)")
    ax.set_ylabel("$e / e_{dry}$ = rebound ratio / 0.97")
    ax.set_title("Steel spheres normal to a wall in 80 % glycerine")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig("rebound.png", dpi=120)
    print(f"rebound: largest |e/e_dry - closed form| = {worst:.3g}")

    d = read_dump("oblique.dump")
    angle = d["v_angle"]
    theta = np.radians(angle)
    st = ST_AT_1MS * np.cos(theta)
    e = E_DRY_OBLIQUE * linear_law(st)
    tan_gamma = 2.0 * np.tan(theta) / (7.0 * (1.0 + e))    # Eq. 27 with S0 = sin, C0 = cos
    stick = F_OBLIQUE >= tan_gamma
    et_closed = np.where(stick, 5.0 / 7.0, 1.0 - F_OBLIQUE * (1.0 + e) / np.tan(theta))
    spin_closed = (1.0 - et_closed) * 2.5
    dev = max(float(np.max(np.abs(d["v_et"] - et_closed))), float(np.max(np.abs(d["v_spin"] - spin_closed))),
              float(np.max(np.abs(d["v_en"] - e))))
    fig, ax = plt.subplots(figsize=(6, 4.2))
    a = np.linspace(0.5, 89.5, 500)
    th = np.radians(a)
    ec = E_DRY_OBLIQUE * linear_law(ST_AT_1MS * np.cos(th))
    stc = F_OBLIQUE >= 2.0 * np.tan(th) / (7.0 * (1.0 + ec))
    etc = np.where(stc, 5.0 / 7.0, 1.0 - F_OBLIQUE * (1.0 + ec) / np.tan(th))
    ax.plot(a, etc, "k-", lw=1, label="closed form (Eqs. 32, 47)")
    ax.plot(a, np.where(stc, 5.0 / 7.0, (1 - etc) * 2.5), "k:", lw=1, label="R$\\omega$/$v_x$ closed form")
    ax.plot(a, ec, "k--", lw=1, label="normal restitution e(St cos$\\theta$)")
    ax.plot(angle, d["v_et"], "o", mfc="none", label="LAMMPS: $v_x'/v_x$")
    ax.plot(angle, d["v_spin"], "^", mfc="none", label="LAMMPS: R$\\omega_y'/v_x$")
    ax.plot(angle, d["v_en"], "s", mfc="none", ms=4, label="LAMMPS: $-v_z'/v_z$")
    crit = math.degrees(math.atan(3.5 * F_OBLIQUE * (1.0 + E_DRY_OBLIQUE * (1 - ST_C / ST_AT_1MS))))
    ax.axvline(crit, color="grey", lw=0.8)
    ax.text(crit + 1, 0.05, "stick | slide", color="grey", fontsize=8)
    ax.set_xlabel("impact angle from the normal (degrees)")
    ax.set_ylabel("restitution")
    ax.set_title(f"Teflon spheres at 1 m/s on a wall, f = {F_OBLIQUE}")
    ax.legend(loc="lower left", fontsize=7)
    ax.set_ylim(0, 1.05)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig("oblique.png", dpi=120)
    print(f"oblique: largest deviation from the closed forms = {dev:.3g}; "
          f"{int(stick.sum())} of {len(stick)} impacts stick (critical angle ~{crit:.1f} deg)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
