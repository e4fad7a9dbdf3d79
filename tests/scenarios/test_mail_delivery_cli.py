"""``ddp run examples/mail_delivery``: event lines, exit status, faults, bad input, --shell."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from ddp.cli import main

MISSION = Path(__file__).resolve().parents[2] / "examples" / "mail_delivery"

pytestmark = pytest.mark.scenario


def test_mission_prints_events_and_exits_0(tmp_path, capsys):
    out = tmp_path / "run"
    rc = main(["run", str(MISSION), "--out", str(out), "--no-plots"])
    stdout = capsys.readouterr().out
    assert rc == 0
    lines = stdout.splitlines()
    kinds = [line.split()[2] for line in lines]
    for kind in ("plan", "operator", "recognized", "accepted", "done", "goal_reached"):
        assert kind in kinds, kind
    assert any("go-in-rm(roomb, doorb)" in line and "operator" in line for line in lines)
    assert any("InRoom(roomb)" in line and "recognized" in line for line in lines)
    # the run directory, with both logs written line by line
    plan = [json.loads(x) for x in (out / "plan.jsonl").read_text().splitlines()]
    assert plan[0]["event"] == "plan" and plan[-1]["event"] == "goal_reached"
    assert all({"time", "event", "reason"} <= set(e) for e in plan)
    facts = [json.loads(x) for x in (out / "facts.jsonl").read_text().splitlines()]
    assert all({"time", "event", "fact"} <= set(e) for e in facts)
    assert {"activations.parquet", "truth.parquet", "run.json"} <= {p.name for p in out.iterdir()}


def test_fault_from_the_command_line_exits_1_with_json_lines(tmp_path, capsys):
    out = tmp_path / "run"
    rc = main(
        ["run", str(MISSION), "--fault", "door_closed", "--json", "--no-plots", "--out", str(out)]
    )
    stdout = capsys.readouterr().out
    assert rc == 1
    rows = [json.loads(line) for line in stdout.splitlines()]
    meta = rows[-1]
    assert meta["summary"]["goal_status"] == "unreachable"
    unreachable = [r for r in rows if r.get("event") == "goal_unreachable"]
    assert len(unreachable) == 1 and "Blocked(doorb)" in unreachable[0]["reason"]


def test_unknown_fault_is_bad_input(tmp_path, capsys):
    out = tmp_path / "run"
    rc = main(["run", str(MISSION), "--fault", "meteor", "--no-plots", "--out", str(out)])
    err = capsys.readouterr().err
    assert rc == 2
    assert "unknown fault 'meteor'" in err and "Traceback" not in err
    assert not out.exists()  # bad input writes nothing


def test_bad_deliberation_section_is_reported_at_its_line(tmp_path, capsys):
    folder = tmp_path / "mission"
    folder.mkdir()
    for p in MISSION.iterdir():
        (folder / p.name).write_bytes(p.read_bytes())
    root = MISSION.parents[1]  # the copy's paths up to the project become absolute
    text = (MISSION / "scenario.toml").read_text().replace('"../../', f'"{root}/')
    text = text.replace(f'influence = "{root}/domains', 'influence = "../nowhere')
    (folder / "scenario.toml").write_text(text)
    line = next(i for i, t in enumerate(text.splitlines(), 1) if t.startswith("influence"))
    rc = main(["run", str(folder), "--no-plots", "--out", str(tmp_path / "run")])
    err = capsys.readouterr().err
    assert rc == 2
    assert f"scenario.toml:{line}:" in err and "influence file" in err


def test_shell_after_the_run_answers_on_the_live_belief_base(tmp_path):
    script = "?- InRoom(X).\nwhy Delivered(letter1)\nplan\ngoals\nquit\n"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "ddp",
            "run",
            str(MISSION),
            "--shell",
            "--quiet",
            "--no-plots",
            "--out",
            str(tmp_path / "run"),
        ],
        input=script,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    out = done.stdout
    assert "X = roomb" in out
    assert "Delivered(letter1): believed" in out
    assert "executor" in out  # the source of Delivered(letter1)
    assert "done deliver(letter1, roomb)" in out
    assert "Delivered(letter1)" in out.split("done deliver(letter1, roomb)")[-1]


def _run_with_stdin(tmp_path, script: str, *args: str) -> subprocess.CompletedProcess:
    command = [sys.executable, "-m", "ddp", "run", str(MISSION), "--quiet", "--no-plots"]
    return subprocess.run(
        [*command, "--out", str(tmp_path / "run"), *args],
        input=script,
        capture_output=True,
        text=True,
        timeout=120,
    )


def test_shell_at_pauses_on_the_live_belief_base_and_continues(tmp_path):
    # at 10 s the robot passes doora on its way to doorb: CloseTo(rooma), nothing entered yet
    script = "?- CloseTo(X).\n?- InRoom(X).\nbogus ((\ncontinue\n"
    done = _run_with_stdin(tmp_path, script, "--shell-at", "10")
    assert done.returncode == 0, done.stderr  # resumed, and the mission still succeeds
    assert done.stdout.splitlines()[:2] == ["X = rooma", "false."]
    assert done.stderr.startswith("<stdin>:3:")
    summary = json.loads((tmp_path / "run" / "run.json").read_text())
    assert summary["summary"]["goal_status"] == "reached"


def test_stop_in_a_paused_shell_ends_the_run_there(tmp_path):
    done = _run_with_stdin(tmp_path, "stop\n", "--shell-at", "5")
    assert done.returncode == 1  # the goal was not reached
    summary = json.loads((tmp_path / "run" / "run.json").read_text())
    assert summary["status"] == "stopped" and abs(summary["seconds"] - 5.0) < 0.05


def test_a_fact_asserted_in_a_paused_shell_reaches_the_executor(tmp_path):
    # the addressee takes the letter in the corridor: the rest of the plan is skipped
    done = _run_with_stdin(tmp_path, "assert Delivered(letter1).\ncontinue\n", "--shell-at", "10")
    assert done.returncode == 0, done.stderr
    run = tmp_path / "run"
    facts = [json.loads(x) for x in (run / "facts.jsonl").read_text().splitlines()]
    asserted = [f for f in facts if f["event"] == "asserted" and f["fact"] == "Delivered(letter1)"]
    assert len(asserted) == 1 and abs(asserted[0]["time"] - 10.0) < 1e-6
    plan = [json.loads(x) for x in (run / "plan.jsonl").read_text().splitlines()]
    skipped = {e["operator"] for e in plan if e["event"] == "skip"}
    assert "deliver(letter1, roomb)" in skipped
    reached = [e for e in plan if e["event"] == "goal_reached"]
    assert len(reached) == 1 and reached[0]["time"] < 10.1


def test_run_directory_replays_in_ddp_shell(tmp_path):
    out = tmp_path / "run"
    assert main(["run", str(MISSION), "--quiet", "--no-plots", "--out", str(out)]) == 0
    done = subprocess.run(
        [sys.executable, "-m", "ddp", "shell", str(out)],
        input="goals\nplan\nassert InRoom(rooma).\n",
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == "Delivered(letter1)"  # the goals, from plan.jsonl
    assert "deliver(letter1, roomb)" in lines
    # run.json lists the office rules: the robot is at doorb, so InRoom(rooma) is rejected
    assert "rejected" in lines[-1] and "InRoom(rooma)" in lines[-1]
