"""Shared for the sweep tests: a local Ray (``num_cpus=2``) for the whole session, its
files in a temporary directory, and one pool sweep of Example 1 that several tests read."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE1 = ROOT / "examples" / "example1"
OFFICE = ROOT / "examples" / "office"
SECONDS = 30.0  # Example 1 enters the room at about 20 s: every seed has a visit


@pytest.fixture(scope="session")
def local_ray(tmp_path_factory):
    """A real local Ray with two CPUs; the fault-injection module goes to its workers
    by value (they need not find ``tests`` on their path)."""
    import ray
    import ray.cloudpickle

    import tests.sweep.faults

    ray.init(
        num_cpus=2,
        include_dashboard=False,
        log_to_driver=False,
        configure_logging=False,
        _temp_dir=str(tmp_path_factory.mktemp("ray")),
    )
    ray.cloudpickle.register_pickle_by_value(tests.sweep.faults)
    yield ray
    ray.shutdown()


@pytest.fixture(scope="module")
def pool_sweep(tmp_path_factory):
    """Eight seeds of Example 1 through the local pool (two workers)."""
    from ddp.sweep import sweep

    out = tmp_path_factory.mktemp("pool") / "sweep"
    return sweep(EXAMPLE1, seeds=range(8), seconds=SECONDS, workers=2, out=out)
