"""The office as a :class:`ddp.executive.domain.Domain`."""

from __future__ import annotations

from dataclasses import dataclass

from ddp.domains.office import errand, faults
from ddp.domains.office.behaviors import office_behaviors
from ddp.domains.office.localization import Door, OfficeLocalization
from ddp.domains.office.mcl import LikelihoodField, MonteCarloLocalizer
from ddp.domains.office.percepts import OfficePerception
from ddp.domains.office.team import TEAM
from ddp.executive.domain import Domain, Section
from ddp.executive.localization import Setting
from ddp.tomlfile import Table, load_dataclass

# simulated seconds an operator of each schema may run before the executor gives up on it
OPERATOR_TIMEOUTS_S = {"go-to-door": 90.0, "go-in-rm": 45.0, "leave-rm": 60.0}


@dataclass(frozen=True)
class LocalizationOptions:
    """The office's keys in ``[deliberation]``.

    ``at_door_m``: enter / leave radius (m) around a door's centre for ``At(door)``;
    ``corridor_margin_m``: ``InCorridor`` when the estimate is this far inside the
    corridor again (``None``, written ``false``: off); ``pose``: where the pose estimate
    comes from, ``"mcl"`` (Monte Carlo localization on the laser against the floor plan,
    the default) or ``"odometry"`` (dead reckoning alone); ``room_margin_m``: with
    ``mcl``, ``InRoom(room)`` when the estimate is inside a room and this far from its
    doors (``false``: off), so that a room entered by mistake is noticed.
    """

    at_door_m: tuple[float, float] = (0.6, 0.9)
    corridor_margin_m: float | None = 0.3
    pose: str = "mcl"  # "mcl": Monte Carlo localization on the laser; "odometry": dead reckoning
    room_margin_m: float | None = 0.5  # InRoom(r): estimate in r, this far past its doors (mcl)


@dataclass
class _Keys:
    """The office's keys as written, read by the one loader (types, unknown keys)."""

    at_door_m: tuple[float, float] = (0.6, 0.9)
    corridor_margin_m: float | bool = 0.3
    pose: str = "mcl"
    room_margin_m: float | bool = 0.5


def parse_localization(table: Table) -> LocalizationOptions:
    """The office's keys of ``[deliberation]``, checked (located errors)."""
    others = frozenset(table.data) - LOCALIZATION_KEYS  # the deliberation's own keys
    keys = load_dataclass(_Keys, table, skip=others)
    enter, leave = keys.at_door_m
    if not 0 < enter <= leave:
        raise table.error(
            "at_door_m", "'at_door_m' must be [enter, leave] radii, 0 < enter <= leave"
        )
    for name in ("corridor_margin_m", "room_margin_m"):
        value = getattr(keys, name)
        if value is True or (value is not False and value < 0):
            raise table.error(name, f"'{name}' must be >= 0 (m) or false")
    if keys.pose not in POSE_SOURCES:
        raise table.error("pose", f"'pose' must be one of {', '.join(map(repr, POSE_SOURCES))}")
    return LocalizationOptions(
        (enter, leave),
        None if keys.corridor_margin_m is False else float(keys.corridor_margin_m),
        keys.pose,
        None if keys.room_margin_m is False else float(keys.room_margin_m),
    )


POSE_SOURCES = ("mcl", "odometry")
LOCALIZATION_KEYS = frozenset({"at_door_m", "corridor_margin_m", "pose", "room_margin_m"})


def localization(setting: Setting, options: LocalizationOptions | None) -> OfficeLocalization:
    """The office's belief source, on the floor plan the robot is given."""
    options = options or LocalizationOptions()
    plan = setting.floor_plan
    mcl = None
    if options.pose == "mcl":
        spec = setting.spec
        mcl = MonteCarloLocalizer(
            LikelihoodField.for_arena(plan),
            setting.start_pose,
            spec.laser_angles(),
            spec.laser_x_m,
            spec.laser_range_m,
            seed=setting.seed,
        )
    rooms = (
        [(r.name, r.polygon) for r in plan.rooms]
        if mcl is not None and options.room_margin_m is not None
        else []
    )
    return OfficeLocalization(
        [Door.from_arena(d) for d in plan.doors],
        options.at_door_m,
        plan.corridor,
        options.corridor_margin_m,
        mcl,
        rooms,
        options.room_margin_m or 0.0,
        {r.name: [d.jambs for d in plan.doors if d.room == r.name] for r in plan.rooms},
    )


DOMAIN = Domain(
    name="office",
    behaviors=office_behaviors,
    perception=OfficePerception,
    localization=localization,
    localization_keys=LOCALIZATION_KEYS,
    parse_localization=parse_localization,
    operator_timeouts_s=OPERATOR_TIMEOUTS_S,
    sections={
        "faults": Section(edit_world=faults.edit_world, hooks=faults.hooks_from_scenario),
        "errand": Section(hooks=errand.hooks_from_scenario),
    },
    parse_fault=faults.parse_cli_fault,
    generate_problem=errand.generate_problem,
    apply_errands=errand.apply_errands,
    needs_deliberation=frozenset({"faults", "errand"}),
    team=TEAM,
)
