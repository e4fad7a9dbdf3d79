"""Scenarios: a folder with ``scenario.toml``, an arena, behaviors and chronicles.

```toml
[scenario]
name = "example1"
seconds = 40            # default run length (simulated)
seed = 0

[arena]
file = "arena.toml"
start = "default"

[robot]                 # optional: sensor noise / odometry drift (see ddp.sim.robot.Noise)
noise = { laser_m = 0.01, ir_m = 0.01, odom_dist_frac = 0.02 }

[behaviors]
module = "ddp.runtime.office_behaviors"   # or a .py file in the folder
factory = "office_behaviors"              # returns the list of behaviors
perception = "ddp.runtime.office_percepts:OfficePerception"
[behaviors.params.Wander]                 # per-behavior parameter overrides
k1 = 2.0

[recognition]
chronicles = ["inroom.chr"]               # paths relative to the folder
```

``run_scenario`` builds the world, the engine, the recorder and the hooks, runs the loop
and returns a :class:`ScenarioRun` with the recorded frames and assertion helpers. Other
sections (``[deliberation]``) are handed to the module registered in ``SECTION_HOOKS``,
which returns extra hooks.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import math
import sys
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ddp.errors import InputError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

# section name -> (module, function(scenario, loop) -> list of hooks)
SECTION_HOOKS: dict[str, tuple[str, str]] = {
    "deliberation": ("ddp.runtime.deliberation", "hooks_from_scenario"),
    "faults": ("ddp.runtime.faults", "hooks_from_scenario"),
}
# section name -> (module, function(scenario, arena, noise) -> (arena, noise)), before the
# world is built (e.g. a fault closes a door or makes the odometry drift)
SECTION_WORLD_EDITS: dict[str, tuple[str, str]] = {
    "faults": ("ddp.runtime.faults", "edit_world"),
}
_SIM_SECTIONS = {"scenario", "arena", "robot", "behaviors", "recognition"}


@dataclass
class Scenario:
    """A parsed scenario folder."""

    path: Path  # the scenario.toml file
    name: str
    seconds: float
    seed: int
    arena_file: Path
    start: str
    noise: dict[str, float]
    behaviors_module: str
    behaviors_factory: str
    perception: str | None
    behavior_params: dict[str, dict[str, Any]]
    chronicles: list[Path]
    data: dict[str, Any] = field(repr=False, default_factory=dict)

    @property
    def folder(self) -> Path:
        return self.path.parent

    def section(self, name: str) -> dict[str, Any] | None:
        value = self.data.get(name)
        return value if isinstance(value, dict) else None

    def key_location(self, section: str, key: str | None = None) -> tuple[int, int]:
        from ddp.sim.arena import _Locator

        loc = _Locator(self.data.get("__text__", ""))
        if key is None:
            return loc.table(section), 1
        return loc.key(section, None, key)


def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario folder (or its scenario.toml); InputError on bad content."""
    from ddp.sim.arena import _Locator, toml_error

    p = Path(path)
    file = p / "scenario.toml" if p.is_dir() else p
    if not file.exists():
        raise InputError(file, "no scenario.toml here (a scenario is a folder with scenario.toml)")
    text = file.read_text(encoding="utf-8")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise toml_error(exc, text, file) from None
    loc = _Locator(text)

    def fail(section: str, key: str | None, message: str) -> InputError:
        line, col = loc.key(section, None, key) if key else (loc.table(section), 1)
        return InputError(file, message, line, col)

    for section in data:
        if section not in _SIM_SECTIONS and section not in SECTION_HOOKS:
            known = ", ".join(sorted(_SIM_SECTIONS | set(SECTION_HOOKS)))
            raise fail(section, None, f"unknown section [{section}] (known: {known})")
    meta = data.get("scenario", {})
    arena = data.get("arena", {})
    if "file" not in arena:
        raise fail("arena", None, "[arena] needs 'file' (the arena TOML, relative to the folder)")
    arena_file = file.parent / str(arena["file"])
    if not arena_file.exists():
        raise fail("arena", "file", f"arena file '{arena['file']}' not found")
    robot = data.get("robot", {})
    noise = robot.get("noise", {})
    if not isinstance(noise, dict):
        raise fail("robot", "noise", "'noise' must be a table of standard deviations")
    from ddp.sim.robot import Noise

    for key in noise:
        if key not in Noise.__dataclass_fields__:
            raise fail(
                "robot",
                "noise",
                f"unknown noise key '{key}' (known: {', '.join(Noise.__dataclass_fields__)})",
            )
    beh = data.get("behaviors", {})
    rec = data.get("recognition", {})
    chronicles = []
    for c in rec.get("chronicles", []):
        cp = file.parent / str(c)
        if not cp.exists():
            raise fail("recognition", "chronicles", f"chronicle file '{c}' not found")
        chronicles.append(cp)
    seconds = meta.get("seconds", 40.0)
    seed = meta.get("seed", 0)
    if not isinstance(seconds, int | float) or seconds <= 0:
        raise fail("scenario", "seconds", "'seconds' must be a positive number")
    if not isinstance(seed, int):
        raise fail("scenario", "seed", "'seed' must be an integer")
    data["__text__"] = text
    return Scenario(
        path=file,
        name=str(meta.get("name", file.parent.name)),
        seconds=float(seconds),
        seed=int(seed),
        arena_file=arena_file,
        start=str(arena.get("start", "default")),
        noise={k: float(v) for k, v in noise.items()},
        behaviors_module=str(beh.get("module", "ddp.runtime.office_behaviors")),
        behaviors_factory=str(beh.get("factory", "office_behaviors")),
        perception=beh.get("perception", "ddp.runtime.office_percepts:OfficePerception"),
        behavior_params=dict(beh.get("params", {})),
        chronicles=chronicles,
        data=data,
    )


