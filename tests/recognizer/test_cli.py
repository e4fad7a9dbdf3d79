"""The recognizer's commands: replay, qa, compile, plot (through ddp.cli.main)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ddp.cli import main

DATA = Path(__file__).resolve().parents[1] / "data" / "fig3"
LOG, CHR = str(DATA / "activations.csv"), str(DATA / "inroom.chr")


def test_replay_json_lines(capsys):
    assert main(["replay", LOG, "--chronicles", CHR, "--json"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 1
    obj = json.loads(lines[0])
    assert set(obj) == {"chronicle", "tick", "time", "points", "fact"}
    assert (obj["chronicle"], obj["tick"], obj["fact"]["name"], obj["fact"]["tick"]) == (
        "InRoom",
        276,
        "InRoom",
        246,
    )
    assert obj["points"]["t"] == 276 and obj["fact"]["time"] == pytest.approx(24.6)


def test_replay_online_adds_reported_tick(capsys):
    assert main(["replay", LOG, "-c", CHR, "--json", "--online"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert obj["tick"] == 276 and 276 <= obj["reported_tick"] <= 279


def test_replay_table_and_plot(tmp_path, capsys):
    png, svg = tmp_path / "a.png", tmp_path / "a.svg"
    assert main(["replay", LOG, "-c", CHR, "--plot", str(png)]) == 0
    out = capsys.readouterr().out
    assert "InRoom @ 24.6 s" in out and "276" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["replay", LOG, "-c", CHR, "--plot", str(svg)]) == 0
    assert b"<svg" in svg.read_bytes()[:400]


def test_replay_without_occurrence_exits_1(tmp_path, capsys):
    chr_ = tmp_path / "never.chr"
    chr_.write_text("chronicle Never\n points a < b\n [a, b] hi(TimeOut)\nend\n")
    assert main(["replay", LOG, "-c", str(chr_), "--json"]) == 1
    captured = capsys.readouterr()
    assert captured.out == "" and "no occurrence" in captured.err


def test_replay_missing_signal_exits_2_naming_columns(tmp_path, capsys):
    chr_ = tmp_path / "other.chr"
    chr_.write_text("chronicle Other\n points a < b\n [a, b] hi(Sonar)\nend\n")
    assert main(["replay", LOG, "-c", str(chr_)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{chr_}:3:12:") and "'Sonar'" in err and "GoThruDoor" in err
    assert "Traceback" not in err


def test_replay_bad_chronicle_exits_2(tmp_path, capsys):
    chr_ = tmp_path / "bad.chr"
    chr_.write_text("chronicle Bad\n points a < b\n [a, b] hi(S\nend\n")
    assert main(["replay", LOG, "-c", str(chr_)]) == 2
    assert capsys.readouterr().err.startswith(f"{chr_}:3:")


def test_qa_json_lists_runs_and_edges(capsys):
    assert main(["qa", LOG, "--json", "-c", CHR]) == 0
    report = json.loads(capsys.readouterr().out)
    by = {s["signal"]: s for s in report["signals"]}
    assert set(by) == {"GoThruDoor", "TurnToDoor", "CloseToDoor", "InCorridor", "TimeOut"}
    go = by["GoThruDoor"]
    assert [(e["t1"], e["t2"]) for e in go["rise"]] == [(203, 222)]
    assert [(e["t1"], e["t2"]) for e in go["fall"]] == [(249, 276)]
    assert go["params"]["min_hi"] == 3


def test_qa_asp_and_compile_run_with_clingo(tmp_path, capsys):
    import clingo

    assert main(["qa", LOG, "-c", CHR, "--asp"]) == 0
    facts = capsys.readouterr().out
    assert 'rise("GoThruDoor",0,0,203,222,249).' in facts
    assert main(["compile", CHR, "--dt", "0.1"]) == 0
    program = capsys.readouterr().out
    assert "% --- chronicle InRoom" in program and "within" in program
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], program + facts)
    ctl.ground([("base", [])])
    with ctl.solve(yield_=True) as handle:
        shown = {str(s) for s in next(iter(handle)).symbols(shown=True)}
    assert 'occurrence("InRoom",u,276)' in shown


def test_qa_table(capsys):
    assert main(["qa", LOG]) == 0
    out = capsys.readouterr().out
    assert "GoThruDoor" in out and "rise" in out


def test_plot_command(tmp_path, capsys):
    out = tmp_path / "fig.svg"
    assert main(["plot", LOG, "-c", CHR, "--out", str(out)]) == 0
    assert "1 occurrences" in capsys.readouterr().out and out.exists()
    assert main(["plot", LOG, "--out", str(tmp_path / "fig.gif")]) == 2


def test_batch_replay_over_a_glob_gives_each_log_its_own_results(tmp_path, capsys):
    # three runs: the fixture twice and a log with nothing to recognize (all zero)
    import polars as pl

    for name in ("a", "b"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "activations.csv").write_text(Path(LOG).read_text())
    frame = pl.read_csv(LOG)
    quiet = frame.with_columns([pl.lit(0.0).alias(c) for c in frame.columns if c != "time"])
    (tmp_path / "c").mkdir()
    quiet.write_csv(tmp_path / "c" / "activations.csv")
    single = {}
    for name in ("a", "b", "c"):
        rc = main(["replay", str(tmp_path / name / "activations.csv"), "-c", CHR, "--json"])
        single[name] = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
        assert rc == (1 if name == "c" else 0)
    pattern = str(tmp_path / "*" / "activations.csv")
    assert main(["replay", pattern, "-c", CHR, "--workers", "2"]) == 0
    batch = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert [Path(o["log"]).parent.name for o in batch] == ["a", "b"]  # sorted, c has none
    for o in batch:
        name = Path(o.pop("log")).parent.name
        assert [o] == single[name]


def test_batch_replay_of_a_pattern_matching_nothing_is_bad_input(tmp_path, capsys):
    assert main(["replay", str(tmp_path / "*.parquet"), "-c", CHR]) == 2
    assert "no log matches this pattern" in capsys.readouterr().err
