#!/usr/bin/python3
"""A model of fix lb/ibm's time per lattice step T(N, P) for N spheres on P ranks, from costs
measured here in the same run, and what it projects for a large system on a cluster.

Measured (this machine, the built lmp; times from the split that fix lb/ibm prints):
  t_node    fluid time per node and lattice step: a closed 96^3 box without spheres, on 1 rank and
            on 2 ranks (both cores busy: the bandwidth share a rank gets on a full node)
  t_marker  coupling time per marker and lattice step (begin, two direct-forcing passes, store,
            sums): 64 spheres of diameter d in the same box on 1 rank, less the fluid alone
  M_s       markers per sphere at that diameter (from the fix's marker-pass count)
  traffic   bench/ib_weak_scaling.py's counts (mpicount) at 4 ranks, 48 x 48 x 96 blocks cut along
            z: c_pop = population halo bytes per face node and lattice step (spheres away from
            the faces), c_dense = all traffic per face node when spheres straddle every face
            (velocity window halo, ghosts' values and partial sums included), and the messages
            per exchanged dimension.

The model, per rank of a 3D decomposition into cubic blocks of b = (n_total / P)^(1/3) nodes:
  T = n t_node' + m t_marker + messages L + bytes / B + 2 log2(P) L
  n = N (pi/6) d^3 / (phi P)                 nodes per rank (phi: solid fraction of the box)
  m = (N / P) M_s (1 + 3 w / b)              markers a rank computes: its own, and those of the
                                             spheres within w = R + halo of a face (computed on
                                             both sides), about 3 w / b of them
  bytes = 6 b^2 c + g (24 + 8 * 15 + 8 * 95)  halo faces (c = c_pop, or c_dense when spheres are near
                                             every face) and g ghost spheres per rank: LAMMPS's
                                             positions, the fix's forwarded values (15 doubles) and
                                             its partial sums (95 int64) each step
  g = (N / P) ((b + 2 r_c)^3 - b^3) / b^3    spheres within the ghost cutoff r_c of the block
  messages = 3 x the measured messages per exchanged dimension (x, y and z sweeps)
  t_node' = t_node (2 ranks) x bandwidth here per core / bandwidth per core there (the fluid is
            bandwidth-bound); t_marker is taken as measured (cache-bound work)
The last term is the NaN check's one-int allreduce (a tree of log2 P steps).

  bench/ib_model.py --lmp build/lmp [--mpicount DIR/mpicount.so] [--diameter 8] [--steps 40]
                    [--spheres 1e5] [--ranks 1000] [--latency 2e-6] [--bandwidth 0.4e9]
                    [--core-bandwidth 4e9] [--phi 0.02 0.1]
"""
import argparse
import math
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from ib_benchmark import copy_bandwidth, run_script  # noqa: E402
from ib_scaling import SCRIPT, atoms  # noqa: E402

ITERATIONS = 2          # direct-forcing passes per lattice step (the fix's default)
HALO = 2                # the Roma3 kernel's window halo (dx)
FACE_NODES = 48 * 48    # bench/ib_weak_scaling.py's block face
GHOST_BYTES = 24 + 8 * 15 + 8 * 95


