#!/usr/bin/python3
"""Where the contact solver's time goes in a resting bed (issue 28).

1000 brass spheres (d = 12.7 mm, 8500 kg/m^3, SI units) settle into a bed in a closed box on one
rank: pair_style wet/stereo (mu = 1 Pa s, St_c = 10), fix wall/wet/stereo, e_dry 0.97, f 0.2,
fix nve/sphere, gravity 9.81, dt = 1e-4 s, no fluid. The spheres start as a 10 x 10 x 10 array of
spacing 1.1 d within a layer, with a deterministic jitter of +-0.01 d (random.Random(28)); the box
is 10.5 x 10.5 spacings wide. Scenes (--scene):

  staggered (default)  odd layers shifted by half a spacing in x and y (the layering of
                       unittest/lammps/inputs/in.bed64), each layer 0.1 d above the height at
                       which it rests in the hollows of the one below: the spheres land (by some
                       1000 steps) and come to rest.
  cubic                the layers straight above each other, 1.1 d apart (box 10 x 10 spacings):
                       the array of issue 28 as first written; its columns topple. Measured
                       (24 Dec, build/lmp, --settle 6000 --settle-max 6000,
                       bench/results/bed_profile_cubic.txt): still moving after 6000 steps
                       (drift 0.13 m/s), no contact left approaching, largest overlap 7.1e-13
                       R*, 53 s. Before the shock-propagation pass took its levels in the order
                       of support (the same day), contacts stayed approaching after the 50
                       rounds from step ~1400 on and the overlap reached 3.5e-2 R* by step 6000.

Steps, each a separate LAMMPS process on 1 rank (copies of the binary are run, so that a rebuild
meanwhile does not mix two binaries):
  1. settle: thermo every 100 steps; at least --settle steps (2500), then until the largest drift
     speed (compute wet/stereo/atom, what the spheres move with in the next step) is below
     --rest-speed (1e-5 m/s), at most --settle-max steps; write_restart and a dump.
  2. resting runs from the restart file: --repeat times "run 100" with thermo 100 (LAMMPS's loop
     time and timing breakdown: the collision fix, WET_STEREO_COLLIDE, is under Modify), then a
     "run 100" with thermo 1 for the solver's counters (compute wet/stereo: impacts, passes,
     rounds, unresolved, overlap, shock-propagation passes) and the creep (compute displace/atom).
  3. contacts of the resting bed, from the dump: pairs and sphere-wall contacts closer than the
     near margin the fix resolves together (4 dt v_max, v_max = g dt for a bed at rest), i.e. the
     contact list of every solve; the gaps are printed in decades to show the cut is clean.
  4. with --perf: perf record (cpu-clock, dwarf call graphs) of a "run 200" from the restart file,
     only that run (perf --control fifo, enabled by the input's shell command), grouped by where in
     the solver the samples fall (below), with the top functions (self and children).
  5. the estimate of what a warm-started solve of an unchanging bed should cost.

Groups (the call chain of each sample, from the leaf up): the resting-contact solve, the
Gauss-Seidel impact passes and the support test are inlined into resolve_contacts, so its
addresses are split at call-site landmarks of its disassembly (objdump): up to the first operator
new after the first apply_impulse (the impact passes and count_active), from there to the first
operator new after the last apply_impulse (resting_contacts: set-up, warm start, projected
Gauss-Seidel sweeps, results), then the support test (union-find over all contacts) and the final
count. resolve()'s own code is split likewise at its calls of find_contacts, allgather and
resolve_contacts. The landmarks are printed.

  bed_profile.py [--lmp build/lmp] [--perf] [--scene staggered|cubic] [--settle 2500]
                 [--settle-max 8000] [--rest-speed 1e-5] [--repeat 3] [--perf-steps 200]
                 [--perf-freq 1000] [--keep DIR] [--reuse DIR] [--out FILE]

--keep DIR keeps the run directory (inputs, logs, restart, perf.data); --reuse DIR takes the
settled bed (bed.restart, log.settle) from such a directory instead of settling again.

Measured (24 Dec, build/lmp of 20:24, --perf, bench/results/bed_profile.txt; another user's jobs
on the second core, the process had 60-65 % of a CPU): landed by step 1000, no unresolved contact,
overlap below 3e-13 R*, but still creeping at 3.3e-5 m/s (largest drift speed) after 8000 steps.
Resting: 69 ms per step = 69 us per sphere and step wall (45 us of CPU time), all of it Modify,
58x issue 28's 1.2 us. Every step: 1 round, 201 passes = 1 impact pass + 200 resting sweeps (the
cap kRestingSweeps: the warm-started projected Gauss-Seidel never converges), 1 shock-propagation
pass; 3065 contacts (2765 sphere-sphere, 300 sphere-wall). perf (9375 samples): resting sweeps
85 %, shock propagation 5 %, building 2 %, packing/MPI 2 %, detection 1.5 %, applying 1.4 %,
support test 1 %, maps 0.7 %, impact passes 0.2 %. One contact evaluation in a sweep: 96 ns wall
(62 ns CPU); one sweep of the bed 0.3 ms, so a warm start that needs 1-2 sweeps would cost 1.3-1.6
us per sphere and step with detection, the excess being the 199 further sweeps (85 % of the step).
build-native/lmp: 65 ms per step at 66 % CPU, 5 % faster.
After the resting solve held nearly touching contacts closed (25 Dec; --perf --reuse of a bed
settled 3000 steps, bench/results/bed_profile_closed.txt, the process at 50 % of a core beside
other jobs): 1 resting sweep and no shock-propagation pass a step, 4.8 us per sphere and step
(2.4 us of CPU time); detection 28 %, building the network 20 %, applying the results 15 %,
the resting solve 14 %, packing and the gather 8 %.
"""
import argparse
import collections
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

