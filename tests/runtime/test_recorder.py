"""The recorder keeps every flushed tick through a crash, and every tick through Ctrl-C."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import polars as pl
import pytest

from ddp.runtime.recorder import Recorder, read_stream
from ddp.sim.world import Pose, Truth

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "example1"

CHILD = """
import sys
from pathlib import Path
from ddp.scenario import build, load_scenario
sc = load_scenario(sys.argv[1])
parts = build(sc, 0, Path(sys.argv[2]), recognize=False)
parts.loop.recorder.flush_every = 40
print("started", flush=True)
parts.loop.run(3600.0)
"""


def _wait_for(path: Path, min_bytes: int, timeout_s: float = 120.0) -> None:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        if path.exists() and path.stat().st_size >= min_bytes:
            return
        time.sleep(0.05)
    raise AssertionError(f"{path} did not grow to {min_bytes} bytes")


def test_killed_run_leaves_a_readable_stream(tmp_path):
    run_dir = tmp_path / "run"
    proc = subprocess.Popen([sys.executable, "-c", CHILD, str(EXAMPLE), str(run_dir)])
    try:
        _wait_for(run_dir / "activations.arrows", 20_000)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    table = read_stream(run_dir / "activations.arrows")
    assert table.num_rows >= 40 and table.num_rows % 40 == 0
    t = np.asarray(table["time"])
    assert np.allclose(np.diff(t), 1 / 40)
    assert "Wander" in table.column_names and "FollowLeftWall" in table.column_names
    truth = read_stream(run_dir / "truth.arrows")
    # the two streams are flushed one after the other: a kill may fall between them
    assert truth.num_rows % 40 == 0 and table.num_rows - truth.num_rows in (0, 40)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl-c", "sigterm"])
def test_interrupted_cli_run_keeps_every_tick(tmp_path, sig):
    run_dir = tmp_path / "run"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "ddp",
            "run",
            str(EXAMPLE),
            "--seconds",
            "3600",
            "--out",
            str(run_dir),
            "--no-plots",
            "--quiet",
        ],
        stderr=subprocess.PIPE,
    )
    try:
        _wait_for(run_dir / "activations.arrows", 5_000)
        time.sleep(0.3)
    finally:
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err.decode()
    meta = json.loads((run_dir / "run.json").read_text())
    assert meta["status"] == "interrupted"
    act = pl.read_parquet(run_dir / "activations.parquet")
    assert act.height == meta["summary"]["ticks"] + 1  # tick 0 .. last tick
    assert not (run_dir / "activations.arrows").exists()
    assert b"Traceback" not in err


def test_recorder_flushes_partial_batches_on_close(tmp_path):
    rec = Recorder(tmp_path, ["A", "B"], ["rooma"], flush_every=7)
    for k in range(10):
        rec.record(
            k / 40,
            np.array([k, -k], float),
            Truth(k, 0, 0, "rooma" if k > 5 else "corridor", k == 3),
            Pose(k, 1, 2),
        )
    rec.close()
    act = pl.read_parquet(tmp_path / "activations.parquet")
    truth = pl.read_parquet(tmp_path / "truth.parquet")
    assert act.columns == ["time", "A", "B"] and act.height == 10
    assert truth["region"].to_list() == ["corridor"] * 6 + ["rooma"] * 4
    assert truth["contact"].to_list()[3] and truth["odom_y"].to_list() == [1.0] * 10


def test_a_row_of_the_wrong_width_is_refused_and_the_good_rows_are_kept(tmp_path):
    rec = Recorder(tmp_path, ["A", "B"], [], flush_every=100)
    truth, odom = Truth(0.0, 0.0, 0.0, "corridor", False), Pose(0.0, 0.0, 0.0)
    for k in range(5):
        rec.record(k / 40, np.array([k, k], float), truth, odom)
    with pytest.raises(ValueError, match="3 values for 2 signals"):
        rec.record(5 / 40, np.array([1.0, 2.0]), truth, odom, extra=[3.0])
    rec.close()
    act = pl.read_parquet(tmp_path / "activations.parquet")
    assert act["A"].to_list() == [0.0, 1.0, 2.0, 3.0, 4.0]


def test_extra_columns_follow_the_activations(tmp_path):
    rec = Recorder(tmp_path, ["A", "B", "r2_DoorClaim"], [], flush_every=2)
    truth, odom = Truth(0.0, 0.0, 0.0, "corridor", False), Pose(0.0, 0.0, 0.0)
    for k in range(3):
        rec.record(k / 40, np.array([k, 2 * k], float), truth, odom, extra=[10.0 + k])
    rec.close()
    act = pl.read_parquet(tmp_path / "activations.parquet")
    assert act["r2_DoorClaim"].to_list() == [10.0, 11.0, 12.0]
    assert act["B"].to_list() == [0.0, 2.0, 4.0]
