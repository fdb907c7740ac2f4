#!/usr/bin/python3
"""Log-based regression tests of WETLB through the built lmp.

Each case in regression.json runs a LAMMPS input under mpirun and is judged by
  - its thermo columns against a checked-in reference log (per-column abs/rel tolerances),
  - physics checks on columns: bounds (max, min, abs_max) or the exact largest value (peak), over
    every row, the last, the first, or every row but a block's first ("row": "steps"),
  - for "compare" cases, a dump written on 1 rank against the same dump written on N ranks,
  - for "restart" cases, a run of 2N steps against N steps, write_restart, read_restart, N steps,
  - with "reference_case", against another case's reference log (the same flow by another scheme),
  - with "baseline", against the thermo of the same input run with other arguments,
  - with "forbid", strings (e.g. warnings) that must not appear in the output of the run, with
    "require", strings that must,
  - for error cases, the ERROR: message LAMMPS must stop with.
A case's "files" are copied into the directory it runs in (files its input reads by name).

Usage:
  regress.py --lmp build/lmp --case NAME [--np N]          run one case
  regress.py --lmp build/lmp --error NAME                   run one bad-input case
  regress.py --lmp build/lmp --case NAME --np N --update    write the reference log
  regress.py --host liggghts --lmp build/liggghts --case NAME --np N
                                                            the same case on LIGGGHTS (liggghts.json)

On LIGGGHTS the input is derived from the LAMMPS one by the substitutions of liggghts.json (syntax
LIGGGHTS lacks), the run is judged against the same reference log and checks, and LIGGGHTS's thermo
header (c_/v_/f_ prefixes dropped, long names cut) is matched to the reference's column by column.
An executable that does not exist is a skip (exit code 77), not a failure.
"""

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CONFIG = os.path.join(HERE, "regression.json")
HOST_CONFIGS = {"liggghts": os.path.join(HERE, "liggghts.json")}
SKIP = 77
REFERENCE_DIR = os.path.join(HERE, "reference")


def mpirun_command(np_):
    cmd = ["mpirun", "-np", str(np_)]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    if np_ > (os.cpu_count() or 1):
        cmd.append("--oversubscribe")
    return cmd


# --plugin: the styles come from a plugin that every input loads first (plugin load), as a user of
# a LAMMPS with the PLUGIN package would run them
PLUGIN = None


def run_lammps(lmp, input_path, np_, workdir, extra=(), timeout=1800):
    """Run lmp -in input in workdir; return (returncode, log text, screen text)."""
    if PLUGIN is not None:
        wrapper = os.path.join(workdir, f"in.plugin.{os.path.basename(input_path)}")
        with open(wrapper, "w") as out:
            out.write(f"plugin load {os.path.abspath(PLUGIN)}\n"
                      f"include {os.path.abspath(input_path)}\n")
        input_path = wrapper
    cmd = mpirun_command(np_) + [os.path.abspath(lmp), "-in", os.path.abspath(input_path),
                                 "-log", "log.lammps", "-echo", "screen"] + list(extra)
    env = dict(os.environ)
    env.setdefault("OMPI_MCA_btl_vader_single_copy_mechanism", "none")
    proc = subprocess.run(cmd, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          timeout=timeout, env=env)
    screen = proc.stdout.decode(errors="replace")
    log_path = os.path.join(workdir, "log.lammps")
    log = open(log_path, errors="replace").read() if os.path.exists(log_path) else ""
    return proc.returncode, log, screen


def parse_thermo(text):
    """All thermo rows of all runs: a list of (header, [row, ...]) blocks."""
    blocks = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        words = lines[i].split()
        if words and words[0] == "Step":
            header = words
            rows = []
            i += 1
            while i < len(lines):
                if lines[i].startswith("WARNING:"):
                    i += 1    # LAMMPS prints warnings between the rows of a run: not its end
                    continue
                fields = lines[i].split()
                if len(fields) != len(header):
                    break
                try:
                    rows.append([float(f) for f in fields])
                except ValueError:
                    break
                i += 1
            blocks.append((header, rows))
        else:
            i += 1
    return blocks


def reference_log(case, np_):
    pattern = re.compile(r"^log\.\d{1,2}[A-Z][a-z]{2}\d{2}\." + re.escape(case) +
                         r"\.g\+\+\." + str(np_) + "$")
    found = sorted(f for f in os.listdir(REFERENCE_DIR) if pattern.match(f))
    return os.path.join(REFERENCE_DIR, found[-1]) if found else None


