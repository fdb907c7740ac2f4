#!/usr/bin/python3
"""Wet collisions inside the resolved fluid, measured as experiments measure them.

A sphere sent at a wall (in.wet_rebound_wall), or two equal spheres sent at each other
(in.wet_rebound_pair), through fluid at rest, lattice units. For each run:
  St      Stokes number (Eq. 4 for the wall, Eq. 3 with m* = m/2, R* = R/2 for the pair) of the
          normal approach velocity V_a at a gap of d/2 (Joseph et al. 2001, Gondret et al. 2002:
          the velocity before the film slows the sphere)
  loss    1 - V_h / V_a, the speed lost by the resolved approach between the gap d/2 and the
          hand-off (the step before the impulse), V_h the speed there
  brenner the loss of the same approach under the Stokes resistance of Brenner (1961) for a sphere
          and a plane, or for two equal spheres (Brenner's free-surface series, equal to Jeffrey
          1982 / Cooley & O'Neill 1969 at small gaps), F = 6 pi mu a V lambda(h), with the sphere's
          mass plus half the displaced fluid's
  +held   the same plus the far-field drag beyond Stokes the held sphere had before its release
          (finite Re and the box), scaled with the speed as in Schiller-Naumann
  +free   the same with the far-field excess that reproduces the free sphere's own slowing from
          1.4 d to d/2 (the held drag rings with the box's sound waves; the speed integrates them)
  e_3     mean rebound speed over the first 3 lattice steps after the impulse / V_a: what the
          impulse and the fluid's impulsive flow give before the history force acts
  e_eff   mean normal speed over the first 0.05 d of rise after contact / V_a
  e_law   e(St) of the law (Eq. 2 or Legendre et al. 2006)
  e_hist  e_eff of a sphere that leaves at e_law V_a and then feels only the Basset history force
          of its velocity change (what the definition of e_eff takes away by physics)
and plots e_eff against the law curves (wet_rebound.png) and gap and speed around contact for one
case (wet_rebound_trajectory.png).
  wet_rebound.py [--lmp LMP] [--np N] [--out DIR] [--set quick|full|test|reynolds] [--case NAME ...]
                 [--flow potential|rigid|forced] [--reuse] [--retraction 0.3|R|calibrated]
The test set (ctest examples.wet_rebound) checks |e_eff/e_law - 1| <= 0.10 (the
measured ratios of these cases are 0.94-0.97), the wall's approach loss within 20 % of Brenner +
far field (measured 4-7 %), and below St_c no rebound with the gap held at 1 dx.
"""
import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
E_DRY, ST_C, K_LEGENDRE, V0 = 0.97, 10.0, 35.0, 0.05
# tolerances of the test set: 10 % on e and 20 % on the approach loss
E_TOLERANCE, LOSS_TOLERANCE = 0.10, 0.20


def case(geom, d, ratio, st, law="linear"):
    """a run whose approach Stokes number is about st (set by the viscosity, with the approach
    speed at d/2 guessed as 0.8 V0)"""
    factor = 1.0 if geom == "wall" else 2.0
    nu = factor * ratio * 0.8 * V0 * d / (9.0 * st)
    name = f"{geom}_d{d:g}_r{ratio:g}_st{st:g}" + ("" if law == "linear" else "_" + law[:3])
    return dict(name=name, geom=geom, d=d, ratio=ratio, nu=nu, law=law, st=st)


SETS = {
    # St 15 (near St_c) and density ratio 2 are where the fluid took the law's rebound a second
    # time before the rebound window (e_eff / e 0.73 and 0.87)
    "test": [case("wall", 12, 8, 30), case("wall", 12, 8, 120), case("pair", 12, 8, 60),
             case("wall", 12, 8, 5), case("wall", 12, 8, 15), case("wall", 12, 2, 60)],
    "quick": [case("wall", 12, 8, s) for s in (5, 15, 30, 60, 120, 250, 500)] +
             [case("wall", 12, 2, s) for s in (15, 60)] +
             [case("wall", d, 8, 60) for d in (8, 16)] +
             [case("pair", 12, 8, s) for s in (15, 60, 250)] +
             [case("wall", 12, 8, s, "exponential") for s in (30, 120)],
}
# the approach at a fixed St with the sphere's Reynolds number falling as the density ratio grows
# (Re = 9 St / ratio for the wall, 2.25 St / ratio for each sphere of a pair, with its own speed
# V_a / 2): where Brenner's and Jeffrey's Stokes resistances become the physics of the approach
SETS["reynolds"] = [case(g, 12, r, 60) for g in ("pair", "wall") for r in (8, 20, 40)] + \
    [case("pair", d, 40, 60) for d in (8, 16)]
