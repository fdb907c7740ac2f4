#!/usr/bin/python3
"""The hard-sphere collision styles against LAMMPS's soft-sphere granular model on one bed
(issue 28, item 6, strong scaling).

Scene: 16,000 brass spheres (d = 12.7 mm, 8500 kg/m^3, SI units), a 40 x 40 x 10 array in the
staggered layering of bench/bed_profile.py (spacing 1.1 d within a layer, odd layers shifted by
half a spacing, each layer 0.1 d above the height at which it rests in the hollows of the one
below, a deterministic jitter of +-0.01 d), in a closed box (40.5 x 40.5 spacings wide), under
gravity 9.81, for 0.25 s: the array falls, lands and comes to rest. Two codes:

  wet/stereo   pair_style wet/stereo 1 10 (mu 1 Pa s, St_c 10), e_dry 0.97, f 0.2, and
               fix wall/wet/stereo on the six faces; dt 1e-4 s (2,500 steps)
  hooke        LAMMPS's pair_style gran/hooke/history (kn 1e6 N/m, kt 2/7 kn, e 0.1 from the
               normal damping of the pair's reduced mass, gamma_t gamma_n / 2, xmu 0.2,
               dampflag 1) and fix wall/gran hooke/history on the six faces; dt = t_c / 50 =
               6e-6 s (t_c = pi sqrt(m / kn), 41,667 steps)

Each on 1 and 2 ranks (processors * 1 1), --repeat alternated rounds (wet 1, hooke 1, wet 2,
hooke 2, ...); the best of the rounds is reported (LAMMPS's loop time). The bed at the end, from
a dump of the last step (for wet/stereo the drift velocities of compute wet/stereo/atom, what
the spheres move with in the next step, and the spins; for hooke the velocities): contacts (centres closer than
d + 1e-6 d, or a wall within 1e-6 d) still approaching faster than 1e-6 m/s, the largest
overlap per reduced radius R* (R / 2 for a pair, R for a wall), and the kinetic energy against
its peak (thermo every 0.005 s).

Targets of issue 28, printed PASS or FAIL: wall time of wet/stereo at most the anchor's on 1
and on 2 ranks; its speed-up on 2 ranks at least 1.7; for both codes at the end no contact
approaching, overlap below 1e-6 R*, kinetic energy below 1e-6 of its peak. On a 2-core machine
the timings are those of 1 and 2 busy cores: run nothing else meanwhile.

  bench/collision_strong.py [--lmp build/lmp] [--repeat 3] [--ranks 1 2] [--time 0.25]
                            [--nx 40] [--nz 10] [--keep DIR]

Measured (25 Dec 2026, build/lmp after the closed resting contacts, not to the end): the first
wet/stereo run on 1 rank was stopped after 4 minutes (the anchor's 1-rank run took 18.7 s in
issue 28). Its first 400 steps alone (thermo every 50): 5.6 ms per step in free fall, the layers
landing from step ~250, then 282 ms per step (17.6 us per sphere and step) at steps 350-400, the
resting solve's passes at their cap while the 16,000-sphere network forms.
"""
import argparse
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import bed_profile  # noqa: E402  (the constants of the staggered bed)

D, RHO, G = bed_profile.D, bed_profile.RHO, bed_profile.G
MASS = RHO * math.pi / 6 * D ** 3
KN = 1e6                                   # N/m
E_HOOKE = 0.1
DT_HOOKE = 6e-6                            # t_c / 50, t_c = pi sqrt(m / kn)
APPROACH_TOL = 1e-6                        # m/s
CONTACT_MARGIN = 1e-6                      # d


def hooke_damping():
    """gamma_n (1/s) of LAMMPS's Hooke model for a normal restitution E_HOOKE of two spheres:
    m* x'' + m* gamma_n x' + kn x = 0, m* = m / 2, e = exp(-pi zeta / sqrt(1 - zeta^2))"""
    m_eff = MASS / 2
    w0 = math.sqrt(KN / m_eff)
    a = -math.log(E_HOOKE) / math.pi
    zeta = a / math.sqrt(1 + a * a)
    return 2 * zeta * w0


def positions(nx, nz):
    rnd = random.Random(bed_profile.SEED)
    s, jit = bed_profile.SPACING, bed_profile.JITTER
    rest = math.sqrt(1.0 - 2.0 * (s / 2) ** 2)
    step_z, z0 = rest + 0.1, 0.55
    pos = []
    for k in range(nz):
        off = 0.5 * s * (k % 2)
        for j in range(nx):
            for i in range(nx):
                pos.append(((s / 2 + off + s * i + rnd.uniform(-jit, jit)) * D,
                            (s / 2 + off + s * j + rnd.uniform(-jit, jit)) * D,
                            (z0 + step_z * k + rnd.uniform(-jit, jit)) * D))
    width = (nx + 0.5) * s * D
    height = (z0 + step_z * (nz - 1) + 2.0) * D
    return pos, (width, width, height)


