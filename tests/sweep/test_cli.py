"""``ddp sweep``: exit codes, located bad input before any run, sweep directories never
reused, the JSON lines and the summary on disk."""

from __future__ import annotations

import json
import shutil

import polars as pl
import pytest

from ddp.cli import main
from tests.sweep.conftest import EXAMPLE1, OFFICE


def _sweep(capsys, *args: str) -> tuple[int, str, str]:
    rc = main(["sweep", *args])
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--seeds", "0-3,2"], "--seeds:1:5: seed 2 is given twice"),
        (["--seeds", "9-3"], "--seeds:1:1: '9-3': a range runs upwards"),
        (["--seeds", "1,x"], "--seeds:1:3: 'x': not a seed or a range"),
        (["--seeds", "4294967296"], "--seeds:1:1: '4294967296': seeds are 0 to 4294967295"),
        (["--seeds", "1", "--arena", "nope.toml"], "nope.toml:1:1: no such arena file"),
        (["--seeds", "1", "--ray", "not an address"], "--ray:1:1: 'not an address'"),
    ],
)
def test_bad_input_is_located_and_nothing_runs(args, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rc, out, err = _sweep(capsys, str(EXAMPLE1), *args)
    assert rc == 2, err
    assert err.startswith(message), err
    assert "Traceback" not in err
    assert not (tmp_path / "sweeps").exists()  # nothing written


def test_bad_arena_and_errand_located_in_their_files(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    floor = tmp_path / "floor.toml"
    text = (OFFICE / "floor.toml").read_text().splitlines()
    text.insert(3, "bogus_key = 1")
    floor.write_text("\n".join(text) + "\n")
    rc, _, err = _sweep(capsys, str(OFFICE), "--seeds", "0", "--arena", str(floor))
    assert rc == 2 and err.startswith(f"{floor}:4:"), err
    rc, _, err = _sweep(
        capsys,
        str(OFFICE),
        "--seeds",
        "0",
        "--arena",
        str(OFFICE / "floor.toml"),
        "--deliver",
        "letter1=roomz",
    )
    assert rc == 2 and "no room 'roomz'" in err, err
    assert not (tmp_path / "sweeps").exists()


def test_sweeps_never_collide_and_write_their_summary(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for k in (1, 2):
        rc, out, err = _sweep(
            capsys, str(EXAMPLE1), "--seeds", "2,5", "--seconds", "25", "--workers", "2", "--json"
        )
        assert rc == 0, err
        lines = [json.loads(x) for x in out.splitlines()]
        assert sorted(r["run"] for r in lines[:-1]) == ["seed2", "seed5"]
        totals = lines[-1]
        assert totals["sweep"] == f"sweeps/example1-{k}" and totals["completed"] == 2
        summary = pl.read_parquet(tmp_path / totals["sweep"] / "summary.parquet")
        assert summary["run"].to_list() == ["seed2", "seed5"]
        assert summary["sim_s"].to_list() == [25.0, 25.0]
        assert (tmp_path / totals["sweep"] / "seed5" / "truth.parquet").is_file()
    rc, _, err = _sweep(capsys, str(EXAMPLE1), "--seeds", "1", "--out", "sweeps/example1-1")
    assert rc == 2 and "not empty" in err, err


def test_a_run_that_cannot_complete_is_named_exit_1(capsys, tmp_path, monkeypatch):
    """Behaviors that raise after 5 s of a run (validation does not tick): exit 1, and
    each run named with why; the table still printed."""
    monkeypatch.chdir(tmp_path)
    scenario = tmp_path / "broken"
    shutil.copytree(EXAMPLE1, scenario)
    (scenario / "brittle.py").write_text(
        "from ddp.domains.office.behaviors import office_behaviors\n\n"
        "def brittle(**params):\n"
        "    behaviors = office_behaviors(**params)\n"
        "    first, calls = behaviors[0], [0]\n"
        "    on_force = first.on_force\n\n"
        "    def breaking(p, a):\n"
        "        calls[0] += 1\n"
        "        if calls[0] > 200:\n"
        "            raise RuntimeError('a behavior broke')\n"
        "        return on_force(p, a)\n\n"
        "    first.on_force = breaking\n"
        "    return behaviors\n"
    )
    toml = (scenario / "scenario.toml").read_text()
    toml = toml.replace('module = "ddp.domains.office.behaviors"', 'module = "brittle.py"')
    toml = toml.replace('factory = "office_behaviors"', 'factory = "brittle"')
    (scenario / "scenario.toml").write_text(toml)
    rc, out, err = _sweep(capsys, str(scenario), "--seeds", "0-1", "--seconds", "20")
    assert rc == 1, err
    for seed in (0, 1):
        assert (
            f"ddp sweep: seed{seed} could not complete: internal error: RuntimeError: a behavior broke"
            in err
        )
    assert "seed0" in out and "failed" in out


def test_a_room_one_floor_lacks_names_that_floor(capsys, tmp_path, monkeypatch):
    from ddp.domains.office.floors import FloorSpec, floor_toml

    monkeypatch.chdir(tmp_path)
    big, small = tmp_path / "big.toml", tmp_path / "small.toml"
    big.write_text(floor_toml(FloorSpec(2, 2, 2.2, seed=4)))
    small.write_text(floor_toml(FloorSpec(1, 1, 2.2, seed=4)))
    args = ["--seeds", "0", "--arena", str(big), "--arena", str(small)]
    rc, _, err = _sweep(capsys, str(OFFICE), *args, "--deliver", "letter1=roomd")
    assert rc == 2, err
    assert err.startswith(
        f"--deliver:1:1: no room 'roomd' with a door on floor {small} (rooma, roomb)"
    ), err
    assert not (tmp_path / "sweeps").exists()


def test_an_error_on_one_of_several_floors_names_it():
    from ddp.errors import InputError
    from ddp.sweep.cases import _on_floor

    exc = InputError("--fault", "door_closed: no such door 'doorzz'")
    named = _on_floor(exc, "b.toml", 2)
    assert str(named) == "--fault:1:1: door_closed: no such door 'doorzz' (on floor b.toml)"
    assert _on_floor(exc, "b.toml", 1) is exc  # one floor: it is the floor
    located = InputError("b.toml", "bad key", 4, 1)
    assert _on_floor(located, "b.toml", 2) is located  # already in that file
