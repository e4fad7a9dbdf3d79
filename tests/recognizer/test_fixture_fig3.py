"""The paper's worked example (Fig. 3, eq. 15): the fixture in ``tests/data/fig3``.

The reference (written from the spec) must reproduce ``expected.json`` — recognition at
tick 276, fact dated at tick 246, and the feasible range of every point — and so must the
offline recognizer, the online recognizer and ``ddp replay --json``.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

import ddp.recognizer as rec
from ddp.recognizer.symbols import OccurrenceAtom, WitnessAtom, shown_atom

from . import reference as ref

DATA = Path(__file__).resolve().parents[1] / "data" / "fig3"
DT_S = 0.1  # 10 samples per time unit
EXPECTED = json.loads((DATA / "expected.json").read_text())

# eq. 15 as plain data, transcribed from the paper (no ``within`` in the fixture's file).
POINTS = ("t0", "t1", "t2", "t3", "t4", "t")
INROOM = ref.Chron(
    "InRoom",
    POINTS,
    (
        (4, 5, (("fall", "GoThruDoor"),)),
        (3, 4, (("rise", "GoThruDoor"), ("fall", "TurnToDoor"), ("hi", "CloseToDoor"))),
        (2, 3, (("hi", "TurnToDoor"), ("lo", "InCorridor"))),
        (1, 2, (("rise", "TurnToDoor"), ("rise", "CloseToDoor"), ("fall", "InCorridor"))),
        (0, 1, (("hi", "InCorridor"),)),
        (0, 5, (("lo", "TimeOut"),)),
    ),
    (),
    4,
    "InRoom",
)
GESTALT = INROOM.gestalts[1][2]  # rise(GoThruDoor), fall(TurnToDoor), hi(CloseToDoor)


@pytest.fixture(scope="module")
def data() -> dict[str, np.ndarray]:
    with open(DATA / "activations.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "time"}


@pytest.fixture(scope="module")
def params(data) -> dict[str, ref.Params]:
    # signal default hi=0.8 lo=0.2 min=0.3s tol=0.05 -> 3 ticks at 10 Hz
    return {s: ref.Params(0.8, 0.2, 3, 3, 0.05) for s in data}


@pytest.fixture(scope="module")
def tables(data, params) -> ref.Tables:
    return ref.build_tables(data, params, INROOM)


def test_expected_file_is_the_one_occurrence():
    assert len(EXPECTED) == 1
    e = EXPECTED[0]
    assert (e["chronicle"], e["tick"], e["fact"]["tick"]) == ("InRoom", 276, 246)
    assert e["time"] == pytest.approx(27.6)


# ---------------------------------------------------------------------- the reference


def test_reference_recognizes_inroom_at_276_dated_246(data, params, tables):
    results = ref.solve(data, params, INROOM, tables=tables)
    assert ref.occurrences_from(results) == [ref.RefOccurrence(276, 246)]


@pytest.mark.parametrize("point", range(len(POINTS)))
def test_reference_feasible_ranges_match_expected(data, params, tables, point):
    lo, hi = (round(v / DT_S) for v in EXPECTED[0]["feasible_ranges_at_tick"][POINTS[point]])

    def feasible(v: int) -> bool:
        return ref.feasible_range(data, params, INROOM, 276, point, v, tables=tables)

    assert feasible(lo) and feasible(hi)
    assert not feasible(lo - 1) and not feasible(hi + 1)


def test_paper_substitution_is_a_valid_assignment(data, params):
    # "t=28, t0=3, t1=12, t2=16, t3=20, t4=24" (times; ticks are 10x).
    assignment = [30, 120, 160, 200, 240, 280]
    assert ref.witness_problems(data, params, INROOM, assignment) == []


@pytest.mark.parametrize(
    ("a", "c", "holds"), [(20, 24, True), (16, 23, True), (16, 24, True), (16, 25, False)]
)
def test_paper_gestalt_statement(data, params, a, c, holds):
    assert ref.gestalt_holds(data, params, GESTALT, a * 10, c * 10) is holds


# ---------------------------------------------------------------------- the recognizer


@pytest.fixture(scope="module")
def chronicles():
    return rec.load_chronicles([DATA / "inroom.chr"])


def check_occurrences(occs, data, params) -> None:
    e = EXPECTED[0]
    assert [(o.chronicle, o.tick, o.fact, o.fact_tick) for o in occs] == [
        (e["chronicle"], e["tick"], e["fact"]["name"], e["fact"]["tick"])
    ]
    o = occs[0]
    assert o.time == pytest.approx(e["time"])
    assert o.fact_time == pytest.approx(e["fact"]["time"])
    assert o.fact_args == ()
    assert o.fact_atom() == "InRoom"
    assignment = [o.points[p] for p in POINTS]
    assert ref.witness_problems(data, params, INROOM, assignment) == []
    for p in POINTS:
        lo, hi = EXPECTED[0]["feasible_ranges_at_tick"][p]
        assert lo - 1e-9 <= o.points[p] * DT_S <= hi + 1e-9


def test_offline_recognize(chronicles, data, params):
    from ddp.logio import read_log

    log = read_log(DATA / "activations.csv")
    assert log.dt_s == pytest.approx(DT_S)
    check_occurrences(rec.recognize(log, chronicles), data, params)


def test_online_recognizer(chronicles, data, params):
    from ddp.logio import read_log

    log = read_log(DATA / "activations.csv")
    online = rec.OnlineRecognizer(chronicles, signals=log.signals, dt_s=log.dt_s)
    rows = np.column_stack([log.values(s) for s in log.signals])
    found = []
    for i, row in enumerate(rows):
        for o in online.push(row):
            assert o.reported_tick == i
            found.append(o)
    found.extend(online.finish())
    check_occurrences(found, data, params)
    # min=0.3s is 3 ticks: certain at most 3 ticks after the recognition tick.
    assert 276 <= found[0].reported_tick <= 279


@pytest.mark.parametrize("online", [False, True])
def test_replay_json_through_the_cli(capsys, online):
    from ddp.cli import main

    args = ["replay", str(DATA / "activations.csv"), "--chronicles", str(DATA / "inroom.chr")]
    args += ["--json"] + (["--online"] if online else [])
    try:
        status = main(args)
    except SystemExit as exc:  # click's standalone mode
        status = exc.code
    assert status in (0, None)
    # One JSON object per occurrence and line.
    items = [json.loads(line) for line in capsys.readouterr().out.splitlines() if line.strip()]
    assert len(items) == 1
    got, e = items[0], EXPECTED[0]
    assert (got["chronicle"], got["tick"]) == (e["chronicle"], e["tick"])
    assert got["time"] == pytest.approx(e["time"])
    assert got["fact"]["name"] == e["fact"]["name"]
    assert got["fact"]["tick"] == e["fact"]["tick"]
    assert got["fact"]["time"] == pytest.approx(e["fact"]["time"])
    assert got["points"]["t"] == e["tick"]
    if online:
        assert 276 <= got["reported_tick"] <= 279


@pytest.mark.parametrize(
    ("a", "c", "holds"), [(20, 24, True), (16, 23, True), (16, 24, True), (16, 25, False)]
)
def test_paper_gestalt_statement_recognizer(data, a, c, holds):
    from ddp.recognizer.qualitative import TickParams, gestalt_holds, qualitative

    p = TickParams(0.8, 0.2, 3, 3, 0.05)
    quals = {s: qualitative(s, x, p) for s, x in data.items()}
    assert gestalt_holds(quals, list(GESTALT), a * 10, c * 10) is holds


# The language spec's own example file (with ``within`` and a TimeOut threshold): on the
# fixture it must mean the same as the fixture's chronicle.
SPEC_EXAMPLE = """\
# chronicles/inroom.chr: the paper's eq. 15
signal default hi=0.8 lo=0.2 min=0.3s tol=0.05
signal TimeOut hi=0.7

