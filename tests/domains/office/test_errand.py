"""Errands: deliveries as text, the problem made from a floor plan, errors located."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ddp.domains.office.errand import Delivery, floor_problem
from ddp.domains.office.floors import FloorSpec, floor_toml
from ddp.errors import InputError
from ddp.sim.arena import parse_arena
from ddp.tomlfile import TomlDoc

ARENA = parse_arena(floor_toml(FloorSpec(2, 2, 2.2, seed=4)), "floor.toml")


def test_deliveries_as_text():
    assert Delivery.parse("letter1=roomb") == Delivery("letter1", None, "roomb")
    assert Delivery.parse(" letter2 = rooma -> roomd ") == Delivery("letter2", "rooma", "roomd")
    for bad in ("letter1", "letter1=", "=roomb", "letter1=room b", "Letter1=roomb"):
        with pytest.raises(ValueError, match="bad delivery"):
            Delivery.parse(bad)


def _table(deliveries: list[str]):
    text = "[errand]\ndeliver = [" + ", ".join(f'"{d}"' for d in deliveries) + "]\n"
    return TomlDoc.parse(text, "scenario.toml").table("errand")


def test_the_problem_comes_from_the_floor_and_the_errand():
    errand = [Delivery("letter1", None, "roomb"), Delivery("letter2", "rooma", "roomd")]
    problem = floor_problem(ARENA, errand, _table(["letter1=roomb"]))
    assert set(problem.rooms) == {"rooma", "roomb", "roomc", "roomd"}
    assert problem.start == "corridor"
    init = problem.init()
    assert "(carrying letter1)" in init and "(letter-at letter2 rooma)" in init
    assert "(destination letter2 roomd)" in init
    assert {f"(door-of door{c} room{c})" for c in "abcd"} <= set(init)
    assert problem.goals() == ["(delivered letter1)", "(delivered letter2)"]


def test_a_room_the_floor_does_not_have_is_a_located_error():
    table = _table(["letter1=roomz"])
    with pytest.raises(InputError, match="no room 'roomz'") as err:
        floor_problem(ARENA, [Delivery("letter1", None, "roomz")], table)
    assert (err.value.line, str(err.value.path)) == (2, "scenario.toml")


@pytest.mark.parametrize(
    ("letter", "what"),
    [("rooma", "a room of floor floor.toml"), ("doorb", "a door of floor floor.toml")],
)
def test_a_letter_named_like_a_room_or_door_is_a_located_error(letter, what):
    table = _table([f"{letter}=roomb"])
    with pytest.raises(InputError) as err:
        floor_problem(ARENA, [Delivery(letter, None, "roomb")], table)
    assert str(err.value) == (
        f"scenario.toml:2:1: letter name '{letter}' is already {what}; "
        "name the letter otherwise (e.g. letter1)"
    )


def test_a_letter_named_like_a_name_of_the_domain_is_a_located_error():
    table = _table(["delivered=roomb"])
    names = {"delivered": "a predicate", "letter": "a type"}
    with pytest.raises(InputError, match=r"'delivered' is already a name of the planning domain"):
        floor_problem(ARENA, [Delivery("delivered", None, "roomb")], table, names)


def test_a_letter_listed_twice_is_named():
    from ddp.domains.office.errand import deliveries

    table = _table(["letter1=roomb", "letter2=rooma", "letter2=roomc"])
    with pytest.raises(InputError) as err:
        deliveries(table)
    assert str(err.value) == (
        "scenario.toml:2:1: letter 'letter2' is delivered twice: each letter at most once"
    )


def test_a_missing_room_names_the_floor_file():
    table = _table(["letter1=roomz"])
    with pytest.raises(InputError, match=r"no room 'roomz' with a door on floor floor.toml \("):
        floor_problem(ARENA, [Delivery("letter1", None, "roomz")], table)


OFFICE = Path(__file__).resolve().parents[3] / "examples" / "office"


def test_cli_deliver_a_letter_named_like_a_room(tmp_path, capsys):
    from ddp.cli import main

    out = tmp_path / "run"
    rc = main(["run", str(OFFICE), "--deliver", "rooma=roomb", "--out", str(out), "--no-plots"])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert err.startswith("--deliver:1:1: letter name 'rooma' is already a room of floor "), err
    assert "problem.pddl" not in err and "Traceback" not in err
    assert not out.exists()


def test_scenario_errand_with_a_letter_named_like_a_door(tmp_path, capsys):
    from ddp.cli import main

    folder = tmp_path / "office"
    shutil.copytree(OFFICE, folder)
    root = OFFICE.parents[1]
    toml = (folder / "scenario.toml").read_text().replace('"../../', f'"{root}/')
    toml = toml.replace('"letter2=roome"', '"doore=roome"')
    (folder / "scenario.toml").write_text(toml)
    line = next(i for i, t in enumerate(toml.splitlines(), 1) if t.startswith("deliver"))
    rc = main(["check", str(folder / "scenario.toml")])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert err.startswith(
        f"{folder / 'scenario.toml'}:{line}:1: letter name 'doore' is already a door of floor "
    ), err
