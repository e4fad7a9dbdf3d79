"""Recognition on the Fig. 3 fixture and variations: offline, online, triggers, facts, ASP."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import polars as pl
import pytest

from ddp.logio import read_log
from ddp.recognizer import FactInterval, OnlineRecognizer, load_chronicles, parse_text, recognize
from ddp.recognizer.language import ChronicleSet

DATA = Path(__file__).resolve().parents[1] / "data" / "fig3"
EXPECTED = json.loads((DATA / "expected.json").read_text())
INROOM = (DATA / "inroom.chr").read_text()


@pytest.fixture(scope="module")
def log():
    return read_log(DATA / "activations.csv")


def online(log, chronicles, facts=()):
    rec = OnlineRecognizer(chronicles, signals=log.signals, dt_s=log.dt_s)
    rows = np.column_stack([log.values(s) for s in log.signals])
    out = []
    for i, row in enumerate(rows):
        for f in facts:  # the belief base tells the recognizer as facts come and go
            if f.start_tick == i:
                rec.assert_fact(f.predicate, f.args, f.start_tick)
            if f.end_tick == i - 1:
                rec.retract_fact(f.predicate, f.args, f.end_tick)
        got = rec.push(row)
        assert all(o.reported_tick == i for o in got)
        out += got
    return out + rec.finish()


def summary(occs):
    return sorted((o.chronicle, o.tick, o.fact, o.fact_args, o.fact_tick) for o in occs)


def check_expected(occs):
    (e,) = EXPECTED
    assert summary(occs) == [(e["chronicle"], e["tick"], e["fact"]["name"], (), e["fact"]["tick"])]
    (o,) = occs
    assert o.time == pytest.approx(e["time"]) and o.fact_time == pytest.approx(e["fact"]["time"])
    # the witness is the latest assignment: each point at the top of its feasible range
    for point, (lo, hi) in e["feasible_ranges_at_tick"].items():
        assert o.points[point] == round(hi * 10), point
        assert lo <= o.points[point] / 10 <= hi


def test_fig3_offline(log):
    check_expected(recognize(log, load_chronicles([DATA / "inroom.chr"])))


def test_fig3_online(log):
    occs = online(log, load_chronicles([DATA / "inroom.chr"]))
    check_expected(occs)
    assert 276 <= occs[0].reported_tick <= 276 + 3


def test_fig3_from_a_polars_frame(log):
    occs = recognize(log.frame, load_chronicles([DATA / "inroom.chr"]))
    assert [o.tick for o in occs] == [276]


VARIANTS = {
    "inroom": INROOM,
    "no_within_hit": INROOM.replace(
        "fact InRoom at t4", "within t - t0 <= 25s\n  fact InRoom at t4"
    ),
    "within_cuts": INROOM.replace("fact InRoom at t4", "within t - t0 <= 14s\n  fact InRoom at t4"),
    "inner_bound": INROOM.replace("fact InRoom at t4", "within t4 - t3 <= 3s\n  fact InRoom at t4"),
    "short_min": INROOM.replace("min=0.3s", "min=0.1s"),
    "fact_at_t1": INROOM.replace("fact InRoom at t4", "fact InRoom at t1"),
}


def triggers(text: str) -> list[str]:
    (c,) = parse_text(text)
    items = {str(i) for g in c.gestalts for i in g.items}
    return sorted(items)


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_trigger_never_changes_the_result(log, name):
    text = VARIANTS[name]
    base = [line for line in text.splitlines() if not line.strip().startswith("trigger")]
    plain = "\n".join(base) + "\n"
    expect = summary(recognize(log, ChronicleSet(tuple(parse_text(plain)))))
    for item in triggers(text)[:4]:
        with_trigger = plain.replace("  fact InRoom", f"  trigger {item}\n  fact InRoom")
        chron = ChronicleSet(tuple(parse_text(with_trigger)))
        assert summary(recognize(log, chron)) == expect, item
        assert summary(online(log, chron)) == expect, item


def test_variants_differ_where_they_should(log):
    def ticks(name):
        return [
            (o.tick, o.fact_tick)
            for o in recognize(log, ChronicleSet(tuple(parse_text(VARIANTS[name]))))
        ]

    assert ticks("inroom") == [(276, 246)]
    assert ticks("within_cuts") == []  # t0 cannot be later than 12.3 s, t not before 27.6 s
    assert ticks("fact_at_t1")[0][1] == 124


def test_parameterized_inroom_offline_and_online(log):
    chron = load_chronicles([Path(__file__).resolve().parents[2] / "chronicles" / "inroom_at.chr"])
    facts = [
        FactInterval("DoorOf", ("doora", "rooma"), 0, None),
        FactInterval("DoorOf", ("doorb", "roomb"), 0, None),
        # at the door across the corridor while GoThruDoor rose (tick 246), at doora when
        # it fell (the recognition point, 276): the door passed is the one held at the end
        FactInterval("At", ("doorb",), 100, 260),
        FactInterval("At", ("doora",), 260, 300),
    ]
    occs = recognize(log, chron, facts)
    assert [(o.fact_atom(), o.tick, o.fact_tick) for o in occs] == [("InRoom(rooma)", 276, 246)]
    assert occs[0].to_json()["fact"]["args"] == ["rooma"]
    assert summary(online(log, chron, facts)) == summary(occs)
    # without the position fact there is nothing to instantiate
    assert recognize(log, chron, facts[:2]) == []


RANDOM_CHRONICLES = """\
signal default hi=0.7 lo=0.3 min=75ms tol=0.05
chronicle Up
  points a < b < c
  [a, b] rise(A)
  [b, c] hi(A), lo(B)
  within c - a <= 2s