def measure_costs(lmp, d, steps):
    box = (96, 96, 96)
    nodes = box[0] * box[1] * box[2]
    text = atoms(4, box)
    fmt = dict(nx=box[0], ny=box[1], nz=box[2], atoms=text, d=d, steps=steps)
    split = r"([0-9.eE+-]+) s in lattice steps, of which ([0-9.eE+-]+) s in the"
    out = {}
    for np_ in (1, 2):
        screen = run_script(lmp, np_, SCRIPT.format(coupled=2, **fmt))
        lattice, _ = map(float, re.findall(split, screen)[-1])
        out[f"t_node_{np_}"] = lattice * np_ / (steps * nodes)
    screen = run_script(lmp, 1, SCRIPT.format(coupled=1, **fmt))
    lattice, coupling = map(float, re.findall(split, screen)[-1])
    passes = int(re.findall(r"s in ([0-9]+) marker passes", screen)[-1])
    cutoff = float(re.findall(r"ghost cutoff ([0-9.eE+-]+)", screen)[-1])
    markers = passes / (ITERATIONS * steps)
    out["t_marker"] = coupling / (steps * markers)
    out["M_s"] = markers / 64
    out["r_c"] = cutoff
    # the check: the same coupled box on 2 ranks (rank 0's lattice step and markers)
    screen = run_script(lmp, 2, SCRIPT.format(coupled=1, **fmt))
    lattice, _ = map(float, re.findall(split, screen)[-1])
    passes = int(re.findall(r"s in ([0-9]+) marker passes", screen)[-1])
    out["check_step"] = lattice / steps
    out["check_markers"] = passes / (ITERATIONS * steps)
    out["check_nodes"] = nodes / 2
    out["check_face"] = box[1] * box[2]
    return out


def measure_traffic(lmp, mpicount):
    cmd = [sys.executable, os.path.join(HERE, "ib_weak_scaling.py"), "--lmp", lmp, "--ranks", "4"]
    if mpicount:
        cmd += ["--mpicount", mpicount]
    text = subprocess.run(cmd, check=True, stdout=subprocess.PIPE, text=True).stdout
    rows = {}
    layout = None
    for line in text.splitlines():
        if line.startswith(("spread:", "dense:")):
            layout = line.split(":")[0]
        m = re.match(r"\| 4 \| \d+ \| ([\d,]+) \| ([\d,]+) \| ([\d.,]+) \| (\d+) \|", line)
        if m and layout:
            rows[layout] = [float(g.replace(",", "")) for g in m.groups()]
    # a block cut along z has two faces; messages per step are those of one exchanged dimension
    return {"c_pop": rows["spread"][0] / (2 * FACE_NODES),
            "c_dense": rows["dense"][0] / (2 * FACE_NODES),
            "msg_pop": rows["spread"][2], "msg_dense": rows["dense"][2]}