D = 0.0127            # m
RHO = 8500.0          # kg/m^3
SPACING = 1.1         # in d, within a layer
JITTER = 0.01         # in d, each coordinate, uniform
SEED = 28
N_SIDE = 10
MU, STC = 1.0, 10.0
E_DRY, FRICTION = 0.97, 0.2
DT = 1e-4
G = 9.81
NEAR_MARGIN = 4.0     # kNearMargin of src/fix_wet_stereo_collide.cpp
ISSUE28_US = 1.2      # us per sphere and step, issue 28


def mpirun(np_=1):
    cmd = ["mpirun", "-np", str(np_)]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd


# ---------------------------------------------------------------------------------------------
# the scene

def scene(kind):
    """positions (m), box (Lx, Ly, Lz) (m)"""
    rnd = random.Random(SEED)
    pos = []
    if kind == "staggered":
        # height of a layer resting in the hollows of the one below (4 spheres SPACING d apart)
        rest = math.sqrt(1.0 - 2.0 * (SPACING / 2) ** 2)
        step_z = rest + 0.1
        z0 = 0.55
        width = (N_SIDE + 0.5) * SPACING
    else:
        step_z = SPACING
        z0 = SPACING / 2
        width = N_SIDE * SPACING
    for k in range(N_SIDE):
        off = 0.5 * SPACING * (k % 2) if kind == "staggered" else 0.0
        for j in range(N_SIDE):
            for i in range(N_SIDE):
                x = SPACING / 2 + off + SPACING * i + rnd.uniform(-JITTER, JITTER)
                y = SPACING / 2 + off + SPACING * j + rnd.uniform(-JITTER, JITTER)
                z = z0 + step_z * k + rnd.uniform(-JITTER, JITTER)
                pos.append((x * D, y * D, z * D))
    height = z0 + step_z * (N_SIDE - 1) + 2.0
    return pos, (width * D, width * D, height * D)


def write_data(path, pos, box):
    with open(path, "w") as fp:
        fp.write("brass spheres, bench/bed_profile.py\n\n%d atoms\n1 atom types\n\n" % len(pos))
        fp.write("0 %.17g xlo xhi\n0 %.17g ylo yhi\n0 %.17g zlo zhi\n\nAtoms # sphere\n\n" % box)
        for n, (x, y, z) in enumerate(pos, 1):
            fp.write("%d 1 %.17g %.17g %.17g %.17g %.17g\n" % (n, D, RHO, x, y, z))


def common_fixes(box):
    return f"""neighbor        0.002 bin
neigh_modify    every 1 delay 0 check yes
fix             walls all wall/wet/stereo {E_DRY} {FRICTION} xplane 0 {box[0]!r} yplane 0 {box[1]!r} zplane 0 {box[2]!r}
fix             integ all nve/sphere
fix             grav all gravity {G} vector 0 0 -1
compute         wet all wet/stereo
compute         drift all wet/stereo/atom
variable        vd atom sqrt(c_drift[1]^2+c_drift[2]^2+c_drift[3]^2)
compute         vdmax all reduce max v_vd
compute         ke all ke
compute         zmax all reduce max z
timestep        {DT}
"""


def settle_input(box, settle, settle_max, rest_speed):
    return f"""# bench/bed_profile.py: settle the bed
units           si
atom_style      sphere
atom_modify     map array
boundary        f f f
read_data       bed.data
pair_style      wet/stereo {MU} {STC}
pair_coeff      1 1 {E_DRY} {FRICTION}
{common_fixes(box)}
thermo_style    custom step c_wet[1] c_wet[5] c_wet[6] c_wet[7] c_wet[9] c_wet[10] c_wet[11] c_ke c_vdmax c_zmax cpu
thermo_modify   flush yes
thermo          100
variable        rest equal "step >= {settle} && c_vdmax < {rest_speed}"
fix             stop all halt 100 v_rest > 0.5 error continue
run             {settle_max}
unfix           stop
write_restart   bed.restart
"""