end
chronicle Swap
  points a < b < c
  [a, c] fall(B)
  [a, b] rise(A)
  fact Swapped at b
end
chronicle Both
  points a < b
  [a, b] hi(A), hi(B)
end
"""


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_online_equals_offline_on_random_histories(seed):
    rng = np.random.default_rng(seed)
    n = 3000
    cols = {"time": np.arange(n) * 0.025}
    for s in ("A", "B"):
        walk = np.cumsum(np.abs(rng.normal(0.02, 0.02, n))) + rng.uniform(0, 6)
        cols[s] = np.clip(0.5 + 0.6 * np.sin(walk), 0, 1)
    frame = pl.DataFrame(cols)
    chron = ChronicleSet(tuple(parse_text(RANDOM_CHRONICLES)))
    from ddp.logio import validate_frame

    log = validate_frame(frame)
    off = recognize(log, chron)
    on = online(log, chron)
    assert summary(on) == summary(off)
    assert len({o.chronicle for o in off}) >= 2 and len(off) >= 4
    for o in on:
        assert o.tick <= o.reported_tick <= o.tick + 3


def test_missing_signal_is_bad_input(log):
    from ddp.errors import InputError

    chron = ChronicleSet(
        tuple(parse_text("chronicle X\n points a < b\n [a, b] hi(Nope)\nend\n", "x.chr"))
    )
    with pytest.raises(InputError, match="'Nope'.*InCorridor"):
        recognize(log, chron)
    with pytest.raises(InputError, match="'Nope'"):
        OnlineRecognizer(chron, signals=log.signals, dt_s=log.dt_s)


def test_compiled_program_runs_on_the_qa_facts(log):
    """What `ddp compile` and `ddp qa --asp` print gives clingo's answer by itself."""
    import clingo

    from ddp.recognizer.compiler import compile_chronicles
    from ddp.recognizer.matching import extract, qualitative_facts

    chron = load_chronicles([DATA / "inroom.chr"])
    program = compile_chronicles(chron, log.dt_s)
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], program.text() + qualitative_facts(extract(log, program), log.n_ticks))
    ctl.ground([("base", [])])
    with ctl.solve(yield_=True) as handle:
        shown = {str(s) for s in next(iter(handle)).symbols(shown=True)}
    assert 'occurrence("InRoom",u,276)' in shown
    assert 'witness("InRoom",u,276,4,246)' in shown
