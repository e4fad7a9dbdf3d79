"""Arena files: the Example 1 arena parses; bad files fail at FILE:LINE:COL."""

from pathlib import Path

import pytest

from ddp.errors import InputError
from ddp.sim.arena import load_arena, parse_arena

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "example1" / "arena.toml"

SMALL = """[arena]
name = "box"

[[walls]]
from = [0.0, 0.0]
to = [4.0, 0.0]

[[rooms]]
name = "rooma"
polygon = [[0.0, 2.0], [4.0, 2.0], [4.0, 4.0], [0.0, 4.0]]

[[doors]]
name = "doora"
room = "rooma"
jambs = [[1.0, 2.0], [1.9, 2.0]]

[[starts]]
at = [1.0, 1.0]
heading_deg = 90
"""


def test_example_arena_has_the_fig2_parts():
    a = load_arena(EXAMPLE)
    assert [d.name for d in a.doors] == ["doora"]
    assert a.doors[0].width_m == pytest.approx(0.9) and a.doors[0].room == "rooma"
    assert len(a.obstacles) == 1 and a.obstacles[0].radius_m < 0.3
    assert {r.name for r in a.rooms} == {"rooma", "closet"}
    assert a.region(-1.0, 6.0) == "rooma" and a.region(1.0, 6.0) == "corridor"
    assert a.start().heading_rad == pytest.approx(1.5707963)


def test_door_properties_and_region():
    a = parse_arena(SMALL)
    d = a.door("doora")
    assert d.center_world == pytest.approx((1.45, 2.0)) and not d.closed
    assert a.region(2.0, 3.0) == "rooma" and a.region(2.0, 1.0) == "corridor"


@pytest.mark.parametrize(
    "edit,line,col,message",
    [
        (("to = [4.0, 0.0]", "to = [4.0, 0.0"), 8, 1, "malformed TOML"),
        (("to = [4.0, 0.0]", "to = [4.0]"), 6, 1, "'to' must be a point"),
        (('room = "rooma"', 'room = "roomb"'), 14, 1, "unknown room 'roomb'"),
        (('name = "doora"', 'name = "Door A"'), 13, 1, "lowercase identifier"),
        (("heading_deg = 90", "heading = 90"), 19, 1, "unknown key 'heading'"),
        (("[[starts]]", "[[start]]"), 17, 1, "unknown section 'start'"),
        (("jambs = [[1.0, 2.0], [1.9, 2.0]]", "jambs = [[1.0, 2.0]]"), 15, 1, "two points"),
    ],
)
def test_bad_arena_reports_file_line_col(tmp_path, edit, line, col, message):
    p = tmp_path / "bad.toml"
    p.write_text(SMALL.replace(*edit))
    with pytest.raises(InputError) as err:
        load_arena(p)
    assert (err.value.line, err.value.col) == (line, col), str(err.value)
    assert message in err.value.message
    assert str(err.value).startswith(f"{p}:{line}:")


def test_missing_file_is_an_input_error(tmp_path):
    with pytest.raises(InputError, match="cannot read"):
        load_arena(tmp_path / "nope.toml")