def tolerance_for(spec, column):
    tol = dict(spec.get("default", {"abs": 0.0, "rel": 0.0}))
    tol.update(spec.get(column, {}))
    return tol.get("abs", 0.0), tol.get("rel", 0.0)


def compare_thermo(blocks, ref_blocks, tolerances):
    failures = []
    worst = {}
    if len(blocks) != len(ref_blocks):
        return [f"{len(blocks)} thermo blocks, reference has {len(ref_blocks)}"], worst
    for b, ((header, rows), (ref_header, ref_rows)) in enumerate(zip(blocks, ref_blocks)):
        if header != ref_header:
            failures.append(f"block {b}: columns {header} differ from reference {ref_header}")
            continue
        if len(rows) != len(ref_rows):
            failures.append(f"block {b}: {len(rows)} rows, reference has {len(ref_rows)}")
            continue
        for row, ref in zip(rows, ref_rows):
            for col, value, expected in zip(header, row, ref):
                if col in tolerances.get("ignore", []):
                    continue    # a timing column (cpuremain), not physics
                atol, rtol = tolerance_for(tolerances, col)
                diff = abs(value - expected)
                if not math.isfinite(value):
                    failures.append(f"step {row[0]:.0f} {col}: {value} is not finite")
                    continue
                worst[col] = max(worst.get(col, 0.0), diff)
                if diff > atol + rtol * abs(expected):
                    failures.append(f"step {row[0]:.0f} {col}: {value!r} vs reference {expected!r}"
                                    f" (diff {diff:.3g} > abs {atol:g} + rel {rtol:g})")
    return failures, worst


def run_checks(blocks, checks):
    failures = []
    notes = []
    for check in checks:
        col = check["column"]
        values = []
        for header, rows in blocks:
            if col in header:
                k = header.index(col)
                values += [r[k] for r in rows]
        if not values:
            failures.append(f"check: column {col} not found")
            continue
        which = check.get("row", "all")
        if which == "last":
            values = values[-1:]
        elif which == "first":
            values = values[:1]
        elif which == "steps":
            # every row but each block's first (the state a run starts from)
            values = []
            for header, rows in blocks:
                if col in header:
                    k = header.index(col)
                    values += [r[k] for r in rows[1:]]
        label = check.get("what", col)
        if "max" in check:
            got = max(values)
            notes.append(f"{label}: max {got:.6g} (bound {check['max']:g})")
            if not got <= check["max"]:
                failures.append(f"{label}: {col} reaches {got!r} > {check['max']!r}")
        if "min" in check:
            got = min(values)
            notes.append(f"{label}: min {got:.6g} (bound {check['min']:g})")
            if not got >= check["min"]:
                failures.append(f"{label}: {col} falls to {got!r} < {check['min']!r}")
        if "peak" in check:
            got = max(values)
            notes.append(f"{label}: largest {got:.6g} (expected {check['peak']:g})")
            if got != check["peak"]:
                failures.append(f"{label}: largest {col} is {got!r}, expected {check['peak']!r}")
        if "abs_max" in check:
            got = max(abs(v) for v in values)
            notes.append(f"{label}: max |.| {got:.6g} (bound {check['abs_max']:g})")
            if not got <= check["abs_max"]:
                failures.append(f"{label}: |{col}| reaches {got!r} > {check['abs_max']!r}")
    return failures, notes


def read_dump(path):
    """Atom rows of a LAMMPS text dump: {id: [values]}, with the column names."""
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    names = lines[k].split()[2:]
    atoms = {}
    for line in lines[k + 1:]:
        fields = line.split()
        atoms[int(fields[0])] = [float(f) for f in fields[1:]]
    return names[1:], atoms


def compare_dumps(a, b):
    names, atoms_a = read_dump(a)
    _, atoms_b = read_dump(b)
    if set(atoms_a) != set(atoms_b):
        return math.inf, "atom IDs differ"
    worst, where = 0.0, ""
    for tag in atoms_a:
        for name, x, y in zip(names, atoms_a[tag], atoms_b[tag]):
            d = abs(x - y)
            if d > worst or not math.isfinite(d):
                worst, where = d, f"atom {tag} {name}"
    return worst, where