def lmp_input(code, box, time):
    dt = bed_profile.DT if code == "wet" else DT_HOOKE
    steps = int(round(time / dt))
    every = int(round(0.005 / dt))
    head = f"""units           si
atom_style      sphere
atom_modify     map array
boundary        f f f
comm_modify     vel yes
processors      * 1 1
read_data       bed.data
neighbor        0.002 bin
neigh_modify    every 1 delay 0 check yes
fix             integ all nve/sphere
fix             grav all gravity {G} vector 0 0 -1
timestep        {dt!r}
"""
    if code == "wet":
        styles = f"""pair_style      wet/stereo {bed_profile.MU} {bed_profile.STC}
pair_coeff      1 1 {bed_profile.E_DRY} {bed_profile.FRICTION}
fix             walls all wall/wet/stereo {bed_profile.E_DRY} {bed_profile.FRICTION} xplane 0 {box[0]!r} yplane 0 {box[1]!r} zplane 0 {box[2]!r}
compute         wet all wet/stereo
compute         drift all wet/stereo/atom
variable        ked atom 0.5*mass*(c_drift[1]^2+c_drift[2]^2+c_drift[3]^2)
compute         ketr all reduce sum v_ked
compute         erot all erotate/sphere
variable        ke equal c_ketr+c_erot
thermo_style    custom step time v_ke c_wet[7] c_wet[9] cpu
dump            end all custom {steps} end.dump id radius x y z c_drift[1] c_drift[2] c_drift[3]
"""
    else:
        gn = hooke_damping()
        args = f"{KN!r} NULL {gn!r} NULL {bed_profile.FRICTION} 1"
        styles = f"""pair_style      gran/hooke/history {args}
pair_coeff      * *
fix             wx all wall/gran hooke/history {args} xplane 0 {box[0]!r}
fix             wy all wall/gran hooke/history {args} yplane 0 {box[1]!r}
fix             wz all wall/gran hooke/history {args} zplane 0 {box[2]!r}
compute         erot all erotate/sphere
compute         etr all ke
variable        ke equal c_etr+c_erot
thermo_style    custom step time v_ke cpu
dump            end all custom {steps} end.dump id radius x y z vx vy vz
"""
    return head + styles + f"""dump_modify     end sort id format float %.17g
thermo          {every}
run             {steps}
"""