def model(N, P, d, phi, c, net, dense):
    R = d / 2
    n = N * math.pi / 6 * d ** 3 / phi / P
    b = n ** (1.0 / 3.0)
    per_rank = N / P
    m = per_rank * c["M_s"] * (1 + 3 * (R + HALO) / b)
    g = per_rank * ((b + 2 * c["r_c"]) ** 3 - b ** 3) / b ** 3 if P > 1 else 0.0
    t_node = c["t_node_2"] * c["core_bw_here"] / net["core_bandwidth"]
    face = c["c_dense"] if dense else c["c_pop"]
    bytes_ = (6 * b * b * face + g * GHOST_BYTES) if P > 1 else 0.0
    messages = 3 * (c["msg_dense"] if dense else c["msg_pop"]) if P > 1 else 0.0
    terms = {"fluid": n * t_node, "markers": m * c["t_marker"],
             "latency": messages * net["latency"], "bandwidth": bytes_ / net["bandwidth"],
             "allreduce": 2 * math.log2(P) * net["latency"] if P > 1 else 0.0}
    return terms, dict(n=n, b=b, m=m, g=g, bytes=bytes_, messages=messages)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", required=True)
    parser.add_argument("--mpicount")
    parser.add_argument("--diameter", type=float, default=8.0)
    parser.add_argument("--steps", type=int, default=40)
    parser.add_argument("--spheres", type=float, default=1e5)
    parser.add_argument("--ranks", type=int, default=1000)
    parser.add_argument("--latency", type=float, default=2e-6)
    parser.add_argument("--bandwidth", type=float, default=0.4e9)
    parser.add_argument("--core-bandwidth", type=float, default=4e9)
    parser.add_argument("--phi", type=float, nargs="+", default=[0.02, 0.1])
    args = parser.parse_args()
    lmp = os.path.abspath(args.lmp)
    d = args.diameter

    c = measure_costs(lmp, d, args.steps)
    c.update(measure_traffic(lmp, args.mpicount))
    # copy bandwidth of one core here, both cores busy: the triad share a rank gets, estimated as
    # half the copy bandwidth measured by one process with the other core idle (indicative)
    c["core_bw_here"] = copy_bandwidth() / 2
    print(f"measured here (d = {d:g} dx, {args.steps} lattice steps):")
    print(f"  t_node   {1e9 * c['t_node_1']:.2f} ns per node and step on 1 rank, "
          f"{1e9 * c['t_node_2']:.2f} with 2 ranks busy")
    print(f"  t_marker {1e9 * c['t_marker']:.0f} ns per marker and step (1 rank); "
          f"M_s = {c['M_s']:.0f} markers per sphere; ghost cutoff r_c = {c['r_c']:.4g} dx")
    print(f"  c_pop    {c['c_pop']:.1f} B per face node and step ({c['msg_pop']:.0f} messages "
          f"per dimension); c_dense {c['c_dense']:.1f} B ({c['msg_dense']:.0f} messages)")
    print(f"  copy bandwidth per core with both busy (half of one process's copy): "
          f"{c['core_bw_here'] / 1e9:.1f} GB/s")

    # the model against a run it was not made from: the coupled box on 2 ranks of this machine
    # (its halo through shared memory: taken at the copy bandwidth, latency 1 us)
    fluid = c["check_nodes"] * c["t_node_2"]
    marker = c["check_markers"] * c["t_marker"]
    halo = c["check_face"] * c["c_pop"] / c["core_bw_here"] + c["msg_pop"] * 1e-6
    predicted = fluid + marker + halo
    print(f"  check, the coupled box on 2 ranks: the model {1e3 * predicted:.2f} ms per lattice "
          f"step (fluid {1e3 * fluid:.2f}, {c['check_markers']:.0f} markers {1e3 * marker:.2f}, "
          f"halo {1e3 * halo:.3f}), measured {1e3 * c['check_step']:.2f} ms "
          f"({100 * (predicted / c['check_step'] - 1):+.0f} %)")

    # a projection is only as good as the stated network and memory figures
    net = {"latency": args.latency, "bandwidth": args.bandwidth,
           "core_bandwidth": args.core_bandwidth}
    print(f"\nprojection: N = {args.spheres:.3g} spheres of d = {d:g} dx on P = {args.ranks} "
          f"ranks; network: MPI latency {1e6 * net['latency']:.1f} us, {net['bandwidth'] / 1e9:.2f}"
          f" GB/s per rank (an InfiniBand HDR node, 25 GB/s, shared by 64 ranks all sending off "
          f"the node: the worst case), {net['core_bandwidth'] / 1e9:.1f} GB/s memory bandwidth "
          "per core (a 64-core node with about 256 GB/s)")
    print("| solid fraction | nodes per rank (block side) | markers per rank | ghosts per rank | "
          "bytes per rank | fluid ms | markers ms | latency ms | bandwidth ms | allreduce ms | "
          "T ms per lattice step | T(P=1) / (P T) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for phi in args.phi:
        terms, q = model(args.spheres, args.ranks, d, phi, c, net, dense=True)
        serial, _ = model(args.spheres, 1, d, phi, c, net, dense=True)
        T, T1 = sum(terms.values()), sum(serial.values())
        print(f"| {phi:g} | {q['n']:,.0f} ({q['b']:.0f}) | {q['m']:,.0f} | {q['g']:,.0f} | "
              f"{q['bytes']:,.0f} | " + " | ".join(f"{1e3 * terms[k]:.3f}" for k in
                                                  ("fluid", "markers", "latency", "bandwidth",
                                                   "allreduce")) +
              f" | {1e3 * T:.2f} | {T1 / (args.ranks * T):.2f} |")
    print("(T(P=1) / (P T): the parallel efficiency the model gives against one rank holding it "
          "all)")


if __name__ == "__main__":
    main()
