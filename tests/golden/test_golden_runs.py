"""Behavior unchanged: Example 1 and the mail-delivery mission, three seeds each, make the
same decisions, events and trajectories as the recorded golden runs (see golden.py)."""

from __future__ import annotations

import json

import pytest

from tests.golden.golden import CASES, GOLDEN, run_case

pytestmark = pytest.mark.scenario


@pytest.mark.parametrize(("name", "seed"), CASES, ids=[f"{n}-seed{s}" for n, s in CASES])
def test_run_matches_golden(name, seed, tmp_path):
    expected = json.loads((GOLDEN / f"{name}-seed{seed}.json").read_text())
    got = run_case(name, seed, tmp_path / "run")
    assert got["run"] == expected["run"]
    assert got["plan"] == expected["plan"]
    assert got["facts"] == expected["facts"]
    assert got["ticks"] == expected["ticks"]
    assert got["last_activations"] == expected["last_activations"]
    # columns added to truth.parquet since the recording are not compared
    assert {k: got["last_truth"][k] for k in expected["last_truth"]} == expected["last_truth"]
