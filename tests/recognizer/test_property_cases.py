"""Hand-made cases of the recognition semantics, each with its answer worked out by hand.

Every case is checked three ways: the reference, the offline recognizer and the online
recognizer must all give the stated occurrences.  The cases pin the corners of the spec
that random data reaches only now and then: a too-short L run does not join two H runs,
values equal to a threshold count, a filtered spike still counts in the monotonicity test,
``within`` bounds, and the largest fact tick.
"""

from __future__ import annotations

import numpy as np
import pytest

import ddp.recognizer as rec

from . import reference as ref
from .strategies import Case, frame_of, load_text, run_online


def chron(points, gestalts, bounds=(), fact_point=None) -> ref.Chron:
    return ref.Chron("Case", tuple(points), tuple(gestalts), tuple(bounds), fact_point, None)


P1 = ref.Params(0.8, 0.2, 1, 1, 0.05)
CASES = {
    # An L tick shorter than min_lo between two H runs becomes M: two H runs, two occurrences.
    "short_lo_does_not_join_hi_runs": (
        {"A": [0.9] * 5 + [0.1] + [0.9] * 5},
        {"A": ref.Params(0.8, 0.2, 1, 3, 0.05)},
        chron(["a", "t"], [(0, 1, (("hi", "A"),))]),
        [(1, 1), (7, 7)],
    ),
    # x == lo is L and x == hi is H; the rise is (1, 3); fact at a: the largest a is 1.
    "threshold_values_count": (
        {"A": [0.2, 0.2, 0.5, 0.8, 0.8]},
        {"A": P1},
        chron(["a", "t"], [(0, 1, (("rise", "A"),))], fact_point=0),
        [(3, 1)],
    ),
    # A spike to 0.9 (H run of 1 < min_hi 2, so M) still counts for monotonicity: no rise.
    "filtered_spike_breaks_monotonicity": (
        {"A": [0.1, 0.1, 0.5, 0.9, 0.6, 0.7, 0.9, 0.9]},
        {"A": ref.Params(0.8, 0.2, 2, 1, 0.05)},
        chron(["a", "t"], [(0, 1, (("rise", "A"),))]),
        [],
    ),
    # ... unless the tolerance allows the dip: rise (1, 6), recognized at 6.
    "tolerance_allows_the_dip": (
        {"A": [0.1, 0.1, 0.5, 0.9, 0.6, 0.7, 0.9, 0.9]},
        {"A": ref.Params(0.8, 0.2, 2, 1, 0.35)},
        chron(["a", "t"], [(0, 1, (("rise", "A"),))]),
        [(6, 6)],
    ),
    # A falling edge straight from H to L (no M tick between).
    "adjacent_fall": (
        {"A": [0.9, 0.9, 0.1, 0.1]},
        {"A": P1},
        chron(["a", "t"], [(0, 1, (("fall", "A"),))]),
        [(2, 2)],
    ),
    # L, M, back to L: no edge at all.
    "no_edge_without_the_other_level": (
        {"A": [0.1, 0.1, 0.5, 0.6, 0.1, 0.1]},
        {"A": P1},
        chron(["a", "t"], [(0, 1, (("rise", "A"),))]),
        [],
    ),
    # hi(A) then hi(B), t - p0 <= 3: R = {4, 5, 6}; at t = 4 only p1 = 3 fits.
    "within_bound_and_fact_point": (
        {"A": [0.9] * 5 + [0.1] * 5, "B": [0.1] * 3 + [0.9] * 6 + [0.1]},
        {"A": P1, "B": P1},
        chron(["p0", "p1", "t"], [(0, 1, (("hi", "A"),)), (1, 2, (("hi", "B"),))], [(0, 2, 3)], 1),
        [(4, 3)],
    ),
    # Same, fact at p0: at t = 4, p0 ranges over {1, 2}; the largest is 2.
    "largest_fact_tick": (
        {"A": [0.9] * 5 + [0.1] * 5, "B": [0.1] * 3 + [0.9] * 6 + [0.1]},
        {"A": P1, "B": P1},
        chron(["p0", "p1", "t"], [(0, 1, (("hi", "A"),)), (1, 2, (("hi", "B"),))], [(0, 2, 3)], 0),
        [(4, 2)],
    ),
    # Edges of two signals need not be synchronous, only inside [a, t].
    "asynchronous_edges": (
        {"A": [0.1, 0.1, 0.9, 0.9, 0.9, 0.9, 0.9], "B": [0.9, 0.9, 0.9, 0.9, 0.5, 0.1, 0.1]},
        {"A": P1, "B": P1},
        chron(["a", "t"], [(0, 1, (("rise", "A"), ("fall", "B")))]),
        [(5, 5)],
    ),
    # Found by the online property test: the online recognizer must keep p1's H run of A
    # (ended at 5) until the fall of B completes at 19 — nothing bounds p1 - t.
    "online_keeps_runs_without_bound": (
        {
            "A": [0, 0, 0.05, 0.05, 0.7, 0.7] + [0.0] * 7 + [0.05] * 3 + [0.0] * 10,
            "B": [0.99, 0.98, 0.96, 0.95, 0.94, 0.92, 0.91, 0.9, 0.7, 0.64, 0.58, 0.52, 0.47]
            + [0.41, 0.35, 0.29, 0.23, 0.18, 0.12, 0.06, 0, 0, 0, 0, 0, 0],
        },
        {"A": ref.Params(0.6, 0.1, 1, 1, 0.0), "B": ref.Params(0.6, 0.1, 1, 1, 0.0)},
        chron(
            ["p0", "p1", "p2", "t"],
            [
                (0, 1, (("hi", "A"),)),
                (1, 2, (("hi", "B"),)),
                (2, 3, (("lo", "A"),)),
                (1, 3, (("fall", "B"),)),
            ],
        ),
        [(19, 19)],
    ),
}


