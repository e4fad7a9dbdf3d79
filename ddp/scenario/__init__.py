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

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ddp.errors import InputError
from ddp.scenario.assembly import Parts, build, check_scenario, deliberation_config, trial_build
from ddp.scenario.config import Scenario, load_scenario
from ddp.scenario.results import (
    ScenarioRun,
    TeamRun,
    default_run_dir,
    succeeded,
    write_run_json,
)
from ddp.scenario.rundir import claim

__all__ = [
    "Parts",
    "Scenario",
    "ScenarioRun",
    "TeamRun",
    "build",
    "check_scenario",
    "default_run_dir",
    "deliberation_config",
    "load_scenario",
    "prepare",
    "run_scenario",
    "succeeded",
    "trial_build",
    "write_run_json",
]


def prepare(
    path: str | Path | Scenario,
    seed: int | None = None,
    out: str | Path | None = None,
    faults: dict[str, Any] | None = None,
    arena: str | Path | None = None,
    fault_texts: Sequence[str] = (),
    errands: Sequence[str] = (),
    unplug_deliberation: bool = False,
    overwrite: bool = False,
    **overrides: Any,
) -> Parts:
    """Load a scenario (unless given one) and assemble its closed loop, ready to ``run``.

    ``seed`` defaults to the scenario's; ``out`` to a new ``runs/<name>-seed<N>/`` (or
    ``…-2``, ``…-3``, … if taken: see :mod:`ddp.scenario.rundir`); an ``out`` that holds a
    run is refused unless ``overwrite``, and then emptied only after the whole input was
    validated by a trial assembly. The directory stays locked until ``Parts.release``
    (``run_scenario`` does it). ``faults``
    (``{"door_closed": "doorb"}``) are added to the domain's fault section, and so are
    ``fault_texts`` as written on the command line (``door_closed=doorb``); ``arena``
    replaces the scenario's floor plan; ``errands`` go to the domain (the office:
    ``letter1=roomb``); ``unplug_deliberation`` leaves out the deliberation and the
    domain's sections that need it. Other overrides go to :func:`build`: ``noise``,
    ``start``, ``hooks``, ``recognize``, ``record``, ``clock``, ``on_event``,
    ``skip_sections``.
    """
    scenario = path if isinstance(path, Scenario) else load_scenario(path)
    domain = scenario.domain
    if arena is not None:
        if not Path(arena).is_file():
            raise InputError(arena, "no such arena file")
        scenario.arena_file = Path(arena)
    for name, value in (faults or {}).items():
        scenario.override(domain.fault_section, name, value)
    for text in fault_texts:
        if domain.parse_fault is None:
            raise InputError("--fault", f"domain '{domain.name}' has no faults")
        try:
            name, value = domain.parse_fault(text)
        except ValueError as exc:
            raise InputError("--fault", str(exc)) from None
        scenario.override(domain.fault_section, name, value, source="--fault")
    if errands:
        if scenario.robots:
            raise InputError(
                "--deliver", "with several robots, each [[robots]] entry gives its own errand"
            )
        if domain.apply_errands is None:
            raise InputError("--deliver", f"domain '{domain.name}' has no errands")
        domain.apply_errands(scenario, list(errands))
    if unplug_deliberation:
        skip = {"deliberation", *domain.needs_deliberation}
        overrides["skip_sections"] = (*overrides.get("skip_sections", ()), *skip)
    seed_ = scenario.seed if seed is None else seed
    directory = claim(out, default_run_dir(scenario, seed_), overwrite)
    try:
        if directory.holds_run:  # validate everything before the old run is emptied
            trial_build(scenario, seed_, **overrides)
            directory.clear()
        parts = build(scenario, seed_, directory.path, **overrides)
    except BaseException:
        directory.abandon()
        raise
    parts.directory = directory
    return parts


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
    (callable(event)). A scenario with several robots gives a :class:`TeamRun`.
    """
    progress = overrides.pop("progress", None)
    parts = prepare(path, seed=seed, out=out, **overrides)
    try:
        parts.run(seconds, progress=progress)
    finally:
        parts.release()
    if getattr(parts, "team_loop", None) is not None:
        return TeamRun.load(parts.run_dir)  # type: ignore[return-value]
    return ScenarioRun.load(parts.run_dir)
