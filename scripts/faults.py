#!/usr/bin/env python3
"""Faults a long run must survive, made as a user meets them (ctest runs each by name):

    scripts/faults.py NAME [--occloop build/bin/occloop] [--work DIR]

  regress-sigkill     regress killed with SIGKILL mid-run, then rerun: the same case statuses and
                      scores as an uninterrupted run, and no process of the killed run left behind
  regress-child       a case's child process killed by a signal: the case is an error naming the
                      signal, the other cases run, and the rerun retries it (and only it)
  sweep-child         a sweep variant's process killed by a signal: reported with the signal, and
                      the rerun completes the variant
  closedloop-lock     a second closedloop into an --out in use is refused, naming the first's pid
  openloop-full-disk  openloop --export onto a full disk (a file-size limit stands in for it): a
                      clear error, and every line of results.jsonl still parses
  synth-full-disk     synth onto a full disk: a clear error, no scene marked done; the rerun
                      completes the set, equal to one made without the fault

Exits 0 when the fault was survived, 1 (with what went wrong) otherwise. The runs are tiny: a
2 x 2 grid town without traffic, 4-5 s episodes at 2 Hz, and the 2-scene synthetic set.
"""
import argparse
import hashlib
import json
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
NET = ("net: {generate: {kind: grid, grid_number: 2, grid_length: 200, lanes: 1, sidewalks: false, crossings: false}}\n"
       "world: {construction_zones_per_km: 0, walkers_per_km: 0, parking_lot_probability: 0, building_probability: 0,"
       " tree_probability: 0}\n")
FULL_DISK_BYTES = 256 * 1024  # the largest file a "full disk" lets a run write


class Fault(Exception):
    """The fault was not survived: what went wrong."""


def check(condition, what):
    if not condition:
        raise Fault(what)


def env():
    return dict(os.environ, SUMO_HOME=os.environ.get("SUMO_HOME", "/usr/share/sumo"), OCCLOOP_PROGRESS="lines")


def run(occloop, args, limit_bytes=None, timeout=600):
    """occloop with args to its end; with limit_bytes, on a "full disk" (writes past that size fail
    with EFBIG, SIGXFSZ ignored so the program sees the error instead of dying of the signal)."""
    def full_disk():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit_bytes, limit_bytes))
    proc = subprocess.run([occloop] + args, capture_output=True, text=True, errors="replace", env=env(), cwd=ROOT,
                          timeout=timeout, preexec_fn=full_disk if limit_bytes else None)
    return proc.returncode, proc.stdout + proc.stderr


def start(occloop, args, log):
    return subprocess.Popen([occloop] + args, stdout=log, stderr=subprocess.STDOUT, env=env(), cwd=ROOT)


def wait_for(condition, what, timeout=300):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if condition():
            return
        time.sleep(0.05)
    raise Fault(f"gave up waiting for {what} after {timeout} s")


def lines(path):
    return [l for l in Path(path).read_text().splitlines() if l.strip()] if Path(path).exists() else []


def children(pid):
    """The pids whose parent is pid (from /proc)."""
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def processes_naming(text):
    """The pids whose command line holds text (a run's output folder)."""
    out = []
    for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
        try:
            if text.encode() in cmdline.read_bytes():
                out.append(int(cmdline.parent.name))
        except OSError:
            continue
    return [p for p in out if p != os.getpid()]


def kill_first_child(proc, what):
    """SIGKILL the first child process of proc to appear (again if it ended before the signal)."""
    end = time.monotonic() + 300
    while time.monotonic() < end:
        for pid in children(proc.pid):
            try:
                os.kill(pid, signal.SIGKILL)
                return
            except ProcessLookupError:
                continue
        time.sleep(0.05)
    raise Fault(f"gave up waiting for {what}")


# ---- the tiny regression suite ----------------------------------------------------------------

