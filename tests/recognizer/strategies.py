"""Hypothesis strategies: piecewise activation histories and random chronicles.

Histories are built from segments (plateaus, ramps, noisy stretches, one-tick spikes) on a
0.01 grid so that values hit the thresholds exactly now and then.  Chronicles have 2-4
points, gestalts mostly between neighbouring points plus a few longer-range ones, optional
``within`` bounds, alternatives (``or``) now and then, and an optional fact point; signal parameters are drawn per signal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from hypothesis import strategies as st

from .reference import KINDS, NO_KINDS, Chron, Params

DT_S = 0.025
LEVELS = (0.0, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.7, 0.8, 0.85, 0.9, 0.95, 1.0)


@dataclass(frozen=True)
class Case:
    """One random recognition problem."""

    data: dict[str, np.ndarray]
    params: dict[str, Params]
    chrons: tuple[Chron, ...]
    dt_s: float = DT_S

    @property
    def n_ticks(self) -> int:
        return len(next(iter(self.data.values())))

    @property
    def signals(self) -> list[str]:
        return list(self.data)


@st.composite
def history(draw: st.DrawFn, n_ticks: int, max_len: int = 12) -> np.ndarray:
    """One signal's values in [0, 1]: a sequence of shaped segments of 1..max_len ticks."""
    out: list[float] = []
    current = draw(st.sampled_from(LEVELS))
    while len(out) < n_ticks:
        shape = draw(st.sampled_from(("plateau", "plateau", "ramp", "ramp", "noise", "spike")))
        length = draw(st.integers(1, max_len))
        if shape == "plateau":
            current = draw(st.sampled_from(LEVELS))
            seg = [current] * length
        elif shape == "ramp":
            target = draw(st.sampled_from(LEVELS))
            seg = list(np.linspace(current, target, length + 1)[1:])
            current = target
        elif shape == "noise":
            amp = draw(st.sampled_from((0.02, 0.05, 0.1)))
            jitter = draw(st.lists(st.floats(-1, 1), min_size=length, max_size=length))
            seg = [current + amp * j for j in jitter]
        else:
            seg = [draw(st.sampled_from(LEVELS))]
        out.extend(seg)
    arr = np.clip(np.round(np.array(out[:n_ticks], dtype=float), 2), 0.0, 1.0)
    return arr


@st.composite
def params(draw: st.DrawFn, max_min: int = 3) -> Params:
    return Params(
        hi=draw(st.sampled_from((0.6, 0.7, 0.8, 0.9))),
        lo=draw(st.sampled_from((0.1, 0.2, 0.3, 0.4))),
        min_hi=draw(st.integers(1, max_min)),
        min_lo=draw(st.integers(1, max_min)),
        tol=draw(st.sampled_from((0.0, 0.02, 0.05, 0.1))),
    )