def resting_input(box, repeat):
    runs = "\n".join("run             100" for _ in range(repeat))
    return f"""# bench/bed_profile.py: the resting bed, timed, then its counters step by step
read_restart    bed.restart
{common_fixes(box)}
write_dump      all custom bed.dump id x y z radius modify sort id format float %.17g
compute         disp all displace/atom
compute         dmax all reduce max c_disp[4]
thermo_style    custom step c_wet[1] c_wet[5] c_wet[6] c_wet[7] c_wet[9] c_wet[11] c_vdmax c_dmax cpu
thermo_modify   format float %.6g
thermo          100
{runs}
thermo          1
run             100
"""


def profile_input(box, steps):
    return f"""# bench/bed_profile.py: the resting bed under perf (recording enabled for run {steps} only)
read_restart    bed.restart
{common_fixes(box)}
thermo_style    custom step c_wet[1] c_wet[5] c_wet[6] c_wet[11] cpu
thermo          100
run             0 post no
shell           echo enable > perf.ctl
run             {steps}
shell           echo disable > perf.ctl
"""


def run_lmp(lmp, workdir, name, text, prefix=()):
    with open(os.path.join(workdir, name), "w") as fp:
        fp.write(text)
    log = name.replace("in.", "log.")
    cmd = list(prefix) + [lmp, "-in", name, "-log", log, "-screen", "none"]
    t0 = time.time()
    proc = subprocess.run(cmd, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True)
    wall = time.time() - t0
    with open(os.path.join(workdir, log)) as fp:
        out = fp.read()
    if proc.returncode != 0 or "ERROR" in out:
        err = [l for l in out.splitlines() if "ERROR" in l]
        sys.exit("LAMMPS failed (%s, exit %d): %s\n%s" % (name, proc.returncode,
                                                          " ".join(err), proc.stdout[-2000:]))
    return out, wall


# ---------------------------------------------------------------------------------------------
# LAMMPS logs

def parse_runs(log):
    """per run: thermo header, rows (lists of floats), loop time, steps, CPU use, breakdown"""
    runs = []
    lines = log.splitlines()
    k = 0
    while k < len(lines):
        if lines[k].split()[:1] == ["Step"]:
            header = lines[k].split()
            rows = []
            k += 1
            while k < len(lines) and not lines[k].startswith("Loop time"):
                f = lines[k].split()
                if len(f) == len(header):
                    try:
                        rows.append([float(v) for v in f])
                    except ValueError:
                        pass
                k += 1
            run = {"header": header, "rows": rows}
            if k < len(lines):
                m = re.match(r"Loop time of (\S+) on \d+ procs for (\d+) steps", lines[k])
                run["loop"], run["steps"] = float(m.group(1)), int(m.group(2))
                for j in range(k, min(k + 20, len(lines))):
                    m = re.match(r"([\d.]+)% CPU use", lines[j])
                    if m:
                        run["cpu"] = float(m.group(1))
                    m = re.match(r"(\w+)\s+\|\s*(\S+)\s*\|\s*(\S+)\s*\|\s*(\S+)\s*\|.*\|\s*(\S+)$",
                                 lines[j])
                    if m and m.group(1) != "Section":
                        run.setdefault("breakdown", {})[m.group(1)] = float(m.group(3))
            runs.append(run)
        k += 1
    return runs


def column(run, name):
    i = run["header"].index(name)
    return [r[i] for r in run["rows"]]


# ---------------------------------------------------------------------------------------------
# contacts of the resting bed

def contacts_of(dump, box):
    """gaps (m) of all sphere pairs closer than 1 d of surface separation and of all sphere-wall
    pairs, from a dump of id x y z radius"""
    with open(dump) as fp:
        lines = fp.read().splitlines()
    start = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS"))) + 1
    a = np.array([[float(v) for v in l.split()[1:5]] for l in lines[start:] if l.strip()])
    x, r = a[:, :3], a[:, 3]
    diff = x[:, None, :] - x[None, :, :]
    dist = np.sqrt((diff ** 2).sum(axis=2))
    gap = dist - (r[:, None] + r[None, :])
    iu = np.triu_indices(len(r), 1)
    pair_gaps = gap[iu]
    pair_gaps = pair_gaps[pair_gaps < D]
    walls = []
    for dim in range(3):
        walls.append(x[:, dim] - r)                 # lower wall
        walls.append(box[dim] - x[:, dim] - r)      # upper wall
    wall_gaps = np.concatenate(walls)
    return len(r), pair_gaps, wall_gaps[wall_gaps < D]


# ---------------------------------------------------------------------------------------------
# perf

def symbol_range(binary, pattern):
    """(start, end) of the largest defined text symbol whose demangled name matches pattern"""
    out = subprocess.run(["nm", "-C", "-S", "--defined-only", binary], stdout=subprocess.PIPE,
                         text=True).stdout
    best = None
    for line in out.splitlines():
        f = line.split(None, 3)
        if len(f) < 4 or f[2] not in "Tt" or not re.search(pattern, f[3]):
            continue
        start, size = int(f[0], 16), int(f[1], 16)
        if best is None or size > best[1] - best[0]:
            best = (start, start + size)
    return best


