"""Chronicles over chronicles: ``occurs NAME at P`` (docs/chronicles.md).

``occurs NAME at P`` holds when NAME has an occurrence whose recognition tick is P's tick.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import polars as pl
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ddp.cli import main
from ddp.errors import InputError
from ddp.recognizer import FactInterval, OnlineRecognizer, load_chronicles, parse_text, recognize
from ddp.recognizer.explain import explain
from ddp.recognizer.language import ChronicleSet, occurs_delays, occurs_layers

from . import reference as ref
from .strategies import Case, cases, frame_of, load_text, run_online

DT = 0.1

# X: L 0-2, rise (2, 4), H 4-6, L 7-9, rise (9, 11), H 11-12, L 13-
X = [0, 0, 0, 0.5, 1, 1, 1, 0, 0, 0, 0.5, 1, 1, 0, 0, 0, 0, 0, 0, 0]
# Y: L 0-2, rise (2, 4), H 4-8, L 9-11, rise (11, 13), H 13-16, L 17-
Y = [0, 0, 0, 0.5, 1, 1, 1, 1, 1, 0, 0, 0, 0.5, 1, 1, 1, 1, 0, 0, 0]

UP = "chronicle Up\n  points a < t\n  [a, t] rise(X)\nend\n"
BOTH = (
    "chronicle Both\n  points a < b < t\n  [a, b] rise(Y)\n  [b, t] hi(Y)\n  occurs Up at b\nend\n"
)


def frame(**cols: list[float]) -> pl.DataFrame:
    n = len(next(iter(cols.values())))
    return pl.DataFrame(
        {"time": np.arange(n) * DT, **{k: np.array(v, dtype=float) for k, v in cols.items()}}
    )


def online(chronicles, data: pl.DataFrame, facts=()) -> list:
    signals = [c for c in data.columns if c != "time"]
    rec = OnlineRecognizer(chronicles, signals=signals, dt_s=DT)
    out = []
    for i, row in enumerate(data.drop("time").to_numpy()):
        for f in facts:
            if f.start_tick == i:
                rec.assert_fact(f.predicate, f.args, i)
        out += rec.push(row)
        for f in facts:
            if f.end_tick == i:
                rec.retract_fact(f.predicate, f.args, i)
    return out + rec.finish()


def test_pinned_case_to_the_tick():
    # Up: R = {4, 5, 6} (rise(X) with a <= 2 and t in the H run 4..6) -> one occurrence at
    # 4; R = {11, 12} -> one at 11. Both: b must be 4 or 11 (Up's recognition ticks) and in
    # Y's H run reached by a rise (4..8 or 13..16): b = 4 only; t in 5..8 (hi(Y) over
    # [b, t]): R = 5..8, one occurrence at 5, witness a = 2 (the rise's t1), b = 4, t = 5.
    chronicles = load_text(UP + BOTH)
    data = frame(X=X, Y=Y)
    off = recognize(data, chronicles)
    got = [(o.chronicle, o.tick, o.fact_tick, o.points) for o in off]
    assert got == [
        ("Up", 4, 4, {"a": 2, "t": 4}),
        ("Both", 5, 5, {"a": 2, "b": 4, "t": 5}),
        ("Up", 11, 11, {"a": 9, "t": 11}),
    ]
    on = online(chronicles, data)
    assert sorted((o.chronicle, o.tick, o.fact_tick) for o in on) == sorted(
        (o.chronicle, o.tick, o.fact_tick) for o in off
    )
    # Both's delay is its own (1) plus Up's (1): decided one tick later than without occurs
    assert {o.chronicle: o.reported_tick - o.tick for o in on if o.tick in (4, 5)} == {
        "Up": 0,
        "Both": 1,
    }


def test_the_tick_must_be_exact_and_the_order_of_files_is_free():
    # occurs Up at t: t must be 4 or 11 and in 5..8: nothing
    at_t = BOTH.replace("occurs Up at b", "occurs Up at t")
    assert [o.chronicle for o in recognize(frame(X=X, Y=Y), load_text(UP + at_t))] == ["Up", "Up"]
    # the user is defined first: same results as with the inner chronicle first
    first = recognize(frame(X=X, Y=Y), load_text(BOTH + UP))
    assert [(o.chronicle, o.tick) for o in first] == [("Up", 4), ("Both", 5), ("Up", 11)]


def test_occurs_without_at_means_the_recognition_point_and_chains():
    # Again: Both's recognition tick (5) is its own recognition tick... so it needs an
    # occurrence of Both at its recognition point: R = {5}, one occurrence at 5.
    again = "chronicle Again\n  points a < t\n  [a, t] hi(Y)\n  occurs Both\nend\n"
    chronicles = load_text(UP + BOTH + again)
    assert [s.names for s in occurs_layers(chronicles)] == [["Up"], ["Both"], ["Again"]]
    assert occurs_delays(chronicles, DT) == {"Up": 1, "Both": 2, "Again": 3}
    data = frame(X=X, Y=Y)
    off = recognize(data, chronicles)
    assert [(o.chronicle, o.tick, o.points) for o in off if o.chronicle == "Again"] == [
        ("Again", 5, {"a": 4, "t": 5})
    ]
    on = online(chronicles, data)
    assert sorted((o.chronicle, o.tick) for o in on) == sorted((o.chronicle, o.tick) for o in off)


def test_occurs_mixes_with_belief_base_facts():
    at = BOTH.replace("  occurs Up at b\n", "  occurs Up at b\n  holds At(?d) at t\n")
    at = at.replace("end\n", "  fact Seen(?d)\nend\n")
    chronicles = load_text(UP + at)
    data = frame(X=X, Y=Y)
    facts = [FactInterval("At", ("da",), 6, 7)]
    off = recognize(data, chronicles, facts)
    assert [(o.chronicle, o.tick, o.fact_args) for o in off if o.chronicle == "Both"] == [
        ("Both", 6, ("da",))
    ]
    on = online(chronicles, data, facts)
    assert sorted((o.chronicle, o.tick, o.fact_args) for o in on) == sorted(
        (o.chronicle, o.tick, o.fact_args) for o in off
    )


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        (UP + BOTH.replace("occurs Up", "occurs Down"), "9:3", "no chronicle 'Down'"),
        (
            "chronicle A\n  points a < t\n  [a, t] hi(X)\n  occurs A at a\nend\n",
            "4:3",
            "cycle of chronicles, A occurs in A",
        ),
        (
            "chronicle A\n  points a < t\n  [a, t] hi(X)\n  occurs B at a\nend\n"
            "chronicle B\n  points a < t\n  [a, t] hi(X)\n  occurs A\nend\n",
            "9:3",
            "cycle of chronicles, A occurs in B occurs in A",
        ),
        (UP + BOTH.replace("occurs Up at b", "occurs Up at z"), "9:16", "undeclared point 'z'"),
        (UP + BOTH.replace("occurs Up at b", "occurs Up(x) at b"), "9:12", "unexpected"),
    ],
)
def test_located_errors(tmp_path, capsys, text, where, message):
    path = tmp_path / "bad.chr"
    path.write_text(text)
    with pytest.raises(InputError):
        load_chronicles([path])
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:{where}: " in err and message in err and "Traceback" not in err


def test_a_name_outside_the_set_reads_its_facts_from_the_caller():
    # Both alone: the ``occurs Up`` facts are whatever the caller passes (no error)
    both = ChronicleSet(tuple(parse_text(BOTH)))
    assert recognize(frame(X=X, Y=Y), both) == []
    facts = [FactInterval("occurs Up", (), 4, 4)]
    assert [o.tick for o in recognize(frame(X=X, Y=Y), both, facts)] == [5]


def test_explain_knows_the_inner_occurrences():
    e = explain(frame(X=X, Y=Y), load_text(UP + BOTH), "Both")
    assert e.occurred and e.witness == {"a": 2, "b": 4, "t": 5}


def test_replay_from_the_command_line(tmp_path, capsys):
    chr_file = tmp_path / "occ.chr"
    chr_file.write_text(UP + BOTH)
    log = tmp_path / "log.parquet"
    frame(X=X, Y=Y).write_parquet(log)
    assert main(["check", str(chr_file)]) == 0
    for extra in ([], ["--online"]):
        assert main(["replay", str(log), "-c", str(chr_file), "--json", *extra]) == 0
        out = capsys.readouterr().out
        assert '"chronicle": "Both"' in out and '"tick": 5' in out


# ------------------------------------------------------------------ random cases


@st.composite
def occurs_cases(draw: st.DrawFn) -> tuple[Case, int | None]:
    """Two random chronicles over one log, the second with ``occurs C0`` at a point."""
    case = draw(cases(max_chronicles=2))
    if len(case.chrons) < 2:
        other = draw(cases(max_chronicles=1))
        case = replace(case, chrons=(case.chrons[0], replace(other.chrons[0], name="C1")))
        # the other chronicle's signals must be the log's
        if not set(case.chrons[1].signals) <= set(case.signals):
            case = replace(case, chrons=(case.chrons[0], replace(case.chrons[0], name="C1")))
    inner, outer = case.chrons
    if draw(st.integers(0, 2)) == 0:  # the inner chronicle again: occurrences more often
        outer = replace(inner, name="C1")
    point = draw(st.one_of(st.none(), st.integers(0, outer.n)))
    outer = replace(outer, holds=((ref.occurs_pred(inner.name), (), point),))
    return replace(case, chrons=(inner, outer)), point


def expected(case: Case) -> list[tuple[str, int, int]]:
    inner, outer = case.chrons
    out = [(inner.name, o.tick, o.fact_tick) for o in ref.recognize(case.data, case.params, inner)]
    out += [
        (outer.name, o.tick, o.fact_tick)
        for o in ref.recognize_occurs(case.data, case.params, inner, outer)
    ]
    return sorted(out)


@settings(max_examples=30, deadline=None)
@given(occurs_cases())
def test_offline_and_online_equal_the_reference_applied_twice(drawn):
    case, point = drawn
    inner, outer = case.chrons
    chronicles = load_text(ref.render_occurs(inner, outer, case.params, case.dt_s, point))
    want = expected(case)
    off = recognize(frame_of(case), chronicles)
    assert sorted((o.chronicle, o.tick, o.fact_tick) for o in off) == want
    reported = run_online(chronicles, case)
    on = [o for _, o in reported]
    assert sorted((o.chronicle, o.tick, o.fact_tick) for o in on) == want
    delays = occurs_delays(chronicles, case.dt_s)
    for pushed_at, o in reported:
        if pushed_at is not None:
            assert o.reported_tick == pushed_at
        assert o.tick <= o.reported_tick <= o.tick + delays[o.chronicle]


def test_check_reads_chronicle_files_together_for_occurs(tmp_path, capsys):
    from ddp.cli import main

    inner = tmp_path / "inner.chr"
    inner.write_text("chronicle Up\n  points a < t\n  [a, t] rise(X)\nend\n")
    outer = tmp_path / "outer.chr"
    outer.write_text(
        "chronicle Both\n  points a < b < t\n  [a, b] rise(Y)\n  [b, t] hi(Y)\n"
        "  occurs Up at b\nend\n"
    )
    assert main(["check", str(inner), str(outer)]) == 0
    assert f"{outer}: ok (1 chronicle: Both)" in capsys.readouterr().out
    assert main(["check", str(outer)]) == 2  # alone, Up is unknown
    assert f"{outer}:5:3: occurs Up: no chronicle 'Up'" in capsys.readouterr().err
