"""The example planner written in Python drives a closed-loop scenario run by the occloop binary,
which embeds the interpreter."""
import json
import os
import subprocess

from conftest import ROOT

PYTHON_ROW = "Python route follower (boxes)"


def test_the_python_route_follower_drives_a_scenario_in_the_binary(tmp_path):
    binary = os.environ.get("OCCLOOP_BINARY", str(ROOT / "build" / "bin" / "occloop"))
    run = subprocess.run([binary, "closedloop", "--config", "configs/experiments/closedloop_python.yaml",
                          "--scenario", "scenarios/stopped_vehicle.yaml", "--row", PYTHON_ROW,
                          "--out", str(tmp_path / "out")], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    episodes = [json.loads(line) for line in (tmp_path / "out" / "results.jsonl").read_text().splitlines()]
    assert [e["row"] for e in episodes] == [PYTHON_ROW]
    episode = episodes[0]
    assert "error" not in episode and episode["steps"] > 100, episode
    assert episode["collisions_at_fault"] == 0, episode
    assert episode["progress_m"] > 5.0, episode


def test_run_closedloop_from_python_drives_the_python_planner_in_process(tmp_path):
    import occloop
    rows = occloop.run_closedloop(ROOT / "configs/experiments/closedloop_python.yaml", tmp_path / "out",
                                  scenario=str(ROOT / "scenarios/stopped_vehicle.yaml"), row=PYTHON_ROW)
    assert [r["row"] for r in rows if r["episodes"]] == [PYTHON_ROW]
    lines = occloop.read_results(tmp_path / "out")
    assert list(lines["row"]) == [PYTHON_ROW] and lines["collisions_at_fault"].iloc[0] == 0
