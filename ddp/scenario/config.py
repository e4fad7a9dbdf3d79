"""Scenario folders: ``scenario.toml`` read into typed sections, with file positions.

```toml
[scenario]
name = "example1"
seconds = 40            # default run length (simulated)
seed = 0
domain = "ddp.domains.office"   # the domain package (the default)

[arena]
file = "arena.toml"
start = "default"

[robot]                 # optional: sensor noise / odometry drift (see ddp.sim.robot.Noise)
noise = { laser_m = 0.01, ir_m = 0.01, odom_dist_frac = 0.02 }

[behaviors]             # optional: the domain's behaviors unless named here
module = "ddp.domains.office.behaviors"   # or a .py file in the folder
factory = "office_behaviors"              # returns the list of behaviors
perception = "ddp.domains.office.percepts:OfficePerception"   # "" = raw Readings
[behaviors.params.Wander]                 # per-behavior parameter overrides
k1 = 2.0

[recognition]
chronicles = ["inroom.chr"]               # paths relative to the folder
```

Several robots on one floor: one ``[[robots]]`` entry each (a name, its start pose, and
the domain's sections that differ per robot, e.g. the office's ``errand``), and the
radio link of their team variables:

```toml
[[robots]]
name = "r1"
start = "south"
errand = { deliver = ["letter1=roomb"] }

[[robots]]
name = "r2"
start = "north"
errand = { deliver = ["letter2=roome"] }

[team]
delay_s = 0.1   # a team variable reaches the others this much later
loss = 0.05     # and each message is lost with this probability
```

``[deliberation]`` is read by :mod:`ddp.executive.deliberation`; a domain may add sections
of its own (the office: ``[faults]``). Every section is read by one loader,
:func:`ddp.tomlfile.load_dataclass`, so unknown keys and wrong types are located errors.
"""

from __future__ import annotations

import importlib
import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ddp.errors import InputError
from ddp.executive.domain import Domain
from ddp.tomlfile import Locator, Table, TomlDoc, load_dataclass

DEFAULT_DOMAIN = "ddp.domains.office"
# module paths of the first release -> where they live now (old scenario files keep working)
MOVED_MODULES = {
    "ddp.runtime.office_behaviors": "ddp.domains.office.behaviors",
    "ddp.runtime.office_percepts": "ddp.domains.office.percepts",
}
# a run's length and seed: ticks (40 Hz) stay far inside clingo's 32-bit integers, seeds
# are what numpy and pymunk take
MAX_SECONDS = 1e6
MAX_SEED = 2**32 - 1
CORE_SECTIONS = (
    "scenario",
    "arena",
    "robot",
    "behaviors",
    "recognition",
    "deliberation",
    "robots",
    "team",
)
ROBOT_NAME = re.compile(r"^[a-z][a-z0-9]{0,15}$")
MAX_DELAY_S = 60.0
MAX_PROCESSES = 16  # [team] processes: at most one per robot is used


@dataclass
class ScenarioSection:
    name: str | None = None
    seconds: float = 40.0
    seed: int = 0
    domain: str = DEFAULT_DOMAIN


@dataclass
class ArenaSection:
    file: str
    start: str = "default"


@dataclass
class RobotSection:
    noise: dict[str, float] = field(default_factory=dict)


@dataclass
class BehaviorsSection:
    module: str | None = None
    factory: str | None = None
    perception: str | None = None
    params: dict[str, dict[str, Any]] = field(default_factory=dict)


@dataclass
class RecognitionSection:
    chronicles: list[str] = field(default_factory=list)


@dataclass
class TeamSection:
    delay_s: float = 0.1
    loss: float = 0.0
    # the robots' loops run in this many processes, side by side on a machine with the
    # cores (ddp.runtime.lockstep; the same run, bit for bit); 1: in the one process;
    # "auto": as many as the robots, the CPUs and the cores left idle allow
    processes: int | str = 1


@dataclass(frozen=True)
class RobotEntry:
    """One ``[[robots]]`` entry: the robot's name, start pose and its own values of the
    domain's sections (``{"errand": {"deliver": [...]}}``), with where it was written."""

    name: str
    start: str
    sections: dict[str, dict[str, Any]]
    table: Table

    def source(self, key: str) -> tuple[Path | None, int, int]:
        """File, line and column of one of the entry's keys (errors in its sections point
        there)."""
        line, col = self.table.where(key)
        return (self.table.doc.path, line, col)


