"""What online recognition forgets (ddp/recognizer/retention.py).

The lower bounds are checked against brute force (every assignment of the whole log whose
recognition point is still to decide respects them, from the runs seen up to any tick);
the online recognizer, forgetting at every event, against the reference on long logs with
long gaps and chronicles whose points no ``within`` bound limits; memory against a long
periodic run.
"""

from __future__ import annotations

import itertools
from unittest.mock import patch

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ddp.recognizer import online
from ddp.recognizer.language import parse_text
from ddp.recognizer.qualitative import H, L
from ddp.recognizer.retention import (
    INF,
    Link,
    Structure,
    Track,
    lower_bounds,
    thresholds,
    unanchored_notes,
    unanchored_points,
)

from . import reference as ref
from .strategies import LEVELS, Case, frame_of, load_text, params, run_online

P1 = ref.Params(0.8, 0.2, 1, 1, 0.05)
EXAMPLES = settings.default.max_examples  # the profile's (conftest.py): scaled below
LEVEL = {"H": H, "L": L}

# ------------------------------------------------------------------------------ tracks


def test_same_run_bound_is_the_start_of_the_earliest_run_reaching_the_tick():
    tr = Track([0, 5, 12], [4, 9, INF], [L, H, L], future=20)
    assert tr.same_run_bound(H, 7) == 5
    assert tr.same_run_bound(H, 9) == 5
    assert tr.same_run_bound(H, 10) == 20  # no H run reaches 10: one still to come
    assert tr.same_run_bound(L, 3) == 0
    assert tr.same_run_bound(L, 5) == 12  # the open L run
    assert tr.same_run_bound(L, -INF) == 0


def test_edge_bound_is_the_start_of_the_run_the_edge_leaves():
    tr = Track([0, 5, 12], [4, 9, INF], [L, H, L], future=20)
    assert tr.edge_bound(H, 7) == 0  # rise into H 5-9 leaves L 0-4
    assert tr.edge_bound(H, 10) == 12  # a rise still to come leaves the open L run
    assert tr.edge_bound(L, 10) == 5  # fall into L 12-: leaves H 5-9
    assert tr.edge_bound(L, 2) == 0  # L 0-4 has no run before it: its own start


def test_edge_bound_when_the_last_run_cannot_be_left_that_way():
    tr = Track([0, 5], [4, 9], [L, H], future=13)  # H closed at 9, nothing valid since
    assert tr.edge_bound(H, 12) == 13  # a later rise leaves an L run still to come
    assert tr.edge_bound(L, 12) == 5  # a later fall leaves H 5-9
    empty = Track([], [], [], future=3)
    assert empty.same_run_bound(H, 0) == empty.edge_bound(L, 0) == 3


# ----------------------------------------------------------------------- lower bounds


def far3_structure() -> Structure:
    """p0 < p1 < t: [p0, p1] hi(A), lo(C); [p1, t] rise(B) (channels A=0, B=1, C=2)."""
    links = (Link("rise", 1, 1, 2), Link("hi", 0, 0, 1), Link("lo", 2, 0, 1))
    return Structure("Far3", 3, links, (), (), 1)


def test_an_open_run_before_the_edge_keeps_everything_since_its_start():
    s = far3_structure()
    tracks = {
        0: Track([0, 20, 40], [9, 29, 49], [H, H, H], future=60),  # A: three H runs
        1: Track([0], [INF], [L], future=1000),  # B: low from 0, still open
        2: Track([0], [9], [L], future=10),  # C: low only during A's first run
    }
    low = lower_bounds(s, tracks, 999)
    assert low == [0, 1, 999]  # p1 anywhere in B's L run, p0 in the A run holding it
    keep = thresholds([s], tracks, 1000)
    assert keep.channels == {0: 0, 1: 1, 2: 0}


def test_bounds_move_on_once_the_edge_is_done():
    s = far3_structure()
    tracks = {
        0: Track([0, 300], [9, INF], [H, H], future=1000),
        1: Track([0, 100, 200], [89, 149, INF], [L, H, L], future=1000),  # B rose at 100
        2: Track([0, 290], [9, INF], [L, L], future=1000),
    }
    # recognition at 999 or later: B must rise again, leaving its L run opened at 200, so
    # p1 >= 200; p0 shares an H run of A with p1: A's run from 300; then p1 > p0
    assert lower_bounds(s, tracks, 999) == [300, 301, 999]


