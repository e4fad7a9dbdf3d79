"""``ddp run``: outputs of a short run, and bad input as exit 2 with FILE:LINE:COL."""

import json
import shutil
from pathlib import Path

import polars as pl
import pytest

from ddp.cli import main

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "example1"


@pytest.fixture(autouse=True)
def in_tmp_path(tmp_path, monkeypatch):
    """A run without --out writes runs/ in the current directory: here, never the checkout."""
    monkeypatch.chdir(tmp_path)


@pytest.fixture
def scenario(tmp_path):
    dst = tmp_path / "ex"
    shutil.copytree(EXAMPLE, dst)
    return dst


def test_short_run_writes_the_run_directory(scenario, tmp_path, capsys):
    out = tmp_path / "run"
    rc = main(["run", str(scenario), "--seconds", "2", "--seed", "4", "--out", str(out), "--json"])
    assert rc == 0
    meta = json.loads(capsys.readouterr().out)
    assert meta["seed"] == 4 and meta["status"] == "completed" and meta["summary"]["ticks"] == 80
    act = pl.read_parquet(out / "activations.parquet")
    assert act.columns[0] == "time" and len(act.columns) == 10 and act.height == 81
    truth = pl.read_parquet(out / "truth.parquet")
    for col in ("time", "x", "y", "theta", "region", "contact", "odom_x", "odom_y", "odom_theta"):
        assert col in truth.columns
    assert (out / "activations.png").stat().st_size > 0 and (out / "trajectory.png").exists()
    assert (out / "facts.jsonl").exists()


def _fails(args, capsys):
    rc = main(args)
    err = capsys.readouterr().err
    assert rc == 2, err
    assert "Traceback" not in err
    return err


def test_malformed_arena_names_file_and_line(scenario, capsys):
    arena = scenario / "arena.toml"
    text = arena.read_text().replace("radius = 0.15", "radius = 0.15.2")
    arena.write_text(text)
    line = text.splitlines().index("radius = 0.15.2") + 1
    err = _fails(["run", str(scenario), "--seconds", "1", "--no-plots"], capsys)
    assert err.startswith(f"{arena}:{line}:")


def test_schema_error_in_arena_points_at_the_key(scenario, capsys):
    arena = scenario / "arena.toml"
    text = arena.read_text().replace('room = "rooma"', 'room = "roomz"')
    arena.write_text(text)
    line = text.splitlines().index('room = "roomz"') + 1
    err = _fails(["run", str(scenario), "--seconds", "1"], capsys)
    assert err.startswith(f"{arena}:{line}:1: ") and "unknown room 'roomz'" in err


def test_robot_inside_a_wall(scenario, capsys):
    arena = scenario / "arena.toml"
    arena.write_text(arena.read_text().replace("at = [0.75, 0.5]", "at = [0.05, 0.5]"))
    err = _fails(["run", str(scenario), "--seconds", "1"], capsys)
    assert str(arena) in err and "inside a wall or obstacle" in err


def test_bad_scenario_files(scenario, tmp_path, capsys):
    err = _fails(["run", str(tmp_path / "nowhere")], capsys)
    assert "scenario.toml" in err
    sc = scenario / "scenario.toml"
    sc.write_text(sc.read_text().replace("[robot]", "[robott]"))
    err = _fails(["run", str(scenario)], capsys)
    assert err.startswith(f"{sc}:") and "unknown section [robott]" in err


def test_behavior_inventory_breaking_level_rules(scenario, capsys):
    (scenario / "mybehaviors.py").write_text(
        "from ddp.runtime.behavior import HighLevelBehavior, LowLevelBehavior\n"
        "class Go(LowLevelBehavior):\n    pass\n"
        "class Boss(HighLevelBehavior):\n    reads = ('Go',)\n"
        "def make():\n    return [Go(), Boss()]\n"
    )
    sc = scenario / "scenario.toml"
    text = sc.read_text()
    text = text.replace('module = "ddp.domains.office.behaviors"', 'module = "mybehaviors.py"')
    text = text.replace('factory = "office_behaviors"', 'factory = "make"')
    text = text.replace(
        'perception = "ddp.domains.office.percepts:OfficePerception"', 'perception = ""'
    )
    text = text.replace('chronicles = ["inroom.chr"]', "chronicles = []")
    sc.write_text(text)
    err = _fails(["run", str(scenario), "--seconds", "1"], capsys)
    assert err.startswith(f"{sc}:") and "may not modulate" in err


def test_gif_of_the_trajectory(scenario, tmp_path):
    from PIL import Image

    out = tmp_path / "run"
    rc = main(["run", str(scenario), "--seconds", "2", "--out", str(out), "--gif", "--quiet"])
    assert rc == 0
    with Image.open(out / "trajectory.gif") as gif:
        assert gif.format == "GIF" and gif.n_frames >= 5


def test_unknown_behavior_in_the_influence_matrix_exits_2_cleanly(tmp_path):
    """In a subprocess: the error must also survive interpreter shutdown (no crash)."""
    import subprocess
    import sys

    repo = EXAMPLE.parents[1]
    mission = tmp_path / "mission"
    shutil.copytree(repo / "examples" / "mail_delivery", mission)
    office = repo / "domains" / "pddl" / "office"
    lines = (office / "influence.txt").read_text().splitlines()
    row = next(i for i, x in enumerate(lines) if x.startswith("Wander"))
    lines[row] = lines[row].replace("Wander", "Wandr", 1)
    bad = mission / "influence.txt"
    bad.write_text("\n".join(lines) + "\n")
    line = row + 1
    sc = mission / "scenario.toml"
    text = sc.read_text().replace("../../domains/pddl/office/influence.txt", "influence.txt")
    sc.write_text(text.replace("../../", f"{repo}/"))  # the copy lives elsewhere
    done = subprocess.run(
        [sys.executable, "-m", "ddp", "run", str(mission), "--seconds", "1", "--quiet"],
        capture_output=True,
        text=True,
        cwd=tmp_path,  # runs/ of a default run directory lands here, not in the checkout
    )
    assert done.returncode == 2, done.stderr
    assert done.stderr.startswith(f"{bad}:{line}:1: ")
    assert "unknown behavior 'Wandr'" in done.stderr
    assert "Traceback" not in done.stderr and "extern" not in done.stderr


def test_scenario_names_and_the_default(tmp_path, monkeypatch, capsys):
    from ddp.cli.run import resolve_scenario

    monkeypatch.chdir(tmp_path)  # nothing named like an example here
    assert resolve_scenario(None) == EXAMPLE.parent / "mail_delivery"
    assert resolve_scenario(Path("example1")) == EXAMPLE
    (tmp_path / "example1").mkdir()  # a folder of the user's own wins over the example
    assert resolve_scenario(Path("example1")) == Path("example1")
    assert main(["run", "no_such_scenario"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("no_such_scenario:1:1: ") and "example1, mail_delivery" in err