@dataclass
class Scenario:
    """A parsed scenario folder: the typed core sections, the domain, the raw document."""

    path: Path  # the scenario.toml file
    doc: TomlDoc
    name: str
    seconds: float
    seed: int
    domain: Domain
    arena_file: Path
    start: str
    noise: dict[str, float]
    behaviors: BehaviorsSection
    chronicles: list[Path]
    warnings: list[str] = field(default_factory=list)
    robots: list[RobotEntry] = field(default_factory=list)  # several robots: [[robots]]
    team: TeamSection = field(default_factory=TeamSection)
    overrides: dict[str, dict[str, Any]] = field(default_factory=dict)
    override_sources: dict[str, dict[str, Any]] = field(default_factory=dict)

    @property
    def folder(self) -> Path:
        return self.path.parent

    def copy(self, **changes: Any) -> Scenario:
        """A copy whose overrides and warnings change without touching this one's
        (``changes``: fields to replace, e.g. a robot's ``start``)."""
        return replace(
            self,
            **{
                "overrides": {k: dict(v) for k, v in self.overrides.items()},
                "override_sources": {k: dict(v) for k, v in self.override_sources.items()},
                "warnings": list(self.warnings),
                **changes,
            },
        )

    @property
    def data(self) -> dict[str, Any]:
        return self.doc.data

    def table(self, name: str) -> Table:
        """A section of the file, with ``overrides`` (e.g. ``--fault``) merged in."""
        table = self.doc.table(name)
        extra = self.overrides.get(name)
        if not extra:
            return table
        return Table(table.doc, name, {**table.data, **extra}, self.override_sources.get(name, {}))

    def section(self, name: str) -> dict[str, Any] | None:
        """A section's data (with overrides), or None when the scenario has none."""
        if name not in self.doc.data and name not in self.overrides:
            return None
        return dict(self.table(name).data)

    def override(self, section: str, key: str, value: Any, source: Any = None) -> None:
        """Set ``[section] key = value`` for this run only (``--fault``, ``faults=``);
        errors about it name ``source`` (e.g. ``"--fault"``) when given."""
        self.overrides.setdefault(section, {})[key] = value
        if source is not None:
            self.override_sources.setdefault(section, {})[key] = source

    def key_location(self, section: str, key: str | None = None) -> tuple[int, int]:
        return self.doc.table(section).where(key)


def import_named(module_name: str, where: Table, key: str, what: str = "") -> Any:
    """Import a module a scenario names; a missing one is a located error at ``key``.
    A module that exists but imports something missing is a bug and propagates."""
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        if exc.name is None or not module_name.startswith(exc.name):
            raise
        raise where.error(key, f"cannot import {what}'{module_name}': {exc}") from None


def _finite_numbers(value: Any) -> bool:
    """No NaN or infinity in a value (a number, or numbers in lists and tables)."""
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, list):
        return all(_finite_numbers(v) for v in value)
    if isinstance(value, dict):
        return all(_finite_numbers(v) for v in value.values())
    return True


def default_domain() -> Domain:
    """The domain of scenarios that name none (the office)."""
    return importlib.import_module(DEFAULT_DOMAIN).DOMAIN


def load_domain(module_name: str, where: Table) -> Domain:
    """The ``DOMAIN`` of a domain package, or a located error."""
    module = import_named(module_name, where, "domain", "domain ")
    domain = getattr(module, "DOMAIN", None)
    if not isinstance(domain, Domain):
        raise where.error(
            "domain", f"'{module_name}' has no DOMAIN (a ddp.executive.domain.Domain)"
        )
    return domain


