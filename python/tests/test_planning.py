"""Samples, PlanningStack, score and run_openloop on a small synthetic set."""
import numpy as np
import pytest

import occloop

BOXES_ROW = {"source": "gt_boxes", "rasterizer": "boxes", "classes": "vehicle_pedestrian",
             "planner": "configs/planners/stp3.yaml"}


@pytest.fixture(scope="module")
def samples(synth_set):
    ds = occloop.Dataset(synth_set, "v1.0-synth")
    # The tiny set's validation scene (splits.yaml) with its exact occupancy.
    return occloop.Samples(ds, {"past": 3, "future": 6, "scenes": ["synth-0001"],
                                "occupancy_index": "occupancy/openocc_v1/occ_gt_val.json"})


def test_samples_carry_the_experts_future_and_boxes(samples):
    assert len(samples) > 0 and len(samples.tokens) == len(samples)
    sample = samples.build(samples.tokens[0])
    assert sample.token == samples.tokens[0]
    future = sample.gt_future
    assert future.shape == (6, 5)
    np.testing.assert_allclose(future[:, 0], [0.5, 1.0, 1.5, 2.0, 2.5, 3.0])
    assert sample.command in ("left", "forward", "right")
    assert sample.boxes["center"].shape[1] == 3
    assert sample.occupancy is not None and sample.occupancy.labels.shape == (200, 200, 16)


def test_the_expert_scores_zero_l2_and_a_plan_is_scored_like_a_results_line(samples):
    sample = samples.build(samples.tokens[0])
    expert = occloop.score(sample, sample.gt_future)
    assert expert["l2"] == [0.0] * 6
    stack = occloop.PlanningStack(BOXES_ROW)
    assert stack.available, stack.missing
    plan = stack.plan(sample)
    trajectory = plan["trajectory"]
    assert trajectory.shape == (6, 5) and np.isfinite(trajectory).all()
    scored = occloop.score(sample, trajectory)
    assert len(scored["l2"]) == 6 and scored["l2"][-1] > 0
    # ST-P3's L2 is the LiDAR origin's (1 m or so ahead of the ego centre): close to the centres'.
    centres = np.hypot(*(trajectory[:, 1:3] - sample.gt_future[:, 1:3]).T)
    np.testing.assert_allclose(scored["l2"], centres, atol=0.05)


def test_the_plan_is_the_cheapest_candidate_and_its_costs_are_per_term(samples):
    sample = samples.build(samples.tokens[1])
    plan = occloop.PlanningStack(BOXES_ROW).plan(sample)
    total = plan["total"]
    assert 0 <= plan["chosen"] < len(total)
    assert plan["costs"] and all(len(v) == len(total) for v in plan["costs"].values())
    allowed = plan["allowed"]
    assert plan["chosen"] in allowed
    assert total[plan["chosen"]] == np.min(total[allowed])
    assert plan["scored"] == len(total)  # stp3.yaml prunes nothing: every candidate is scored


def test_rasterize_gives_the_planners_bev_layers(samples):
    sample = samples.build(samples.tokens[0])
    bev = occloop.PlanningStack(BOXES_ROW).rasterize(sample)
    assert bev["obstacle"].shape == (7, 200, 200)
    assert bev["drivable"].shape == (200, 200)
    assert 0.0 <= bev["obstacle"].min() and bev["obstacle"].max() <= 1.0
    assert bev["drivable"].max() == 1.0  # the synthetic map has roads around the ego


def test_config_errors_cross_as_python_exceptions_with_the_key():
    with pytest.raises(occloop.ConfigError, match=r"source.*gt_boxs.*gt_boxes"):
        occloop.PlanningStack(dict(BOXES_ROW, source="gt_boxs"))
    with pytest.raises(TypeError, match=r"PlanningStack\(pipeline\)\.noise: a object"):
        occloop.PlanningStack(dict(BOXES_ROW, noise=object()))
    with pytest.raises(occloop.ConfigError, match="nowhere.yaml"):
        occloop.PlanningStack("configs/planners/nowhere.yaml")


def test_run_openloop_writes_a_results_folder_and_returns_its_rows(synth_set, tmp_path):
    config = {"version": "v1.0-synth", "split": "all", "max_samples": 3, "bootstrap": 20,
              "rows": [dict(BOXES_ROW, name="Bbox GT")]}
    rows = occloop.run_openloop(config, synth_set, tmp_path / "out")
    assert [r["row"] for r in rows] == ["Bbox GT"] and rows[0]["samples"] == 3
    lines = occloop.read_results(tmp_path / "out")
    assert len(lines) == 3
    assert set(lines["row"]) == {"Bbox GT"}


def test_a_planner_written_in_python_plans_from_python_through_its_planner_file(synth_set):
    ds = occloop.Dataset(synth_set, "v1.0-synth")
    samples = occloop.Samples(ds, {"past": 3, "future": 6, "route": "logged"})
    sample = samples.build(samples.tokens[0])
    stack = occloop.PlanningStack(dict(BOXES_ROW, planner="configs/planners/python_route_follower.yaml"), route=True)
    assert stack.available, stack.missing
    trajectory = stack.plan(sample)["trajectory"]
    assert trajectory.shape == (6, 5) and np.isfinite(trajectory).all()
    np.testing.assert_allclose(trajectory[:, 0], [0.5, 1.0, 1.5, 2.0, 2.5, 3.0])
    assert (np.diff(trajectory[:, 1]) >= -1e-9).all()  # forward along the logged route
    without_route = occloop.PlanningStack(dict(BOXES_ROW, planner="configs/planners/python_route_follower.yaml"))
    assert not without_route.available and "route" in without_route.missing
