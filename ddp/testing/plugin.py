"""pytest plugin (registered as ``ddp`` under ``pytest11``): scenario runs as fixtures.

```python
import pytest

@pytest.mark.scenario
def test_enters_the_room(ddp_run):
    run = ddp_run("examples/example1", seed=3, seconds=40)
    assert run.first_time_in("rooma") is not None
    assert run.recognized("InRoom")
```

``ddp_run(path, seed=0, seconds=None, **overrides)`` runs the scenario once per session
for each distinct (path, seed, seconds, overrides) and returns the cached
:class:`ddp.ScenarioRun` (runs with unhashable overrides such as ``hooks=[...]`` are not
cached);
runs are written under pytest's temporary directory, or under ``--ddp-runs DIR`` to keep
them for inspection (``ddp shell``, ``ddp plot``).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("ddp")
    group.addoption(
        "--ddp-runs",
        default=None,
        metavar="DIR",
        help="write scenario runs of the ddp_run fixture under DIR (kept after the session)",
    )


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", "scenario: closed-loop scenario with real physics, clingo and planners"
    )


def _hashable(value: Any) -> bool:
    try:
        hash(value)
    except TypeError:
        return False
    return True


@pytest.fixture(scope="session")
def ddp_run(
    request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory
) -> Callable[..., Any]:
    """Factory: run a scenario folder (cached per session) and return its ScenarioRun."""
    from ddp.scenario import run_scenario

    keep = request.config.getoption("--ddp-runs")
    base = Path(keep) if keep else tmp_path_factory.mktemp("ddp-runs")
    cache: dict[tuple, Any] = {}

    def run(path: str | Path, seed: int = 0, seconds: float | None = None, **overrides: Any) -> Any:
        name = f"{Path(path).resolve().name}-seed{seed}-{len(cache)}"
        if not all(_hashable(v) for v in overrides.values()):  # e.g. hooks: never cached
            cache[("uncached", len(cache))] = None
            return run_scenario(path, seed=seed, seconds=seconds, out=base / name, **overrides)
        key = (str(Path(path).resolve()), seed, seconds, tuple(sorted(overrides.items())))
        if key not in cache:
            cache[key] = run_scenario(
                path, seed=seed, seconds=seconds, out=base / name, **overrides
            )
        return cache[key]

    return run