def run(work, lmp, code, ranks, box, time):
    path = os.path.join(work, f"in.{code}")
    with open(path, "w") as fp:
        fp.write(lmp_input(code, box, time))
    log = os.path.join(work, f"log.{code}.{ranks}")
    cmd = ["mpirun", "-np", str(ranks)] + (["--allow-run-as-root"] if os.geteuid() == 0 else []) + \
        [lmp, "-in", path, "-log", log, "-screen", "none"]
    proc = subprocess.run(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if proc.returncode != 0:
        sys.exit(f"{code} on {ranks} ranks failed:\n{proc.stdout.decode(errors='replace')[-3000:]}")
    text = open(log).read()
    loop = float(re.search(r"Loop time of ([0-9.eE+-]+)", text).group(1))
    rows = []
    inside = False
    for line in text.splitlines():
        w = line.split()
        if w and w[0] == "Step":
            inside = True
            cols = w
            continue
        if inside:
            if line.startswith("Loop time"):
                break
            try:
                rows.append([float(x) for x in w])
            except ValueError:
                pass
    table = np.array(rows)
    ke = table[:, cols.index("v_ke")]
    return loop, ke


def bed_state(work, box):
    """(contacts approaching faster than APPROACH_TOL, largest overlap per R*) of end.dump"""
    with open(os.path.join(work, "end.dump")) as fp:
        lines = fp.read().splitlines()
    k = max(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    a = np.array([[float(x) for x in l.split()] for l in lines[k + 1:]])
    r, x, v = a[:, 1], a[:, 2:5], a[:, 5:8]
    reach = 2 * r.max() * (1 + CONTACT_MARGIN)
    cell = np.floor(x / reach).astype(int)
    cells = {}
    for i, c in enumerate(map(tuple, cell)):
        cells.setdefault(c, []).append(i)
    approaching, overlap = 0, 0.0
    offsets = [(i, j, k) for i in (-1, 0, 1) for j in (-1, 0, 1) for k in (-1, 0, 1)]
    for c, members in cells.items():
        for o in offsets:
            other = cells.get((c[0] + o[0], c[1] + o[1], c[2] + o[2]))
            if not other:
                continue
            for i in members:
                for j in other:
                    if j <= i:
                        continue
                    dvec = x[j] - x[i]
                    dist = math.sqrt(dvec @ dvec)
                    gap = dist - r[i] - r[j]
                    if gap > CONTACT_MARGIN * D:
                        continue
                    rstar = r[i] * r[j] / (r[i] + r[j])
                    overlap = max(overlap, -gap / rstar)
                    if (v[i] - v[j]) @ dvec / dist > APPROACH_TOL:
                        approaching += 1
    for d in range(3):
        for side, n in ((0.0, -1.0), (box[d], 1.0)):
            gap = (x[:, d] - r - side) if n < 0 else (side - x[:, d] - r)
            near = gap < CONTACT_MARGIN * D
            overlap = max(overlap, float((-gap[near] / r[near]).max(initial=0.0)))
            approaching += int((n * v[near, d] > APPROACH_TOL).sum())
    return approaching, overlap


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    p.add_argument("--time", type=float, default=0.25)
    p.add_argument("--nx", type=int, default=40)
    p.add_argument("--nz", type=int, default=10)
    p.add_argument("--keep", help="run directory to keep (default: a temporary one)")
    a = p.parse_args()
    work = a.keep or tempfile.mkdtemp(prefix="collision_strong.")
    os.makedirs(work, exist_ok=True)
    lmp = os.path.join(work, "lmp")
    shutil.copy(os.path.abspath(a.lmp), lmp)    # a rebuild meanwhile does not mix two binaries
    pos, box = positions(a.nx, a.nz)
    bed_profile.write_data(os.path.join(work, "bed.data"), pos, box)
    print(f"collision_strong: {len(pos)} brass spheres (d = {D} m), box {box[0]:.4f} x {box[1]:.4f}"
          f" x {box[2]:.4f} m, {a.time} s; {a.repeat} alternated rounds; load average at the start "
          f"{os.getloadavg()[0]:.2f}; {a.lmp}")
    print(f"  hooke: kn {KN:g} N/m, gamma_n {hooke_damping():.6g} 1/s (e {E_HOOKE}), dt {DT_HOOKE:g}"
          f" s; wet/stereo: dt {bed_profile.DT:g} s, e_dry {bed_profile.E_DRY}, f "
          f"{bed_profile.FRICTION}, mu {bed_profile.MU} Pa s, St_c {bed_profile.STC}")
    best, end = {}, {}
    for rnd in range(a.repeat):
        for P in a.ranks:
            for code in ("wet", "hooke"):
                loop, ke = run(work, lmp, code, P, box, a.time)
                best[(code, P)] = min(best.get((code, P), math.inf), loop)
                if rnd == 0:
                    n_app, ov = bed_state(work, box)
                    end[(code, P)] = (n_app, ov, ke[-1] / ke.max())
                print(f"  round {rnd + 1}: {code:5s} on {P} rank(s): {loop:.2f} s", flush=True)
    print("code   ranks  best wall (s)  speed-up  approaching at the end  overlap / R*  "
          "KE / peak KE")
    ok = True
    for code in ("wet", "hooke"):
        for P in a.ranks:
            n_app, ov, ke = end[(code, P)]
            su = best[(code, a.ranks[0])] / best[(code, P)]
            print(f"{code:5s}  {P:5d}  {best[(code, P)]:13.2f}  {su:8.2f}  {n_app:22d}  {ov:12.3g}  "
                  f"{ke:12.3g}")
            good = n_app == 0 and ov < 1e-6 and ke < 1e-6
            print(f"  {'PASS' if good else 'FAIL'} {code} on {P}: the bed at rest (no approach, "
                  f"overlap < 1e-6 R*, KE < 1e-6 of its peak)")
            ok = ok and good
    for P in a.ranks:
        good = best[("wet", P)] <= best[("hooke", P)]
        print(f"  {'PASS' if good else 'FAIL'} wet/stereo on {P} rank(s) {best[('wet', P)]:.2f} s, "
              f"the anchor {best[('hooke', P)]:.2f} s: at most the anchor's")
        ok = ok and good
    if 2 in a.ranks and 1 in a.ranks:
        su = best[("wet", 1)] / best[("wet", 2)]
        print(f"  {'PASS' if su >= 1.7 else 'FAIL'} wet/stereo speed-up on 2 ranks {su:.2f} "
              f"(target 1.7; the anchor's {best[('hooke', 1)] / best[('hooke', 2)]:.2f})")
        ok = ok and su >= 1.7
    if not a.keep:
        shutil.rmtree(work)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
