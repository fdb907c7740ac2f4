#!/usr/bin/python3
"""compute lb/spectrum on the fluid of fix lb/ibm (inputs/in.lb_spectrum, lattice units):

  taylor_green  a decaying 2D Taylor-Green vortex u = U sin(kx) cos(ky), v = -U cos(kx) sin(ky),
                k = 2 pi / L, in a periodic 32 x 32 x 2 box (TRT, nu = 0.02, U = 0.02: Re = 32).
                Navier-Stokes: the nonlinear term is a pure gradient, so the vortex keeps its shape
                and its velocity decays as exp(-nu |K|^2 t), |K|^2 = 2 k^2: the kinetic energy as
                E(t) = E0 exp(-4 nu k^2 t), E0 = U^2 / 4 (the mean of (u^2 + v^2) / 2). Checked: the
                sum of the shells against E(t) over 1000 steps (E falls to 4.5 % of E0), the energy
                stays in shell 1 (the modes (+-1, +-1) at |K| = sqrt(2) dk), the sum of the shells
                is the fix's kinetic energy f_fluid[5] per unit mass, and no pile-up warning.
  noise         the same vortex with uniform random noise of 0.5 U on every component and node,
                BGK at nu = 0.002 (grid Re 10 for U = 0.02): the pile-up share is above 0.01 and
                the compute warns once (it is quiet on the smooth vortex, above).
  diverging     the smooth vortex at grid Re U dx / nu = 1e4 with BGK (tau = 0.50003): energy
                piles up at the grid scale until the fix stops (lattice Mach number above 0.3);
                the compute warns before that.
  ranks         the shear wave of fix lb/ibm (initial shear_wave) on 1 and 2 ranks: the gathered
                spectrum is the same to round-off, and at step 0 the wave's U^2 / 4 is in shell 1.

The initial fluid is written as a fix lb/ibm fluid state (read_fluid): post-collision populations
with the vortex's velocity, its pressure p = (U^2 / 4)(cos 2kx + cos 2ky), rho = 1 + 3 p, and the
first-order non-equilibrium part of its strain rate (without it the energy drops by 1.3 % in the
first 5 steps, an initial layer), A/B streaming, one rank.
  lb_spectrum.py --lmp build/lmp [taylor_green] [noise] [diverging] [ranks]
"""
import argparse
import math
import os
import re
import struct
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regress  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
INPUT = os.path.join(HERE, "inputs", "in.lb_spectrum")

N = 32           # nodes along x and y (2 along z)
U = 0.02         # lattice velocity of the vortex
NU = 0.02        # lattice viscosity of the smooth vortex
STEPS = 1000
EVERY = 100
# Largest relative difference of the sum of the shells from E0 exp(-4 nu k^2 t) over the run, by
# collision operator. Measured, 32 nodes a wavelength (k dx = 0.196), 1000 steps: BGK 1.4e-4, TRT
# (magic 3/16) 7.3e-3, growing linearly in time: the lattice's O((k dx)^2) viscosity error, 2.4e-3 of
# nu for TRT; the bounds leave a factor of about 2 (BGK) and 1.4 (TRT).
TG_TOLERANCE = {"bgk": 3e-4, "trt": 1e-2}
# Shells other than 1 may hold this share of the energy: measured 1e-7 (acoustic waves and the
# products of rho and u); bound 10x
TG_OTHER_SHELLS = 1e-6
# The fix's f_fluid[5] is sum 1/2 rho u^2 over nodes; the spectrum weighs every node alike: they
# differ by the density's variation; measured 3e-7 (BGK) and 4e-7 (TRT), bound 3e-6
FIX_AGREEMENT = 3e-6
WARNING = "WARNING: Compute lb/spectrum spec:"

D3Q19_C = np.array([[0, 0, 0], [1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1],
                    [0, 0, -1], [1, 1, 0], [-1, -1, 0], [1, -1, 0], [-1, 1, 0], [1, 0, 1],
                    [-1, 0, -1], [1, 0, -1], [-1, 0, 1], [0, 1, 1], [0, -1, -1], [0, 1, -1],
                    [0, -1, 1]], dtype=float)
D3Q19_W = np.array([1 / 3] + [1 / 18] * 6 + [1 / 36] * 12)


