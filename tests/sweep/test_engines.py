"""The pool and Ray give the same records; a killed worker costs a retry, never a run."""

from __future__ import annotations

import polars as pl
import pytest

from ddp.sweep import Outcome, PoolEngine, RayEngine, init_worker, sweep
from ddp.sweep.summary import COSTS
from tests.sweep.conftest import EXAMPLE1, SECONDS
from tests.sweep.faults import kill_or_run


def _without_costs(frame: pl.DataFrame) -> pl.DataFrame:
    return frame.drop(list(COSTS))


def test_pool_and_ray_give_identical_summaries(pool_sweep, local_ray, tmp_path):
    ray_sweep = sweep(
        EXAMPLE1, seeds=range(8), seconds=SECONDS, workers=2, ray=True, out=tmp_path / "ray"
    )
    assert ray_sweep.engine == "ray" and pool_sweep.engine == "pool"
    assert [r.run for r in pool_sweep.records] == [f"seed{s}" for s in range(8)]
    assert all(r.outcome is Outcome.COMPLETED for r in pool_sweep.records + ray_sweep.records)
    assert [r.without_costs() for r in ray_sweep.records] == [
        r.without_costs() for r in pool_sweep.records
    ]
    on_disk = {
        name: pl.read_parquet(s.out / "summary.parquet")
        for name, s in (("pool", pool_sweep), ("ray", ray_sweep))
    }
    assert on_disk["pool"].height == 8
    assert _without_costs(on_disk["pool"]).equals(_without_costs(on_disk["ray"]))
    assert _without_costs(on_disk["pool"]).equals(_without_costs(pool_sweep.frame()))
    # the runs are different from each other (the comparison is not of empty tables)
    assert on_disk["pool"]["pose_err_p95_m"].n_unique() == 8
    assert on_disk["pool"]["InRoom_recall"].to_list() == [1.0] * 8


def _kill(root, kind, names):
    (root / kind).mkdir(exist_ok=True)
    for name in names:
        (root / kind / name).touch()


@pytest.mark.parametrize("engine_name", ["pool", "ray"])
def test_killed_worker_retried_or_named(engine_name, tmp_path, request):
    """seed1's worker is killed mid-run on its first attempt (it is retried and
    completes); seed2's on every attempt (a named failure); every other run completes."""
    if engine_name == "ray":
        request.getfixturevalue("local_ray")
        engine = RayEngine(workers=2)
    else:
        engine = PoolEngine(workers=2, initializer=init_worker)
    _kill(tmp_path, "kill-once", ["seed1"])
    _kill(tmp_path, "kill-always", ["seed2"])
    result = sweep(
        EXAMPLE1,
        seeds=range(4),
        seconds=10.0,
        out=tmp_path / "sweep",
        task=kill_or_run,
        engine_=engine,
    )
    by_run = {r.run: r for r in result.records}
    assert sorted(by_run) == ["seed0", "seed1", "seed2", "seed3"]
    assert by_run["seed1"].outcome is Outcome.COMPLETED and by_run["seed1"].attempt == 2
    retried = {r.run for r in result.retried}
    # a broken pool takes down every run in flight (retried too); Ray only the one
    assert retried == {"seed1", "seed2"} if engine_name == "ray" else retried >= {"seed1", "seed2"}
    assert [r.run for r in result.failed] == ["seed2"]
    assert "died" in by_run["seed2"].error and by_run["seed2"].attempt == 2
    for name in ("seed0", "seed3"):
        assert by_run[name].outcome is Outcome.COMPLETED and by_run[name].sim_s == 10.0
    summary = pl.read_parquet(tmp_path / "sweep" / "summary.parquet")
    assert summary.filter(pl.col("outcome") == "failed")["run"].to_list() == ["seed2"]
    lines = (tmp_path / "sweep" / "records.jsonl").read_text().splitlines()
    assert len(lines) == 4  # written as they arrived, one each
