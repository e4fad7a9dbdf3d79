"""``[deliberation]`` and ``[faults]``: what they configure, and bad input at its line."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ddp.domains.office.faults import edit_world, parse_cli_fault
from ddp.errors import InputError
from ddp.scenario import deliberation_config, load_scenario

MISSION = Path(__file__).resolve().parents[2] / "examples" / "mail_delivery"
ROOT = MISSION.parents[1]


def mission_copy(tmp_path: Path, extra: str = "", replace: tuple[str, str] | None = None) -> Path:
    folder = tmp_path / "mission"
    shutil.copytree(MISSION, folder)
    text = (MISSION / "scenario.toml").read_text().replace('"../../', f'"{ROOT}/')
    if replace is not None:
        assert replace[0] in text
        text = text.replace(*replace)
    (folder / "scenario.toml").write_text(text + extra)
    return folder


def line_of(folder: Path, start: str) -> int:
    lines = (folder / "scenario.toml").read_text().splitlines()
    return next(i for i, t in enumerate(lines, 1) if t.startswith(start))


def test_mission_section_is_read() -> None:
    config = deliberation_config(load_scenario(MISSION))
    assert config.domain.resolve() == ROOT / "domains" / "pddl" / "office" / "domain.pddl"
    assert config.planner == "fast-downward"
    assert config.executor.timeout_for("go-in-rm") == 40.0
    assert config.executor.timeout_for("deliver") == config.executor.default_timeout_s
    assert config.executor.failure_beliefs == {"go-in-rm": ["Blocked(?d)"]}
    assert config.localization.at_door_m == (1.3, 1.6)


@pytest.mark.parametrize(
    ("replace", "start", "message"),
    [
        (('planner = "fast-downward"', 'plannr = "x"'), "plannr", "unknown key 'plannr'"),
        (("at_door_m = [1.3, 1.6]", "at_door_m = [2.0, 1.0]"), "at_door_m", "radii"),
        (("go-in-rm = 40.0", "go-in-rm = -1"), "go-in-rm", "positive number"),
        (('problem = "problem.pddl"', 'problem = "nope.pddl"'), "problem", "not found"),
    ],
)
def test_bad_deliberation_values(tmp_path, replace, start, message) -> None:
    folder = mission_copy(tmp_path, replace=replace)
    with pytest.raises(InputError) as err:
        deliberation_config(load_scenario(folder))
    assert message in str(err.value)
    assert err.value.line == line_of(folder, start)


def test_bad_goal(tmp_path) -> None:
    folder = mission_copy(
        tmp_path, replace=("planner =", 'goal = "Delivered(letter 1)"\nplanner =')
    )
    with pytest.raises(InputError, match="bad goal"):
        deliberation_config(load_scenario(folder))


def test_faults_edit_the_world(tmp_path) -> None:
    from ddp.sim.arena import load_arena
    from ddp.sim.robot import Noise

    folder = mission_copy(tmp_path, extra="\n[faults]\ndoor_closed = true\nodometry_drift = 2.0\n")
    scenario = load_scenario(folder)
    arena, noise = edit_world(scenario, load_arena(folder / "arena.toml"), Noise())
    assert [d.name for d in arena.doors if d.closed] == ["doorb"]  # the goal room's door
    assert noise.odom_turn_rad_per_m == pytest.approx(2.0 * Noise().odom_turn_rad_per_m)


def test_unknown_fault_is_reported_at_its_line(tmp_path) -> None:
    from ddp.sim.arena import load_arena
    from ddp.sim.robot import Noise

    folder = mission_copy(tmp_path, extra="\n[faults]\nmeteor = true\n")
    with pytest.raises(InputError, match=r"unknown key 'meteor' in \[faults\]") as err:
        edit_world(load_scenario(folder), load_arena(folder / "arena.toml"), Noise())
    assert err.value.line == line_of(folder, "meteor")


def test_cli_fault_syntax() -> None:
    assert parse_cli_fault("door_closed") == ("door_closed", True)
    assert parse_cli_fault("door-closed=doorc") == ("door_closed", "doorc")
    assert parse_cli_fault("door_closed=doorb,doorc") == ("door_closed", "doorb,doorc")
    assert parse_cli_fault("odometry_drift=8") == ("odometry_drift", 8.0)
    assert parse_cli_fault("new_goal=Delivered(letter2)@10") == (
        "new_goal",
        "Delivered(letter2)@10",
    )
    with pytest.raises(ValueError, match="unknown fault"):
        parse_cli_fault("meteor")


@pytest.mark.parametrize(
    ("fault", "message"),
    [
        ('new_goal = "bad goal!@3"', "not a ground atom"),
        ('new_goal = "Delivered(letter2)@soon"', "is not a time in seconds"),
        ('assert_fact = { at = -1, fact = "Delivered(letter1)" }', "the time must be >= 0 s"),
        ("odometry_drift = -2.0", "odometry_drift must be a factor >= 0"),
    ],
)
def test_bad_timed_faults_are_found_before_the_run(tmp_path, fault, message) -> None:
    from ddp.sim.arena import load_arena
    from ddp.sim.robot import Noise

    folder = mission_copy(tmp_path, extra=f"\n[faults]\n{fault}\n")
    with pytest.raises(InputError, match=message) as err:
        edit_world(load_scenario(folder), load_arena(folder / "arena.toml"), Noise())
    assert err.value.line == line_of(folder, fault.split(" ")[0])


def test_a_fault_from_the_command_line_is_reported_there(tmp_path) -> None:
    from ddp.sim.arena import load_arena
    from ddp.sim.robot import Noise

    scenario = load_scenario(mission_copy(tmp_path))
    scenario.override("faults", "door_closed", "doorzz", source="--fault")
    with pytest.raises(InputError) as err:
        edit_world(scenario, load_arena(scenario.arena_file), Noise())
    assert str(err.value).startswith("--fault:1:1: door_closed: no such door 'doorzz'")


def test_failure_tries_is_read_and_checked(tmp_path) -> None:
    folder = mission_copy(
        tmp_path,
        replace=('planner = "fast-downward"', 'planner = "fast-downward"\nfailure_tries = 1'),
    )
    assert deliberation_config(load_scenario(folder)).executor.failure_tries == 1
    folder = mission_copy(
        tmp_path / "bad",
        replace=('planner = "fast-downward"', 'planner = "fast-downward"\nfailure_tries = 0'),
    )
    with pytest.raises(InputError, match="at least 1") as err:
        deliberation_config(load_scenario(folder))
    assert err.value.line == line_of(folder, "failure_tries")


PLANNER = 'planner = "fast-downward"'


@pytest.mark.parametrize(
    ("replace", "start", "message"),
    [
        (
            (PLANNER, 'planner = "fastdownward"'),
            "planner",
            "unknown planner 'fastdownward' (did you mean 'fast-downward'?); available: ",
        ),
        (("go-in-rm = 40.0", "go-in-rm = nan"), "go-in-rm", "time-out of go-in-rm must be"),
        (("go-in-rm = 40.0", "go-in-rm = inf"), "go-in-rm", "time-out of go-in-rm must be"),
        (("go-in-rm = 40.0", "go-in-rm = 0"), "go-in-rm", "time-out of go-in-rm must be"),
        ((PLANNER, f"{PLANNER}\nplan_timeout_s = -1"), "plan_timeout_s", "'plan_timeout_s'"),
        ((PLANNER, f"{PLANNER}\nplan_timeout_s = nan"), "plan_timeout_s", "'plan_timeout_s'"),
        ((PLANNER, f"{PLANNER}\nplan_timeout_s = 0"), "plan_timeout_s", "'plan_timeout_s'"),
        ((PLANNER, f"{PLANNER}\nmax_replans = -3"), "max_replans", "'max_replans' must be"),
        ((PLANNER, f"{PLANNER}\ndefault_timeout_s = -1"), "default_timeout_s", "must be"),
        ((PLANNER, f"{PLANNER}\ndefault_timeout_s = nan"), "default_timeout_s", "finite"),
        (
            ("go-in-rm = 40.0", "go-in-room = 40.0"),
            "go-in-room",
            "'go-in-room' is not an operator of the domain (did you mean 'go-in-rm'?); "
            "its operators: go-to-door, go-in-rm, leave-rm, pick-up, deliver",
        ),
        (
            ('go-in-rm = ["Blocked(?d)"]', 'go-in-room = ["Blocked(?d)"]'),
            "go-in-room",
            "'go-in-room' is not an operator of the domain (did you mean 'go-in-rm'?)",
        ),
        (
            ('go-in-rm = ["Blocked(?d)"]', 'go-in-rm = ["Blocked(?x)"]'),
            'go-in-rm = ["Blocked',
            "'?x' is not a parameter of go-in-rm (its parameters: ?r, ?d)",
        ),
        (
            ('go-in-rm = ["Blocked(?d)"]', 'go-in-rm = ["Blocked(?d"]'),
            'go-in-rm = ["Blocked',
            "bad failure belief 'Blocked(?d' of go-in-rm: not a ground atom",
        ),
    ],
)
def test_bad_deliberation_values_are_located(tmp_path, replace, start, message) -> None:
    folder = mission_copy(tmp_path, replace=replace)
    with pytest.raises(InputError) as err:
        deliberation_config(load_scenario(folder))
    assert message in str(err.value)
    assert err.value.path == folder / "scenario.toml"
    assert err.value.line == line_of(folder, start)


def test_good_deliberation_limits_are_read(tmp_path) -> None:
    extra = f"{PLANNER}\nplan_timeout_s = 5\nmax_replans = 0\ndefault_timeout_s = 12.5"
    folder = mission_copy(tmp_path, replace=(PLANNER, extra))
    config = deliberation_config(load_scenario(folder))
    assert config.plan_timeout_s == 5.0
    assert config.executor.max_replans == 0
    assert config.executor.default_timeout_s == 12.5
    folder = mission_copy(
        tmp_path / "nolimit", replace=(PLANNER, f"{PLANNER}\nplan_timeout_s = false")
    )
    assert deliberation_config(load_scenario(folder)).plan_timeout_s is None


@pytest.mark.parametrize("command", ["check", "run"])
def test_bad_planner_is_found_before_anything_is_written(tmp_path, capsys, command) -> None:
    from ddp.cli import main

    folder = mission_copy(tmp_path, replace=(PLANNER, 'planner = "fastdownward"'))
    out = tmp_path / "out"
    toml = str(folder / "scenario.toml")
    args = [toml] if command == "check" else [str(folder), "--out", str(out), "--no-plots"]
    rc = main([command, *args])
    err = capsys.readouterr().err
    assert rc == 2
    line = line_of(folder, "planner")
    assert f"{folder / 'scenario.toml'}:{line}:1: unknown planner 'fastdownward'" in err
    assert "fast-downward" in err and "Traceback" not in err
    assert not out.exists()
