"""OccLoop from Python: nuScenes-layout datasets, occupancy volumes, planning stacks and the open loop.

    import occloop
    ds = occloop.Dataset("/data/nuscenes", "v1.0-mini")
    samples = occloop.Samples(ds, {"past": 3, "future": 6})
    sample = samples.build(samples.tokens[0])
    stack = occloop.PlanningStack({"source": "gt_boxes", "rasterizer": "boxes",
                                   "planner": "configs/planners/stp3.yaml"})
    plan = stack.plan(sample)                    # plan["trajectory"]: (6, 5) t, x, y, yaw, v
    metrics = occloop.score(sample, plan["trajectory"])
    index = occloop.report(["results/main/closedloop"], "site")  # the results browser's site

Arrays are numpy views of the C++ storage where one exists (Volume.labels, flow, masks) and take
over C++ results without copying them otherwise. Errors are ConfigError (file, key and line),
DatasetError (table and token), ValueError or RuntimeError with the C++ message.
"""
import json
from pathlib import Path

from ._occloop import (ConfigError, Dataset, DatasetError, PlanningStack, Sample, Samples, Volume,
                       read_occupancy, report, run_closedloop, run_openloop, score)

__all__ = ["ConfigError", "Dataset", "DatasetError", "PlanningStack", "Sample", "Samples", "Volume",
           "read_occupancy", "report", "run_closedloop", "run_openloop", "score", "records", "read_results"]


def records(rows):
    """Rows (a list of dicts) as a pandas DataFrame where pandas is installed, else the list itself."""
    try:
        import pandas
    except ImportError:
        return rows
    return pandas.DataFrame(rows)


def read_results(folder):
    """The lines of <folder>/results.jsonl (one per sample and row, or per episode) as records()."""
    path = Path(folder) / "results.jsonl"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no results.jsonl (not a results folder of occloop)")
    with open(path) as f:
        return records([json.loads(line) for line in f if line.strip()])
