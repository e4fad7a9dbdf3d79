"""Alternatives within a gestalt (``[a, b] Q or Q ...``): the union of the
conjunctive variants' recognition ticks, merged before occurrences are dated.

Small named cases pin the meaning to the tick; random cases compare offline and online
recognition with the brute-force reference (``reference.py``: ``Chron.choices``, which
checks "some alternative holds" per assignment, never splitting into variants).
"""

from __future__ import annotations

import numpy as np
import polars as pl
import pytest
from hypothesis import given, settings

from ddp.cli import main
from ddp.errors import InputError
from ddp.recognizer import OnlineRecognizer, parse_text, recognize
from ddp.recognizer.explain import explain

from . import reference as ref
from .strategies import Case, cases, frame_of, load_text, run_online
from .test_property_offline import check_against_reference
from .test_property_online import check_online, key

DT = 0.1
P = ref.Params(0.8, 0.2, 1, 1, 0.05)

# X: L 0-2, rise (2, 5), H 5-9, then M (no fall): rise(X) over [a, t] for a <= 2, t in 5..9
X = [0.0, 0.0, 0.0, 0.5, 0.6, 1.0, 1.0, 1.0, 1.0, 1.0, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
# Y: L 0-6, rise (6, 8), H 8-12: rise(Y) for a <= 6, t in 8..12
Y = [0.0] * 7 + [0.5] + [1.0] * 5 + [0.5] * 3
# Y2: L 0-3, rise (3, 5), H 5-12: rise(Y2) for a <= 3, t in 5..12
Y2 = [0.0] * 4 + [0.5] + [1.0] * 8 + [0.5] * 3

EITHER = "chronicle E\n points a < t\n [a, t] rise(X) or rise(Y)\n fact E at a\nend\n"


def frame(**cols: list[float]) -> pl.DataFrame:
    n = len(next(iter(cols.values())))
    return pl.DataFrame({"time": np.arange(n) * DT, **{k: np.array(v) for k, v in cols.items()}})


def both(text: str, data: pl.DataFrame) -> list[tuple[int, int]]:
    """(tick, fact tick) offline; online must agree, and each witness satisfies the file."""
    chronicles = load_text(text)
    found = recognize(data, chronicles)
    off = [(o.tick, o.fact_tick) for o in found]
    signals = [c for c in data.columns if c != "time"]
    rec = OnlineRecognizer(chronicles, signals=signals, dt_s=DT)
    on = []
    for row in data.drop("time").to_numpy():
        on += rec.push(row)
    on += rec.finish()
    assert sorted((o.tick, o.fact_tick) for o in on) == off
    return off


def test_the_recognition_ticks_are_the_union_of_the_alternatives():
    # rise(X) alone: R = 5..9; rise(Y) alone: R = 8..12; with `or`: R = 5..12, one run
    assert both(EITHER.replace(" or rise(Y)", ""), frame(X=X, Y=Y)) == [(5, 2)]
    assert both(EITHER.replace("rise(X) or ", ""), frame(X=X, Y=Y)) == [(8, 6)]
    assert both(EITHER, frame(X=X, Y=Y)) == [(5, 2)]  # one occurrence, not two
    chron = ref.Chron(
        "E", ("a", "t"), (), fact_point=0, choices=((0, 1, (("rise", "X"), ("rise", "Y"))),)
    )
    data = {"X": np.array(X), "Y": np.array(Y)}
    assert ref.recognize(data, {"X": P, "Y": P}, chron) == [ref.RefOccurrence(5, 2)]


def test_the_fact_tick_is_the_largest_over_every_alternative():
    # at t = 5 both alternatives hold: a <= 2 by rise(X), a <= 3 by rise(Y2): a = 3
    text = EITHER.replace("Y", "Y2")
    assert both(text, frame(X=X, Y2=Y2)) == [(5, 3)]
    o = recognize(frame(X=X, Y2=Y2), load_text(text))[0]
    assert o.points == {"a": 3, "t": 5}  # the witness of the alternative that dates it


def test_alternatives_mix_with_items_on_a_line():
    c = parse_text("chronicle A\n points a < t\n [a, t] hi(Z), rise(X) or no lo(Y)\nend\n")[0]
    assert [str(it) for g in c.gestalts for it in g.items] == ["hi(Z)"]
    assert [str(ch) for ch in c.choices] == ["rise(X) or no lo(Y)"]
    assert c.signals == ["Z", "X", "Y"]
    assert len(c.variants()) == 2
    # Z high throughout: the conjunction with the choice
    z = [1.0] * 16
    assert both(
        "chronicle A\n points a < t\n [a, t] hi(Z), rise(X) or rise(Y)\nend\n", frame(X=X, Y=Y, Z=z)
    ) == [(5, 5)]
    z[7] = 0.5  # Z leaves H at 7: [a, t] hi(Z) needs a, t in 0..6 or 8..15 (rise(Y): a <= 6)
    assert both(
        "chronicle A\n points a < t\n [a, t] hi(Z), rise(X) or rise(Y)\nend\n", frame(X=X, Y=Y, Z=z)
    ) == [(5, 5)]


def test_a_trigger_may_name_an_alternative():
    text = EITHER.replace(" fact", " trigger rise(Y)\n fact")
    assert both(text, frame(X=X, Y=Y)) == [(5, 2)]


@pytest.mark.parametrize(
    ("text", "where", "message"),
    [
        (
            "chronicle A\n points a < t\n [a, t] hi(X) or\nend\n",
            "3:17",
            "unexpected end of line",
        ),
        ("chronicle A\n points a < t\n [a, t] or hi(X)\nend\n", "3:12", "unexpected"),
        (
            "chronicle A\n points a < t\n [a, t] hi(X) or lo(X), hi(Y) or lo(Y)\n"
            " [a, t] hi(Z) or lo(Z), hi(W) or lo(W)\n [a, t] rise(V) or fall(V)\nend\n",
            "5:9",
            "32 conjunctive variants",
        ),
        (
            "chronicle A\n points a < t\n [a, t] hi(X) or up(Y)\nend\n",
            "3:18",
            "unknown qualitative",
        ),
        ("chronicle A\n points a < t\n [t, a] hi(X) or lo(Y)\nend\n", "3:3", "goes backwards"),
    ],
)
def test_located_errors(tmp_path, capsys, text, where, message):
    path = tmp_path / "bad.chr"
    path.write_text(text)
    with pytest.raises(InputError):
        parse_text(text, path)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:{where}: " in err and message in err and "Traceback" not in err


def test_compile_shows_each_variant_and_plain_clingo_merges_them(tmp_path):
    import clingo

    from ddp.recognizer.compiler import compile_chronicles
    from ddp.recognizer.matching import extract, qualitative_facts

    chronicles = load_text(EITHER)
    program = compile_chronicles(chronicles, DT)
    text = program.text()
    assert 'variant("E|1", "E", 1).' in text and 'variant("E|2", "E", 2).' in text
    log = frame(X=X, Y=Y)
    from ddp.logio import as_log

    facts = qualitative_facts(extract(as_log(log), program), 16, (), program.absences)
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], text + facts)
    ctl.ground([("base", [])])
    shown: list[str] = []
    ctl.solve(on_model=lambda m: shown.extend(str(s) for s in m.symbols(shown=True)))
    pieces = sorted(s for s in shown if s.startswith("vpiece"))
    assert pieces == ['vpiece("E",1,u,5,9)', 'vpiece("E",2,u,8,12)']
    # merged by asp/merge.lp: one occurrence at 5 (R = 5..12), as recognize gives it
    assert [s for s in shown if s.startswith("occurrence")] == ['occurrence("E",u,5)']
    [o] = recognize(log, chronicles)
    witness = sorted(s for s in shown if s.startswith("witness"))
    assert witness == [f'witness("E",u,5,{i},{o.points[p]})' for i, p in enumerate(("a", "t"))]