def call_sites(binary, rng):
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-C",
                          "--start-address=%#x" % rng[0], "--stop-address=%#x" % rng[1], binary],
                         stdout=subprocess.PIPE, text=True).stdout
    calls = []
    for line in out.splitlines():
        m = re.match(r"\s*([0-9a-f]+):\s+call\s+[0-9a-f]+ <(.*)>\s*$", line)
        if m:
            calls.append((int(m.group(1), 16), m.group(2)))
    return calls


def landmarks(binary):
    """address ranges of the inlined parts of resolve_contacts and resolve()"""
    out = {}
    rc = symbol_range(binary, r"^WETLB::Collision::resolve_contacts\(.*SolverOptions const&\)$")
    if rc:
        calls = call_sites(binary, rc)
        ai = [a for a, t in calls if "apply_impulse" in t]
        new = [a for a, t in calls if t.startswith("operator new")]
        sp = [a for a, t in calls if "shock_propagation" in t]
        si = [a for a, t in calls if "stereomechanical_impact" in t]
        r1 = next((a for a in new if ai and a > ai[0]), None)
        r2 = next((a for a in new if ai and a > ai[-1]), None)
        if (r1 and r2 and sp and len(si) >= 2 and rc[0] < si[0] < r1 < si[1] < ai[-1] < r2 < sp[0]):
            # the resting solve: set-up (approaches, template impacts) up to its
            # stereomechanical_impact call, then the warm start and the sweeps up to the last
            # apply_impulse, then the results (impulses, impact records, energy)
            out["resolve_contacts"] = (rc, [(rc[0], "gs"), (r1, "resting:setup"),
                                            (si[1] + 1, "resting:sweeps"),
                                            (ai[-1] + 1, "resting:results"), (r2, "support")])
        else:
            out["resolve_contacts"] = (rc, [(rc[0], "solver_inlined")])
    rs = symbol_range(binary, r"^LAMMPS_NS::FixWetStereoCollide::resolve\(bool, long\)$")
    if rs:
        calls = call_sites(binary, rs)
        fc = [a for a, t in calls if "find_contacts" in t]
        ag = [a for a, t in calls if "allgather" in t.lower()]
        rcc = [a for a, t in calls if "resolve_contacts" in t]
        if fc and ag and rcc and fc[0] < ag[-1] < rcc[0]:
            out["resolve"] = (rs, [(rs[0], "prep"), (fc[0], "packing"), (ag[-1] + 1, "building"),
                                   (rcc[0] + 1, "apply")])
        else:
            out["resolve"] = (rs, [(rs[0], "resolve_inlined")])
    return out


def region(marks, name, addr):
    rng, parts = marks[name]
    label = parts[0][1]
    for start, lab in parts:
        if addr >= start:
            label = lab
    return label


GROUPS = [
    ("detection", "detection: find_contacts (neighbor-list walk, wall planes, approach velocities)"),
    ("packing", "packing the records, MPI_Allgatherv and Allreduce (on 1 rank copies)"),
    ("building", "building the network (bodies, sort, SolverContact records)"),
    ("maps_int", "maps keyed by atom ID (index, slot: std::map; owned: unordered_map)"),
    ("maps_hist", "history maps keyed by (ID, key) (warm_, approach_: std::map)"),
    ("maps_generic", "std::map tree operations, map unknown (insert/rebalance/increment)"),
    ("gs", "Gauss-Seidel impact passes (+ count_active)"),
    ("resting", "resting-contact solve (projected Gauss-Seidel: set-up, warm start, sweeps)"),
    ("support", "support test (union-find over the contacts) and final count"),
    ("shock", "shock-propagation pass (levels, plastic impacts, projections)"),
    ("solver_inlined", "resolve_contacts (regions not identified)"),
    ("apply", "applying the results (warm_next, impact rows, drift velocities, v/omega)"),
    ("prep", "preparation (drift velocities, v_max, accelerations, forward comm)"),
    ("resolve_inlined", "resolve() own code (regions not identified)"),
    ("lammps", "outside the collision fix (nve/sphere, gravity, neighbor, output, ...)"),
    ("startup", "outside the run (start-up, set-up)"),
]

MAP_PATTERNS = ("_Rb_tree", "std::map", "_Hashtable", "unordered_map", "_Map_base")