def write_suite(work):
    suite = work / "suite"
    suite.mkdir(parents=True, exist_ok=True)
    (suite / "open_road.yaml").write_text("name: open_road\nduration: 4\n" + NET +
                                          "ego: {route: [A0B0], position: 20, speed: 5}\n")
    (suite / "blocked.yaml").write_text("name: blocked\nduration: 5\n" + NET +
                                        "actors: [{id: wall, type: truck, edge: A0B0, position: 40, speed: 0, stop_at: 0}]\n"
                                        "ego: {route: [A0B0], position: 20, speed: 8}\n"
                                        "expect: [{row: \"Constant velocity\", fails: [no_at_fault_collision], "
                                        "reason: it never brakes}]\n")
    rows = work / "rows.yaml"
    rows.write_text("rows:\n"
                    f"  - {{name: \"Constant velocity\", source: gt_boxes, rasterizer: boxes, planner: {ROOT}/configs/planners/constant_velocity.yaml}}\n"
                    f"  - {{name: Stop, source: gt_boxes, rasterizer: boxes, planner: {ROOT}/configs/planners/stop.yaml}}\n"
                    f"params: {{replan_rate_hz: 2}}\nscoring: {ROOT}/configs/scoring/nuplan_closedloop.yaml\n")
    return [str(suite), "--config", str(rows), "--jobs", "1"]


def case_results(out):
    """case/row -> (status, score) of a regression folder's results.jsonl (the last line per case)."""
    got = {}
    for l in lines(Path(out) / "results.jsonl"):
        try:
            j = json.loads(l)
        except json.JSONDecodeError:
            continue  # a line being appended while the run is polled
        if "case" in j:
            got[j["case"] + "/" + j["row"]] = (j["status"], j.get("metrics", {}).get("score"), j.get("message", ""))
    return got


def regress_sigkill(occloop, work):
    suite = write_suite(work)
    code, text = run(occloop, ["regress"] + suite + ["--out", str(work / "whole")])
    check(code == 0, f"the uninterrupted run failed ({code}):\n{text}")
    whole = case_results(work / "whole")
    check(len(whole) == 4, f"the uninterrupted run has {len(whole)} cases, not 4")
    out = work / "killed"
    with open(work / "killed.log", "w") as log:
        proc = start(occloop, ["regress"] + suite + ["--out", str(out)], log)
        wait_for(lambda: len(case_results(out)) >= 1, "the first case's result line")
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    check(len(case_results(out)) < 4, "the run finished before it was killed: the test proves nothing")
    wait_for(lambda: not processes_naming(str(out)), "the killed run's children to end", timeout=10)
    code, text = run(occloop, ["regress"] + suite + ["--out", str(out)])
    check(code == 0, f"the rerun failed ({code}):\n{text}")
    resumed = {k: v[:2] for k, v in case_results(out).items()}
    check(resumed == {k: v[:2] for k, v in whole.items()},
          f"statuses and scores differ:\n  rerun:         {resumed}\n  uninterrupted: {whole}")


def regress_child(occloop, work):
    suite = write_suite(work)
    out = work / "out"
    with open(work / "run.log", "w") as log:
        proc = start(occloop, ["regress"] + suite + ["--out", str(out)], log)
        kill_first_child(proc, "the first case's process")
        proc.wait()
    check(proc.returncode == 2, f"regress exited {proc.returncode}, not 2 (a case erred)")
    got = case_results(out)
    errors = [k for k, v in got.items() if v[0] == "error"]
    check(len(got) == 4 and len(errors) == 1, f"expected 4 cases, one an error: {got}")
    check("killed by signal 9" in got[errors[0]][2], f"the error does not name the signal: {got[errors[0]][2]!r}")
    code, text = run(occloop, ["regress"] + suite + ["--out", str(out)])
    check(code == 0, f"the rerun failed ({code}):\n{text}")
    check("4 cases (1 to run" in text, f"the rerun did not retry exactly the killed case:\n{text}")
    check(all(v[0] != "error" for v in case_results(out).values()), f"an error is left: {case_results(out)}")


