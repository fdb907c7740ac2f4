"""Readers shared by the scene analyses: LAMMPS thermo output of a log, custom and local dumps,
and the output directory (WETLB_OUTPUT_DIR, default examples/scenes/output)."""
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.environ.get("WETLB_OUTPUT_DIR", os.path.join(HERE, "output"))


def out_path(name):
    return name if os.path.isabs(name) else os.path.join(OUT, name)


def read_thermo(path):
    """The thermo table of a LAMMPS log: {column: array}, the runs of the log concatenated (a
    repeated step, the last of one run and the first of the next, kept once)."""
    cols, rows = None, []
    with open(out_path(path)) as fp:
        inside = False
        for line in fp:
            words = line.split()
            if words and words[0] == "Step":
                if cols is None:
                    cols = words
                inside = words == cols
                continue
            if inside:
                if line.startswith("Loop time") or line.startswith("ERROR") or not words:
                    inside = False
                    continue
                try:
                    values = [float(w) for w in words]
                except ValueError:
                    continue    # a warning inside the table
                if len(values) == len(cols):
                    if rows and rows[-1][0] == values[0]:
                        rows[-1] = values
                    else:
                        rows.append(values)
    if cols is None:
        raise SystemExit(f"{path}: no thermo output")
    table = np.array(rows)
    return {c: table[:, k] for k, c in enumerate(cols)}


def read_log_value(path, key):
    """The first number after KEY in a log line (e.g. 'Time step     :')"""
    with open(out_path(path)) as fp:
        for line in fp:
            if key in line:
                return float(line.split(key, 1)[1].split()[0])
    return None


def read_dump(path):
    """{timestep: array of rows} of a LAMMPS custom or local dump (rows sorted as written)"""
    frames = {}
    with open(out_path(path)) as fp:
        lines = fp.read().splitlines()
    k = 0
    while k < len(lines):
        if lines[k].startswith("ITEM: TIMESTEP"):
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            rows = [list(map(float, lines[k + 9 + i].split())) for i in range(n)]
            if n:
                frames[step] = np.array(rows)
            elif "ENTRIES" not in lines[k + 8]:
                frames[step] = np.zeros((0, 0))
            k += 9 + n
        else:
            k += 1
    return frames


def walltime(log):
    """Wall time of a run as appended to walltimes.txt by run.sh, or None"""
    path = out_path("walltimes.txt")
    if not os.path.exists(path):
        return None
    found = None
    for line in open(path):
        words = line.split()
        if words and words[0] == os.path.basename(log):
            found = (int(words[1]), int(words[2]))
    return found


def timestep(log):
    """The run's time step, from the thermo columns Step and v_t (time) of its log"""
    th = read_thermo(log)
    k = len(th["Step"]) - 1
    return th["v_t"][k] / th["Step"][k]