SETS["full"] = SETS["quick"] + \
    [case("wall", 12, 5, s) for s in (20, 100)] + [case("wall", 12, 10, 1000)] + \
    [case("wall", d, 8, s) for d in (8, 16) for s in (20, 200)] + \
    [case("pair", d, 8, 60) for d in (8, 16)] + [case("pair", 12, 2, 60)] + \
    [case("pair", 12, 8, s, "exponential") for s in (60,)]


def law(name, st):
    if name == "exponential":
        return E_DRY * math.exp(-K_LEGENDRE / st)
    return E_DRY * (1.0 - ST_C / st) if st > ST_C else 0.0


def lam_wall(eps):
    """Brenner (1961): sphere approaching a plane wall, gap eps = h/a"""
    return _brenner(1.0 + eps, free=False)


def lam_pair(eps):
    """two equal spheres approaching each other at equal speeds, total gap eps = h/a: Brenner's
    free-surface series at the half gap (1/(2 eps) - (9/20) ln eps + 1.346 at small eps)"""
    return _brenner(1.0 + 0.5 * eps, free=True)


def _brenner(l_over_a, free):
    al = math.acosh(l_over_a)
    total = 0.0
    for n in range(1, int(min(2000, 40 + 80 / al))):
        if (2 * n + 1) * al > 600:
            break
        k = n * (n + 1) / ((2 * n - 1) * (2 * n + 3))
        sh = math.sinh
        if free:
            t = (4 * math.cosh((n + 0.5) * al) ** 2 + (2 * n + 1) ** 2 * sh(al) ** 2) / \
                (2 * sh((2 * n + 1) * al) - (2 * n + 1) * sh(2 * al)) - 1
        else:
            t = (2 * sh((2 * n + 1) * al) + (2 * n + 1) * sh(2 * al)) / \
                (4 * sh((n + 0.5) * al) ** 2 - (2 * n + 1) ** 2 * sh(al) ** 2) - 1
        total += k * t
    return 4.0 / 3.0 * math.sinh(al) * total


def model_speed(c, h_from, h_to, v_from, excess):
    """normal (relative, for a pair) speed at the gap h_to of a sphere that had v_from at h_from,
    under F = 6 pi mu a V (lambda(h) + excess (V / V0_each)^0.687) with the sphere's mass plus
    half the displaced fluid's (the far-field excess scaled with the speed like Schiller-Naumann's
    0.15 Re^0.687), integrated in the gap"""
    a, nu, d = 0.5 * c["d"], c["nu"], c["d"]
    m_eff = (c["ratio"] + 0.5) * math.pi / 6.0 * d ** 3
    pair = c["geom"] == "pair"
    lam = lam_pair if pair else lam_wall
    held = 0.5 * V0 if pair else V0    # speed of one sphere while held
    steps = 4000
    dh = (h_from - h_to) / steps
    v = v_from
    for k in range(steps):
        h = h_from - (k + 0.5) * dh
        each = 0.5 * v if pair else v    # speed of one sphere
        x = excess * (max(each, 0.0) / held) ** 0.687
        # wall: m dv/dt = -F, dh = -v dt; pair: each sphere m dV/dt = -F, dh = -2V dt, v = 2V
        v -= 6 * math.pi * nu * a * (lam(h / a) + x) / m_eff * dh
    return v