# ---- the tiny synthetic set -------------------------------------------------------------------

def synth(occloop, out, limit_bytes=None, config=ROOT / "configs/synth/tiny.yaml"):
    return run(occloop, ["synth", "--config", str(config), "--out", str(out), "--threads", "1"], limit_bytes)


def replay_set(occloop, work):
    """The tiny set with 5 s scenes, long enough for a sample's 2 past and 6 future key frames."""
    config = work / "tiny_5s.yaml"
    config.write_text((ROOT / "configs/synth/tiny.yaml").read_text().replace("scene_seconds: 3.0", "scene_seconds: 5.0"))
    code, text = synth(occloop, work / "set", config=config)
    check(code == 0, f"synth failed ({code}):\n{text}")
    return work / "set"


def digest(root, parts=False):
    """path -> sha256 of every file of a set (or, with parts, of its .parts folder) but its lock."""
    got = {}
    for f in sorted(Path(root).rglob("*")):
        if f.is_file() and (parts or ".parts" not in f.relative_to(root).parts) and f.name != ".occloop.lock":
            got[str(f.relative_to(root))] = hashlib.sha256(f.read_bytes()).hexdigest()
    return got


def synth_full_disk(occloop, work):
    code, text = synth(occloop, work / "whole")
    check(code == 0, f"synth failed without the fault ({code}):\n{text}")
    code, text = synth(occloop, work / "full", FULL_DISK_BYTES)
    check(code != 0, "synth on a full disk exited 0")
    check("File too large" in text or "No space" in text or "write" in text.lower(),
          f"the error does not say what failed:\n{text[-2000:]}")
    # A part marked DONE must be whole: its files equal those of the set made without the fault.
    whole_parts, full_parts = digest(work / "whole" / ".parts", True), digest(work / "full" / ".parts", True)
    done = sorted(p.parent.name for p in (work / "full" / ".parts").glob("*/DONE"))
    for part in done:
        mine = {k: v for k, v in full_parts.items() if k.startswith(part + "/")}
        theirs = {k: v for k, v in whole_parts.items() if k.startswith(part + "/")}
        check(mine == theirs, f"part {part} is marked DONE but is not whole")
    check(not (work / "full" / "COMPLETE").exists(), "the set is marked COMPLETE")
    code, text = synth(occloop, work / "full")
    check(code == 0, f"the rerun failed ({code}):\n{text}")
    a, b = digest(work / "whole"), digest(work / "full")
    differ = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
    check(not differ, f"the completed set differs from one made without the fault in {len(differ)} files "
                      f"(first: {differ[:5]}; parts marked done at the fault: {done})")


def openloop_full_disk(occloop, work):
    replay_set(occloop, work)
    config = work / "openloop.yaml"
    config.write_text(f"""version: v1.0-synth
split: synth_val
samples: {{past: 2, future: 6, occupancy_index: occupancy/openocc_v1/occ_gt_val.json}}
bootstrap: 50
seed: 0
rows:
  - {{name: "Occupancy GT (full)", source: gt_occupancy, rasterizer: occupancy, classes: full,
     planner: {ROOT}/configs/planners/stp3.yaml}}
""")
    # The disk fills while results.jsonl grows (its third line crosses 1200 bytes; the exports are
    # ~2 KB each, so with --export the first export hits a 1900-byte disk first).
    for name, limit, export in [("results", 1200, []), ("export", 1900, ["--export", str(work / "export")])]:
        out = work / name
        code, text = run(occloop, ["openloop", "--config", str(config), "--dataroot", str(work / "set"), "--out",
                                   str(out)] + export, limit)
        check(code != 0, f"openloop ({name}) on a full disk exited 0")
        check("error" in text and ("too large" in text or "No space" in text),
              f"the error ({name}) does not say what failed:\n{text[-2000:]}")
        for k, l in enumerate(lines(out / "results.jsonl")):
            try:
                json.loads(l)
            except json.JSONDecodeError:
                raise Fault(f"{name}: results.jsonl line {k + 1} does not parse: {l[:200]!r}")
        code, text = run(occloop, ["openloop", "--config", str(config), "--dataroot", str(work / "set"), "--out",
                                   str(out)])
        check(code == 0, f"the rerun ({name}) after the full disk failed ({code}):\n{text[-2000:]}")
        samples = [r["samples"] for r in json.loads((out / "summary.json").read_text())]
        check(samples == [3], f"the rerun ({name}) did not complete the 3 samples: {samples}")


