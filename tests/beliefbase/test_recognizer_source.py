"""Occurrences from the real recognizer (Fig. 3 fixture) as belief-base evidence."""

from __future__ import annotations

from pathlib import Path

import pytest

from ddp.beliefbase import BeliefBase, Shell, Source
from ddp.logio import read_log
from ddp.recognizer import load_chronicles, recognize

FIG3 = Path(__file__).resolve().parents[1] / "data" / "fig3"


def test_recognized_in_room_is_believed_with_its_chronicle_and_witness_points():
    chronicles = load_chronicles([FIG3 / "inroom.chr"])
    occurrences = recognize(read_log(FIG3 / "activations.csv"), chronicles)
    assert occurrences
    base = BeliefBase()
    occ = occurrences[0]
    source = Source.from_occurrence(occ, chronicles=chronicles)
    events = base.add_hypothesis(occ.fact_atom(), occ.time, source, valid_from=occ.fact_time)
    assert [e.event for e in events] == ["recognized", "accepted"]
    why = base.why(occ.fact_atom())
    assert why.status == "believed" and why.since == occ.time and why.valid_from == occ.fact_time
    points = why.source.detail["points"]
    assert points["t4"] == pytest.approx(occ.points["t4"] * occ.time / occ.tick)
    text = Shell(base).execute(f"why {occ.fact_atom()}")
    assert f"chronicle {occ.chronicle}" in text
    assert "rise(GoThruDoor), fall(TurnToDoor), hi(CloseToDoor)" in text