def compare_rows(log, other):
    """largest difference of the thermo rows two logs share (same step and columns), and their
    number"""
    rows = {}
    for header, block in parse_thermo(other):
        for row in block:
            rows[row[0]] = (header, row)
    worst, compared = 0.0, 0
    for header, block in parse_thermo(log):
        for row in block:
            if row[0] not in rows or rows[row[0]][0] != header:
                continue
            compared += 1
            for a, b in zip(row, rows[row[0]][1]):
                d = abs(a - b)
                worst = max(worst, d if math.isfinite(d) else math.inf)
    return worst, compared


def case_input(case):
    return os.path.join(HERE, case["input"])


def host_input(case, host, workdir):
    """the case's input for the host: the LAMMPS input itself, or (LIGGGHTS) the input with the host's
    substitutions (regular expressions, in order: those of every case, then the case's own) applied,
    written into workdir"""
    path = case_input(case)
    if host is None:
        return path
    text = open(path).read()
    for pattern, replacement in host["substitutions"] + host["case"].get("substitutions", []):
        text, n = re.subn(pattern, replacement, text, flags=re.M)
    derived = os.path.join(workdir, os.path.basename(path) + ".liggghts")
    with open(derived, "w") as fh:
        fh.write(text)
    return derived


def align_header(header, ref_header):
    """LIGGGHTS prints c_wet[1] as wet[1] and cuts long names (f_before[1] as before[1): the
    reference's names if every column is the reference's, so shortened"""
    if len(header) != len(ref_header):
        return header
    for h, r in zip(header, ref_header):
        short = re.sub(r"^[cvf]_", "", r)
        if h != r and not (h and short.startswith(h)):
            return header
    return list(ref_header)


