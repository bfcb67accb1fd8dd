"""Shared test data: the real fixtures (../shared/fixtures, skipped where absent) and a small
synthetic set made once per session by the occloop binary (OCCLOOP_BINARY, set by ctest)."""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FIXTURES = ROOT.parent / "shared" / "fixtures"


def fixture(name):
    path = FIXTURES / name
    if not path.is_dir():
        pytest.skip(f"{path} is absent: the real-data fixtures live in ../shared/fixtures")
    return path


@pytest.fixture(scope="session")
def synth_set(tmp_path_factory):
    """The tiny synthetic config with scenes long enough for 3 past and 6 future key frames."""
    binary = os.environ.get("OCCLOOP_BINARY", str(ROOT / "build" / "bin" / "occloop"))
    work = tmp_path_factory.mktemp("synth")
    config = (ROOT / "configs" / "synth" / "tiny.yaml").read_text()
    config = config.replace("scene_seconds: 3.0", "scene_seconds: 6.0").replace("cameras: true", "cameras: false")
    assert "scene_seconds: 6.0" in config
    (work / "set.yaml").write_text(config)
    run = subprocess.run([binary, "synth", "--config", str(work / "set.yaml"), "--out", str(work / "set")],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    return work / "set"
