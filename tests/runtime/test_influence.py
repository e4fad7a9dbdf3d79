"""Influence matrix files: parsing and FILE:LINE:COL errors."""

import numpy as np
import pytest

from ddp.domains.office.behaviors import office_behaviors
from ddp.errors import InputError
from ddp.runtime.influence import InfluenceMatrix

NAMES = [b.name for b in office_behaviors()]
GOOD = """# rows: behaviors; columns: operator schemas
behavior         go-to-door  go-in-rm  leave-rm
CloseToDoor      5           5         0
FollowLeftWall   -5          -5        0
Wander           -2          -2        0
"""


def test_column_aligns_with_behaviors_and_unlisted_are_zero(tmp_path):
    p = tmp_path / "office.txt"
    p.write_text(GOOD)
    m = InfluenceMatrix.load(p, behaviors=NAMES, operators=["go-to-door", "GO-IN-RM", "leave-rm"])
    col = m.column("GO-IN-RM", NAMES)
    assert col[NAMES.index("CloseToDoor")] == 5 and col[NAMES.index("Wander")] == -2
    assert col[NAMES.index("TurnToDoor")] == 0 and col.shape == (9,)
    assert np.count_nonzero(m.column("leave-rm", NAMES)) == 0


@pytest.mark.parametrize(
    "bad,line,col,message",
    [
        (GOOD.replace("Wander ", "Wandr  "), 5, 1, "unknown behavior 'Wandr'"),
        (GOOD.replace("-5          -5", "-5          x5"), 4, 30, "'x5' is not a number"),
        (GOOD.replace("5           5 ", "5           41"), 3, 30, "outside [-40, 40]"),
        (GOOD.replace("-2          -2        0", "-2          -2"), 5, 30, "has 2 values"),
        (GOOD.replace("leave-rm", "fly"), 2, 40, "unknown operator 'fly'"),
        ("CloseToDoor 5\n", 1, 1, "must start with 'behavior'"),
    ],
)
def test_bad_matrices_point_at_the_cell(tmp_path, bad, line, col, message):
    p = tmp_path / "bad.txt"
    p.write_text(bad)
    with pytest.raises(InputError) as err:
        InfluenceMatrix.load(p, behaviors=NAMES, operators=["go-to-door", "go-in-rm", "leave-rm"])
    assert err.value.line == line and err.value.col == col
    assert message in err.value.message
    assert str(err.value).startswith(f"{p}:{line}:{col}: ")