def write_state(path, nu, noise=0.0, seed=12, amplitude=U, nodes=N):
    """Fluid state file of fix lb/ibm (write_restart_file's layout; FILE.lb.fluid for fix ID fluid): a
    nodes x nodes x 2 lattice (also used by bench/stability_map.py)."""
    n = (nodes, nodes, 2)
    A = amplitude
    k = 2 * math.pi / nodes
    x = np.arange(n[0]) + 0.5
    y = np.arange(n[1]) + 0.5
    X, Y = np.meshgrid(x, y, indexing="xy")          # [j, i]
    u = A * np.sin(k * X) * np.cos(k * Y)
    v = -A * np.cos(k * X) * np.sin(k * Y)
    p = 0.25 * A * A * (np.cos(2 * k * X) + np.cos(2 * k * Y))
    vel = np.zeros((n[2], n[1], n[0], 3))            # [k, j, i, component]
    vel[:, :, :, 0] = u
    vel[:, :, :, 1] = v
    if noise > 0.0:
        rng = np.random.default_rng(seed)
        vel += noise * A * rng.uniform(-1.0, 1.0, vel.shape)
    rho = np.broadcast_to(1.0 + 3.0 * p, (n[2], n[1], n[0]))
    cu = np.einsum("kjid,qd->qkji", vel, D3Q19_C)
    uu = np.einsum("kjid,kjid->kji", vel, vel)
    feq = D3Q19_W[:, None, None, None] * rho * (1 + 3 * cu + 4.5 * cu * cu - 1.5 * uu)
    # post-collision populations: f* = f_eq + (1 - 1/tau) f_neq with the first-order
    # f_neq = -3 tau w rho c_a c_b d_a u_b of the (divergence-free) vortex
    grad = np.zeros((3, 3) + X.shape)               # d_a u_b
    grad[0, 0] = A * k * np.cos(k * X) * np.cos(k * Y)
    grad[1, 0] = -A * k * np.sin(k * X) * np.sin(k * Y)
    grad[0, 1] = A * k * np.sin(k * X) * np.sin(k * Y)
    grad[1, 1] = -A * k * np.cos(k * X) * np.cos(k * Y)
    ccg = np.einsum("qa,qb,abji->qji", D3Q19_C, D3Q19_C, grad)
    tau = 3 * nu + 0.5
    feq -= (3 * (tau - 1) * D3Q19_W[:, None, None] * ccg)[:, None, :, :] * rho
    with open(path, "wb") as fh:
        # the companion-file header of fix_lb_ibm_restart.cpp (layout version 3, 16 int64): magic
        # "WLBF", version, lattice, bytes per value, streaming (0: A/B), parity, force-field flag,
        # spheres, step, lattice steps, the initial mass (a double's bits), 3 unused
        mass = struct.unpack("q", struct.pack("d", float(rho.sum())))[0]
        fh.write(struct.pack("16q", 0x46424c57, 3, *n, 8, 0, 0, 0, 0, 0, 0, mass, 0, 0, 0))
        fh.write(feq.astype("<f8").tobytes())    # slot q of node (i, j, k) in global order


def read_spectra(path):
    """fix ave/time mode vector file: {step: array of rows (k, E, E/dk, modes)}."""
    spectra, step, rows, count = {}, None, [], 0
    for line in open(path):
        if line.startswith("#"):
            continue
        words = line.split()
        if len(words) == 2:
            step, count, rows = int(words[0]), int(words[1]), []
            spectra[step] = rows
        else:
            rows.append([float(w) for w in words[1:]])
    return {s: np.array(r) for s, r in spectra.items()}


def thermo(log):
    header, rows = regress.parse_thermo(log)[-1]
    return {name: np.array([r[i] for r in rows]) for i, name in enumerate(header)}


def run(np_, variables, may_fail=False):
    work = regress.tempfile.mkdtemp(prefix="wetlb-spectrum-")
    extra = []
    for name, value in variables.items():
        if name == "state" and value != "none":
            write_state(os.path.join(work, "tg.lb.fluid"), float(variables["nu"]), noise=value,
                        amplitude=float(variables.get("U", U)))
            value = "tg"
        extra += ["-var", name, str(value)]
    rc, log, screen = regress.run_lammps(args.lmp, INPUT, np_, work, extra)
    if rc != 0 and not may_fail:
        print(screen[-3000:])
        sys.exit(f"FAIL lb_spectrum: lmp failed ({variables}, {np_} ranks)")
    spectra = read_spectra(os.path.join(work, "spectrum.dat"))
    regress.shutil.rmtree(work, ignore_errors=True)
    return spectra, thermo(log), screen


def check(ok, what):
    print(("  ok    " if ok else "  FAIL  ") + what)
    return ok