def run_case(args, name, case):
    np_ = args.np
    workdir = tempfile.mkdtemp(prefix=f"wetlb-{name}-{np_}-")
    failures, notes = [], []
    try:
        case_in = host_input(case, args.host_config, workdir)
        # files the input reads by a relative name (molecule files), next to it in workdir
        for name_ in case.get("files", []):
            shutil.copy(os.path.join(HERE, name_), workdir)
        extra = case.get("args", [])
        kind = case.get("kind", "thermo")
        start = time.time()
        def run_restart_modes(after_full=None):
            """the input with mode full, first and second; returns the full and second logs"""
            logs = {}
            for mode in ("full", "first", "second"):
                # restart_np: the ranks that read the restart file (default: the same)
                ranks = case.get("restart_np", np_) if mode == "second" else np_
                rc, text, screen = run_lammps(args.lmp, case_in, ranks, workdir,
                                              extra + ["-var", "mode", mode])
                if rc != 0:
                    failures.append(f"lmp ({mode}) exited with {rc}:\n{screen[-3000:]}")
                logs[mode] = text
                if mode == "full" and after_full:
                    after_full()
            return logs["full"], logs["second"]

        if kind == "restart_thermo":
            full_log, log = run_restart_modes()
            if not failures:
                worst, compared = compare_rows(log, full_log)
                notes.append(f"restart: {compared} thermo rows, largest difference {worst:.3g}")
                if compared == 0:
                    failures.append("restart: no common thermo rows")
                elif worst > case.get("max_difference", 0.0):
                    failures.append(f"restart differs from the straight run by {worst!r}")
        elif kind == "restart":
            def keep_full_dump():
                if os.path.exists(os.path.join(workdir, case["dump"])):
                    shutil.move(os.path.join(workdir, case["dump"]),
                                os.path.join(workdir, "full.dump"))

            _, log = run_restart_modes(keep_full_dump)
            if not failures:
                diff, where = compare_dumps(os.path.join(workdir, "full.dump"),
                                            os.path.join(workdir, case["dump"]))
                notes.append(f"restart: largest difference {diff:.3g} ({where or 'none'})")
                if diff > case.get("max_difference", 0.0):
                    failures.append(f"restart differs by {diff!r} at {where}")
        else:
            rc, log, screen = run_lammps(args.lmp, case_in, np_, workdir, extra)
            if rc != 0:
                failures.append(f"lmp exited with {rc}:\n{screen[-3000:]}")
            if "nan" in log.lower().split() or re.search(r"\bnan\b", log, re.I):
                failures.append("the log contains NaN")
            for text in case.get("forbid", []):
                found = [line for line in (screen + log).splitlines() if text in line]
                if found:
                    failures.append(f"the output contains {text!r}: {found[0]}")
            for text in case.get("require", []):
                if text not in screen + log:
                    failures.append(f"the output lacks {text!r}")
        elapsed = time.time() - start
        if failures:
            return failures, notes
        blocks = parse_thermo(log)
        if not blocks:
            failures.append("no thermo output in the log")
            return failures, notes
        if args.host_config is not None:
            # LIGGGHTS's header against the reference's (checks name the reference's columns)
            ref = reference_log(case.get("reference_case", name), case.get("reference_np", np_))
            if ref is not None:
                ref_blocks = parse_thermo(open(ref).read())
                blocks = [(align_header(h, rb[0]) if b < len(ref_blocks) else h, rows)
                          for b, ((h, rows), rb) in enumerate(zip(blocks, ref_blocks + [None] * len(blocks)))]
        f, n = run_checks(blocks, case.get("checks", []))
        failures += f
        notes += n
        if kind == "compare":
            # the same input on one rank, then the dump must agree
            serial = os.path.join(workdir, "serial")
            os.makedirs(serial)
            rc, _, screen = run_lammps(args.lmp, case_in, 1, serial, extra)
            if rc != 0:
                failures.append(f"lmp on 1 rank exited with {rc}:\n{screen[-3000:]}")
            else:
                diff, where = compare_dumps(os.path.join(serial, case["dump"]),
                                            os.path.join(workdir, case["dump"]))
                notes.append(f"1 vs {np_} ranks: largest difference {diff:.3g} ({where or 'none'})")
                if diff > case.get("max_difference", 0.0):
                    failures.append(f"1 vs {np_} ranks differ by {diff!r} at {where}")
        if "baseline" in case:
            # the same input with other arguments (another scheme), on baseline np ranks: the thermo
            # rows both print must agree within baseline max_difference
            base = case["baseline"]
            bdir = os.path.join(workdir, "baseline")
            os.makedirs(bdir)
            rc, base_log, screen = run_lammps(args.lmp, case_in, base.get("np", np_), bdir,
                                              base.get("args", []))
            if rc != 0:
                failures.append(f"lmp (baseline) exited with {rc}:\n{screen[-3000:]}")
            else:
                worst, compared = compare_rows(log, base_log)
                notes.append(f"vs baseline {' '.join(base.get('args', []))} on "
                             f"{base.get('np', np_)} rank(s): {compared} thermo rows, largest "
                             f"difference {worst:.3g}")
                if compared == 0:
                    failures.append("baseline: no common thermo rows")
                elif worst > base.get("max_difference", 0.0):
                    failures.append(f"differs from the baseline by {worst!r}")
        ref_np = case.get("reference_np", np_)
        # a case may be judged by another case's reference log (the same flow by another scheme)
        ref_name = case.get("reference_case", name)
        ref = reference_log(ref_name, ref_np)
        if args.update and (ref_np != np_ or ref_name != name):
            notes.append(f"compared with the {ref_np}-rank reference of {ref_name}, not written")
        elif args.update:
            stamp = time.strftime("%d%b%y").lstrip("0")
            target = os.path.join(REFERENCE_DIR, f"log.{stamp}.{name}.g++.{np_}")
            if ref and ref != target:
                os.remove(ref)
            shutil.copy(os.path.join(workdir, "log.lammps"), target)
            notes.append(f"reference written: {os.path.relpath(target, HERE)}")
        writes = args.update and ref_np == np_ and ref_name == name
        if ref is None and "baseline" in case and "reference_case" not in case:
            pass    # judged by its baseline alone
        elif ref is None and case.get("reference") is False:
            pass    # judged by its own comparison alone (a restart case: straight against restarted)
        elif ref is None and not writes:
            failures.append(f"no reference log for {ref_name} on {ref_np} rank(s) in {REFERENCE_DIR}")
        elif ref is not None and not writes:
            f, worst = compare_thermo(blocks, parse_thermo(open(ref).read()),
                                      case.get("tolerance", {}))
            failures += f[:20]
            if worst:
                col = max(worst, key=worst.get)
                notes.append(f"vs {os.path.basename(ref)}: largest column difference "
                             f"{worst[col]:.3g} ({col})")
        notes.append(f"wall time {elapsed:.1f} s")
        return failures, notes
    finally:
        if not args.keep:
            shutil.rmtree(workdir, ignore_errors=True)
        else:
            print(f"kept {workdir}")


