"""Batch replay: the same occurrences as one log at a time, in the pool and on Ray."""

from __future__ import annotations

import pytest

from ddp.errors import InputError
from ddp.logio import read_log
from ddp.recognizer import load_chronicles, recognize
from ddp.sweep import expand_logs, replay_many
from tests.sweep.conftest import EXAMPLE1

CHRONICLES = [str(EXAMPLE1 / "inroom.chr")]


def _one_at_a_time(logs):
    chronicles = load_chronicles(CHRONICLES)
    return [
        {"log": str(log), **o.to_json()}
        for log in logs
        for o in recognize(read_log(log), chronicles)
    ]


@pytest.mark.parametrize("engine", ["serial", "pool", "ray"])
def test_same_results_as_one_log_at_a_time(engine, pool_sweep, request):
    logs = expand_logs([f"{pool_sweep.out}/**/activations.parquet"])
    assert [p.parent.name for p in logs] == [f"seed{s}" for s in range(8)]
    ray = None
    if engine == "ray":
        request.getfixturevalue("local_ray")
        ray = True
    workers = 1 if engine == "serial" else 2
    got = list(replay_many(logs, CHRONICLES, workers=workers, ray=ray))
    expected = _one_at_a_time(logs)
    assert len(expected) >= 8  # every run entered the room
    assert got == expected


def test_a_bad_log_is_located_after_the_earlier_logs(pool_sweep, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,InCorridor\n0.0,0.5\n0.025,oops\n")
    good = pool_sweep.out / "seed0" / "activations.parquet"
    stream = replay_many([good, bad], CHRONICLES, workers=2)
    first = next(stream)
    assert first["log"] == str(good)
    with pytest.raises(InputError) as err:
        list(stream)
    assert str(err.value).startswith(str(bad))


def test_patterns_and_chronicles_checked_first(tmp_path):
    with pytest.raises(InputError, match="no log matches"):
        expand_logs([f"{tmp_path}/**/*.parquet"])
    broken = tmp_path / "broken.chr"
    broken.write_text("chronicle X\n  points a < b\n  [a, b] hi(Y\nend\n")
    with pytest.raises(InputError) as err:
        next(replay_many([tmp_path / "none.parquet"], [broken]))
    assert str(err.value).startswith(f"{broken}:3:")