def _import(scenario: Scenario, spec: str) -> Any:
    """``module:attr`` or a ``file.py:attr`` relative to the scenario folder."""
    module_name, _, attr = spec.partition(":")
    if module_name.endswith(".py"):
        file = scenario.folder / module_name
        mod_spec = importlib.util.spec_from_file_location(f"_ddp_scenario_{file.stem}", file)
        if mod_spec is None or mod_spec.loader is None or not file.exists():
            raise InputError(scenario.path, f"cannot load behaviors file '{module_name}'")
        module = importlib.util.module_from_spec(mod_spec)
        mod_spec.loader.exec_module(module)
    else:
        try:
            module = importlib.import_module(module_name)
        except ImportError as exc:
            line, col = scenario.key_location("behaviors", "module")
            raise InputError(
                scenario.path, f"cannot import '{module_name}': {exc}", line, col
            ) from None
    if not attr:
        return module
    try:
        return getattr(module, attr)
    except AttributeError:
        raise InputError(scenario.path, f"'{module_name}' has no '{attr}'") from None


@dataclass
class Parts:
    """The assembled closed loop of a scenario, before it runs."""

    scenario: Scenario
    world: Any
    engine: Any
    loop: Any
    run_dir: Path
    recognition: Any = None
    warnings: list[str] = field(default_factory=list)