def test_within_bounds_and_the_strict_order_propagate():
    # p0 < p1 < t, [p1, t] hi(A), within p1 - p0 <= 5
    s = Structure("W", 3, (Link("hi", 0, 1, 2),), ((0, 1, 5),), (), 1)
    tracks = {0: Track([50], [INF], [H], future=1000)}
    assert lower_bounds(s, tracks, 100) == [45, 50, 100]


def test_facts_of_a_point_without_a_moving_bound_are_all_kept():
    # p0 < p1 < t: [p1, t] hi(A), holds At at p0 (nothing ties p0 to a later point)
    s = Structure("F", 3, (Link("hi", 0, 1, 2),), (), (("At", 0), ("In", 2)), 1)
    keep = thresholds([s], {0: Track([50], [INF], [H], future=1000)}, 100)
    assert keep.facts == {"At": -INF, "In": 99}
    assert keep.channels == {0: 50}


def test_unanchored_points_and_the_check_note():
    text = (
        "chronicle Linked\n  points a < b < t\n  [a, b] hi(A)\n  [a, t] lo(B)\nend\n"
        "chronicle Loose\n  points a < b < c < t\n  [a, b] hi(A)\n  [c, t] lo(B)\nend\n"
        "chronicle Bound\n  points a < b < c < t\n  [a, b] hi(A)\n  [c, t] lo(B)\n"
        "  within c - a <= 3s\nend\n"
    )
    linked, loose, bound = parse_text(text)
    assert unanchored_points(linked) == []  # b follows a, which t's lo(B) anchors
    assert unanchored_points(loose) == ["a", "b"]
    assert unanchored_points(bound) == []
    assert unanchored_notes([linked, loose, bound]) == [
        "chronicle Loose: point b is not linked to a later point: online recognition keeps "
        "all its evidence (and that of a)"
    ]


