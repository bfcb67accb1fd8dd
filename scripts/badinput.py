#!/usr/bin/env python3
"""The bad-input suite: malformed inputs to the subcommands, as a careless user would give them.

    scripts/badinput.py [--occloop build/bin/occloop] [--out results/badinput] [--per-command N]
                        [--commands plan-viz,check-scenario,synth,info] [--seed S]

Each case is a config or table with one mutation: a value replaced by one outside any domain (0,
-1, huge, NaN, infinity, a string, a list, a map, null), a key deleted, an unknown or duplicated
key, a second YAML document, a truncated or garbled file, an empty file, a folder or a missing path
in its place. Each case runs the subcommand in its own process with a time limit and is classified:
  rejected   non-zero exit with a message that names the file (or table) and no library internals
  accepted   exit 0 (a mutation can be valid: a weight of 0, a seed of -1 is refused only where
             the domain says so)
  unclear    non-zero exit whose message lacks the file or shows internals (std::bad_alloc,
             stoul, vector::reserve, an uncaught exception)
  crash      killed by a signal (SIGSEGV, SIGABRT, SIGFPE, ...)
  hang       still running at the time limit
Writes <out>/cases.jsonl (one line per case: command, mutation, outcome, the message's last line)
and <out>/summary.md; exits 1 when any case crashed, hung or was unclear. Deterministic for a seed.
"""
import argparse
import copy
import json
import math
import os
import random
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT.parent / "shared" / "fixtures"
BAD_VALUES = [0, -1, -1e9, 1e9, 1e308, float("nan"), float("inf"), "x", [], {}, None, True]
INTERNALS = ["bad_alloc", "stoul", "stoi", "stod", "vector::", "basic_string", "terminate called",
             "std::invalid_argument", "std::out_of_range", "what():", "Assertion", "out_of_range.4"]


