"""Durative facts: ``fact F at P`` starts a fact, ``ends F at Q`` ends it
(docs/chronicles.md). The expected spans are worked out by hand from the signals."""

from __future__ import annotations

import json

import numpy as np
import polars as pl
import pytest

from ddp.cli import main
from ddp.errors import InputError
from ddp.recognizer import FactInterval, FactSpan, fact_spans, load_chronicles, recognize
from ddp.recognizer.language import ChronicleSet, parse_text
from ddp.recognizer.spans import check_ends

DT = 0.1
# X: L 0-2, rise (2, 4), H 4-5, L 6, rise (6, 7), H 7-8, L 9-14, rise (15, 16), H 16-17
X = [0, 0, 0, 0.5, 1, 1, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0]
# Y: L 0-8, rise (8, 10), H 10-11, L 12-
Y = [0, 0, 0, 0, 0, 0, 0, 0, 0, 0.5, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]

ENTER = "chronicle Enter\n  points a < t\n  [a, t] rise(X)\n  fact InRoom at t\nend\n"
LEAVE = "chronicle Leave\n  points a < t\n  [a, t] rise(Y)\n  ends InRoom at t\nend\n"


def frame() -> pl.DataFrame:
    return pl.DataFrame(
        {
            "time": np.arange(len(X)) * DT,
            "X": np.array(X, dtype=float),
            "Y": np.array(Y, dtype=float),
        }
    )


def chronicles(text: str) -> ChronicleSet:
    return ChronicleSet(tuple(parse_text(text)))


def test_spans_by_hand():
    # Enter occurs at 4, 7 and 16 (fact ticks the same), Leave at 10 (its t = 10): the
    # start at 4 opens a span, 7 is inside it, Leave ends it at 10; 16 opens the next,
    # open at the end of the log.
    cs = chronicles(ENTER + LEAVE)
    occs = recognize(frame(), cs)
    assert [(o.chronicle, o.tick, o.fact_tick) for o in occs] == [
        ("Enter", 4, 4),
        ("Enter", 7, 7),
        ("Leave", 10, 10),
        ("Enter", 16, 16),
    ]
    assert fact_spans(occs, cs) == [
        FactSpan("InRoom", (), 4, 10, "Enter", "Leave"),
        FactSpan("InRoom", (), 16, None, "Enter", None),
    ]


def test_no_ends_no_spans():
    cs = chronicles(ENTER)
    assert fact_spans(recognize(frame(), cs), cs) == []


def test_end_must_come_after_the_start():
    # Leave at t = 10 cannot end a span starting at 10 (nor earlier).
    enter_y = ENTER.replace("Enter", "EnterY").replace("rise(X)", "rise(Y)")
    cs = chronicles(enter_y + LEAVE)
    spans = fact_spans(recognize(frame(), cs), cs)
    assert spans == [FactSpan("InRoom", (), 10, None, "EnterY", None)]


ENTER_R = (
    "chronicle Enter\n  points a < t\n  [a, t] rise(X)\n  holds Room(?r) at t\n"
    "  fact InRoom(?r) at t\nend\n"
)
LEAVE_R = (
    "chronicle Leave\n  points a < t\n  [a, t] rise(Y)\n  holds Room(?r) at t\n"
    "  ends InRoom(?r) at t\nend\n"
)
# Room(a) always, Room(b) at 6..8 only: Enter binds a at 4, 7, 16 and b at 7; Leave at 10
# binds a only.
FACTS = [FactInterval("Room", ("a",), 0, None), FactInterval("Room", ("b",), 6, 8)]


def test_arguments_must_match():
    cs = chronicles(ENTER_R + LEAVE_R)
    occs = recognize(frame(), cs, FACTS)
    assert fact_spans(occs, cs) == [
        FactSpan("InRoom", ("a",), 4, 10, "Enter", "Leave"),
        FactSpan("InRoom", ("b",), 7, None, "Enter", None),
        FactSpan("InRoom", ("a",), 16, None, "Enter", None),
    ]


def test_unbound_ends_matches_any_arguments():
    cs = chronicles(ENTER_R + LEAVE)
    occs = recognize(frame(), cs, FACTS)
    assert fact_spans(occs, cs) == [
        FactSpan("InRoom", ("a",), 4, 10, "Enter", "Leave"),
        FactSpan("InRoom", ("b",), 7, 10, "Enter", "Leave"),
        FactSpan("InRoom", ("a",), 16, None, "Enter", None),
    ]


def test_constant_arguments():
    cs = chronicles(ENTER_R + LEAVE.replace("ends InRoom at t", "ends InRoom(b) at t"))
    occs = recognize(frame(), cs, FACTS)
    assert fact_spans(occs, cs) == [
        FactSpan("InRoom", ("a",), 4, None, "Enter", None),
        FactSpan("InRoom", ("b",), 7, 10, "Enter", "Leave"),
    ]


def test_ends_at_another_point():
    # ``at a``: Leave's a is 8 (the last L tick before Y rises), still after 4.
    cs = chronicles(ENTER + LEAVE.replace("at t\nend", "at a\nend"))
    spans = fact_spans(recognize(frame(), cs), cs)
    assert spans[0] == FactSpan("InRoom", (), 4, 8, "Enter", "Leave")