chronicle InRoom
  points t0 < t1 < t2 < t3 < t4 < t
  [t4, t]  fall(GoThruDoor)
  [t3, t4] rise(GoThruDoor), fall(TurnToDoor), hi(CloseToDoor)
  [t2, t3] hi(TurnToDoor), lo(InCorridor)
  [t1, t2] rise(TurnToDoor), rise(CloseToDoor), fall(InCorridor)
  [t0, t1] hi(InCorridor)
  [t0, t]  lo(TimeOut)
  within t - t0 <= 60s
  trigger rise(GoThruDoor)
  fact InRoom at t4
end
"""


def test_spec_example_text(tmp_path, data, params):
    from ddp.logio import read_log

    path = tmp_path / "inroom.chr"
    path.write_text(SPEC_EXAMPLE)
    chronicles = rec.load_chronicles([path])
    check_occurrences(rec.recognize(read_log(DATA / "activations.csv"), chronicles), data, params)


@pytest.mark.parametrize("bound_s", [15.0, 15.3, 20.0])
def test_within_bound_on_the_fixture(tmp_path, bound_s):
    # t - t0 >= 276 - 123 = 15.3 s for every assignment at t = 276 (t0 <= 12.3 s): a tighter
    # bound removes the recognition; the reference decides what each bound gives.
    from ddp.logio import read_log

    text = SPEC_EXAMPLE.replace("within t - t0 <= 60s", f"within t - t0 <= {bound_s}s")
    path = tmp_path / "inroom.chr"
    path.write_text(text)
    got = rec.recognize(read_log(DATA / "activations.csv"), rec.load_chronicles([path]))
    with open(DATA / "activations.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    d = {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "time"}
    p = {s: ref.Params(0.7 if s == "TimeOut" else 0.8, 0.2, 3, 3, 0.05) for s in d}
    bound = ((0, 5, round(bound_s / DT_S)),)
    bounded = ref.Chron(INROOM.name, POINTS, INROOM.gestalts, bound, 4, "InRoom")
    expect = ref.recognize(d, p, bounded)
    assert [(o.tick, o.fact_tick) for o in got] == [(e.tick, e.fact_tick) for e in expect]


def _cli(args: list[str], capsys) -> str:
    from ddp.cli import main

    try:
        status = main(args)
    except SystemExit as exc:
        status = exc.code
    assert status in (0, None)
    return capsys.readouterr().out


def test_qa_json_lists_the_reference_runs_and_edges(capsys, data, params):
    out = _cli(
        ["qa", str(DATA / "activations.csv"), "-c", str(DATA / "inroom.chr"), "--json"], capsys
    )
    signals = {s["signal"]: s for s in json.loads(out)["signals"]}
    assert set(signals) >= set(INROOM.signals)
    for name, x in data.items():
        if name not in signals:
            continue
        s, p = signals[name], params[name]
        assert [(r["start"], r["end"], r["level"]) for r in s["runs"]] == ref.valid_runs(x, p)
        assert [(e["t1"], e["t2"]) for e in s["rise"]] == ref.edges(x, p, True)
        assert [(e["t1"], e["t2"]) for e in s["fall"]] == ref.edges(x, p, False)


def test_compiled_program_with_qa_facts_recognizes_in_plain_clingo(capsys, tmp_path):
    """``ddp compile`` + ``ddp qa --asp``, solved by clingo alone: the same occurrence."""
    import clingo

    program = _cli(["compile", "--dt", str(DT_S), str(DATA / "inroom.chr")], capsys)
    facts = _cli(
        ["qa", str(DATA / "activations.csv"), "-c", str(DATA / "inroom.chr"), "--asp"], capsys
    )
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], program)
    ctl.add("base", [], facts)
    ctl.ground([("base", [])])
    shown: list[clingo.Symbol] = []
    ctl.solve(on_model=lambda m: shown.extend(m.symbols(shown=True)))
    atoms = [shown_atom(s) for s in shown]
    occ = [a for a in atoms if isinstance(a, OccurrenceAtom)]
    assert occ == [OccurrenceAtom("InRoom", (), EXPECTED[0]["tick"])]
    witness = {a.point: a.point_tick for a in atoms if isinstance(a, WitnessAtom)}
    assert sorted(witness) == list(range(len(POINTS)))
    assert witness[POINTS.index("t4")] == EXPECTED[0]["fact"]["tick"]


PARAMETERIZED = """\
signal default hi=0.8 lo=0.2 min=0.3s tol=0.05