def run_error(args, name, case):
    workdir = tempfile.mkdtemp(prefix=f"wetlb-err-{name}-")
    try:
        # an input of its own, or another input (a scene) with arguments that make it bad
        input_path = (os.path.join(HERE, case["input"]) if "input" in case
                      else os.path.join(HERE, "inputs", "errors", f"in.{name}"))
        rc, log, screen = run_lammps(args.lmp, input_path, case.get("np", 1), workdir,
                                     case.get("args", []), timeout=120)
        failures, notes = [], []
        text = screen + log
        if "style" in case:    # a style of an optional LAMMPS package: skipped where it is absent
            kind, style = case["style"].split()
            if f"Unrecognized {kind} style '{style}'" in text:
                return None, [f"SKIP: this LAMMPS has no {case['style']}"]
        if rc == 0:
            failures.append("lmp finished normally; an ERROR was expected")
        if "ERROR" not in text:
            failures.append(f"no ERROR line (exit code {rc}):\n{text[-2000:]}")
        elif not any(e in text for e in case.get("expect_any", [case.get("expect")])):
            got = [line for line in text.splitlines() if "ERROR" in line]
            want = case.get("expect_any", [case.get("expect")])
            failures.append(f"expected ERROR containing one of {want!r}, got {got[:3]}")
        if re.search(r"Segmentation|signal \d+|core dumped", text):
            failures.append("lmp crashed")
        lines = [line for line in text.splitlines() if "ERROR" in line]
        notes.append(lines[0] if lines else "")
        return failures, notes
    finally:
        shutil.rmtree(workdir, ignore_errors=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--lmp", required=True, help="the lmp executable to test")
    parser.add_argument("--case", help="a case of regression.json")
    parser.add_argument("--error", help="a bad-input case of regression.json")
    parser.add_argument("--np", type=int, default=1, help="MPI ranks")
    parser.add_argument("--update", action="store_true", help="write the reference log")
    parser.add_argument("--keep", action="store_true", help="keep the work directory")
    parser.add_argument("--list", action="store_true", help="list cases as 'case np' lines")
    parser.add_argument("--plugin", help="load the styles from this plugin (plugin load) into "
                        "an lmp of a LAMMPS with the PLUGIN package")
    parser.add_argument("--host", choices=["lammps", "liggghts"], default="lammps",
                        help="the program --lmp is: LAMMPS (default) or LIGGGHTS")
    args = parser.parse_args()
    global PLUGIN
    PLUGIN = args.plugin
    config = json.load(open(CONFIG))
    args.host_config = None
    if args.host != "lammps":
        host = json.load(open(HOST_CONFIGS[args.host]))
        if args.list:
            for name, case in host["cases"].items():
                for np_ in case["np"]:
                    print(f"case {name} {np_}")
            return 0
        if not os.path.exists(args.lmp):
            print(f"SKIP: {args.lmp} does not exist ({args.host} not installed or not built)")
            return SKIP
        if args.case and args.case not in host["cases"]:
            print(f"SKIP: {args.case} is not a {args.host} case ({os.path.basename(HOST_CONFIGS[args.host])})")
            return SKIP
        if args.error or args.update:
            parser.error(f"--host {args.host} runs --case only, against the LAMMPS reference logs")
        args.host_config = {"substitutions": host.get("substitutions", []),
                            "case": host["cases"].get(args.case, {})}
    if args.list:
        for name, case in config["cases"].items():
            for np_ in case["np"]:
                print(f"case {name} {np_}")
        for name in config["errors"]:
            print(f"error {name}")
        return 0
    if args.case:
        case = config["cases"].get(args.case)
        if args.host_config is not None and "base" in args.host_config["case"]:
            # a host-only variant of a case: its input, reference log and checks
            base = args.host_config["case"]["base"]
            case = dict(config["cases"][base])
            case.setdefault("reference_case", base)
        failures, notes = run_case(args, args.case, case)
        label = f"{args.case} on {args.np} rank(s)"
        if args.host != "lammps":
            label += f" ({args.host})"
    elif args.error:
        errors = dict(config["errors"], **config.get("plugin_errors", {}))
        failures, notes = run_error(args, args.error, errors[args.error])
        label = f"bad input {args.error}"
        if failures is None:
            print(notes[0])
            return SKIP
    else:
        parser.error("give --case or --error")
    for note in notes:
        print(f"  {note}")
    if failures:
        print(f"FAIL {label}")
        for f in failures:
            print(f"  {f}")
        return 1
    print(f"PASS {label}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