def classify(frames, marks):
    """frames: [(ip, sym)] leaf first"""
    syms = [s for _, s in frames]
    if "LAMMPS_NS::FixWetStereoCollide::resolve" not in syms:
        return "lammps" if any("Verlet::run" in s for s in syms) else "startup"
    map_kind = None
    for depth, (ip, sym) in enumerate(frames):
        addr = ip if depth == 0 else ip - 1
        if "shock_propagation" in sym or "project_level" in sym or "project_onto_polyhedron" in sym:
            return "shock"
        if sym == "WETLB::Collision::resolve_contacts":
            if "resolve_contacts" in marks:
                return region(marks, "resolve_contacts", addr)
            return "solver_inlined"
        if any(p in sym for p in MAP_PATTERNS) and map_kind is None:
            if "pair<double, double>" in sym:
                map_kind = "maps_hist"
            elif "_Rb_tree<int" in sym or "_Hashtable<int" in sym or "_Map_base<int" in sym:
                map_kind = "maps_int"
            else:
                map_kind = "maps_generic"
        if "allgather" in sym.lower() or sym.startswith("MPI_") or sym.startswith("PMPI_"):
            return "packing"
        if sym == "LAMMPS_NS::FixWetStereoCollide::find_contacts":
            if map_kind:
                return map_kind
            if depth > 0 and "_M_range_insert" in syms[depth - 1]:
                return "packing"
            return "detection"
        if sym in ("LAMMPS_NS::FixWetStereoCollide::drift_velocity",
                   "LAMMPS_NS::FixWetStereoCollide::grow_arrays",
                   "LAMMPS_NS::FixWetStereoCollide::fluid_accelerations"):
            return "prep"
        if sym == "LAMMPS_NS::FixWetStereoCollide::open_rebound_windows":
            return "apply"
        if sym == "LAMMPS_NS::FixWetStereoCollide::resolve":
            if map_kind:
                return map_kind
            if "resolve" in marks:
                lab = region(marks, "resolve", addr)
                if depth > 0 and lab == "prep" and "Comm" in syms[depth - 1]:
                    return "prep"
                return lab
            return "resolve_inlined"
    return "resolve_inlined"


def parse_perf_script(text):
    """[(period, [(ip, sym)])] of the lmp samples"""
    samples = []
    cur = None
    for line in text.splitlines():
        if not line.strip():
            continue
        if not line[0].isspace():
            f = line.split()
            cur = None
            if f and f[0] == "lmp":
                cur = (int(f[1]) if len(f) > 1 and f[1].isdigit() else 1, [])
                samples.append(cur)
            continue
        if cur is None:
            continue
        m = re.match(r"\s*([0-9a-f]+)\s+(.*?)(\+0x[0-9a-f]+)?\s+\((.*)\)\s*$", line)
        if m:
            cur[1].append((int(m.group(1), 16), m.group(2)))
    return samples


def run_perf(lmp, workdir, box, steps, freq, report):
    ctl = os.path.join(workdir, "perf.ctl")
    if os.path.exists(ctl):
        os.remove(ctl)
    os.mkfifo(ctl)
    prefix = ["perf", "record", "-e", "cpu-clock", "-F", str(freq), "--call-graph", "dwarf,16384",
              "-D", "-1", "--control", "fifo:perf.ctl", "-o", "perf.data", "--"]
    log, wall = run_lmp(lmp, workdir, "in.profile", profile_input(box, steps), prefix)
    runs = [r for r in parse_runs(log) if r.get("steps") == steps]
    text = subprocess.run(["perf", "script", "-i", "perf.data", "-F",
                           "comm,period,ip,sym,symoff,dso"], cwd=workdir, stdout=subprocess.PIPE,
                          stderr=subprocess.DEVNULL, text=True).stdout
    samples = parse_perf_script(text)
    marks = landmarks(lmp)
    return runs[0] if runs else None, samples, marks