def leaf_paths(node, prefix=()):
    """Every scalar's path in a YAML tree (keys and list indices)."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from leaf_paths(v, prefix + (k,))
    elif isinstance(node, list) and node:
        for i, v in enumerate(node):
            yield from leaf_paths(v, prefix + (i,))
    else:
        yield prefix


def set_path(tree, path, value):
    node = tree
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value


def yaml_mutations(text):
    """(name, new text or None for 'no file', kind) for one YAML file's mutations."""
    tree = yaml.safe_load(text)
    out = []
    for path in leaf_paths(tree):
        if not path:
            continue
        for v in BAD_VALUES:
            t = copy.deepcopy(tree)
            set_path(t, path, v)
            out.append((f"{'.'.join(map(str, path))} = {v!r}", yaml.safe_dump(t, sort_keys=False), "file"))
    for key in list(tree) if isinstance(tree, dict) else []:
        t = copy.deepcopy(tree)
        del t[key]
        out.append((f"delete {key}", yaml.safe_dump(t, sort_keys=False), "file"))
    first = text.strip().splitlines()
    first_key = next((l for l in first if l and not l.startswith((" ", "#", "-"))), "x: 1")
    out += [("unknown key", text + "\nno_such_setting: 1\n", "file"),
            ("duplicate key", text + "\n" + first_key + "\n", "file"),
            ("second document", text + "\n---\n" + text, "file"),
            ("truncated", text[: len(text) // 2], "file"),
            ("garbage", "\x00\xff{[: ,'\n\t- ]]" * 20, "file"),
            ("empty", "", "file"),
            ("a folder", None, "folder"),
            ("missing", None, "missing")]
    return out


def json_table_mutations(dataroot):
    """(name, table file, new text) for the first row of each nuScenes table."""
    out = []
    for table in sorted((dataroot / "v1.0-mini").glob("*.json")):
        rows = json.loads(table.read_text())
        if not rows:
            continue
        for field in rows[0]:
            for v in BAD_VALUES + ["", [1, 2], 18446744073709551615]:
                r = copy.deepcopy(rows)
                r[0][field] = v
                out.append((f"{table.name} row 0 {field} = {v!r}", table.name, json.dumps(r)))
            r = copy.deepcopy(rows)
            del r[0][field]
            out.append((f"{table.name} row 0 delete {field}", table.name, json.dumps(r)))
        text = table.read_text()
        out += [(f"{table.name} truncated", table.name, text[: len(text) // 2]),
                (f"{table.name} not a list", table.name, "{}"),
                (f"{table.name} duplicate key", table.name, text.replace('"token":', '"token": "x", "token":', 1))]
    return out


def classify(proc, timed_out, names):
    if timed_out:
        return "hang", ""
    message = (proc.stdout + proc.stderr).strip().splitlines()
    last = next((l for l in reversed(message) if l.strip()), "")
    if proc.returncode < 0 or proc.returncode >= 128:
        return "crash", last
    if proc.returncode == 0:
        return "accepted", last
    text = proc.stdout + proc.stderr
    if any(m in text for m in INTERNALS) or not any(n in text for n in names):
        return "unclear", last
    return "rejected", last


def run(argv, timeout, names):
    try:
        proc = subprocess.run(argv, capture_output=True, text=True, timeout=timeout, errors="replace")
        return classify(proc, False, names)
    except subprocess.TimeoutExpired:
        return classify(None, True, names)


def clear(path):
    if path.is_dir():
        shutil.rmtree(path)
    elif path.exists():
        path.unlink()


def place(work, name, text, kind):
    """The mutated file (or a folder, or nothing) at work/name."""
    path = work / name
    clear(path)
    if kind == "folder":
        path.mkdir()
    elif kind == "file":
        path.write_text(text)
    return path


def yaml_cases(command, sources, argv_of, timeout, work):
    for src in sources:
        for mutation, text, kind in yaml_mutations(src.read_text()):
            yield {"command": command, "input": str(src.relative_to(ROOT)), "mutation": mutation, "text": text,
                   "kind": kind, "argv_of": argv_of, "timeout": timeout, "names": [src.name]}


def build_cases(args, work):
    occ = FIXTURES / "occ3d-1frame" / "labels.npz"
    nus = FIXTURES / "nuscenes-1frame"
    cases = []
    if "plan-viz" in args.commands and occ.exists():
        planners = [ROOT / "configs/planners" / p for p in ("stp3.yaml", "stp3_speed_limit.yaml", "lattice.yaml")]
        cases += yaml_cases("plan-viz", planners, lambda f: ["plan-viz", "--occupancy", str(occ), "--classes", "full",
                                                             "--planner", str(f), "--out", str(work / "plan.png")], 60, work)
    if "check-scenario" in args.commands:
        scenarios = [ROOT / "scenarios" / s for s in ("stopped_vehicle.yaml", "construction_zone.yaml", "occluded_pedestrian.yaml")]
        cases += yaml_cases("check-scenario", scenarios, lambda f: ["check-scenario", str(f), "--out", str(work / "cs")], 60, work)
    if "synth" in args.commands:
        cases += yaml_cases("synth", [ROOT / "configs/synth/tiny.yaml"],
                            lambda f: ["synth", "--config", str(f), "--out", str(work / "synth_out")], 180, work)
    if "info" in args.commands and nus.exists():
        for mutation, table, text in json_table_mutations(nus):
            cases.append({"command": "info", "input": "nuscenes-1frame/v1.0-mini/" + table, "mutation": mutation,
                          "table": table, "text": text, "timeout": 60,
                          "names": [table] + [table.removesuffix(".json") + c for c in " :"]})  # problems name the table
    rng = random.Random(args.seed)
    by_command = {}
    for c in cases:
        by_command.setdefault(c["command"], []).append(c)
    picked = []
    for command, cs in by_command.items():
        picked += cs if len(cs) <= args.per_command else rng.sample(cs, args.per_command)
    return picked


def info_dataroot(work, table, text):
    """A copy of the nuScenes fixture's tables with one table replaced (sensor files linked)."""
    root = work / "nus"
    if root.exists():
        shutil.rmtree(root)
    shutil.copytree(FIXTURES / "nuscenes-1frame" / "v1.0-mini", root / "v1.0-mini")
    for sub in ("samples", "sweeps", "maps"):
        if (FIXTURES / "nuscenes-1frame" / sub).exists():
            os.symlink(FIXTURES / "nuscenes-1frame" / sub, root / sub)
    (root / "v1.0-mini" / table).write_text(text)
    return root


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--occloop", default=str(ROOT / "build/bin/occloop"))
    ap.add_argument("--out", default=str(ROOT / "results/badinput"))
    ap.add_argument("--per-command", type=int, default=400)
    ap.add_argument("--commands", default="plan-viz,check-scenario,synth,info")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    args.commands = args.commands.split(",")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, SUMO_HOME=os.environ.get("SUMO_HOME", "/usr/share/sumo"))
    os.environ.update(env)
    counts = {}
    with tempfile.TemporaryDirectory(prefix="occloop-badinput-") as tmp, open(out / "cases.jsonl", "w") as log:
        work = Path(tmp)
        cases = build_cases(args, work)
        for k, c in enumerate(cases):
            for stale in ("synth_out", "cs", "plan.png"):  # every case starts from nothing
                clear(work / stale)
            if c["command"] == "info":
                argv = ["info", str(info_dataroot(work, c["table"], c["text"])), "--strict"]
            else:
                f = place(work, Path(c["input"]).name, c["text"], c["kind"])
                argv = c["argv_of"](f)
            outcome, last = run([args.occloop] + argv, c["timeout"], c["names"])
            counts.setdefault(c["command"], {}).setdefault(outcome, 0)
            counts[c["command"]][outcome] += 1
            log.write(json.dumps({"command": c["command"], "input": c["input"], "mutation": c["mutation"],
                                  "outcome": outcome, "message": last[:300]}) + "\n")
            log.flush()
            print(f"[{k + 1}/{len(cases)}] {c['command']} {c['input']}: {c['mutation']}: {outcome}", flush=True)
    kinds = ["rejected", "accepted", "unclear", "crash", "hang"]
    lines = ["| command | tried | " + " | ".join(kinds) + " |", "|---|---|" + "---|" * len(kinds)]
    for command, cs in counts.items():
        lines.append(f"| {command} | {sum(cs.values())} | " + " | ".join(str(cs.get(k, 0)) for k in kinds) + " |")
    (out / "summary.md").write_text("# Bad-input suite\n\n" + "\n".join(lines) + "\n")
    print("\n".join(lines))
    bad = sum(cs.get(k, 0) for cs in counts.values() for k in ("unclear", "crash", "hang"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