def far_field_excess(c, gap, speed):
    """the drag beyond Brenner's Stokes resistance, F / (6 pi mu a V) - lambda(h), that the free
    sphere had on its way from 1.4 d to d/2 (after its release at 1.5 d, before the film): the
    constant (at the held speed) that makes model_speed give the speed measured at d/2. The held
    sphere's drag, the earlier estimate, rings with the sound waves of the closed box (0.3 to 3.3
    times the Stokes drag between samples for the pair); the speed integrates them away."""
    d = c["d"]
    k0 = next(k for k in range(len(gap) - 1) if gap[k + 1] <= 1.4 * d)
    k1 = next(k for k in range(len(gap) - 1) if gap[k + 1] <= 0.5 * d)
    h0, v0, h1, v1 = gap[k0], speed[k0], gap[k1], speed[k1]
    lo, hi = -1.0, 200.0
    if model_speed(c, h0, h1, v0, lo) < v1:
        return lo
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if model_speed(c, h0, h1, v0, mid) > v1:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def held_excess(c, rows):
    """the drag beyond Brenner's resistance, F / (6 pi mu a V) - lambda(h), of the held sphere,
    averaged over the last third of the held phase (the start launches sound waves that ring
    between the walls: for the pair it swings between 0.3 and 3.3 times the Stokes drag)"""
    d, a = c["d"], 0.5 * c["d"]
    release = int(round(3 * d / V0))    # the step the sphere is let go
    held = 0.5 * V0 if c["geom"] == "pair" else V0
    lam = lam_pair if c["geom"] == "pair" else lam_wall
    window = [r for r in rows if 2 * release / 3 <= r[0] <= release]
    return sum(abs(r[3]) / (6 * math.pi * c["nu"] * a * held) - lam(r[1] / a)
               for r in window) / len(window)


def model_loss(c, h_hand, excess):
    """speed lost from gap d/2 to h_hand per unit of the approach speed, under Brenner's Stokes
    resistance plus a far-field excess (0: Stokes alone)"""
    v = model_speed(c, 0.5 * c["d"], h_hand, c["v_a"], excess)
    return 1.0 - v / c["v_a"]


def history_estimate(c, e, v_a):
    """e_eff if the sphere left at e V_a and then only felt the Basset history force of its
    impulsive velocity change (1 + e) V_a, F = 6 a^2 sqrt(pi rho mu) dV / sqrt(t) (unbounded
    fluid; the speed lost by t is (9 / (ratio + 1/2)) sqrt(nu t / (pi a^2)) dV): the mean speed
    over the first 0.05 d of rise / V_a. A pair: each sphere, relative speeds."""
    a, nu, d = 0.5 * c["d"], c["nu"], c["d"]
    k = 9.0 / (c["ratio"] + 0.5) * math.sqrt(nu / (math.pi * a * a)) * (1.0 + e) * v_a
    rise, t, dt = 0.0, 0.0, 0.05
    while rise < 0.05 * d:
        v = e * v_a - k * math.sqrt(t + 0.5 * dt)
        if v <= 0.0:
            return 0.0
        rise += v * dt
        t += dt
    return 0.05 * d / t / v_a


def run(lmp, np_, c, work, flow, reuse=False):
    """the thermo rows (step, gap, impacts, hydrodynamic force) of one case, also kept in
    work/NAME.FLOW.json for --reuse"""
    cache = os.path.join(work, f"{c['name']}.{flow}.json")
    if reuse and os.path.exists(cache):
        with open(cache) as f:
            return json.load(f)
    rows = _run(lmp, np_, c, work, flow)
    with open(cache, "w") as f:
        json.dump(rows, f)
    return rows


