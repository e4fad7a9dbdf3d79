"""``ddp explain``: the witness of an occurrence, or the first construct that fails.

The claims are checked against the brute-force reference: the constructs reported as
holding together have an assignment, with the failing one added they have none, and an
explained occurrence is the reference's with a valid witness.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings

from ddp.cli import main
from ddp.logio import read_log
from ddp.recognizer import load_chronicles
from ddp.recognizer.explain import Construct, explain
from ddp.recognizer.language import Bound, Gestalt

from . import reference as ref
from .strategies import Case, cases, frame_of, load_text

ROOT = Path(__file__).resolve().parents[2]
LOG = str(ROOT / "tests" / "data" / "fig3" / "activations.csv")
INROOM = ROOT / "chronicles" / "inroom.chr"


def variant(tmp_path: Path, old: str, new: str) -> Path:
    """chronicles/inroom.chr with one line changed, as a file of its own."""
    text = INROOM.read_text()
    assert old in text
    path = tmp_path / "variant.chr"
    path.write_text(text.replace(old, new))
    return path


def test_occurrence_witness_construct_by_construct(capsys):
    assert main(["explain", LOG, "-c", str(INROOM), "InRoom"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("InRoom occurred: at tick 276 (27.6 s), fact InRoom at tick 246")
    assert "witness: t0=123 t1=124 t2=202 t3=203 t4=246 t=276" in out
    # each construct with the evidence the paper's Fig. 3 shows (ddp qa's runs and edges)
    assert "[t3, t4] rise(GoThruDoor): t3=203, t4=246: rises from 203 (0.20) to 222" in out
    assert "[t4, t] fall(GoThruDoor): t4=246, t=276: falls from 249 (0.81) to 276" in out
    assert "within t - t0 <= 60s: t - t0 = 153 ticks <= 600" in out
    assert len([line for line in out.splitlines() if line.startswith("  ")]) == 12


def test_a_tighter_bound_is_named_with_its_ticks(tmp_path, capsys):
    chr_ = variant(tmp_path, "within t - t0 <= 60s", "within t - t0 <= 10s")
    png = tmp_path / "why.png"
    args = ["explain", LOG, "-c", str(chr_), "InRoom", "--near", "27.6", "--plot", str(png)]
    assert main(args) == 1
    out = capsys.readouterr().out
    assert out.startswith("InRoom did not occur near 27.6 s (recognition point in ticks 176..376)")
    assert f"first construct that fails: within t - t0 <= 10s  ({chr_}:14:3)" in out
    assert "t0=123 at the latest and t at 276 at the earliest: 153 ticks (15.3 s) > 100" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_failing_gestalt_names_the_signal_and_its_run(tmp_path, capsys):
    chr_ = variant(tmp_path, "  [t0, t]  lo(TimeOut)", "  [t4, t]  hi(CloseToDoor)")
    assert main(["explain", LOG, "-c", str(chr_), "InRoom"]) == 1
    out = capsys.readouterr().out
    assert f"[t4, t] hi(CloseToDoor)  ({chr_}:13:15)" in out
    # CloseToDoor leaves its H run at 246 (0.75 at 247); GoThruDoor falls only at 276
    assert "at t4=246 (0.80) CloseToDoor's H run lasts to tick 246 (next: 0.75 at 247)" in out
    assert "put t at 276 or later" in out


def test_a_signal_that_never_gets_there(tmp_path, capsys):
    chr_ = tmp_path / "up.chr"
    chr_.write_text("chronicle Up\n points a < b\n [a, b] rise(TimeOut)\nend\n")
    assert main(["explain", LOG, "-c", str(chr_), "Up"]) == 1
    out = capsys.readouterr().out
    assert f"first construct that fails: [a, b] rise(TimeOut)  ({chr_}:3:14)" in out
    assert "has no rising edge where it could hold" in out and "max 0.02" in out


def test_occurrence_plot_and_unknown_name(tmp_path, capsys):
    svg = tmp_path / "w.svg"
    assert main(["explain", LOG, "-c", str(INROOM), "InRoom", "--plot", str(svg)]) == 0
    assert b"<svg" in svg.read_bytes()[:400]
    capsys.readouterr()
    assert main(["explain", LOG, "-c", str(INROOM), "Nope"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{INROOM}:1:1: no chronicle 'Nope'") and "InRoom" in err


def test_near_a_time_without_it_looks_only_there(capsys):
    # InRoom occurs at 27.6 s: near 5 s (window 3 s) it does not; its last point can
    # still be placed (nothing asks before t4 that the window rules out) up to t4
    log = read_log(LOG)
    result = explain(log, load_chronicles([INROOM]), "InRoom", near_tick=50, window_ticks=30)
    assert not result.occurred and result.window == (20, 80)
    assert all(t <= 80 for t in result.witness.values())


# --- against the reference --------------------------------------------------------------


def to_reference(chron: ref.Chron, chosen: list[Construct]) -> ref.Chron:
    """The reference chronicle of some constructs (points up to the latest they name)."""
    order = {p: i for i, p in enumerate(chron.points)}
    last = max([1, *(k.end for k in chosen)])
    gestalts, bounds, lower = [], [], []
    for k in chosen:
        w = k.what
        if isinstance(w, Gestalt):
            it = w.items[0]
            kind = f"no_{it.kind}" if it.negated else it.kind
            gestalts.append((order[w.start], order[w.end], ((kind, it.signal),)))
        elif isinstance(w, Bound):
            d = round(w.seconds / 0.025)
            (lower if w.lower else bounds).append((order[w.start], order[w.end], d))
    return ref.Chron(
        chron.name, chron.points[: last + 1], tuple(gestalts), tuple(bounds), lower=tuple(lower)
    )


@settings(max_examples=40, deadline=None)
@given(cases(max_chronicles=1, max_ticks=30))
def test_explanation_against_reference(case: Case):
    chron = case.chrons[0]
    chronicles = load_text(ref.render(case.chrons, case.params, case.dt_s))
    result = explain(frame_of(case), chronicles, chron.name)
    text = result.format()
    assert str(result.failing) in text if result.failing is not None else "witness:" in text
    expect = ref.recognize(case.data, case.params, chron)
    if expect:
        assert result.occurred and result.occurrence.tick == expect[0].tick
        assignment = [result.witness[p] for p in chron.points]
        assert ref.witness_problems(case.data, case.params, chron, assignment) == []
        return
    assert not result.occurred and result.failing is not None
    before = list(result.before)
    # a prefix: every construct on earlier points is in it, none on later points
    assert all(k.end <= result.failing.end for k in before)
    from ddp.recognizer.explain import constructs

    everything = constructs(chronicles[chron.name])
    assert {str(k) for k in everything if k.end < result.failing.end} <= {str(k) for k in before}
    assert ref.solve(case.data, case.params, to_reference(chron, before)) if before else True
    assert not ref.solve(case.data, case.params, to_reference(chron, [*before, result.failing]))
    if result.witness and before:
        sub = to_reference(chron, before)
        shown = [result.witness[p] for p in sub.points if p in result.witness]
        if len(shown) == len(sub.points):
            assert ref.witness_problems(case.data, case.params, sub, shown) == []


@pytest.mark.parametrize("name", ["InRoom"])
def test_every_construct_has_its_location(name):
    from ddp.recognizer.explain import constructs

    c = load_chronicles([INROOM])[name]
    located = [(k.line, k.column) for k in constructs(c)]
    assert len(located) == 12 and all(line >= 7 and col >= 3 for line, col in located)