def taylor_green(op):
    spectra, th, screen = run(1, {"state": 0.0, "nu": NU, "op": op, "steps": STEPS,
                                  "every": EVERY})
    k = 2 * math.pi / N
    e0 = U * U / 4
    worst_decay = worst_other = worst_fix = 0.0
    for step, s in sorted(spectra.items()):
        total = s[:, 1].sum()
        analytic = e0 * math.exp(-4 * NU * k * k * step)
        worst_decay = max(worst_decay, abs(total / analytic - 1))
        worst_other = max(worst_other, 1 - s[1, 1] / total)
        i = int(np.argmin(abs(th["Step"] - step)))
        per_mass = th["f_fluid[5]"][i] / (N * N * 2)     # rho_f = 1, one node per unit volume
        worst_fix = max(worst_fix, abs(total / per_mass - 1))
    print(f"  Taylor-Green, {op}: sum E_s vs E0 exp(-4 nu k^2 t): largest relative difference "
          f"{worst_decay:.3g}; outside shell 1: {worst_other:.3g}; vs f_fluid[5]: {worst_fix:.3g}; "
          f"E(t_end)/E0 = {spectra[STEPS][:, 1].sum() / e0:.4g}")
    ok = check(len(spectra) == STEPS // EVERY + 1, "a spectrum every 100 steps")
    ok &= check(worst_decay < TG_TOLERANCE[op],
                f"decay within {TG_TOLERANCE[op]} of the analytic one")
    ok &= check(worst_other < TG_OTHER_SHELLS, f"share outside shell 1 below {TG_OTHER_SHELLS}")
    ok &= check(worst_fix < FIX_AGREEMENT, f"sum of shells = f_fluid[5] per mass within "
                f"{FIX_AGREEMENT}")
    ok &= check(float(th["c_spec"].max()) < 1e-12, "pile-up share at round-off")
    ok &= check(WARNING not in screen, "no pile-up warning")
    s0 = spectra[0]
    ok &= check(abs(s0[1, 0] - 2 * math.pi / N) < 1e-14 and s0[1, 3] == 8
                and s0[:, 3].sum() == N * N * 2, "shell 1 at 2 pi / L with its 8 modes")
    return ok


def noise():
    spectra, th, screen = run(1, {"state": 0.5, "nu": 0.002, "op": "bgk", "steps": 200,
                                  "every": 50})
    share0 = float(th["c_spec"][0])
    s0 = spectra[0]
    direct = s0[-1, 1] / s0[1:, 1].sum()
    print(f"  noise: pile-up share at step 0 {share0:.3g} (from the array {direct:.3g}), "
          f"{screen.count(WARNING)} warning(s)")
    ok = check(share0 > 0.01, "pile-up share above the threshold 0.01")
    ok &= check(abs(share0 - direct) < 1e-12, "scalar = last shell / shells 1 .. S-1")
    ok &= check(screen.count(WARNING) == 1, "one warning while the share stays above")
    return ok


def diverging():
    """BGK at grid Re = U dx / nu = 1e4 (U = 0.1, nu = 1e-5, tau = 0.50003): the smooth vortex
    piles energy up at the grid scale until the fix stops at a lattice Mach number above 0.3; the
    compute must warn before that (measured, spectrum every 100 steps: share 2.6e-8 at step 500,
    1.6e-3 at 6000, the warning at 6200 with 0.011, the fix's ERROR at step 6565)."""
    spectra, th, screen = run(1, {"state": 0.0, "U": 0.1, "nu": 1e-5, "op": "bgk",
                                  "steps": 10000, "every": 100}, may_fail=True)
    warned = re.search(r"WARNING: Compute lb/spectrum spec: (\S+) .* at step (\d+)", screen)
    failed = re.search(r"ERROR: Fix lb/ibm: lattice Mach number .* at step (\d+)", screen)
    share = th["c_spec"]
    print(f"  diverging: share {share[0]:.3g} at step 0, {share[5]:.3g} at step 500; warning "
          f"{'at step ' + warned.group(2) + ' (share ' + warned.group(1) + ')' if warned else 'none'}"
          f"; fix stopped {'at step ' + failed.group(1) if failed else 'not'}")
    ok = check(share[0] < 1e-12 and share[5] < 1e-6, "smooth at the start")
    ok &= check(warned is not None and failed is not None
                and int(warned.group(2)) < int(failed.group(1)),
                "the pile-up warning comes before the divergence")
    return ok


def ranks():
    one, _, _ = run(1, {"steps": 200, "every": 100})
    two, _, _ = run(2, {"steps": 200, "every": 100})
    worst = max(float(abs(one[s][:, 1] - two[s][:, 1]).max()) for s in one)
    e = one[0][:, 1]
    print(f"  ranks: largest difference 1 vs 2 ranks {worst:.3g}; step 0 shell 1: {e[1]:.6g} "
          f"(U^2/4 = {U * U / 4:.6g})")
    ok = check(worst <= 1e-15 * e.sum(), "1 and 2 ranks: the same spectrum to round-off")
    ok &= check(abs(e[1] / (U * U / 4) - 1) < 1e-12 and e.sum() - e[1] < 1e-12 * e.sum(),
                "the shear wave's U^2 / 4 in shell 1")
    return ok


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", required=True)
    parser.add_argument("cases", nargs="*", help="taylor_green, noise, diverging, ranks (default: all)")
    args = parser.parse_args()
    passed = True
    for case in args.cases or ["taylor_green", "noise", "diverging", "ranks"]:
        if case == "taylor_green":
            passed &= taylor_green("bgk") & taylor_green("trt")
        elif case in ("noise", "diverging", "ranks"):
            passed &= {"noise": noise, "diverging": diverging, "ranks": ranks}[case]()
        else:
            sys.exit(f"lb_spectrum: unknown case {case}")
    sys.exit(0 if passed else "FAIL lb_spectrum")