chronicle InRoomOf
  points t0 < t1 < t2 < t3 < t4 < t
  [t4, t]  fall(GoThruDoor)
  [t3, t4] rise(GoThruDoor), fall(TurnToDoor), hi(CloseToDoor)
  [t2, t3] hi(TurnToDoor), lo(InCorridor)
  [t1, t2] rise(TurnToDoor), rise(CloseToDoor), fall(InCorridor)
  [t0, t1] hi(InCorridor)
  [t0, t]  lo(TimeOut)
  holds At(?d) at t4
  holds DoorOf(?d, ?r)
  fact InRoom(?r) at t4
end
"""
# At(doora) over 20.0-25.0 covers t4's range (22.5-24.6); At(doorb) over 5.0-24.0 covers
# t4 up to 24.0 only; DoorOf holds throughout.
FACTS = [
    ("At", ("doora",), 200, 250),
    ("At", ("doorb",), 50, 240),
    ("DoorOf", ("doora", "rooma"), 0, None),
    ("DoorOf", ("doorb", "roomb"), 0, None),
]


def test_parameterized_inroom_with_belief_base_facts(tmp_path, data, params):
    """The paper's At(Door_A)[t4] extension: one occurrence per binding, each dated by the
    latest t4 its own facts allow (rooma: 246; roomb: 240)."""
    from ddp.logio import read_log

    chron = ref.Chron(
        "InRoomOf",
        POINTS,
        INROOM.gestalts,
        (),
        4,
        "InRoom",
        (("At", ("?d",), 4), ("DoorOf", ("?d", "?r"), None)),
        ("?r",),
    )
    expect = ref.recognize_with_facts(data, params, chron, FACTS)
    assert [(a, o.tick, o.fact_tick) for a, o in expect] == [
        (("rooma",), 276, 246),
        (("roomb",), 276, 240),
    ]
    path = tmp_path / "inroomof.chr"
    path.write_text(PARAMETERIZED)
    chronicles = rec.load_chronicles([path])
    intervals = [rec.FactInterval(*f) for f in FACTS]
    log = read_log(DATA / "activations.csv")
    got = sorted(rec.recognize(log, chronicles, facts=intervals), key=lambda o: o.fact_args)
    assert [(o.fact_atom(), o.tick, o.fact_tick) for o in got] == [
        ("InRoom(rooma)", 276, 246),
        ("InRoom(roomb)", 276, 240),
    ]
    for o in got:
        assignment = [o.points[p] for p in POINTS]
        assert (
            ref.witness_problems_with_facts(data, params, chron, assignment, FACTS, o.fact_args)
            == []
        )


def test_parameterized_inroom_online(tmp_path, data, params):
    from .strategies import Case, run_online_with_facts

    path = tmp_path / "inroomof.chr"
    path.write_text(PARAMETERIZED)
    chronicles = rec.load_chronicles([path])
    case = Case(data, params, (), DT_S)
    found = [o for _, o in run_online_with_facts(chronicles, case, FACTS)]
    got = sorted((o.fact_atom(), o.tick, o.fact_tick) for o in found)
    assert got == [("InRoom(rooma)", 276, 246), ("InRoom(roomb)", 276, 240)]
    assert all(276 <= o.reported_tick <= 279 for o in found)