def test_unknown_fact_is_a_located_error(tmp_path):
    f = tmp_path / "leave.chr"
    f.write_text(LEAVE)
    with pytest.raises(InputError) as exc:
        load_chronicles([f])
    assert str(exc.value).startswith(f"{f}:4:3: ends InRoom: no chronicle among those loaded")
    with pytest.raises(InputError, match="ends InRoom: no chronicle"):
        check_ends(chronicles(LEAVE))


def test_unbound_variable_is_a_located_error(tmp_path):
    f = tmp_path / "bad.chr"
    f.write_text(ENTER_R + LEAVE_R.replace("ends InRoom(?r)", "ends InRoom(?q)"))
    with pytest.raises(InputError) as exc:
        load_chronicles([f])
    assert str(exc.value).startswith(f"{f}:11:3: ends InRoom: variable '?q' is not bound")


def test_wrong_number_of_arguments_is_a_located_error(tmp_path):
    f = tmp_path / "bad.chr"
    f.write_text(ENTER_R + LEAVE_R.replace("ends InRoom(?r)", "ends InRoom(?r, ?r)"))
    with pytest.raises(InputError) as exc:
        load_chronicles([f])
    assert str(exc.value).startswith(f"{f}:11:3: ends InRoom: 2 arguments")


def test_undeclared_point_is_a_located_error():
    with pytest.raises(InputError, match=r":4:18: undeclared point 'u'"):
        parse_text(LEAVE.replace("at t\nend", "at u\nend"), "x.chr")


def test_check_and_replay_from_the_command_line(tmp_path, capsys):
    ok = tmp_path / "inroom.chr"
    ok.write_text(ENTER + LEAVE)
    bad = tmp_path / "leave.chr"
    bad.write_text(LEAVE)
    assert main(["check", str(ok)]) == 0
    capsys.readouterr()
    assert main(["check", str(bad)]) == 2
    assert f"{bad}:4:3: ends InRoom: no chronicle" in capsys.readouterr().err
    log = tmp_path / "log.parquet"
    frame().write_parquet(log)
    assert main(["replay", str(log), "-c", str(ok), "--json"]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [x["chronicle"] for x in lines[:4]] == ["Enter", "Enter", "Leave", "Enter"]
    assert lines[4:] == [
        {
            "span": {
                "fact": "InRoom",
                "args": [],
                "start_tick": 4,
                "end_tick": 10,
                "start_time": 0.4,
                "end_time": 1.0,
                "started_by": "Enter",
                "ended_by": "Leave",
            }
        },
        {
            "span": {
                "fact": "InRoom",
                "args": [],
                "start_tick": 16,
                "end_tick": None,
                "start_time": 1.6,
                "end_time": None,
                "started_by": "Enter",
                "ended_by": None,
            }
        },
    ]
    # without ``ends``, no span lines
    plain = tmp_path / "enter.chr"
    plain.write_text(ENTER)
    assert main(["replay", str(log), "-c", str(plain), "--json"]) == 0
    assert all("span" not in json.loads(x) for x in capsys.readouterr().out.splitlines())


def test_online_occurrences_give_the_same_spans():
    from ddp.recognizer import OnlineRecognizer

    cs = chronicles(ENTER_R + LEAVE_R)
    data = frame()
    rec = OnlineRecognizer(cs, signals=["X", "Y"], dt_s=DT)
    found = []
    for i, row in enumerate(data.drop("time").to_numpy()):
        for f in FACTS:
            if f.start_tick == i:
                rec.assert_fact(f.predicate, f.args, i)
        found += rec.push(row)
        for f in FACTS:
            if f.end_tick == i:
                rec.retract_fact(f.predicate, f.args, i)
    found += rec.finish()
    assert fact_spans(found, cs) == fact_spans(recognize(data, cs, FACTS), cs)


def test_batch_replay_prints_each_logs_spans(tmp_path, capsys):
    # two logs: the one above, and the same with Y flat (Leave never occurs: both open)
    chr_file = tmp_path / "inroom.chr"
    chr_file.write_text(ENTER + LEAVE)
    a, b = tmp_path / "logs" / "a.parquet", tmp_path / "logs" / "b.parquet"
    a.parent.mkdir()
    frame().write_parquet(a)
    frame().with_columns(pl.lit(0.0).alias("Y")).write_parquet(b)
    assert main(["replay", str(tmp_path / "logs" / "*.parquet"), "-c", str(chr_file)]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    spans = [
        (x["log"], x["span"]["start_tick"], x["span"]["end_tick"]) for x in lines if "span" in x
    ]
    assert spans == [(str(a), 4, 10), (str(a), 16, None), (str(b), 4, None)]
    # each log's lines as the single replay prints them, with the log first
    for log in (a, b):
        assert main(["replay", str(log), "-c", str(chr_file), "--json"]) == 0
        single = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
        assert [
            {k: v for k, v in x.items() if k != "log"} for x in lines if x["log"] == str(log)
        ] == single
