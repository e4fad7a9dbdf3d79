"""Replay with belief facts: a run directory's facts.jsonl, ``--facts FILE``, and
``ddp qa --asp`` with them, so that plain clingo gives ``ddp replay``'s answer."""

from __future__ import annotations

import json
from pathlib import Path

import clingo
import polars as pl

from ddp.cli import main
from ddp.recognizer.symbols import OccurrenceAtom, shown_atom

ROOT = Path(__file__).resolve().parents[2]
FIG3 = ROOT / "tests" / "data" / "fig3"
INROOM_AT = ROOT / "chronicles" / "inroom_at.chr"  # holds At(?d) at t, DoorOf(?d, ?r)


def event(time: float, kind: str, fact: str) -> dict:
    return {"time": time, "event": kind, "fact": fact, "source": {"kind": "external"}}


def run_dir(tmp_path: Path, events: list[dict]) -> Path:
    """A run directory: the Fig. 3 log (InRoom's t at tick 276 = 27.6 s) and its facts."""
    run = tmp_path / "run"
    run.mkdir()
    pl.read_csv(FIG3 / "activations.csv").write_parquet(run / "activations.parquet")
    (run / "facts.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    return run


AT_DOOR = [
    event(0.0, "asserted", "DoorOf(doora, rooma)"),
    event(0.0, "asserted", "DoorOf(doorb, roomb)"),
    event(27.0, "asserted", "At(doora)"),  # ticks 270 .. 279 (retracted at 28.0)
    event(28.0, "retracted", "At(doora)"),
    event(29.0, "asserted", "At(doorb)"),  # GoThruDoor still low, but t - t4 <= 3 s
]
# (inroom_at.chr bounds t - t4 by 3 s since 3f20e5b: with t4 <= 246 the recognition point
# cannot lie at 290 under At(doorb), so only the entry under At(doora) is found)
EXPECTED = [(276, ["rooma"], 246)]


def replay_json(args: list[str], capsys) -> tuple[int, list[dict]]:
    rc = main(["replay", *args, "--json"])
    return rc, [json.loads(line) for line in capsys.readouterr().out.splitlines()]


def test_a_run_directory_is_replayed_with_its_belief_facts(tmp_path, capsys):
    run = run_dir(tmp_path, AT_DOOR)
    for extra in ([], ["--online"]):
        rc, occs = replay_json([str(run), "-c", str(INROOM_AT), *extra], capsys)
        assert rc == 0
        assert [(o["tick"], o["fact"]["args"], o["fact"]["tick"]) for o in occs] == EXPECTED


def test_without_the_facts_nothing_is_recognized(tmp_path, capsys):
    run = run_dir(tmp_path, AT_DOOR)
    log = run / "activations.parquet"
    assert replay_json([str(log), "-c", str(INROOM_AT)], capsys) == (1, [])


def test_facts_from_any_file_and_their_times(tmp_path, capsys):
    run = run_dir(tmp_path, [])
    other = tmp_path / "beliefs.jsonl"
    early = [
        *AT_DOOR[:2],
        event(20.0, "asserted", "At(doora)"),
        event(27.5, "retracted", "At(doora)"),
    ]
    other.write_text("".join(json.dumps(e) + "\n" for e in early))
    # At(doora) ends at tick 274, before t may lie (276): no entry
    assert replay_json([str(run), "-c", str(INROOM_AT), "--facts", str(other)], capsys) == (1, [])
    other.write_text("".join(json.dumps(e) + "\n" for e in AT_DOOR))
    rc, occs = replay_json([str(run), "-c", str(INROOM_AT), "--facts", str(other)], capsys)
    assert rc == 0 and [o["fact"]["args"] for o in occs] == [["rooma"]]


def test_plain_clingo_on_qa_asp_gives_the_replay_answer(tmp_path, capsys):
    run = run_dir(tmp_path, AT_DOOR)
    assert main(["qa", str(run), "-c", str(INROOM_AT), "--asp"]) == 0
    facts = capsys.readouterr().out
    assert "fint(" in facts and '"At",("doora",),270,279' in facts
    assert main(["compile", str(INROOM_AT), "--dt", "0.1"]) == 0
    program = capsys.readouterr().out
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], program + facts)
    ctl.ground([("base", [])])
    found = []
    ctl.solve(on_model=lambda m: found.extend(m.symbols(shown=True)))
    occ = [a for a in map(shown_atom, found) if isinstance(a, OccurrenceAtom)]
    _, replayed = replay_json([str(run), "-c", str(INROOM_AT)], capsys)
    assert [(o.tick, o.binding[-1]) for o in occ] == [
        (o["tick"], o["fact"]["args"][0]) for o in replayed
    ]
    assert [o.tick for o in occ] == [276]


def test_qa_asp_is_valid_for_odd_names_and_paths(tmp_path, capsys):
    odd = tmp_path / 'we"ird\nlog.parquet'
    pl.DataFrame({"time": [0.0, 0.1, 0.2], 'A"b\\c\nd': [0.0, 0.5, 1.0]}).write_parquet(odd)
    assert main(["qa", str(odd), "--asp"]) == 0
    text = capsys.readouterr().out
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], text)  # parses: the comment stays one line, strings are escaped
    ctl.ground([("base", [])])
    atoms = []
    ctl.solve(on_model=lambda m: atoms.extend(m.symbols(atoms=True)))
    names = {a.arguments[0].string for a in atoms if a.name in ("hi", "lo")}
    assert names == {'A"b\\c\nd'}