def _run(lmp, np_, c, work, flow):
    cmd = ["mpirun", "-np", str(np_)]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    if np_ > 2:
        cmd.append("--oversubscribe")
    # steps after the release: the approach from 1.5 d at 0.6 V0 and a rise of 0.1 d at 0.05 V0
    steps = int(1.5 * c["d"] / (0.6 * V0) + 0.1 * c["d"] / (0.05 * V0))
    cmd += [lmp, "-in", os.path.join(HERE, f"in.wet_rebound_{c['geom']}"), "-log", "none",
            "-var", "d", str(c["d"]), "-var", "ratio", str(c["ratio"]), "-var", "nu",
            repr(c["nu"]), "-var", "law", c["law"], "-var", "steps", str(steps), "-var", "flow",
            flow, "-var", "V0", str(V0)]
    for key, value in c.get("vars", {}).items():
        cmd += ["-var", key, str(value)]
    out = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(out.stdout[-3000:] + out.stderr[-2000:])
    rows, started = [], False
    for line in out.stdout.splitlines():
        parts = line.split()
        if parts[:1] == ["Step"]:
            started = True
            continue
        if started:
            try:
                row = [float(p) for p in parts]
            except ValueError:
                started = False
                continue
            if rows and row[0] == rows[-1][0]:    # the first line of the second run
                continue
            rows.append(row)
    return rows


