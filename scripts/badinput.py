#!/usr/bin/env python3
"""The bad-input suite: malformed inputs to the subcommands, as a careless user would give them.

    scripts/badinput.py [--occloop build/bin/occloop] [--out results/badinput] [--per-command N]
                        [--commands plan-viz,check-scenario,synth,info,...] [--seed S]

Each case is a config, table, occupancy file or command-line option with one mutation: a value
replaced by one outside any domain (0, -1, huge, NaN, infinity, a string, a list, a map, null, a
path that leaves the output folder), a key deleted, an unknown or duplicated key, a second YAML
document, a truncated or garbled file, an empty file, a folder or a missing path in its place; for
occupancy files, labels outside the class table, fractional or NaN labels, wrong shapes, a shape
whose product overflows, a missing member, a bad zip CRC; YAML whose aliases expand ten deep;
configs of absurd sizes (sizes); a table emptied, a FIFO or a row linking itself (tables). Commands: the configs of plan-viz,
check-scenario, synth, openloop, closedloop and train-gru; the nuScenes tables through info; the
occupancy files through render-occ, convert-occ and plan-viz (occ-files); and every option of
every subcommand (cli). openloop, closedloop, train-gru and the cli cases of openloop run on a tiny
synthetic set the suite makes first. Each case runs the subcommand in its own process with a time limit and is classified:
  rejected   non-zero exit with a message that names the file (or table) and no library internals
  accepted   exit 0 (a mutation can be valid: a weight of 0, a seed of -1 is refused only where
             the domain says so)
  unclear    non-zero exit whose message lacks the file or shows internals (std::bad_alloc,
             stoul, vector::reserve, an uncaught exception)
  crash      killed by a signal (SIGSEGV, SIGABRT, SIGFPE, ...)
  silent     exit 0 from a value that cannot be right, without a warning that names its table
  hang       still running at the time limit
  base-failed the suite's own unmutated config (one per command) did not run: the suite is broken
Writes <out>/cases.jsonl (one line per case: command, mutation, outcome, the message's last line)
and <out>/summary.md; exits 1 when any case crashed, hung or was unclear. Deterministic for a seed.
"""
import argparse
import copy
import json
import math
import os
import random
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
FIXTURES = ROOT.parent / "shared" / "fixtures"
sys.path.insert(0, str(ROOT / "fuzz"))
from make_seeds import npy, npz  # noqa: E402  (the .npy and .npz writers the fuzz seeds use)
BAD_VALUES = [0, -1, -1e9, 1e9, 1e308, float("nan"), float("inf"), "x", [], {}, None, True]
BAD_OPTION_VALUES = ["0", "-1", "-5", "1e308", "nan", "inf", "x", "", "../../../occloop-escape", "/dev/null",
                     "18446744073709551617"]
