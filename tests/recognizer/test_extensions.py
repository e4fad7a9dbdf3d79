"""The language extensions on small named cases: lower bounds in ``within``,
absences (``no K(S)``), and the located errors of ``ddp check`` / ``ddp replay``.

The random cases against the brute-force reference (``reference.py``: ``NO_KINDS``,
``Chron.lower``) are in the property tests; these pin the meaning to the tick.
"""

from __future__ import annotations

import numpy as np
import polars as pl
import pytest

from ddp.cli import main
from ddp.errors import InputError
from ddp.recognizer import OnlineRecognizer, parse_text, recognize

from . import reference as ref
from .strategies import load_text

DT = 0.1
P = ref.Params(0.8, 0.2, 1, 1, 0.05)


def frame(**cols: list[float]) -> pl.DataFrame:
    n = len(next(iter(cols.values())))
    return pl.DataFrame({"time": np.arange(n) * DT, **{k: np.array(v) for k, v in cols.items()}})


def both(text: str, data: pl.DataFrame) -> list[tuple[int, int]]:
    """(tick, fact tick) offline; online must agree."""
    chronicles = load_text(text)
    off = [(o.tick, o.fact_tick) for o in recognize(data, chronicles)]
    signals = [c for c in data.columns if c != "time"]
    rec = OnlineRecognizer(chronicles, signals=signals, dt_s=DT)
    on = []
    for row in data.drop("time").to_numpy():
        on += rec.push(row)
    on += rec.finish()
    assert sorted((o.tick, o.fact_tick) for o in on) == off
    return off


# X: L 0-2, rise 2->5 (M 3-4), H 5-9, fall 9->11, L 11-15
X = [0.0, 0.0, 0.0, 0.5, 0.6, 1.0, 1.0, 1.0, 1.0, 1.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0]


def test_no_hi_holds_on_ticks_outside_every_h_run():
    text = "chronicle A\n points a < t\n [a, t] no hi(X)\nend\n"
    # R: every t whose [a, t] (a < t) avoids ticks 5..9: t in 1..4 and 11..15
    assert both(text, frame(X=X)) == [(1, 1), (11, 11)]


def test_no_rise_counts_an_edge_at_the_tick_it_reaches_h():
    # the rise of X is (t1=2, t2=5): [a, t] no rise(X) fails exactly when a <= 5 <= t
    text = "chronicle A\n points a < t\n [a, t] no rise(X)\nend\n"
    assert both(text, frame(X=X)) == [(1, 1), (7, 7)]  # t in 1..4, then a >= 6: t >= 7
    data = {"X": np.array(X)}
    chron = ref.Chron("A", ("a", "t"), ((0, 1, (("no_rise", "X"),)),))
    assert [(o.tick, o.fact_tick) for o in ref.recognize(data, {"X": P}, chron)] == [
        (1, 1),
        (7, 7),
    ]


def test_absence_and_presence_exclude_each_other():
    text = (
        "chronicle A\n points a < t\n [a, t] rise(X), no rise(X)\nend\n"
        "chronicle B\n points a < t\n [a, t] hi(X), no hi(X)\nend\n"
    )
    assert both(text, frame(X=X)) == []


def test_lower_bound_between_consecutive_points():
    # a in H 5-9 of X, t in L 11-15 after the fall; t - a >= 0.5 s = 5 ticks
    text = (
        "chronicle A\n points a < t\n [a, t] fall(X)\n within 0.5 s <= t - a <= 1s\n"
        "  fact F at a\nend\n"
    )
    # t = 11 needs a <= 6: a = 6 (latest); t = 12: a = 7 ... fact at the latest a
    assert both(text, frame(X=X)) == [(11, 6)]
    text_hi = "chronicle A\n points a < t\n [a, t] fall(X)\n within 7s <= t - a\nend\n"
    assert both(text_hi, frame(X=X)) == []  # no a in 5..9 has t <= 15 with t - a >= 70


def test_lower_bound_alone_and_with_an_upper_bound_parse():
    (c,) = parse_text(
        "chronicle A\n points a < b < t\n [a, b] hi(X)\n [b, t] lo(X)\n"
        " within 2s <= t - b <= 60s\n within 250 ms <= b - a\nend\n"
    )
    assert [(b.start, b.end, b.seconds) for b in c.bounds] == [("b", "t", 60.0)]
    assert [(b.start, b.end, b.seconds) for b in c.lower_bounds] == [
        ("b", "t", 2.0),
        ("a", "b", 0.25),
    ]
    assert c.gaps(0.025) == (10, 80)


@pytest.mark.parametrize(
    ("body", "where", "message"),
    [
        (" within 2s <= t - a\n", (4, 9), "consecutive points only"),
        (" within t - a\n", (4, 2), "needs a bound"),
        (" within t - a <= 5 h\n", (4, 20), "unexpected 'h'; expected end of line"),
        (" within t - a <= 5\n", (4, 18), "bad duration '5'"),
        (" [a, b] no hi(time)\n", (4, 15), "'time' is the log's clock"),
        (" [a, b] no up(X)\n", (4, 12), "unknown qualitative activation 'up'"),
        (" trigger hi(Y)\n", (4, 2), "not one of the chronicle's"),
    ],
)
def test_located_errors(tmp_path, capsys, body, where, message):
    path = tmp_path / "bad.chr"
    path.write_text(f"chronicle A\n points a < b < t\n [a, b] hi(X), no hi(Y)\n{body}end\n")
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:{where[0]}:{where[1]}: "), err
    assert message in err


def test_a_space_before_the_unit_is_accepted():
    (c,) = parse_text(
        "signal X min=3 s\nchronicle A\n points a < t\n [a, t] hi(X)\n within t - a <= 5 s\nend\n"
    )
    assert c.bounds[0].seconds == 5.0 and c.params["X"].min_hi_s == 3.0


def test_unknown_signal_is_located_at_its_gestalt(tmp_path, capsys):
    log = tmp_path / "log.csv"
    frame(X=X).write_csv(log)
    path = tmp_path / "c.chr"
    path.write_text("chronicle A\n points a < t\n\n  [a, t] hi(X), fall(Nope)\nend\n")
    assert main(["replay", str(log), "-c", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:4:22: ") and "'Nope'" in err and "X" in err


def test_time_is_not_a_signal():
    with pytest.raises(InputError, match="'time' is the log's clock"):
        parse_text("chronicle A\n points a < t\n [a, t] hi(time)\nend\n")