def as_case(name: str) -> Case:
    data, params, c, _ = CASES[name]
    return Case({s: np.array(v, dtype=float) for s, v in data.items()}, params, (c,))


@pytest.mark.parametrize("name", CASES)
def test_reference(name):
    case, expect = as_case(name), CASES[name][3]
    occs = ref.recognize(case.data, case.params, case.chrons[0])
    assert [(o.tick, o.fact_tick) for o in occs] == expect
    assert ref.recognize_exhaustive(case.data, case.params, case.chrons[0]) == occs


@pytest.mark.parametrize("name", CASES)
def test_offline_and_online(name):
    case, expect = as_case(name), CASES[name][3]
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    offline = rec.recognize(frame_of(case), chronicles)
    assert [(o.tick, o.fact_tick) for o in offline] == expect
    online = [o for _, o in run_online(chronicles, case)]
    assert [(o.tick, o.fact_tick) for o in online] == expect
    for o in offline + online:
        assignment = [o.points[p] for p in case.chrons[0].points]
        assert ref.witness_problems(case.data, case.params, case.chrons[0], assignment) == []


# ---------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("body", "line"),
    [
        ("chronicle X\n  points a < t\n  [a, u] hi(A)\nend\n", 3),  # undeclared point
        ("chronicle X\n  points a < t\n  [t, a] hi(A)\nend\n", 3),  # backwards
        ("chronicle X\n  points a < t\n  [a, t] high(A)\nend\n", 3),  # unknown activation
        ("chronicle X\n  points a < t\n  within t - a <= 3\nend\n", 3),  # duration unit
    ],
)
def test_bad_chronicle_text_is_an_input_error_at_its_line(body, line):
    from ddp.errors import InputError

    with pytest.raises(InputError) as exc:
        load_text(body)
    assert exc.value.line == line
    assert str(exc.value).split(":")[1] == str(line)


def test_missing_signal_is_named():
    from ddp.errors import InputError

    case = as_case("adjacent_fall")
    chronicles = load_text("chronicle X\n  points a < t\n  [a, t] hi(Nope)\nend\n")
    with pytest.raises(InputError, match="Nope"):
        rec.recognize(frame_of(case), chronicles)
    with pytest.raises(InputError, match="Nope"):
        rec.OnlineRecognizer(chronicles, signals=case.signals, dt_s=case.dt_s)