def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario folder (or its scenario.toml); InputError on bad content."""
    from ddp.sim.robot import Noise

    p = Path(path)
    file = p / "scenario.toml" if p.is_dir() else p
    if not file.exists():
        raise InputError(file, "no scenario.toml here (a scenario is a folder with scenario.toml)")
    doc = TomlDoc.read(file)
    meta_table = doc.table("scenario")
    meta = load_dataclass(ScenarioSection, meta_table)
    domain = load_domain(meta.domain, meta_table)
    known = (*CORE_SECTIONS, *domain.sections)
    for section in doc.data:
        if section not in known:
            raise InputError(
                file,
                f"unknown section [{section}] (known: {', '.join(sorted(known))})",
                Locator(doc.text).table(section),
                1,
            )
    arena_table = doc.table("arena")
    if "file" not in arena_table.data:
        raise arena_table.error(
            None, "[arena] needs 'file' (the arena TOML, relative to the folder)"
        )
    arena = load_dataclass(ArenaSection, arena_table)
    arena_file = file.parent / arena.file
    if not arena_file.exists():
        raise arena_table.error("file", f"arena file '{arena.file}' not found")
    robot_table = doc.table("robot")
    if not isinstance(robot_table.data.get("noise", {}), dict):
        raise robot_table.error("noise", "'noise' must be a table of standard deviations")
    robot = load_dataclass(RobotSection, robot_table)
    for key in robot.noise:
        if key not in Noise.__dataclass_fields__:
            raise robot_table.error(
                "noise",
                f"unknown noise key '{key}' (known: {', '.join(Noise.__dataclass_fields__)})",
            )
    for key, value in robot.noise.items():
        if value < 0:
            raise robot_table.error("noise", f"noise '{key}' must not be negative ({value:g})")
    behaviors_table = doc.table("behaviors")
    behaviors = load_dataclass(BehaviorsSection, behaviors_table)
    for behavior, params in behaviors.params.items():
        for key, value in params.items():
            if not _finite_numbers(value):
                raise doc.table(f"behaviors.params.{behavior}").error(
                    key, f"parameter '{key}' of {behavior} must be a finite number"
                )
    warnings = []
    for attr in ("module", "perception"):
        value = getattr(behaviors, attr)
        name, sep, rest = (value or "").partition(":")
        if name in MOVED_MODULES:
            setattr(behaviors, attr, MOVED_MODULES[name] + sep + rest)
            line, _ = behaviors_table.where(attr)
            warnings.append(
                f"{file}:{line}: '{name}' moved to '{MOVED_MODULES[name]}'; "
                "this scenario still runs, please update it"
            )
    recognition_table = doc.table("recognition")
    recognition = load_dataclass(RecognitionSection, recognition_table)
    chronicles = []
    for c in recognition.chronicles:
        cp = file.parent / c
        if not cp.exists():
            raise recognition_table.error("chronicles", f"chronicle file '{c}' not found")
        chronicles.append(cp)
    if not 0 < meta.seconds <= MAX_SECONDS:
        raise meta_table.error(
            "seconds", f"'seconds' must be a positive number, at most {MAX_SECONDS:g}"
        )
    if not 0 <= meta.seed <= MAX_SEED:
        raise meta_table.error("seed", f"'seed' must be an integer from 0 to {MAX_SEED}")
    robots = _robots(doc, domain)
    team_table = doc.table("team")
    if team_table.present and not robots:
        raise team_table.error(None, "[team] needs several robots ([[robots]] entries)")
    team = load_dataclass(TeamSection, team_table)
    if not 0.0 <= team.delay_s <= MAX_DELAY_S:
        raise team_table.error("delay_s", f"'delay_s' must be from 0 to {MAX_DELAY_S:g} (s)")
    if not 0.0 <= team.loss < 1.0:
        raise team_table.error("loss", "'loss' must be a probability from 0 up to (not) 1")
    if team.processes != "auto" and not (
        isinstance(team.processes, int) and 1 <= team.processes <= MAX_PROCESSES
    ):
        raise team_table.error(
            "processes", f"'processes' must be \"auto\" or an integer from 1 to {MAX_PROCESSES}"
        )
    return Scenario(
        path=file,
        doc=doc,
        name=meta.name if meta.name is not None else file.parent.name,
        seconds=meta.seconds,
        seed=meta.seed,
        domain=domain,
        arena_file=arena_file,
        start=arena.start,
        noise=dict(robot.noise),
        behaviors=behaviors,
        chronicles=chronicles,
        warnings=warnings,
        robots=robots,
        team=team,
    )


def _robots(doc: TomlDoc, domain: Domain) -> list[RobotEntry]:
    """The ``[[robots]]`` entries, checked: names, start poses, per-robot sections."""
    entries = doc.tables("robots")
    out: list[RobotEntry] = []
    for table in entries:
        for key, value in table.data.items():
            if key in ("name", "start"):
                if not isinstance(value, str):
                    raise table.error(key, f"'{key}' must be a string")
            elif key in domain.sections:
                if domain.sections[key].edit_world is not None:
                    raise table.error(
                        key,
                        f"[{key}] changes the world all robots share: give it once, not per robot",
                    )
                if not isinstance(value, dict):
                    raise table.error(key, f"'{key}' must be a table of [{key}]'s keys")
            else:
                known = ", ".join(("name", "start", *sorted(domain.sections)))
                raise table.error(key, f"unknown key '{key}' in [[robots]] (known: {known})")
        name = table.data.get("name")
        if name is None:
            raise table.error(None, "a [[robots]] entry needs 'name'")
        if "start" not in table.data:
            raise table.error(None, f"robot '{name}' needs 'start' (a start pose of the arena)")
        if not ROBOT_NAME.match(name):
            raise table.error(
                "name", f"robot name {name!r}: a lowercase letter, then up to 15 letters or digits"
            )
        if any(r.name == name for r in out):
            raise table.error("name", f"two robots named '{name}'")
        sections = {k: dict(v) for k, v in table.data.items() if k in domain.sections}
        out.append(RobotEntry(name, table.data.get("start", "default"), sections, table))
    if len(out) == 1:
        raise entries[0].error(None, "one [[robots]] entry: a single robot needs none")
    if out:
        arena = doc.table("arena")
        if "start" in arena.data:
            raise arena.error("start", "with [[robots]], each robot's entry names its start")
        for section in domain.sections:
            if section in doc.data and any(section in r.sections for r in out):
                raise doc.table(section).error(
                    None, f"[{section}] and the robots' own '{section}': give it per robot"
                )
    for k, r in enumerate(out):
        if any(o.start == r.start for o in out[:k]):
            raise r.table.error(
                "start" if "start" in r.table.data else None, f"two robots start at '{r.start}'"
            )
    return out
