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


def test_a_regression_with_a_python_row_runs_it_in_every_case_process(tmp_path):
    """occloop regress runs each case in a child process of its own: each must find the planner's
    module as the parent did."""
    binary = os.environ.get("OCCLOOP_BINARY", str(ROOT / "build" / "bin" / "occloop"))
    config = tmp_path / "regress_python.yaml"
    config.write_text(
        f'rows:\n  - {{name: "{PYTHON_ROW}", source: gt_boxes, rasterizer: boxes,\n'
        f'     planner: {ROOT}/configs/planners/python_route_follower.yaml}}\n'
        "params: {replan_rate_hz: 10, controller: lqr_pid, end_on_collision: true}\n"
        f"scoring: {ROOT}/configs/scoring/nuplan_closedloop.yaml\n")
    run = subprocess.run([binary, "regress", "scenarios", "--filter", "smoke", "--config", str(config), "--jobs", "2",
                          "--out", str(tmp_path / "out")], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert run.returncode in (0, 2), run.stdout + run.stderr  # 2: a case failed its criteria, not an error
    cases = [json.loads(line) for line in (tmp_path / "out" / "results.jsonl").read_text().splitlines()]
    assert len(cases) == 3 and {c["row"] for c in cases} == {PYTHON_ROW}
    assert all(c["status"] != "error" for c in cases), cases
    assert all(c["metrics"]["progress_ratio"] > 0.1 for c in cases), cases
