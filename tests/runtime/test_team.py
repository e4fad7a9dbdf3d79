"""Team variables: exported values, read by all, written by the owner only."""

import pytest

from ddp.runtime.team import TeamVariables


def test_owner_writes_others_read():
    board = TeamVariables()
    board.export("kurt1", "DoorBusy", 0.0)
    board.set("kurt1", "DoorBusy", 1.0)
    assert board.get("DoorBusy") == 1.0
    with pytest.raises(PermissionError, match="owned by kurt1"):
        board.set("kurt2", "DoorBusy", 0.0)
    assert board.get("DoorBusy") == 1.0


def test_a_name_has_one_exporter_and_must_exist():
    board = TeamVariables()
    board.export("kurt1", "X")
    with pytest.raises(PermissionError):
        board.export("kurt2", "X")
    with pytest.raises(KeyError):
        board.get("Y")
    with pytest.raises(KeyError):
        board.set("kurt1", "Y", 1.0)
    assert board.names() == ["X"] and board.owner("X") == "kurt1"