ALL_COMMANDS = "plan-viz,check-scenario,synth,info,tables,sizes,openloop,closedloop,train-gru,occ-files,cli"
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
            out.append((f"{'.'.join(map(str, path))} = {v!r}", yaml.safe_dump(t, sort_keys=False), "file", v))
    for key in list(tree) if isinstance(tree, dict) else []:
        t = copy.deepcopy(tree)
        del t[key]
        out.append((f"delete {key}", yaml.safe_dump(t, sort_keys=False), "file", None))
    first = text.strip().splitlines()
    first_key = next((l for l in first if l and not l.startswith((" ", "#", "-"))), "x: 1")
    out += [(f"YAML aliases ({shape})", bomb, "file", None, True) for shape, bomb in alias_bombs(text)]
    out += [("unknown key", text + "\nno_such_setting: 1\n", "file"),
            ("duplicate key", text + "\n" + first_key + "\n", "file"),
            ("second document", text + "\n---\n" + text, "file"),
            ("truncated", text[: len(text) // 2], "file"),
            ("garbage", "\x00\xff{[: ,'\n\t- ]]" * 20, "file"),
            ("empty", "", "file"),
            ("a folder", None, "folder"),
            ("missing", None, "missing")]
    return [m + (None, False)[len(m) - 3:] if len(m) < 5 else m for m in out]


def nested_anchors(indent, levels=10):
    """`levels` anchors, each a list of ten aliases of the one before: 10^levels nodes once expanded."""
    lines = [indent + "a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    lines += [indent + f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 10) + "]" for k in range(1, levels)]
    return "\n".join(lines) + "\n"


def alias_bombs(text):
    """The "billion laughs" shapes: ten levels under an unknown top-level key; five levels (under the
    bound alone) used twelve times as a list of cost mappings or as a mapping's values (a vehicle
    mix), so that the bound is crossed where they are used; an anchor that holds its own alias."""
    anchors = "bomb_anchors:\n" + nested_anchors("  ", 5)
    costs = "[" + ", ".join(["{name: *a4}"] * 12) + "]"
    mix = "{" + ", ".join(f"m{k}: *a4" for k in range(12)) + "}"
    return [("an unknown key", text + "\nbomb_anchors:\n" + nested_anchors("  ")),
            ("a list of mappings", anchors + text + f"\ncosts: {costs}\n"),
            ("a mapping's values", anchors + text + f"\nvehicle_mix: {mix}\n"),
            ("an anchor holding its own alias", text + "\nbomb_loop: &loop [*loop]\n")]


def value_names(value):
    """A string value the mutation set also identifies the problem when a message names it (a path)."""
    if isinstance(value, float) and not math.isfinite(value):
        return []
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = str(value)
    return [value] if isinstance(value, str) and len(value) > 3 else []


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


def table_structure_cases(dataroot, work):
    """Each reading command (info --strict, render, plan-viz) on the fixture with one table emptied
    ([]), a FIFO in a table's place (a reader that opens it would wait forever) and a row whose
    prev / next names itself: a clear error or an empty result, never a crash or a hang."""
    commands = {"info": lambda root: ["info", str(root), "--strict"],
                "render": lambda root: ["render", str(root), "--out", str(work / "out")],
                "plan-viz": lambda root: ["plan-viz", "--dataroot", str(root), "--out", str(work / "out.png")]}
    edits = []
    for table in sorted((dataroot / "v1.0-mini").glob("*.json")):
        edits.append((f"{table.name} = []", table.name, "[]", "file"))
    edits.append(("sample.json is a FIFO", "sample.json", None, "fifo"))
    for table in ("sample", "sample_data", "sample_annotation"):
        rows = json.loads((dataroot / "v1.0-mini" / f"{table}.json").read_text())
        rows[0]["next"] = rows[0]["token"]
        edits.append((f"{table}.json row 0 next = its own token", f"{table}.json", json.dumps(rows), "file"))
    # Values that cannot be right: render must say it drew on a broken set (a warning naming them)
    for table, field, value in [("ego_pose", "translation", [1e308, 0.0, 0.0]),
                                ("sample_annotation", "size", [-1.0, 2.0, 1.5]),
                                ("ego_pose", "rotation", [0.0, 0.0, 0.0, 0.0]),
                                ("calibrated_sensor", "camera_intrinsic", [[0.0] * 3] * 3),
                                ("sample_annotation", "instance_token", "0" * 32)]:
        rows = json.loads((dataroot / "v1.0-mini" / f"{table}.json").read_text())
        row = next(r for r in rows if field != "camera_intrinsic" or r[field])
        row[field] = value
        yield {"command": "tables", "input": "render", "mutation": f"{table}.json {field} = {value!r}",
               "table": f"{table}.json", "text": json.dumps(rows), "table_kind": "file", "must_warn": True,
               "argv_of_root": commands["render"], "timeout": 30, "always": True, "names": [table]}
    # info on every edit; the slower drawing commands on the tables they read a sample through
    drawn = {"sample.json", "sample_data.json", "sample_annotation.json", "ego_pose.json", "calibrated_sensor.json"}
    for (mutation, table, text, kind) in edits:
        for command, argv_of in commands.items():
            if command != "info" and (table not in drawn or "own token" in mutation):
                continue
            yield {"command": "tables", "input": command, "mutation": mutation, "table": table, "text": text,
                   "table_kind": kind, "argv_of_root": argv_of, "timeout": 30, "always": True,
                   "names": [table.removesuffix(".json")]}


def empty_table_replays(tiny, work):
    """The replaying commands (openloop, closedloop on logs) on the tiny set with a table emptied."""
    config = work / "empty_tables_openloop.yaml"
    config.write_text(openloop_base())
    commands = {"openloop": lambda root: ["openloop", "--config", str(config), "--dataroot", str(root),
                                          "--out", str(work / "out")],
                "closedloop": lambda root: ["closedloop", "--dataroot", str(root), "--version", "v1.0-synth",
                                            "--split", "synth_val", "--out", str(work / "out")]}
    for table in ("sample.json", "sample_annotation.json", "ego_pose.json"):
        for command, argv_of in commands.items():
            yield {"command": "tables", "input": command, "mutation": f"tiny set {table} = []", "table": table,
                   "text": "[]", "table_kind": "file", "set": tiny, "argv_of_root": argv_of, "timeout": 60,
                   "always": True, "names": [table.removesuffix(".json")], "cwd": ROOT}


def absurd_size_cases(occ, work):
    """Configs whose sizes multiply past what can be allocated: refused naming the keys and the
    product, before anything is allocated (not std::bad_alloc)."""
    def values(n, step):
        return "[" + ", ".join(f"{k * step:.6g}" for k in range(n)) + "]"
    lattice = ("planner: sampling\nparams:\n  sampler:\n    name: lattice\n    lattice:\n"
               f"      speeds: {values(1000, 0.01)}\n      accelerations: {values(1000, 0.001)}\n"
               f"      curvatures: {values(1000, 0.0001)}\n      curvature_rates: {values(100, 0.0001)}\n")
    # the aliased value lists inside the grid, so that only the size check can refuse it
    sweep = "grid:\n  costs.safety.w0: &six ['1', '2', '3', '4', '5', '6']\n" + "".join(
        f"  costs.safety.w{k}: *six\n" for k in range(1, 16))
    yield {"command": "sizes", "input": "lattice_huge.yaml", "mutation": "1000 x 1000 x 1000 x 100 lattice",
           "text": lattice, "kind": "file", "timeout": 30, "always": True, "names": ["candidates per plan; at most"],
           "argv_of": lambda f: ["plan-viz", "--occupancy", str(occ), "--planner", str(f), "--out", str(work / "out.png")]}
    yield {"command": "sizes", "input": "sweep_huge.yaml", "mutation": "6^16 grid variants (aliased lists)",
           "text": sweep, "kind": "file", "timeout": 30, "always": True, "names": ["variants; at most"],
           "argv_of": lambda f: ["sweep", "--config", str(f), "--out", str(work / "out")]}


# ---- occupancy files --------------------------------------------------------------------------

def occ3d_mutations(labels_npz):
    """(name, bytes) for the Occ3D fixture's labels.npz, one problem each."""
    with zipfile.ZipFile(labels_npz) as z:
        raw = {i.filename[:-4]: z.read(i.filename) for i in z.infolist()}
    data = {k: v[10 + struct.unpack("<H", v[8:10])[0]:] for k, v in raw.items()}
    n = len(data["semantics"])
    shape = (200, 200, 16)

    def with_member(name, blob, drop=None):
        m = dict(raw)
        if blob is None:
            del m[name]
        else:
            m[name] = blob
        return npz(m, True)

    sem64 = bytearray(b"".join(struct.pack("<q", b) for b in data["semantics"]))
    sem64[8 * 1000:8 * 1001] = struct.pack("<q", 259)
    semf = bytearray(b"".join(struct.pack("<f", float(b)) for b in data["semantics"]))
    semf[4 * 5:4 * 6] = struct.pack("<f", 3.7)
    maskf = bytearray(b"".join(struct.pack("<f", float(b)) for b in data["mask_camera"]))
    maskf[0:4] = struct.pack("<f", float("nan"))
    sem_bad_label = bytearray(data["semantics"])
    sem_bad_label[77] = 200
    stored = bytearray(npz(raw, False))
    at = stored.find(data["mask_lidar"][:64])
    stored[at + 5000] ^= 0x55
    out = [("semantics label 259 (int64)", with_member("semantics", npy("<i8", shape, bytes(sem64)))),
           ("semantics label 3.7 (float32)", with_member("semantics", npy("<f4", shape, bytes(semf)))),
           ("semantics label 200 (uint8)", with_member("semantics", npy("|u1", shape, bytes(sem_bad_label)))),
           ("mask_camera NaN (float32)", with_member("mask_camera", npy("<f4", shape, bytes(maskf)))),
           ("semantics shape (200, 200, 15)", with_member("semantics", npy("|u1", (200, 200, 15), data["semantics"][: n - n // 16]))),
           ("semantics shape product overflows", with_member("semantics", npy("|u1", (2 ** 62, 8, 1), data["semantics"][:64]))),
           ("semantics 2-d", with_member("semantics", npy("|u1", (40000, 16), data["semantics"]))),
           ("semantics dtype <c8", with_member("semantics", npy("<c8", shape, data["semantics"] * 8))),
           ("semantics dtype object", with_member("semantics", npy("|O", shape, data["semantics"]))),
           ("semantics header garbled", with_member("semantics", raw["semantics"][:20] + b"}}}" + raw["semantics"][23:])),
           ("no semantics member", with_member("semantics", None)),
           ("mask_lidar CRC mismatch (stored)", bytes(stored)),
           ("truncated", (labels_npz.read_bytes())[: labels_npz.stat().st_size // 2]),
           ("not a zip", b"\x00\xff{[: ,'\n" * 50),
           ("empty", b"")]
    return out


def openocc_v1_mutations(occ_npy):
    """(name, bytes) for an OpenOcc v1 _occ.npy ((N, 2) int64 rows [flat index, class])."""
    raw = occ_npy.read_bytes()
    body = raw[10 + struct.unpack("<H", raw[8:10])[0]:]
    rows = len(body) // 16

    def edit(row, col, value, fmt="<q"):
        b = bytearray(body)
        b[16 * row + 8 * col:16 * row + 8 * col + 8] = struct.pack(fmt, value)
        return npy("<i8", (rows, 2), bytes(b))

    return [("class 17", edit(3, 1, 17)), ("class -1", edit(3, 1, -1)), ("flat index past the grid", edit(0, 0, 640000)),
            ("flat index -5", edit(0, 0, -5)), ("shape (N, 3)", npy("<i8", (rows * 2 // 3, 3), body[: (rows * 2 // 3) * 24])),
            ("float rows 3.7", npy("<f8", (rows, 2), struct.pack("<dd", 12.0, 3.7) + body[16:])),
            ("rows claim more data", npy("<i8", (rows * 4, 2), body)),
            ("empty", b""), ("truncated", raw[: len(raw) // 2])]


# ---- command-line options -----------------------------------------------------------------------

def options_of(occloop, command):
    """The value-taking --options of a subcommand, from its --help."""
    text = subprocess.run([occloop, command, "--help"], capture_output=True, text=True, cwd=ROOT).stdout
    opts = []
    for line in text.splitlines():
        m = re.match(r"^\s+(?:-\w,)?(--[a-z][a-z0-9-]*)\s+([A-Z]+)(?=[\s:=]|$)", line)
        if m and m.group(1) != "--help":
            opts.append(m.group(1))
    return opts


def cli_cases(occloop, bases, timeout):
    """Every option of each command's base command line, set to each bad value in turn."""
    cases = []
    for command, base in bases.items():
        for opt in options_of(occloop, command):
            for v in BAD_OPTION_VALUES:
                argv = list(base)
                if opt in argv:
                    argv[argv.index(opt) + 1] = v
                else:
                    argv += [opt, v]
                cases.append({"command": "cli", "input": command, "mutation": f"{opt} {v!r}", "argv": argv,
                              "timeout": timeout, "names": [opt, v if v else opt]})
    return cases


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


def run(argv, timeout, names, cwd, must_warn=False):
    try:
        proc = subprocess.run(argv, capture_output=True, text=True, timeout=timeout, errors="replace", cwd=cwd)
        outcome, last = classify(proc, False, names)
        if must_warn and outcome == "accepted" and not ("warning" in proc.stderr and any(n in proc.stderr for n in names)):
            outcome = "silent"  # drew from a value that cannot be right without a word
        return outcome, last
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
        if isinstance(text, bytes):
            path.write_bytes(text)
        else:
            path.write_text(text)
    return path


def yaml_cases(command, sources, argv_of, timeout, work):
    """A project file's mutations, run from the project root (the file's relative paths resolve there);
    the first file's class cases (the alias shapes) always run, the rest are sampled."""
    for n, src in enumerate(sources):
        yield {"command": command, "input": str(src.relative_to(ROOT)), "mutation": "none (the file itself)",
               "text": src.read_text(), "kind": "file", "argv_of": argv_of, "timeout": timeout, "names": [src.name],
               "base": True, "cwd": ROOT}
        for mutation, text, kind, value, always in yaml_mutations(src.read_text()):
            yield {"command": command, "input": str(src.relative_to(ROOT)), "mutation": mutation, "text": text,
                   "kind": kind, "argv_of": argv_of, "timeout": timeout, "names": [src.name] + value_names(value),
                   "cwd": ROOT, "always": always and n == 0}


# ---- the tiny synthetic set and the base configs of the commands that run on it ------------------

def make_tiny_set(occloop, work):
    """configs/synth/tiny.yaml with three scenes (two to train on: train-gru holds one out), made once
    for the cases that need a dataroot."""
    root = work / "tiny"
    config = work / "tiny_synth.yaml"
    text = (ROOT / "configs/synth/tiny.yaml").read_text()
    config.write_text(text.replace("scenes: 2", "scenes: 3").replace("val_fraction: 0.5", "val_fraction: 0.34")
                      .replace("scene_seconds: 3.0", "scene_seconds: 5.0"))
    print("making the tiny synthetic set ...", flush=True)
    subprocess.run([occloop, "synth", "--config", str(config), "--out", str(root)], check=True, capture_output=True,
                   cwd=ROOT)
    return root


def openloop_base():
    return f"""version: v1.0-synth
split: synth_val
samples: {{past: 2, future: 6, occupancy_index: occupancy/openocc_v1/occ_gt_val.json}}
bootstrap: 50
seed: 0
max_samples: 3
rows:
  - {{name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: {ROOT}/configs/planners/stp3.yaml}}
  - {{name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: {ROOT}/configs/planners/stp3.yaml}}
"""


def closedloop_base():
    return f"""rows:
  - {{name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: {ROOT}/configs/planners/stp3_closedloop.yaml}}
scenarios:
  - {ROOT}/scenarios/stopped_vehicle.yaml
params: {{replan_rate_hz: 10, controller: lqr_pid, end_on_collision: true}}
scoring: {ROOT}/configs/scoring/nuplan_closedloop.yaml
bootstrap: 50
seed: 0
"""


def train_gru_base():
    return f"""version: v1.0-synth
train_split: synth_train
val_split: synth_val
selection_fraction: 0.5
samples: {{past: 2, future: 6}}
rows:
  - {{name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: {ROOT}/configs/planners/stp3.yaml}}
model: {{hidden: 16, in_channels: 9, bev_downsample: 4, steps: 6}}
training: {{learning_rate: 0.0005, weight_decay: 0.01, grad_clip: 35.0, batch_size: 2, seed: 0}}
epochs: 1
max_train_samples: 0
max_val_samples: 4
"""


def text_cases(command, name, text, argv_of, timeout):
    """The base config itself (which must be accepted), then its mutations."""
    yield {"command": command, "input": name, "mutation": "none (the base config)", "text": text, "kind": "file",
           "argv_of": argv_of, "timeout": timeout, "names": [name], "base": True}
    for mutation, t, kind, value, always in yaml_mutations(text):
        yield {"command": command, "input": name, "mutation": mutation, "text": t, "kind": kind,
               "argv_of": argv_of, "timeout": timeout, "names": [name] + value_names(value), "always": always}


def byte_cases(command, name, mutations, argv_of, timeout):
    extra = [("a folder", None, "folder"), ("missing", None, "missing")]
    for mutation, data, kind in [(m, d, "file") for m, d in mutations] + extra:
        yield {"command": command, "input": name, "mutation": mutation, "text": data, "kind": kind,
               "argv_of": argv_of, "timeout": timeout, "names": [name]}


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
    if "sizes" in args.commands and occ.exists():
        cases += list(absurd_size_cases(occ, work))
    if "tables" in args.commands and nus.exists():
        cases += list(table_structure_cases(nus, work))
    needs_set = {"openloop", "closedloop", "train-gru", "cli", "tables"} & set(args.commands)
    tiny = make_tiny_set(args.occloop, work) if needs_set else None
    if "tables" in args.commands and tiny:
        cases += list(empty_table_replays(tiny, work))
    if "openloop" in args.commands:
        cases += text_cases("openloop", "openloop.yaml", openloop_base(),
                            lambda f: ["openloop", "--config", str(f), "--dataroot", str(tiny), "--out", str(work / "out")], 120)
    if "closedloop" in args.commands:
        cases += text_cases("closedloop", "closedloop.yaml", closedloop_base(),
                            lambda f: ["closedloop", "--config", str(f), "--out", str(work / "out")], 180)
    if "train-gru" in args.commands:
        cases += text_cases("train-gru", "train_gru.yaml", train_gru_base(),
                            lambda f: ["train-gru", "--config", str(f), "--dataroot", str(tiny), "--out", str(work / "out")], 180)
    if "occ-files" in args.commands and occ.exists():
        for cmd, argv_of in [("render-occ", lambda f: ["render-occ", str(f), "--out", str(work / "out.png")]),
                             ("convert-occ", lambda f: ["convert-occ", str(f), str(work / "out"), "--to", "openocc_v1"]),
                             ("plan-viz", lambda f: ["plan-viz", "--occupancy", str(f), "--classes", "full",
                                                     "--out", str(work / "out.png")])]:
            cases += [dict(c, command="occ-files") for c in byte_cases(cmd, "labels.npz", occ3d_mutations(occ), argv_of, 60)]
        v1 = work / "v1"
        subprocess.run([args.occloop, "convert-occ", str(occ), str(v1), "--to", "openocc_v1", "--scene", "s",
                        "--sample", "t"], check=True, capture_output=True, cwd=ROOT)
        for m, data in openocc_v1_mutations(v1 / "s" / "t_occ.npy"):
            cases.append({"command": "occ-files", "input": "t_occ.npy", "mutation": m, "text": data, "kind": "file",
                          "argv_of": lambda f: ["render-occ", str(f), "--out", str(work / "out.png")], "timeout": 60,
                          "names": ["t_occ.npy"], "place_in": v1 / "s"})
    if "cli" in args.commands and occ.exists() and nus.exists():
        planner = str(ROOT / "configs/planners/stp3.yaml")
        cfg = work / "cli_openloop.yaml"
        cfg.write_text(openloop_base())
        bases = {"plan-viz": ["plan-viz", "--occupancy", str(occ), "--classes", "full", "--planner", planner,
                              "--out", str(work / "out.png")],
                 "render": ["render", str(nus), "--out", str(work / "out")],
                 "render-occ": ["render-occ", str(occ), "--out", str(work / "out.png")],
                 "convert-occ": ["convert-occ", str(occ), str(work / "out"), "--to", "openocc_v1"],
                 "info": ["info", str(nus)],
                 "check-scenario": ["check-scenario", str(ROOT / "scenarios/stopped_vehicle.yaml"), "--out", str(work / "out")],
                 "openloop": ["openloop", "--config", str(cfg), "--dataroot", str(tiny), "--out", str(work / "out")]}
        cases += cli_cases(args.occloop, bases, 120)
    rng = random.Random(args.seed)
    by_command = {}
    for c in cases:
        by_command.setdefault(c["command"], []).append(c)
    picked = []
    for command, cs in by_command.items():
        bases = [c for c in cs if c.get("base") or c.get("always")]  # the suite's bases and one case per class
        rest = [c for c in cs if not (c.get("base") or c.get("always"))]
        picked += bases + (rest if len(rest) <= args.per_command else rng.sample(rest, args.per_command))
    return picked


def info_dataroot(work, table, text, kind="file", source=FIXTURES / "nuscenes-1frame"):
    """A copy of a dataroot's tables (the nuScenes fixture's by default) with one table replaced
    (everything else linked); kind "fifo" puts a named pipe with no writer in its place."""
    root = work / "nus"
    if root.exists():
        shutil.rmtree(root)
    root.mkdir()
    version = "v1.0-mini"
    for sub in Path(source).iterdir():
        if sub.name.startswith("v1.0"):
            shutil.copytree(sub, root / sub.name)
            version = sub.name
        else:
            os.symlink(sub, root / sub.name)
    (root / version / table).unlink()
    if kind == "fifo":
        os.mkfifo(root / version / table)
    else:
        (root / version / table).write_text(text)
    return root


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--occloop", default=str(ROOT / "build/bin/occloop"))
    ap.add_argument("--out", default=str(ROOT / "results/badinput"))
    ap.add_argument("--per-command", type=int, default=400)
    ap.add_argument("--commands", default=ALL_COMMANDS)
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
        cwd = work / "c1" / "c2" / "c3" / "c4" / "c5"  # "../../../x" from here stays inside the work folder
        cwd.mkdir(parents=True)
        cases = build_cases(args, work)
        for k, c in enumerate(cases):
            for stale in ("synth_out", "cs", "plan.png", "out", "out.png"):  # every case starts from nothing
                clear(work / stale)
            if "table" in c:
                root = info_dataroot(work, c["table"], c["text"], c.get("table_kind", "file"),
                                     c.get("set", FIXTURES / "nuscenes-1frame"))
                argv = c["argv_of_root"](root) if "argv_of_root" in c else ["info", str(root), "--strict"]
            elif "argv" in c:
                argv = c["argv"]
            else:
                f = place(c.get("place_in", work), Path(c["input"]).name, c["text"], c["kind"])
                argv = c["argv_of"](f)
            outcome, last = run([args.occloop] + argv, c["timeout"], c["names"], c.get("cwd", cwd),
                                c.get("must_warn", False))
            if c.get("base") and outcome != "accepted":
                outcome = "base-failed"  # the suite's own base config must run
            counts.setdefault(c["command"], {}).setdefault(outcome, 0)
            counts[c["command"]][outcome] += 1
            log.write(json.dumps({"command": c["command"], "input": c["input"], "mutation": c["mutation"],
                                  "outcome": outcome, "message": last[:300]}) + "\n")
            log.flush()
            print(f"[{k + 1}/{len(cases)}] {c['command']} {c['input']}: {c['mutation']}: {outcome}", flush=True)
    kinds = ["rejected", "accepted", "unclear", "silent", "crash", "hang", "base-failed"]
    lines = ["| command | tried | " + " | ".join(kinds) + " |", "|---|---|" + "---|" * len(kinds)]
    for command, cs in counts.items():
        lines.append(f"| {command} | {sum(cs.values())} | " + " | ".join(str(cs.get(k, 0)) for k in kinds) + " |")
    (out / "summary.md").write_text("# Bad-input suite\n\n" + "\n".join(lines) + "\n")
    print("\n".join(lines))
    bad = sum(cs.get(k, 0) for cs in counts.values() for k in ("unclear", "silent", "crash", "hang", "base-failed"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