# ---------------------------------------------------------------------- signal parameters

BODY = "chronicle {name}\n  points a < t\n  [a, t] hi(A), lo(B)\nend\n"


def params_of(text: str, name: str = "X", dt_s: float = 0.025) -> dict[str, tuple]:
    c = load_text(text + BODY.format(name=name))[name]
    return {
        s: (p.hi, p.lo, p.min_hi, p.min_lo, p.tol)
        for s in ("A", "B")
        for p in [c.tick_params(s, dt_s)]
    }


def test_default_parameters():
    assert params_of("") == {"A": (0.8, 0.2, 1, 1, 0.05), "B": (0.8, 0.2, 1, 1, 0.05)}


def test_default_applies_first_whatever_its_place():
    got = params_of("signal A hi=0.7\nsignal default hi=0.9 min=0.1s\n")
    assert got == {"A": (0.7, 0.2, 4, 4, 0.05), "B": (0.9, 0.2, 4, 4, 0.05)}


def test_later_statements_override_key_by_key():
    got = params_of("signal A min=0.1s tol=0.1\nsignal A min_hi=50ms\nsignal B min_lo=50ms\n")
    assert got["A"] == (0.8, 0.2, 2, 4, 0.1)
    assert got["B"] == (0.8, 0.2, 1, 2, 0.05)
    got = params_of("signal A min_hi=50ms\nsignal A min=0.1s\n")
    assert got["A"][2:4] == (4, 4)


def test_minimum_durations_are_at_least_one_tick():
    assert params_of("signal A min=5ms\n")["A"][2:4] == (1, 1)


def test_signal_statements_apply_to_their_own_file_only(tmp_path):
    one, two = tmp_path / "one.chr", tmp_path / "two.chr"
    one.write_text("signal A hi=0.6\n" + BODY.format(name="One"))
    two.write_text(BODY.format(name="Two"))
    chronicles = rec.load_chronicles([one, two])
    assert chronicles["One"].tick_params("A", 0.025).hi == 0.6
    assert chronicles["Two"].tick_params("A", 0.025).hi == 0.8


def test_chronicle_names_are_unique_across_files(tmp_path):
    from ddp.errors import InputError

    one, two = tmp_path / "one.chr", tmp_path / "two.chr"
    one.write_text(BODY.format(name="Same"))
    two.write_text("\n" + BODY.format(name="Same"))
    with pytest.raises(InputError) as exc:
        rec.load_chronicles([one, two])
    assert "Same" in str(exc.value)


# ---------------------------------------------------------------------- old evidence online

FAR = "chronicle Far\n  points p0 < p1 < t\n  [p0, p1] hi(A)\n  [p1, t] rise(B)\nend\n"


def far_case(n: int, dt_s: float) -> Case:
    """A's H run at ticks 0-4; B low until n - 10, then high: Far recognized at n - 10 with
    p1 <= 4 — evidence older than any fixed look-back window, and no ``within`` bound."""
    a = np.where(np.arange(n) < 5, 0.9, 0.0)
    b = np.where(np.arange(n) < n - 10, 0.0, 0.9)
    c = chron(["p0", "p1", "t"], [(0, 1, (("hi", "A"),)), (1, 2, (("rise", "B"),))])
    return Case({"A": a, "B": b}, {"A": P1, "B": P1}, (c,), dt_s)


@pytest.mark.parametrize(("n", "dt_s"), [(100, 10.0), (40 * 60 * 12, 1 / 40)])
def test_online_keeps_evidence_older_than_ten_minutes(n, dt_s):
    """Spec: online reports exactly the offline occurrences; nothing bounds p1 - t here."""
    case = far_case(n, dt_s)
    if n <= 100:
        expect = ref.recognize(case.data, case.params, case.chrons[0])
        assert [(o.tick, o.fact_tick) for o in expect] == [(n - 10, n - 10)]
    chronicles = load_text(FAR)
    offline = rec.recognize(frame_of(case), chronicles)
    assert [o.tick for o in offline] == [n - 10]
    online = [o for _, o in run_online(chronicles, case)]
    assert [o.tick for o in online] == [n - 10]