def test_explain_takes_the_variants_in_turn():
    chronicles = load_text(EITHER)
    got = explain(frame(X=X, Y=Y), chronicles, "E")
    assert got.occurred and got.occurrence is not None and got.occurrence.tick == 5
    assert len(got.variants) == 2 and all(v.occurred for v in got.variants)
    text = got.format()
    assert "2 conjunctive variants" in text
    assert "--- variant 1: [a, t] rise(X)" in text and "--- variant 2: [a, t] rise(Y)" in text
    flat = [0.0] * 16
    miss = explain(frame(X=flat, Y=flat), chronicles, "E")
    assert not miss.occurred and len(miss.variants) == 2
    assert [str(v.failing) for v in miss.variants] == ["[a, t] rise(X)", "[a, t] rise(Y)"]


# ------------------------------------------------------------------ random cases

CHOICES = settings(max_examples=40, deadline=None)


@CHOICES
@given(cases(choices=True))
def test_offline_equals_reference_with_alternatives(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    check_against_reference(case, recognize(frame_of(case), chronicles))


@settings(max_examples=30, deadline=None)
@given(cases(max_chronicles=1, choices=True))
def test_online_equals_offline_with_alternatives(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    online = sorted(map(key, check_online(case, chronicles)))
    assert online == sorted(map(key, recognize(frame_of(case), chronicles)))


@settings(max_examples=25, deadline=None)
@given(cases(min_ticks=25, max_ticks=60, max_chronicles=1, choices=True))
def test_online_with_alternatives_and_coarse_ticks_forgetting_at_every_event(case):
    """At 30 s a tick and a retention pass at every event: what the online recognizer forgets
    for one variant must not lose what another still needs."""
    from unittest.mock import patch

    from ddp.recognizer import online

    case = Case(case.data, case.params, case.chrons, 30.0)
    with patch.object(online, "FORGET_EVERY", 1):
        check_online(case, load_text(ref.render(case.chrons, case.params, case.dt_s)))


def test_memory_stays_bounded_with_alternatives():
    """A toggles every 10 ticks, B rises every 200 and C every 300 (`rise(B) or rise(C)`
    over the last pair): the retained runs and edges stay few over 15,000 ticks."""
    from .test_retention import periodic, retained

    text = (
        "chronicle Far\n  points p0 < p1 < t\n  [p0, p1] hi(A) or lo(A)\n"
        "  [p1, t] rise(B) or rise(C)\nend\n"
    )
    n = 15_000
    a, b, c = periodic(n, 20, 10), periodic(n, 200, 100, phase=100), periodic(n, 300, 150)
    chronicles = load_text(text)
    rec = OnlineRecognizer(chronicles, signals=["A", "B", "C"], dt_s=0.025)
    rows = np.column_stack([a, b, c])
    found, sizes = [], []
    for i in range(n):
        found += rec.push(rows[i])
        if i % 500 == 0:
            sizes.append(retained(rec))
    found += rec.finish()
    data = pl.DataFrame({"time": np.arange(n) * 0.025, "A": a, "B": b, "C": c})
    assert [(o.tick, o.fact_tick) for o in found] == [
        (o.tick, o.fact_tick) for o in recognize(data, chronicles)
    ]
    assert len(found) > n // 300
    assert max(sizes) <= 3 * 300 // 10  # A's runs over a period and a half, B's and C's
    assert max(sizes[len(sizes) // 2 :]) <= max(sizes[: len(sizes) // 2])


@settings(max_examples=25, deadline=None)
@given(cases(max_chronicles=2, choices=True))
def test_online_equals_reference_with_two_chronicles_with_alternatives(case):
    """Two chronicles with alternatives in one recognizer: each keeps its own results."""
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    reported = [o for _, o in run_online(chronicles, case)]
    check_against_reference(case, reported)