def build(
    scenario: Scenario,
    seed: int,
    run_dir: Path,
    noise: Any = None,
    start: str | None = None,
    hooks: Iterable[Any] = (),
    recognize: bool = True,
    record: bool = True,
    clock: Callable[[], float] | None = None,
    on_event: Callable[[dict], None] | None = None,
    skip_sections: Iterable[str] = (),
) -> Parts:
    """Assemble world, engine, recorder, recognizer and extra hooks for one run.

    ``skip_sections`` leaves out registered sections, e.g. ``("deliberation",)`` runs the
    behaviors with the deliberative part unplugged.
    """
    skip_sections = set(skip_sections)
    from ddp.runtime.behavior import BehaviorDefinitionError
    from ddp.runtime.engine import Engine
    from ddp.runtime.loop import ClosedLoop, EventLog
    from ddp.runtime.recorder import Recorder
    from ddp.sim.arena import load_arena
    from ddp.sim.robot import Noise
    from ddp.sim.world import World

    arena = load_arena(scenario.arena_file)
    if noise is None:
        noise = replace(Noise(), **scenario.noise)
    for section, (module, func) in SECTION_WORLD_EDITS.items():
        if scenario.section(section) is not None and section not in skip_sections:
            arena, noise = getattr(importlib.import_module(module), func)(scenario, arena, noise)
    world = World(arena, seed=seed, noise=noise, start=start or scenario.start)
    try:
        factory = _import(scenario, f"{scenario.behaviors_module}:{scenario.behaviors_factory}")
        perception = None
        if scenario.perception:
            perception_cls = _import(scenario, scenario.perception)
            perception = perception_cls(spec=world.spec, seed=seed, dt_s=world.dt_s)
        try:
            engine = Engine(factory(**scenario.behavior_params), perception, dt_s=world.dt_s)
        except BehaviorDefinitionError as exc:
            line, col = scenario.key_location("behaviors")
            raise InputError(scenario.path, f"behaviors: {exc}", line, col) from None
        run_dir.mkdir(parents=True, exist_ok=True)
        recorder = (
            Recorder(run_dir, engine.behavior_names, [r.name for r in arena.rooms])
            if record
            else None
        )
        events = EventLog(run_dir / "facts.jsonl")
        loop = ClosedLoop(
            world, engine, recorder, events=events, run_dir=run_dir, scenario=scenario, clock=clock
        )
        loop.state.on_event = on_event
        parts = Parts(scenario, world, engine, loop, run_dir)
        if recognize and scenario.chronicles:
            from ddp.runtime.recognition_hook import RecognitionHook

            parts.recognition = RecognitionHook(
                scenario.chronicles, engine.behavior_names, world.dt_s
            )
            loop.add_hook(parts.recognition)
        for section, (module, func) in SECTION_HOOKS.items():
            if scenario.section(section) is not None and section not in skip_sections:
                make = getattr(importlib.import_module(module), func)
                for hook in make(scenario, loop):
                    loop.add_hook(hook)
        for hook in hooks:
            loop.add_hook(hook)
    except BaseException:
        world.close()
        raise
    return parts


def default_run_dir(scenario: Scenario, seed: int) -> Path:
    return Path("runs") / f"{scenario.name}-seed{seed}"


@dataclass
class ScenarioRun:
    """The outcome of a run, read back from its run directory (polars frames)."""

    run_dir: Path
    scenario: str
    seed: int
    seconds: float
    status: str
    activations: Any
    truth: Any
    facts: Any
    plan_events: list[dict]
    summary: dict[str, Any]
    events: list[dict] = field(default_factory=list)  # facts.jsonl, every key

    @classmethod
    def load(cls, run_dir: str | Path) -> ScenarioRun:
        import polars as pl

        d = Path(run_dir)
        meta = json.loads((d / "run.json").read_text()) if (d / "run.json").exists() else {}
        events = []
        if (d / "facts.jsonl").exists():
            events = [
                json.loads(line) for line in (d / "facts.jsonl").read_text().splitlines() if line
            ]
        facts = pl.DataFrame(
            {
                "time": [float(e.get("time", math.nan)) for e in events],
                "event": [str(e.get("event", "")) for e in events],
                "fact": [str(e.get("fact", "")) for e in events],
                "chronicle": [str(e.get("chronicle", "")) for e in events],
            },
            schema={
                "time": pl.Float64,
                "event": pl.String,
                "fact": pl.String,
                "chronicle": pl.String,
            },
        )
        plan = []
        if (d / "plan.jsonl").exists():
            plan = [
                json.loads(line) for line in (d / "plan.jsonl").read_text().splitlines() if line
            ]
        return cls(
            run_dir=d,
            scenario=meta.get("scenario", ""),
            seed=int(meta.get("seed", 0)),
            seconds=float(meta.get("seconds", 0.0)),
            status=str(meta.get("status", "")),
            activations=pl.read_parquet(d / "activations.parquet"),
            truth=pl.read_parquet(d / "truth.parquet"),
            facts=facts,
            plan_events=plan,
            summary=meta.get("summary", {}),
            events=events,
        )

    # -- helpers for assertions ------------------------------------------------------
    def first_time(self, signal: str, above: float = 0.8, after: float = 0.0) -> float | None:
        """First time ``signal`` is >= ``above`` (at or after ``after``), or None."""
        import polars as pl

        hit = self.activations.filter((pl.col("time") >= after) & (pl.col(signal) >= above))
        return None if hit.is_empty() else float(hit["time"][0])

    def last_time(self, signal: str, above: float = 0.8) -> float | None:
        import polars as pl

        hit = self.activations.filter(pl.col(signal) >= above)
        return None if hit.is_empty() else float(hit["time"][-1])

    def fraction_high(
        self, signal: str, above: float = 0.8, start: float = 0.0, end: float | None = None
    ) -> float:
        """Share of ticks in [start, end] with ``signal`` >= ``above``."""
        import polars as pl

        end = math.inf if end is None else end
        window = self.activations.filter((pl.col("time") >= start) & (pl.col("time") <= end))
        if window.is_empty():
            return 0.0
        return float((window[signal] >= above).mean())

    def region_at(self, t: float) -> str:
        import polars as pl

        row = self.truth.filter(pl.col("time") <= t + 1e-9).tail(1)
        return str(row["region"][0]) if not row.is_empty() else str(self.truth["region"][0])

    def first_time_in(self, region: str) -> float | None:
        import polars as pl

        hit = self.truth.filter(pl.col("region") == region)
        return None if hit.is_empty() else float(hit["time"][0])

    def time_in_region(self, name: str) -> float:
        """Seconds spent in region ``name``."""
        import polars as pl

        n = self.truth.filter(pl.col("region") == name).height
        dt = float(self.truth["time"][1] - self.truth["time"][0]) if self.truth.height > 1 else 0.0
        return n * dt

    def longest_contact_s(self) -> float:
        """Longest stretch of consecutive ticks in contact with a wall or obstacle."""
        c = self.truth["contact"].to_list()
        best = run = 0
        for x in c:
            run = run + 1 if x else 0
            best = max(best, run)
        dt = float(self.truth["time"][1] - self.truth["time"][0]) if self.truth.height > 1 else 0.0
        return best * dt

    def recognized(self, fact: str | None = None) -> list[dict]:
        rows = self.facts.filter(self.facts["event"] == "recognized").to_dicts()
        return [
            r for r in rows if fact is None or r["fact"] == fact or r["fact"].startswith(fact + "(")
        ]

    def at(self, t: float) -> dict[str, Any]:
        """Activations and truth of the tick nearest to ``t``."""
        i = min(max(round(t / float(self.activations["time"][1])), 0), self.activations.height - 1)
        return {**self.activations.row(i, named=True), **self.truth.row(i, named=True)}