def analyse(c, rows):
    d = c["d"]
    gap = [r[1] for r in rows]
    impacts = [r[2] for r in rows]
    speed = [gap[k] - gap[k + 1] for k in range(len(gap) - 1)]    # approach speed per step
    c["excess_free"] = far_field_excess(c, gap, speed)
    c["excess_held"] = held_excess(c, rows)
    # approach speed at a gap of d/2: the step that crosses it, interpolated between neighbours
    k = next(k for k in range(len(gap) - 1) if gap[k + 1] <= 0.5 * d)
    v_a = speed[k]
    c["v_a"] = v_a
    factor = 1.0 if c["geom"] == "wall" else 2.0
    st = factor * c["ratio"] * v_a * d / (9.0 * c["nu"])
    events = [k for k in range(1, len(rows)) if impacts[k] > impacts[k - 1]]
    res = dict(name=c["name"], St=st, v_a=v_a, e_law=law(c["law"], st))
    if not events:
        res.update(loss=float("nan"), e_eff=float("nan"))
        return res
    ev = events[0]
    v_h = speed[ev - 1]    # the step before the impulse (the impulse acts at the end of step ev)
    h_hand = gap[ev]
    res["loss"] = 1.0 - v_h / v_a
    res["brenner"] = model_loss(c, h_hand, 0.0)
    res["brenner_sn"] = model_loss(c, h_hand, c["excess_held"])
    res["brenner_free"] = model_loss(c, h_hand, c["excess_free"])
    # the rebound the fluid leaves in the first 3 steps (what the impulse and the fluid's
    # impulsive flow give together, before the history force and the film act)
    res["e_3"] = (gap[ev + 3] - gap[ev]) / 3.0 / v_a
    res["e_hist"] = history_estimate(c, res["e_law"], v_a) if res["e_law"] > 0 else 0.0
    res["h_hand"] = h_hand
    # rise: from the smallest gap after the impact until the gap is 0.05 d larger
    k_min = min(range(ev, len(gap)), key=lambda k: gap[k])
    target = gap[k_min] + 0.05 * d
    cross = next((k for k in range(k_min, len(gap)) if gap[k] >= target), None)
    if cross is None:
        res["e_eff"] = 0.0
        res["gap_end"] = gap[-1]
        res["gap_min"] = gap[k_min]
    else:
        t = cross - 1 + (target - gap[cross - 1]) / (gap[cross] - gap[cross - 1])
        res["e_eff"] = 0.05 * d / (t - k_min) / v_a
    res["rows"] = rows
    res["event"] = ev
    return res


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", default=os.path.join(HERE, "..", "..", "build", "lmp"))
    parser.add_argument("--np", type=int, default=2)
    parser.add_argument("--out", default=os.path.join(HERE, "output"))
    parser.add_argument("--set", default="quick", choices=sorted(SETS))
    parser.add_argument("--case", nargs="*", help="only these case names")
    parser.add_argument("--flow", default="potential", choices=["potential", "rigid", "forced"])
    parser.add_argument("--no-plot", action="store_true")
    parser.add_argument("--rst", help="also write the table as an RST list-table to this file")
    parser.add_argument("--reuse", action="store_true",
                        help="analyse the rows kept in --out by an earlier run instead of running")
    parser.add_argument("--retraction", default="0.3",
                        help="fix lb/ibm's retraction (a number of dx, or calibrated)")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    cases = [c for c in SETS[args.set] if not args.case or c["name"] in args.case]
    if args.retraction != "0.3":
        for c in cases:
            c["vars"] = dict(c.get("vars", {}), rd=args.retraction)
            c["name"] += "_cal" if args.retraction == "calibrated" else f"_rd{args.retraction}"
    print(f"impulse_flow {args.flow}, {args.np} rank(s); loss and model losses from gap d/2 to "
          "the hand-off")
    print(f"{'case':<24} {'nu':>8} {'St':>7} {'Re':>5} {'h_hand':>6} {'loss':>6} {'brenner':>7} "
          f"{'+held':>6} {'+free':>6} {'e_3':>6} {'e_eff':>6} {'e_law':>6} {'ratio':>6} {'e_hist':>6}")
    results = []
    failures = []
    for c in cases:
        r = analyse(c, run(os.path.abspath(args.lmp), args.np, c, args.out, args.flow,
                           args.reuse))
        results.append((c, r))
        ratio = r["e_eff"] / r["e_law"] if r["e_law"] > 0 else float("nan")
        each = 0.5 * r["v_a"] if c["geom"] == "pair" else r["v_a"]    # one sphere's speed
        print(f"{c['name']:<24} {c['nu']:8.5f} {r['St']:7.1f} {each * c['d'] / c['nu']:5.0f} "
              f"{r.get('h_hand', float('nan')):6.3f} "
              f"{r['loss']:6.3f} {r.get('brenner', float('nan')):7.3f} "
              f"{r.get('brenner_sn', float('nan')):6.3f} {r.get('brenner_free', float('nan')):6.3f} "
              f"{r.get('e_3', float('nan')):6.3f} "
              f"{r['e_eff']:6.3f} {r['e_law']:6.3f} "
              f"{ratio:6.3f} {r.get('e_hist', float('nan')):6.3f}" + (f"  no rebound: smallest gap {r['gap_min']:.3f}, last "
                                 f"{r['gap_end']:.3f} dx" if "gap_end" in r else ""),
              flush=True)
        if args.set == "test":
            if r["e_law"] > 0 and not abs(ratio - 1.0) <= E_TOLERANCE:
                failures.append(f"{c['name']}: e_eff/e_law = {ratio:.3f}")
            if r["e_law"] == 0 and not (r["e_eff"] == 0 or math.isnan(r["e_eff"])):
                failures.append(f"{c['name']}: a rebound ({r['e_eff']:.3f}) below St_c")
            if "gap_min" in r and not (r["gap_min"] > 0.9 and abs(r["gap_end"] - 1.0) < 0.05):
                failures.append(f"{c['name']}: at rest below St_c the gap must stay ~1 dx "
                                f"(smallest {r['gap_min']:.3f}, last {r['gap_end']:.3f})")
            # the approach loss against Brenner + far field, at density ratio 8 (at ratio 2 the
            # model's far-field term, from the held sphere's drag at Re ~ 300, is not reliable:
            # see the doc's table)
            model = r.get("brenner_sn", float("nan"))
            if c["geom"] == "wall" and r["e_law"] > 0 and c["ratio"] == 8 and \
                    not abs(r["loss"] / model - 1.0) <= LOSS_TOLERANCE:
                failures.append(f"{c['name']}: approach loss {r['loss']:.4f}, Brenner + far "
                                f"{model:.4f}")
    if not args.no_plot:
        plot(results, args.out)
    if args.rst:
        write_rst(results, args.rst)
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        sys.exit(1)
    if args.set == "test":
        print(f"all within {E_TOLERANCE:.0%} of e(St) and {LOSS_TOLERANCE:.0%} of the approach "
              "loss")