def test_ddp_check_prints_the_note_and_succeeds(tmp_path, capsys):
    from ddp.cli import main

    path = tmp_path / "loose.chr"
    path.write_text("chronicle Loose\n  points a < b < t\n  [a, b] hi(A)\nend\n")
    assert main(["check", str(path)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"{path}: ok (1 chronicle: Loose)"
    assert out[1].startswith(f"{path}: note: chronicle Loose: point b is not linked")


# ------------------------------------------------------------------------- generators


@st.composite
def gappy_history(draw, n: int) -> np.ndarray:
    """Short segments with now and then a plateau of up to a few hundred ticks."""
    out: list[float] = []
    while len(out) < n:
        level = draw(st.sampled_from(LEVELS))
        length = draw(st.sampled_from((1, 2, 3, 5, 8, 40, 150, 400)))
        if draw(st.booleans()):  # a ramp to the level
            start = out[-1] if out else level
            out.extend(np.linspace(start, level, min(length, 6) + 1)[1:])
        out.extend([level] * length)
    return np.round(np.array(out[:n]), 2)


@st.composite
def linked_chronicle(draw, signals: list[str], max_points: int = 4) -> ref.Chron:
    """Every consecutive pair shares a gestalt (so every point is linked), seldom a bound;
    now and then one pair left out (an unanchored point: everything kept)."""
    n_points = draw(st.integers(2, max_points))
    item = st.tuples(st.sampled_from(ref.KINDS), st.sampled_from(signals))
    skip = draw(st.one_of(st.none(), st.none(), st.none(), st.integers(0, n_points - 2)))
    gestalts = []
    for k in range(n_points - 1):
        if k != skip:
            items = draw(st.lists(item, min_size=1, max_size=2, unique=True))
            gestalts.append((k, k + 1, tuple(items)))
    if not gestalts or draw(st.integers(0, 3)) == 0:
        i = draw(st.integers(0, n_points - 2))
        gestalts.append((i, n_points - 1, (draw(item),)))
    bounds = ()
    if draw(st.integers(0, 4)) == 0:
        bounds = ((0, n_points - 1, draw(st.integers(5, 300))),)
    fact_point = draw(st.one_of(st.none(), st.integers(0, n_points - 1)))
    points = tuple(f"p{k}" for k in range(n_points - 1)) + ("t",)
    return ref.Chron("G", points, tuple(gestalts), bounds, fact_point, None)


@st.composite
def gappy_cases(draw) -> Case:
    n = draw(st.integers(150, 500))
    signals = [f"S{k}" for k in range(draw(st.integers(2, 3)))]
    data = {s: draw(gappy_history(n)) for s in signals}
    prm = {s: draw(params(2)) for s in signals}
    return Case(data, prm, (draw(linked_chronicle(signals)),), 30.0)


# ------------------------------------------------- lower bounds against brute force


def tracks_at(data: dict, prm: dict, m: int) -> dict[str, Track]:
    """Each signal's runs as the online recognizer knows them after tick ``m``."""
    out = {}
    for s, x in data.items():
        runs = ref.valid_runs(x[: m + 1], prm[s])
        raw = ref.runs_of(ref.raw_levels(x[: m + 1], prm[s]))
        current = bool(runs) and runs[-1][1] == m
        future = m + 1 if current else raw[-1][0]
        ends = [INF if (k == len(runs) - 1 and current) else e for k, (_, e, _) in enumerate(runs)]
        out[s] = Track([a for a, _, _ in runs], ends, [LEVEL[v] for _, _, v in runs], future)
    return out


def structure_of(chron: ref.Chron, signals: list[str]) -> Structure:
    links = tuple(
        Link(kind, signals.index(s), i, j) for i, j, items in chron.gestalts for kind, s in items
    )
    return Structure(chron.name, len(chron.points), links, chron.bounds, (), 1)


def assignments(case: Case, chron: ref.Chron) -> list[tuple[int, ...]]:
    """Every valid assignment of the whole log (through the reference's pair tables)."""
    tables = ref.build_tables(case.data, case.params, chron)
    return [
        a
        for a in itertools.combinations(range(case.n_ticks), len(chron.points))
        if all(m[a[i], a[j]] for (i, j), m in tables.pair.items())
    ]


@st.composite
def steps(draw, n: int) -> np.ndarray:
    """Plateaus of 1-6 ticks at low, middle and high values: runs and edges aplenty."""
    out: list[float] = []
    while len(out) < n:
        out += [draw(st.sampled_from((0.0, 0.1, 0.5, 0.9, 1.0)))] * draw(st.integers(1, 6))
    return np.array(out[:n])


@st.composite
def tiny_chronicle(draw, signals: list[str]) -> ref.Chron:
    """2-3 points, one item over each consecutive pair (often satisfiable), seldom a bound."""
    n_points = draw(st.integers(2, 3))
    item = st.tuples(st.sampled_from(ref.KINDS), st.sampled_from(signals))
    gestalts = tuple((k, k + 1, (draw(item),)) for k in range(n_points - 1))
    bounds = ((0, n_points - 1, draw(st.integers(1, 8))),) if draw(st.booleans()) else ()
    points = tuple(f"p{k}" for k in range(n_points - 1)) + ("t",)
    return ref.Chron("T", points, gestalts, bounds, None, None)


@st.composite
def small_cases(draw) -> Case:
    from .strategies import chronicle, history

    n = draw(st.integers(8, 22))
    signals = [f"S{k}" for k in range(draw(st.integers(1, 2)))]
    data = {s: draw(st.one_of(steps(n), steps(n), history(n))) for s in signals}
    prm = {s: draw(params(2)) for s in signals}
    chron = draw(st.one_of(chronicle(signals, "C", n), tiny_chronicle(signals)))
    return Case(data, prm, (chron,))


@settings(max_examples=4 * EXAMPLES)  # cheap: brute force on a few dozen ticks
@given(small_cases(), st.data())
def test_no_assignment_with_a_later_recognition_point_lies_below_the_bounds(case, data):
    chron = case.chrons[0]
    signals = case.signals
    found = assignments(case, chron)
    ends = sorted({a[-1] for a in found}) or [0]
    # the bounds as known after tick m, for recognition ticks from `first` on (mostly ones
    # some assignment has, so that there is something to check)
    first = data.draw(st.one_of(st.sampled_from(ends), st.integers(0, case.n_ticks)))
    m = data.draw(st.integers(0, case.n_ticks - 1))
    tracks = {signals.index(s): tr for s, tr in tracks_at(case.data, case.params, m).items()}
    low = lower_bounds(structure_of(chron, signals), tracks, first)
    for a in found:
        if a[-1] >= first:
            assert all(p >= b for p, b in zip(a, low, strict=True)), (a, low)


# --------------------------------------------- online == reference on long, gappy logs


@settings(max_examples=max(10, EXAMPLES // 3))  # hundreds of ticks, clingo at every event
@given(gappy_cases())
def test_online_forgetting_at_every_event_equals_the_reference(case):
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    expect = ref.recognize(case.data, case.params, case.chrons[0])
    with patch.object(online, "FORGET_EVERY", 1):
        got = [o for _, o in run_online(chronicles, case)]
    assert [(o.tick, o.fact_tick) for o in got] == [(o.tick, o.fact_tick) for o in expect]
    for o in got:
        assignment = [o.points[p] for p in case.chrons[0].points]
        assert ref.witness_problems(case.data, case.params, case.chrons[0], assignment) == []


# ------------------------------------------------------------------------------ memory

FAR = "chronicle Far\n  points p0 < p1 < t\n  [p0, p1] hi(A)\n  [p1, t] rise(B)\nend\n"


def periodic(n: int, period: int, high: int, phase: int = 0) -> np.ndarray:
    i = np.arange(n) + phase
    return np.where(i % period < high, 0.9, 0.0)


def retained(rec: online.OnlineRecognizer) -> int:
    return sum(map(len, rec._runs)) + sum(map(len, rec._edges))


def test_memory_stays_bounded_for_a_linked_chronicle_without_bounds():
    """A toggles every 10 ticks, B rises every 200: each occurrence needs A's runs since
    B's last L run began, never more; the retained runs and edges stay few."""
    n = 40_000
    a, b = periodic(n, 20, 10), periodic(n, 200, 100, phase=100)
    rec = online.OnlineRecognizer(load_text(FAR), signals=["A", "B"], dt_s=0.025)
    rows = np.column_stack([a, b])
    found, sizes = [], []
    for i in range(n):
        found += rec.push(rows[i])
        if i % 500 == 0:
            sizes.append(retained(rec))
    found += rec.finish()
    case = Case({"A": a, "B": b}, {"A": P1, "B": P1}, (), 0.025)
    from ddp.recognizer import recognize

    assert [o.tick for o in found] == [o.tick for o in recognize(frame_of(case), load_text(FAR))]
    assert len(found) == n // 200
    assert max(sizes) <= 3 * 200 // 10  # A's runs over a period and a half, and B's
    assert max(sizes[len(sizes) // 2 :]) <= max(sizes[: len(sizes) // 2])


def test_fact_intervals_are_forgotten_once_no_point_can_reach_them():
    text = (
        "chronicle Near\n  points p0 < t\n  [p0, t] rise(B)\n  holds At(?d) at p0\n"
        "  fact Near(?d) at p0\nend\n"
    )
    n = 20_000
    b = periodic(n, 200, 100, phase=100)
    rec = online.OnlineRecognizer(load_text(text), signals=["B"], dt_s=0.025)
    count = []
    for i in range(n):
        if i % 50 == 0:
            rec.assert_fact("At", ("da",), i)
        if i % 50 == 10:
            rec.retract_fact("At", ("da",), i)
        rec.push([b[i]])
        count.append(sum(map(len, rec._facts.values())))
    assert max(count[n // 2 :]) <= 200 // 50 + 3  # the At intervals of one B period


def test_the_opt_in_cap_forgets_old_evidence():
    """``horizon_s`` is a cap that may miss occurrences: with 60 s, the A run 14 minutes
    before B's rise is gone; without it the occurrence is found."""
    from .test_property_cases import far_case

    case = far_case(40 * 60 * 12, 1 / 40)
    rows = np.column_stack([case.data[s] for s in case.signals])

    def run(**kw) -> list[int]:
        rec = online.OnlineRecognizer(load_text(FAR), signals=case.signals, dt_s=case.dt_s, **kw)
        out = [o.tick for i in range(case.n_ticks) for o in rec.push(rows[i])]
        return out + [o.tick for o in rec.finish()]

    assert run() == [case.n_ticks - 10]
    assert run(horizon_s=60.0) == []


@pytest.mark.parametrize("every", [1, online.FORGET_EVERY])
def test_forgetting_schedule_does_not_change_results(every):
    from .test_property_cases import far3_case

    case = far3_case(100, 10.0, 10)
    text = "chronicle Far3\n  points p0 < p1 < t\n  [p0, p1] hi(A), lo(C)\n  [p1, t] rise(B)\nend\n"
    with patch.object(online, "FORGET_EVERY", every):
        assert [o.tick for _, o in run_online(load_text(text), case)] == [90]