def run_scenario(
    path: str | Path,
    seed: int = 0,
    seconds: float | None = None,
    out: str | Path | None = None,
    **overrides: Any,
) -> ScenarioRun:
    """Run a scenario headless and return its recorded outcome.

    Overrides: ``noise`` (a :class:`ddp.sim.robot.Noise`), ``start`` (start pose name),
    ``faults`` (``{"door_closed": "doorb"}``, see ``ddp.runtime.faults``), ``skip_sections``
    (``("deliberation",)``: the behaviors alone),
    ``hooks`` (extra loop hooks), ``recognize`` (bool), ``progress`` (callable(tick, n)),
    ``on_event`` (callable(event)).
    """
    scenario = load_scenario(path)
    secs = float(seconds if seconds is not None else scenario.seconds)
    run_dir = Path(out) if out is not None else default_run_dir(scenario, seed)
    progress = overrides.pop("progress", None)
    faults = overrides.pop("faults", None)  # {name: value}, as in a [faults] section
    if faults:
        scenario.data["faults"] = {**scenario.data.get("faults", {}), **faults}
    parts = build(scenario, seed, run_dir, **overrides)
    result = parts.loop.run(secs, progress=progress)
    write_run_json(parts, seed, result)
    return ScenarioRun.load(run_dir)


def write_run_json(parts: Parts, seed: int, result: Any) -> dict:
    facts = parts.loop.state.events.events
    summary = {
        "ticks": result.ticks,
        "time_s": result.time_s,
        "stop_reason": result.stop_reason,
        "recognized": [e.get("fact") for e in facts if e.get("event") == "recognized"],
        "final_region": parts.world.truth().region,
        "warnings": parts.warnings,
        **parts.loop.state.extras.get("summary", {}),  # e.g. the deliberation's goal status
    }
    meta = {
        "scenario": parts.scenario.name,
        "seed": seed,
        "seconds": result.time_s,
        "status": result.status,
        "summary": summary,
        **parts.loop.state.extras.get("run_meta", {}),  # e.g. the belief rules of the run
    }
    (parts.run_dir / "run.json").write_text(json.dumps(meta, indent=2) + "\n")
    return meta