def write_rst(results, path):
    cols = ["case", "St", "Re", "loss", "Brenner", "+ held", "+ free", "e_3", "e_eff", "e(St)", "e_eff / e(St)",
            "Basset only"]
    lines = [".. list-table::", "   :header-rows: 1", ""]
    lines.append("   * - " + "\n     - ".join(cols))
    for c, r in results:
        nan = float("nan")
        ratio = r["e_eff"] / r["e_law"] if r["e_law"] > 0 else nan
        each = 0.5 * r["v_a"] if c["geom"] == "pair" else r["v_a"]
        vals = [c["name"], f"{r['St']:.1f}", f"{each * c['d'] / c['nu']:.0f}", f"{r['loss']:.3f}",
                f"{r.get('brenner', nan):.3f}", f"{r.get('brenner_sn', nan):.3f}",
                f"{r.get('brenner_free', nan):.3f}",
                f"{r.get('e_3', nan):.3f}", f"{r['e_eff']:.3f}", f"{r['e_law']:.3f}",
                f"{ratio:.3f}", f"{r.get('e_hist', nan):.3f}"]
        lines.append("   * - " + "\n     - ".join(v.replace("nan", "-") for v in vals))
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def plot(results, out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(6, 4.2))
    st = [10 ** (k / 50) for k in range(0, 151)]
    ax.plot(st, [law("linear", s) for s in st], "k-", lw=1, label="Eq. 2, St_c = 10")
    ax.plot(st, [law("exponential", s) for s in st], "k--", lw=1,
            label="Legendre et al. 2006, exp(-35/St)")
    ax.axvline(ST_C, color="0.6", lw=0.8, ls=":", label="no rebound below St_c")
    styles = {("wall", "linear"): ("o", "C0", "wall, Eq. 2"),
              ("pair", "linear"): ("s", "C1", "sphere-sphere, Eq. 2"),
              ("wall", "exponential"): ("^", "C2", "wall, Legendre"),
              ("pair", "exponential"): ("v", "C3", "sphere-sphere, Legendre")}
    seen = set()
    for c, r in results:
        if math.isnan(r["e_eff"]):
            continue
        m, col, lab = styles[(c["geom"], c["law"])]
        ax.plot(r["St"], r["e_eff"], m, color=col, mfc="none" if c["ratio"] != 8 else col,
                label=None if lab in seen else lab)
        seen.add(lab)
        ax.plot(r["St"], r["e_3"], "x", color="0.3", ms=5,
                label=None if "e3" in seen else "first 3 steps after the impulse")
        seen.add("e3")
    ax.set_xscale("log")
    ax.set_xlabel("St of the approach velocity at a gap of d/2")
    ax.set_ylabel("e_eff = rebound over 0.05 d / approach at d/2")
    ax.set_title("wet rebound in the resolved fluid (filled: density ratio 8)", fontsize=9)
    ax.set_ylim(-0.02, 1.02)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "wet_rebound.png"), dpi=120)
    # trajectory of one case around contact
    pick = next((r for c, r in results if "rows" in r and c["name"].startswith("wall_d12_r8_st60")),
                next((r for c, r in results if "rows" in r), None))
    if pick is None:
        return
    rows, ev = pick["rows"], pick["event"]
    lo, hi = max(0, ev - 150), min(len(rows) - 1, ev + 150)
    t = [rows[k][0] - rows[ev][0] for k in range(lo, hi)]
    gap = [rows[k][1] for k in range(lo, hi)]
    spd = [(rows[k][1] - rows[k + 1][1]) / pick["v_a"] for k in range(lo, hi)]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    a1.plot(t, gap, "C0-")
    a1.set_ylabel("gap (dx)")
    a1.set_title(f"{pick['name']}: St = {pick['St']:.0f}, e(St) = {pick['e_law']:.3f}", fontsize=9)
    a2.plot(t, spd, "C0-", label="approach speed / V_a (negative: rebound)")
    a2.axhline(-pick["e_law"], color="k", ls="--", lw=1, label="-e(St)")
    a2.set_xlabel("lattice steps from the impulse")
    a2.set_ylabel("speed / V_a")
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "wet_rebound_trajectory.png"), dpi=120)


if __name__ == "__main__":
    main()
