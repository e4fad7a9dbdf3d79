"""Scenarios: a folder with ``scenario.toml``, an arena, behaviors, chronicles and,
optionally, deliberation.

Files follow the data flow: ``config`` (the TOML file as typed sections, with positions)
→ ``assembly`` (world, engine, recorder, recognizer, deliberation and the domain's hooks
as one closed loop) → ``results`` (run.json, and a run directory read back as a
:class:`ScenarioRun`); ``pictures`` draws a finished run.

```python
import ddp
run = ddp.run_scenario("examples/example1", seed=3)
run.recognized("InRoom"), run.first_time_in("rooma")
```
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ddp.scenario.assembly import Parts, build, check_scenario, deliberation_config
from ddp.scenario.config import Scenario, load_scenario
from ddp.scenario.results import ScenarioRun, default_run_dir, write_run_json

__all__ = [
    "Parts",
    "Scenario",
    "ScenarioRun",
    "build",
    "check_scenario",
    "default_run_dir",
    "deliberation_config",
    "load_scenario",
    "prepare",
    "run_scenario",
    "write_run_json",
]


def prepare(
    path: str | Path | Scenario,
    seed: int | None = None,
    out: str | Path | None = None,
    faults: dict[str, Any] | None = None,
    **overrides: Any,
) -> Parts:
    """Load a scenario (unless given one) and assemble its closed loop, ready to ``run``.

    ``seed`` defaults to the scenario's; ``out`` to ``runs/<name>-seed<N>/``; ``faults``
    (``{"door_closed": "doorb"}``) are added to the scenario's ``[faults]``. Other
    overrides go to :func:`build`: ``noise``, ``start``, ``hooks``, ``recognize``,
    ``record``, ``clock``, ``on_event``, ``skip_sections``.
    """
    scenario = path if isinstance(path, Scenario) else load_scenario(path)
    seed_ = scenario.seed if seed is None else seed
    run_dir = Path(out) if out is not None else default_run_dir(scenario, seed_)
    for name, value in (faults or {}).items():
        scenario.override("faults", name, value)
    return build(scenario, seed_, run_dir, **overrides)


def run_scenario(
    path: str | Path,
    seed: int = 0,
    seconds: float | None = None,
    out: str | Path | None = None,
    **overrides: Any,
) -> ScenarioRun:
    """Run a scenario headless and return its recorded outcome.

    Overrides: ``noise`` (a :class:`ddp.sim.robot.Noise`), ``start`` (start pose name),
    ``faults`` (``{"door_closed": "doorb"}``, see ``ddp.domains.office.faults``),
    ``skip_sections`` (``("deliberation",)``: the behaviors alone), ``hooks`` (extra loop
    hooks), ``recognize`` (bool), ``progress`` (callable(tick, n)), ``on_event``
    (callable(event)).
    """
    progress = overrides.pop("progress", None)
    parts = prepare(path, seed=seed, out=out, **overrides)
    parts.run(seconds, progress=progress)
    return ScenarioRun.load(parts.run_dir)
