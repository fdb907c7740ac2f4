#!/usr/bin/python3
"""scripts/plan-scene's prediction for the 64-sphere scene (Sec. 3.3, in.sediment64 at d = 8 dx)
from the measured table, and its --probe scaling: a probe that reports the machine twice as slow
as the one stored with the table's scene runs (fluid step and coupling) must double the predicted
wall time; a probe that prints no timings must stop the planner with a message, not a guess."""
import json
import os
import re
import stat
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PLAN = os.path.join(ROOT, "scripts", "plan-scene")
TABLE = os.path.join(ROOT, "bench", "results", "speed_vs_error.json")
SCENE = ["--diameter", "0.0127", "--rho-p", "8530", "--rho-f", "1208", "--mu", "0.05748",
         "--box", "0.127", "0.127", "0.254", "--spheres", "64", "--time", "1.0",
         "--resolution", "8"]


def plan(*extra):
    out = subprocess.run([sys.executable, PLAN, *SCENE, *extra], capture_output=True, text=True)
    m = re.search(r"predicted wall time ([0-9.]+) min", out.stdout)
    return out.returncode, (float(m.group(1)) if m else None), out.stdout + out.stderr


def fake_bench(directory, text):
    path = os.path.join(directory, "bench")
    with open(path, "w") as fp:
        fp.write("#!/bin/sh\ncat <<'END'\n" + text + "\nEND\n")
    os.chmod(path, os.stat(path).st_mode | stat.S_IEXEC)
    return path


def main():
    failures = []
    rc, wall, text = plan()
    print(text)
    if rc != 0 or wall is None or not wall > 0:
        sys.exit(f"FAIL: no predicted wall time (rc {rc})")
    probe = json.load(open(TABLE)).get("scene64_probe")
    if not probe:
        sys.exit("FAIL: the table has no machine probe stored with its scene runs")
    fluid = 2 * sum(probe["fluid_ms"]) / len(probe["fluid_ms"])
    coupling = 2 * sum(probe["coupling_ms"]) / len(probe["coupling_ms"])
    with tempfile.TemporaryDirectory() as work:
        bench = fake_bench(work, f"  fluid step     {fluid:.4f} ms per lattice step\n"
                                 f"  coupling       {coupling:.4f} ms per lattice step")
        rc2, wall2, text2 = plan("--probe", bench)
        print(text2)
        # printed to 0.1 min
        if rc2 != 0 or wall2 is None or abs(wall2 - 2 * wall) > 0.1 + 1e-3 * wall:
            failures.append(f"a probe twice as slow gives {wall2} min, not 2 x {wall} min")
        broken = fake_bench(work, "Segmentation fault")
        rc3, wall3, text3 = plan("--probe", broken)
        if rc3 == 0 or wall3 is not None or "printed no fluid step" not in text3:
            failures.append(f"a probe without timings: rc {rc3}, wall {wall3}: {text3[-300:]}")
    for f in failures:
        print("FAIL:", f)
    if failures:
        sys.exit(1)
    print(f"ok: {wall} min predicted; 2 x slower probe -> {wall2} min; a broken probe stops it")


if __name__ == "__main__":
    main()