@st.composite
def chronicle(
    draw: st.DrawFn, signals: list[str], name: str, max_span: int, choices: bool | None = None
) -> Chron:
    """A random chronicle over ``signals``; at least one gestalt. ``choices``: alternatives
    always (True), never (False), or a quarter of the time (None)."""
    n_points = draw(st.integers(2, 4))
    points = tuple(f"{name.lower()}_p{k}" for k in range(n_points - 1)) + ("t",)
    # absences (no hi(S), ...) a fifth of the time
    item = st.tuples(st.sampled_from(KINDS * 2 + NO_KINDS), st.sampled_from(signals))
    pairs = [(k, k + 1) for k in range(n_points - 1)]
    extra = [(i, j) for i in range(n_points) for j in range(i + 2, n_points)]
    gestalts = []
    for i, j in pairs:
        if draw(st.integers(0, 9)) < 8:
            size = draw(st.sampled_from((1, 1, 1, 2)))
            items = draw(st.lists(item, min_size=size, max_size=size, unique=True))
            gestalts.append((i, j, tuple(items)))
    for i, j in extra:
        if draw(st.integers(0, 9)) < 2:
            items = draw(st.lists(item, min_size=1, max_size=1))
            gestalts.append((i, j, tuple(items)))
    if not gestalts:
        i, j = draw(st.sampled_from(pairs))
        gestalts.append((i, j, (draw(item),)))
    if draw(st.integers(0, 9)) == 0:  # the same interval on a second line
        i, j, _ = draw(st.sampled_from(gestalts))
        gestalts.append((i, j, (draw(item),)))
    bounds = []
    if draw(st.booleans()):
        i, j = draw(st.sampled_from(pairs + extra))
        bounds.append((i, j, draw(st.integers(1, max_span))))
    lower = []
    if draw(st.integers(0, 3)) == 0:  # a lower bound between consecutive points
        i, j = draw(st.sampled_from(pairs))
        lower.append((i, j, draw(st.integers(1, max(2, max_span // 3)))))
    alternatives = []  # [a, b] Q or Q ...: always, never, or a quarter of the time
    if choices or (choices is None and draw(st.integers(0, 3)) == 0):
        for _ in range(draw(st.integers(1, 2))):
            i, j = draw(st.sampled_from(pairs + extra))
            size = draw(st.sampled_from((2, 2, 3)))
            options = draw(st.lists(item, min_size=size, max_size=size, unique=True))
            alternatives.append((i, j, tuple(options)))
    fact_point = draw(st.one_of(st.none(), st.integers(0, n_points - 1)))
    return Chron(
        name,
        points,
        tuple(gestalts),
        tuple(bounds),
        fact_point,
        None,
        lower=tuple(lower),
        choices=tuple(alternatives),
    )


@st.composite
def cases(
    draw: st.DrawFn,
    min_ticks: int = 10,
    max_ticks: int = 40,
    max_chronicles: int = 2,
    max_min: int = 3,
    mixed_pace: bool = False,
    choices: bool | None = None,
) -> Case:
    """A random case; with ``mixed_pace`` each signal is either slow (segments up to half the
    log) or fast (segments of 1-3 ticks), so old evidence gets followed by many runs."""
    n_ticks = draw(st.integers(min_ticks, max_ticks))
    n_signals = draw(st.integers(1, 3))
    signals = [f"Sig{k}" for k in range(n_signals)]
    if mixed_pace:
        paces = [draw(st.sampled_from((3, max(3, n_ticks // 2)))) for _ in signals]
    else:
        paces = [12] * n_signals
    data = {s: draw(history(n_ticks, pace)) for s, pace in zip(signals, paces, strict=True)}
    prm = {s: draw(params(max_min)) for s in signals}
    n_chrons = draw(st.integers(1, max_chronicles))
    chrons = tuple(draw(chronicle(signals, f"C{k}", n_ticks, choices)) for k in range(n_chrons))
    return Case(data, prm, chrons)


@st.composite
def trigger_for(draw: st.DrawFn, chron: Chron) -> tuple[str, str] | None:
    """A trigger line's qualitative activation, one of the chronicle's own items."""
    items = [it for _, _, its in (*chron.gestalts, *chron.choices) for it in its if it[0] in KINDS]
    if not items:  # only absences: a trigger names one of the chronicle's activations
        return None
    return draw(st.sampled_from(items))


# ---------------------------------------------------------------------------------------
# Feeding a case to the recognizer under test
# ---------------------------------------------------------------------------------------


def frame_of(case: Case):
    """The case as a log table: ``time`` in seconds plus one column per signal."""
    import polars as pl

    cols = {"time": np.arange(case.n_ticks) * case.dt_s}
    cols.update({s: np.asarray(x, dtype=float) for s, x in case.data.items()})
    return pl.DataFrame(cols)


def load_text(text: str):
    """Chronicle text -> the recognizer's ChronicleSet, through a real ``.chr`` file."""
    import tempfile
    from pathlib import Path

    from ddp.recognizer import load_chronicles

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "case.chr"
        path.write_text(text)
        return load_chronicles([path])


def run_online(chronicles, case: Case, solver: str = "sweep") -> list:
    """Push the case tick by tick, then finish; every occurrence reported, in order.
    ``solver``: what decides the recognizer's windows (``OnlineRecognizer(solver=...)``)."""
    from ddp.recognizer import OnlineRecognizer

    rec = OnlineRecognizer(chronicles, signals=case.signals, dt_s=case.dt_s, solver=solver)
    rows = np.column_stack([case.data[s] for s in case.signals])
    out = []
    for i in range(case.n_ticks):
        for o in rec.push(rows[i]):
            out.append((i, o))
    for o in rec.finish():
        out.append((None, o))
    return out


# ---------------------------------------------------------------------------------------
# Parameterized chronicles and belief-base facts
# ---------------------------------------------------------------------------------------

ARITY = {"At": 1, "DoorOf": 2}
CONSTANTS = ("da", "ra")
VARIABLES = ("?x", "?y")


@st.composite
def fact_cases(draw: st.DrawFn) -> tuple[Case, list]:
    """A one-chronicle case with ``holds`` statements, and fact intervals over the log."""
    from dataclasses import replace

    case = draw(cases(max_chronicles=1))
    chron = case.chrons[0]
    holds = []
    for _ in range(draw(st.integers(1, 2))):
        pred = draw(st.sampled_from(sorted(ARITY)))
        args = tuple(draw(st.sampled_from(VARIABLES + CONSTANTS[:1])) for _ in range(ARITY[pred]))
        point = draw(st.one_of(st.none(), st.integers(0, chron.n)))
        holds.append((pred, args, point))
    used: dict[str, None] = {}
    for _, args, _ in holds:
        for a in args:
            if a.startswith("?"):
                used.setdefault(a, None)
    chron = replace(chron, holds=tuple(holds), fact="Seen", fact_args=tuple(used))
    n = case.n_ticks

    def interval() -> tuple[int, int | None]:
        start = draw(st.integers(0, n // 2))
        return start, draw(st.one_of(st.none(), st.none(), st.integers(start, n - 1)))

    facts = []
    for _ in range(draw(st.integers(1, 2))):  # bindings the holds statements can match
        env = {v: draw(st.sampled_from(CONSTANTS)) for v in used}
        for pred, args, _ in holds:
            if draw(st.integers(0, 9)) < 8:
                facts.append((pred, tuple(env.get(a, a) for a in args), *interval()))
    for _ in range(draw(st.integers(0, 3))):  # and some unrelated ones
        pred = draw(st.sampled_from(sorted(ARITY)))
        args = tuple(draw(st.sampled_from(CONSTANTS)) for _ in range(ARITY[pred]))
        facts.append((pred, args, *interval()))
    return Case(case.data, case.params, (chron,), case.dt_s), facts


def merged(facts) -> list:
    """The same fact intervals with overlapping or adjacent ones of one atom joined: a belief
    base holds an atom or not, so online it is asserted once per maximal interval.

    Computed as plainly as possible (not as ``merge_facts`` does): each interval becomes the
    set of its ticks, an open one (``end`` None) reaching a tick past every finite end; the
    sets of an atom are united and read back as maximal runs of consecutive ticks.
    """
    finite = [t for _, _, start, end in facts for t in (start, end) if t is not None]
    beyond = max(finite, default=0) + 1
    held: dict[tuple, set[int]] = {}
    for pred, args, start, end in facts:
        last = beyond if end is None else end
        held.setdefault((pred, args), set()).update(range(start, last + 1))
    out = []
    for (pred, args), ticks in held.items():
        run: list[int] = []
        for t in sorted(ticks):
            if run and t != run[-1] + 1:
                out.append((pred, args, run[0], run[-1]))
                run = []
            run.append(t)
        if run:
            out.append((pred, args, run[0], None if run[-1] == beyond else run[-1]))
    return out


def run_online_with_facts(chronicles, case: Case, facts) -> list:
    """Like :func:`run_online`, asserting each fact at its start tick (before that tick's
    push) and retracting it right after the push of its end tick (intervals merged first)."""
    from ddp.recognizer import OnlineRecognizer

    facts = merged(facts)

    rec = OnlineRecognizer(chronicles, signals=case.signals, dt_s=case.dt_s)
    rows = np.column_stack([case.data[s] for s in case.signals])
    out = []
    for i in range(case.n_ticks):
        for pred, args, start, _ in facts:
            if start == i:
                rec.assert_fact(pred, args, i)
        for o in rec.push(rows[i]):
            out.append((i, o))
        for pred, args, _, end in facts:
            if end == i:
                rec.retract_fact(pred, args, i)
    for o in rec.finish():
        out.append((None, o))
    return out
