"""Errands: deliveries as text, the problem made from a floor plan, errors located."""

from __future__ import annotations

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