FAR3 = "chronicle Far3\n  points p0 < p1 < t\n  [p0, p1] hi(A), lo(C)\n  [p1, t] rise(B)\nend\n"


def far3_case(n: int, dt_s: float, period: int) -> Case:
    """A is H for half of every ``period`` ticks over the first four periods (8 runs); C is L
    only during A's first H run; B rises at n - 10. Only A's *first* run can hold p0 and p1,
    however many runs A had since: Far3 recognized at n - 10 with p1 < period / 2."""
    i = np.arange(n)
    a = np.where((i % period < period // 2) & (i < 4 * period), 0.9, 0.0)
    c = np.where(i < period // 2, 0.0, 0.9)
    b = np.where(i < n - 10, 0.0, 0.9)
    ch = chron(["p0", "p1", "t"], [(0, 1, (("hi", "A"), ("lo", "C"))), (1, 2, (("rise", "B"),))])
    return Case({"A": a, "B": b, "C": c}, {"A": P1, "B": P1, "C": P1}, (ch,), dt_s)


@pytest.mark.parametrize(
    ("n", "dt_s", "period"), [(100, 10.0, 10), (40 * 60 * 12, 1 / 40, 40 * 10)]
)
def test_online_keeps_old_evidence_behind_later_runs(n, dt_s, period):
    case = far3_case(n, dt_s, period)
    if n <= 100:
        expect = ref.recognize(case.data, case.params, case.chrons[0])
        assert [(o.tick, o.fact_tick) for o in expect] == [(n - 10, n - 10)]
    chronicles = load_text(FAR3)
    assert [o.tick for o in rec.recognize(frame_of(case), chronicles)] == [n - 10]
    online = [o for _, o in run_online(chronicles, case)]
    assert [o.tick for o in online] == [n - 10]


def test_online_keeps_an_old_fact_interval_behind_a_later_one():
    """holds At(?d) at p0, At(da) held over 0-4 and again over 10-14; only 0-4 meets A's H
    run: recognized at 90 (dt = 10 s, so 86 ticks are 14 minutes) — online as offline."""
    from .strategies import run_online_with_facts

    case = far_case(100, 10.0)
    c = ref.Chron(
        "FarFact",
        ("p0", "p1", "t"),
        case.chrons[0].gestalts,
        (),
        None,
        "Seen",
        (("At", ("?d",), 0),),
        ("?d",),
    )
    case = Case(case.data, case.params, (c,), case.dt_s)
    facts = [("At", ("da",), 0, 4), ("At", ("da",), 10, 14)]
    expect = ref.recognize_with_facts(case.data, case.params, c, facts)
    assert [(args, o.tick) for args, o in expect] == [(("da",), 90)]
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    intervals = [rec.FactInterval(*f) for f in facts]
    offline = rec.recognize(frame_of(case), chronicles, facts=intervals)
    assert [(o.fact_args, o.tick) for o in offline] == [(("da",), 90)]
    online = [o for _, o in run_online_with_facts(chronicles, case, facts)]
    assert [(o.fact_args, o.tick) for o in online] == [(("da",), 90)]


def test_online_forgetting_never_starts_a_second_occurrence():
    """Found by the mixed-pace property: [p0, p1] hi(S) and a free recognition point; S's
    H runs at 51-54, 58 and 117-119 (30 s ticks). R is every tick from 53 on — one
    occurrence; forgetting the first runs must not make a new run of R start later."""
    s = np.zeros(120)
    s[[51, 52, 53, 54, 58, 117, 118, 119]] = 0.7
    p = ref.Params(0.6, 0.1, 1, 1, 0.0)
    c = chron(["p0", "p1", "t"], [(0, 1, (("hi", "S"),))])
    case = Case({"S": s}, {"S": p}, (c,), 30.0)
    assert [(o.tick, o.fact_tick) for o in ref.recognize(case.data, case.params, c)] == [(53, 53)]
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    assert [o.tick for o in rec.recognize(frame_of(case), chronicles)] == [53]
    assert [o.tick for _, o in run_online(chronicles, case)] == [53]