# ---------------------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--lmp", default=os.path.join(ROOT, "build", "lmp"))
    ap.add_argument("--perf", action="store_true")
    ap.add_argument("--scene", choices=("staggered", "cubic"), default="staggered")
    ap.add_argument("--settle", type=int, default=2500)
    ap.add_argument("--settle-max", type=int, default=8000)
    ap.add_argument("--rest-speed", type=float, default=1e-5)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--perf-steps", type=int, default=200)
    ap.add_argument("--perf-freq", type=int, default=1000)
    ap.add_argument("--keep", help="keep the run directory here")
    ap.add_argument("--reuse", help="take bed.restart and bed.dump from this directory")
    ap.add_argument("--out", help="also write the output to this file")
    args = ap.parse_args()

    lines = []

    def say(s=""):
        print(s, flush=True)
        lines.append(s)

    lmp_src = os.path.abspath(args.lmp)
    if args.keep:
        workdir = os.path.abspath(args.keep)
        os.makedirs(workdir, exist_ok=True)
    else:
        workdir = tempfile.mkdtemp(prefix="bed_profile_")
    lmp = os.path.join(workdir, "lmp")
    shutil.copy2(lmp_src, lmp)
    build_id = re.search(r"BuildID\[sha1\]=([0-9a-f]+)",
                         subprocess.run(["file", "-L", lmp], stdout=subprocess.PIPE,
                                        text=True).stdout)
    stamp = time.strftime("%Y-%m-%d %H:%M", time.localtime(os.path.getmtime(lmp_src)))
    pos, box = scene(args.scene)
    mass = RHO * math.pi / 6 * D ** 3
    say("bed_profile: %d brass spheres (d = %g m, %g kg/m^3, m = %.4g kg), scene %s, box %.4g x "
        "%.4g x %.4g m, 1 rank" % (len(pos), D, RHO, mass, args.scene, *box))
    say("  %s (built %s, build-id %s), run as a copy in %s" %
        (os.path.relpath(lmp_src, os.getcwd()), stamp, build_id.group(1)[:12] if build_id else "?",
         workdir))
    say("  pair_style wet/stereo %g %g, e_dry %g, f %g, dt %g s, gravity %g; load average at the "
        "start %.2f" % (MU, STC, E_DRY, FRICTION, DT, G, os.getloadavg()[0]))

    # 1. settle
    say()
    if args.reuse:
        for f in ("bed.restart",):
            shutil.copy2(os.path.join(args.reuse, f), os.path.join(workdir, f))
        say("1. settled bed taken from %s" % args.reuse)
        with open(os.path.join(args.reuse, "log.settle")) as fp:
            settle_log = fp.read()
        shutil.copy2(os.path.join(args.reuse, "log.settle"), os.path.join(workdir, "log.settle"))
    else:
        write_data(os.path.join(workdir, "bed.data"), pos, box)
        settle_log, wall = run_lmp(lmp, workdir, "in.settle",
                                   settle_input(box, args.settle, args.settle_max,
                                                args.rest_speed))
        say("1. settling (%.0f s wall)" % wall)
    srun = parse_runs(settle_log)[0]
    say("   thermo every 100 steps: c_wet[1] impacts, [5] passes, [6] rounds, [7] unresolved, [9] "
        "overlap/R*, [10] its max so far, [11] shock passes, KE (J), largest drift speed (m/s), "
        "top centre (m), CPU (s)")
    say("   " + " ".join("%12s" % h.replace("c_wet", "w") for h in srun["header"]))
    for r in srun["rows"]:
        say("   " + " ".join("%12.5g" % v for v in r))
    nsettle = int(srun["rows"][-1][0])
    vd_end = column(srun, "c_vdmax")[-1]
    rested = vd_end < args.rest_speed
    say("   %s after %d steps: largest drift speed %.3g m/s (bound %g), %d warnings of unresolved "
        "contacts, largest overlap ever %.3g R*; loop time %.1f s (%.0f%% CPU)" %
        ("rests" if rested else "DOES NOT REST", nsettle, vd_end, args.rest_speed,
         settle_log.count("still approaching"), column(srun, "c_wet[10]")[-1], srun["loop"],
         srun.get("cpu", 0)))

    # 2. resting runs
    rest_log, wall = run_lmp(lmp, workdir, "in.resting", resting_input(box, args.repeat))
    runs = parse_runs(rest_log)
    timed, counted = runs[:args.repeat], runs[args.repeat]
    n = len(pos)
    say()
    say("2. the resting bed, run 100 from the restart file (%d times), LAMMPS's timing" %
        args.repeat)
    sections = ["Pair", "Neigh", "Comm", "Output", "Modify", "Other"]
    say("   %-6s %9s %6s %10s  " % ("run", "loop (s)", "CPU %", "us/sph/st") +
        " ".join("%9s" % s for s in sections))
    per = []
    for k, r in enumerate(timed):
        us = r["loop"] / (r["steps"] * n) * 1e6
        per.append(us)
        say("   %-6d %9.4f %6.1f %10.2f  " % (k + 1, r["loop"], r.get("cpu", 0), us) +
            " ".join("%9.4f" % r["breakdown"].get(s, 0.0) for s in sections))
    best = min(range(len(timed)), key=lambda k: timed[k]["loop"])
    tb = timed[best]
    modify_share = tb["breakdown"]["Modify"] / tb["loop"]
    say("   (loop time is wall-clock; another user's jobs share the 2 cores: CPU %% x loop time "
        "is the process's CPU time, %s us per sphere and step)" %
        ", ".join("%.2f" % (u * r.get("cpu", 100) / 100) for u, r in zip(per, timed)))
    say("   fastest: %.2f us per sphere and step (%.2f ms per step), Modify %.1f %% of it "
        "(%.2f us per sphere and step); issue 28: %.1f us per sphere and step, %.0fx less" %
        (per[best], tb["loop"] / tb["steps"] * 1e3, 100 * modify_share,
         per[best] * modify_share, ISSUE28_US, per[best] * modify_share / ISSUE28_US))

    # counters
    cols = {"c_wet[1]": "impacts", "c_wet[5]": "passes", "c_wet[6]": "rounds",
            "c_wet[7]": "unresolved", "c_wet[9]": "overlap/R*", "c_wet[11]": "shock passes"}
    say()
    say("   counters of compute wet/stereo per step, over the next run 100 (thermo 1):")
    say("   %-14s %12s %12s %12s" % ("", "min", "mean", "max"))
    stats = {}
    for c, name in cols.items():
        v = column(counted, c)[1:]      # the steps of the run, not the row of its start
        stats[name] = (min(v), sum(v) / len(v), max(v))
        say("   %-14s %12.4g %12.4g %12.4g" % ((name,) + stats[name]))
    vd = column(counted, "c_vdmax")
    dmax = column(counted, "c_dmax")
    say("   largest drift speed %.3g m/s at the end; creep: largest displacement since the timed "
        "runs began %.3g m = %.3g d over %d steps" % (vd[-1], dmax[-1], dmax[-1] / D,
                                                        100 * (args.repeat + 1)))
    rounds = stats["rounds"][1]
    passes = stats["passes"][1]
    gs_sweeps = rounds      # one impact pass per round when nothing approaches fast
    resting_sweeps = passes - gs_sweeps
    say("   passes = impact-law Gauss-Seidel passes + resting-contact sweeps: with %.3g round(s) "
        "and no fast approach (one impact pass per round), %.4g resting sweeps per step (the cap "
        "is 200 per round, kRestingSweeps)" % (rounds, resting_sweeps))

    # 3. contacts
    n_atoms, pair_gaps, wall_gaps = contacts_of(os.path.join(workdir, "bed.dump"), box)
    vmax = G * DT
    margin = NEAR_MARGIN * DT * vmax
    npairs = int((pair_gaps < margin).sum())
    nwalls = int((wall_gaps < margin).sum())
    ncontacts = npairs + nwalls
    n2 = int((pair_gaps < 2 * margin).sum() + (wall_gaps < 2 * margin).sum())
    say()
    say("3. contacts of the resting bed (from the dump after read_restart): pairs within the near "
        "margin 4 dt v_max = %.3g m (v_max = g dt = %.3g m/s, the drift of a resting sphere before "
        "its impulse), the contact list of every solve; the number of surface gaps per decade:" %
        (margin, vmax))
    edges = [-np.inf, 0.0, 1e-12, 1e-10, 1e-9, 1e-8, 1e-7, margin, 1e-6, 1e-5, 1e-4, 1e-3, D]
    say("   gap (m)          " + " ".join("%9s" % ("<%.0e" % e if e != margin else "<margin")
                                          for e in edges[1:]))
    say("   sphere-sphere    " + " ".join("%9d" % ((pair_gaps >= lo) & (pair_gaps < hi)).sum()
                                          for lo, hi in zip(edges[:-1], edges[1:])))
    say("   sphere-wall      " + " ".join("%9d" % ((wall_gaps >= lo) & (wall_gaps < hi)).sum()
                                          for lo, hi in zip(edges[:-1], edges[1:])))
    say("   %d sphere-sphere + %d sphere-wall = %d contacts (%.2f per sphere; %d within twice the "
        "margin: the gaps do not separate cleanly, so +-%d); impacts counted per step %.0f "
        "(every resting contact with a non-zero impulse once, plus each plastic impact of the "
        "shock-propagation pass); compute wet/stereo has no count of the contacts or of the "
        "resting sweeps alone" % (npairs, nwalls, ncontacts, ncontacts / n_atoms, n2,
                                  n2 - ncontacts, stats["impacts"][1]))

    # 4. perf
    shares = None
    if args.perf:
        say()
        if not shutil.which("perf"):
            say("4. perf not found (apt-get install -y linux-perf): no profile")
        else:
            prun, samples, marks = run_perf(lmp, workdir, box, args.perf_steps, args.perf_freq,
                                            say)
            total = len(samples)
            say("4. perf record -e cpu-clock -F %d --call-graph dwarf of run %d from the restart "
                "file (recording only that run): %d samples; loop time %.3f s = %.2f us per "
                "sphere and step (%.0f%% CPU)" % (args.perf_freq, args.perf_steps, total,
                                                  prun["loop"], prun["loop"] / (prun["steps"] * n)
                                                  * 1e6, prun.get("cpu", 0)))
            for name, (rng, parts) in marks.items():
                say("   landmarks of %s (%#x-%#x): %s" % (name, rng[0], rng[1], ", ".join(
                    "%s from %#x" % (lab, a) for a, lab in parts)))
            fine = collections.Counter(classify(fr, marks) for _, fr in samples)
            counts = collections.Counter()
            for key, c in fine.items():
                counts[key.split(":")[0]] += c
            us_step = prun["loop"] / prun["steps"] * 1e6
            say("   %-78s %7s %9s %11s" % ("group", "share", "us/step", "us/sph/st"))
            shares = {k: c / total for k, c in fine.items()}
            for key, label in GROUPS:
                c = counts.get(key, 0)
                if c == 0:
                    continue
                shares[key] = c / total
                say("   %-78s %6.1f%% %9.0f %11.3f" % (label, 100 * c / total,
                                                        us_step * c / total,
                                                        us_step * c / total / n))
                for sub in sorted(k for k in fine if k.startswith(key + ":")):
                    say("     %-76s %6.1f%% %9.0f %11.3f" % (
                        "of which " + sub.split(":")[1], 100 * fine[sub] / total,
                        us_step * fine[sub] / total, us_step * fine[sub] / total / n))
            # top functions, self and children
            selfc = collections.Counter()
            childc = collections.Counter()
            for _, fr in samples:
                if not fr:
                    continue
                selfc[fr[0][1]] += 1
                for s in set(s for _, s in fr):
                    childc[s] += 1
            say()
            say("   top functions (self: the sample's leaf; children: anywhere in its call chain)")
            say("   %7s %9s  %s" % ("self", "children", "function"))
            for sym, c in selfc.most_common(18):
                say("   %6.1f%% %8.1f%%  %s" % (100 * c / total, 100 * childc[sym] / total,
                                               sym[:110]))
            say("   inclusive: " + ", ".join("%s %.1f%%" % (s.split("::")[-1], 100 * childc[s] /
                                                          total) for s in (
                "LAMMPS_NS::FixWetStereoCollide::resolve", "WETLB::Collision::resolve_contacts",
                "LAMMPS_NS::FixWetStereoCollide::find_contacts") if childc[s]))
            # the callees of the resting region, by call site
            callee = collections.Counter()
            for _, fr in samples:
                for depth, (ip, sym) in enumerate(fr):
                    if sym == "WETLB::Collision::resolve_contacts":
                        if "resolve_contacts" in marks and region(
                                marks, "resolve_contacts",
                                ip if depth == 0 else ip - 1).startswith("resting"):
                            callee[fr[depth - 1][1] if depth > 0 else "(own code)"] += 1
                        break
            if callee:
                say("   inside the resting-contact solve: " + ", ".join(
                    "%s %.1f%%" % (s.split("::")[-1][:40], 100 * c / total)
                    for s, c in callee.most_common(6)))

    # 5. the estimate
    say()
    say("5. estimate for a warm-started solve of a bed that does not change")
    t_step = tb["loop"] / tb["steps"]             # s per step, the fastest timed run
    cpu = tb.get("cpu", 100.0) / 100.0
    sweeps = max(resting_sweeps, 1.0)
    if shares and "resting:sweeps" in shares:
        t_sweeps = shares["resting:sweeps"] * t_step
        how = "the sweeps' share of the profile x the timed step"
    elif shares and "resting" in shares:
        t_sweeps = shares["resting"] * t_step
        how = "the resting solve's share of the profile x the timed step"
    else:
        t_sweeps = tb["breakdown"]["Modify"] / tb["steps"]
        how = "all of Modify: an upper bound, --perf splits it"
    t_eval = t_sweeps / (sweeps * ncontacts)
    say("   one contact evaluation in a sweep (normal and friction update: 2 contact velocities, "
        "1-2 impulses, 2-3 divisions, a square root): %.3g s per step (%s) / (%.4g sweeps x %d "
        "contacts) = %.0f ns wall, %.0f ns of CPU time (%.0f%% CPU)" %
        (t_sweeps, how, sweeps, ncontacts, t_eval * 1e9, t_eval * cpu * 1e9, 100 * cpu))
    say("   check: %d contacts x %.0f ns x %.4g sweeps = %.1f ms per step, of the measured %.1f ms "
        "per step (%.0f%%)" % (ncontacts, t_eval * 1e9, sweeps, ncontacts * t_eval * sweeps * 1e3,
                               t_step * 1e3, 100 * ncontacts * t_eval * sweeps / t_step))
    t_detect = shares.get("detection", 0.0) * t_step if shares else 0.0
    say("   a warm start that is the answer needs 1 sweep to confirm it (a few if the load moves a "
        "little); with detection as measured (%.0f us per step):" % (t_detect * 1e6))
    for s_ideal in (1, 2, 5):
        ideal = ncontacts * t_eval * s_ideal + t_detect
        say("     %d sweep(s): %d x %.0f ns x %d = %.0f us + detection = %.0f us per step = %.2f "
            "us per sphere and step (%.2f us of CPU time), %.0fx below the measured %.2f" % (
                s_ideal, ncontacts, t_eval * 1e9, s_ideal, ncontacts * t_eval * s_ideal * 1e6,
                ideal * 1e6, ideal / n * 1e6, ideal / n * 1e6 * cpu, t_step / ideal,
                t_step / n * 1e6))
    if shares:
        say("   where the measured %.0f us per step go beyond 1 sweep + detection:" %
            (t_step * 1e6))
        rs = shares.get("resting:sweeps", 0.0)
        items = [("resting sweeps beyond the first (%.4g of %.4g, at the cap)" % (sweeps - 1, sweeps),
                  rs * (sweeps - 1) / sweeps)]
        for key in sorted(shares):
            if key in ("detection", "resting:sweeps") or ":" not in key and key == "resting":
                continue
            if ":" not in key and any(k.startswith(key + ":") for k in shares):
                continue
            label = dict(GROUPS).get(key.split(":")[0], key)
            if ":" in key:
                label = "resting-contact solve, " + key.split(":")[1]
            items.append((label, shares[key]))
        for label, sh in sorted(items, key=lambda it: -it[1]):
            say("     %-84s %6.1f%% %8.0f us" % (label[:84], 100 * sh, sh * t_step * 1e6))
    if args.out:
        with open(args.out, "w") as fp:
            fp.write("\n".join(lines) + "\n")
    if not args.keep:
        shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    main()