def closedloop_lock(occloop, work):
    suite = write_suite(work)
    out = work / "out"
    args = ["closedloop", "--config", suite[2], "--scenario", suite[0] + "/blocked.yaml", "--out", str(out)]
    lock = out / ".occloop.lock"
    with open(work / "first.log", "w") as log:
        first = start(occloop, args, log)
        try:
            wait_for(lambda: first.poll() is not None or (lock.exists() and f"pid {first.pid}" in lock.read_text()),
                     "the first run's lock")
            # Stopped (SIGSTOP) while it holds the folder: it still holds it when the second comes,
            # however loaded the machine.
            first.send_signal(signal.SIGSTOP)
            check(first.poll() is None, "the first run ended before it could be held")
            code, text = run(occloop, args)
            check(code != 0, "the second run into the same --out exited 0")
            check(f"pid {first.pid}" in text, f"the refusal does not name the first run's pid {first.pid}:\n{text}")
        finally:
            first.kill()
            first.wait()


def sweep_child(occloop, work):
    replay_set(occloop, work)
    experiment = work / "experiment.yaml"
    experiment.write_text(f"""version: v1.0-synth
split: synth_val
samples: {{past: 2, future: 6}}
bootstrap: 50
seed: 0
rows:
  - {{name: "Bbox GT", source: gt_boxes, rasterizer: boxes, planner: {ROOT}/configs/planners/stp3.yaml}}
""")
    config = work / "sweep.yaml"
    config.write_text(f"experiment: {experiment}\ngrid:\n  costs.comfort.weight: ['0.1', '1.0']\n")
    args = ["sweep", "--config", str(config), "--dataroot", str(work / "set"), "--out", str(work / "out"), "--jobs", "1"]
    with open(work / "run.log", "w") as log:
        proc = start(occloop, args, log)
        kill_first_child(proc, "the first variant's process")
        proc.wait()
    text = (work / "run.log").read_text()
    check(proc.returncode != 0, "the sweep exited 0 with a variant killed")
    check("FAILED (killed by signal 9" in text, f"the sweep does not say how the variant ended:\n{text}")
    code, text = run(occloop, args)
    check(code == 0, f"the rerun failed ({code}):\n{text}")
    check("missing" not in (work / "out" / "sweep.md").read_text(), "sweep.md still misses a variant")


FAULTS = {"regress-sigkill": regress_sigkill, "regress-child": regress_child, "sweep-child": sweep_child,
          "closedloop-lock": closedloop_lock, "openloop-full-disk": openloop_full_disk,
          "synth-full-disk": synth_full_disk}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("fault", choices=sorted(FAULTS))
    ap.add_argument("--occloop", default=str(ROOT / "build/bin/occloop"))
    ap.add_argument("--work", help="keep the runs in this folder (default: a temporary one)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix=f"occloop-fault-{args.fault}-") as tmp:
        work = Path(args.work or tmp)
        work.mkdir(parents=True, exist_ok=True)
        try:
            FAULTS[args.fault](str(Path(args.occloop).resolve()), work)
        except Fault as e:
            print(f"{args.fault}: NOT SURVIVED: {e}")
            return 1
    print(f"{args.fault}: survived")
    return 0


if __name__ == "__main__":
    sys.exit(main())
