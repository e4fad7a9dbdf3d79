"""Office errands on generated floors the behaviors were not tuned on (floors 300+), with
real physics, clingo and Fast Downward; judged by ground truth, not by the robot."""

from __future__ import annotations

import io
import json
from pathlib import Path

import polars as pl
import pytest

from ddp.cli import main
from ddp.domains.office.floors import FloorSpec, floor_toml
from ddp.scenario import succeeded

OFFICE = Path(__file__).resolve().parents[2] / "examples" / "office"
CASES = [  # (floor, errand, seed): rooms on both sides, corridors 1.9-2.8 m
    (FloorSpec(3, 2, 2.8, pillars=1, seed=300), ("letter1=roomd", "letter2=roomb"), 0),
    (FloorSpec(3, 2, 2.8, pillars=1, seed=300), ("letter1=rooma", "letter2=roome"), 1),
    (FloorSpec(2, 2, 1.9, seed=301), ("letter1=roomc", "letter2=roomb", "letter3=rooma"), 0),
    (FloorSpec(2, 3, 2.3, pillars=2, seed=302), ("letter1=roome", "letter2=roomb"), 2),
]

pytestmark = pytest.mark.scenario


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = []
    for k, (spec, deliveries, seed) in enumerate(CASES):
        folder = tmp_path_factory.mktemp(f"office{k}")
        floor = folder / "floor.toml"
        floor.write_text(floor_toml(spec))
        args = ["run", str(OFFICE), "--arena", str(floor), "--seed", str(seed)]
        args += ["--out", str(folder / "run"), "--quiet", "--no-plots"]
        for d in deliveries:
            args += ["--deliver", d]
        rc = main(args)
        out.append((rc, folder / "run", deliveries))
    return out


def _delivered_by_facts(run_dir: Path) -> dict[str, float]:
    """When the belief base first held Delivered(letter), from facts.jsonl alone."""
    when = {}
    for line in (run_dir / "facts.jsonl").read_text().splitlines():
        e = json.loads(line)
        if e["event"] in ("asserted", "accepted") and e["fact"].startswith("Delivered("):
            when.setdefault(e["fact"][len("Delivered(") : -1], e["time"])
    return when


def test_no_delivery_is_claimed_outside_its_room(runs):
    for _, run_dir, deliveries in runs:
        truth = pl.read_parquet(run_dir / "truth.parquet")
        wanted = dict(d.split("=") for d in deliveries)
        for letter, t in _delivered_by_facts(run_dir).items():
            row = truth.filter(pl.col("time") <= t + 1e-9).tail(1)
            assert row["region"][0] == wanted[letter], (run_dir, letter, t)


def test_the_exit_status_and_run_json_say_what_happened(runs):
    for rc, run_dir, deliveries in runs:
        summary = json.loads((run_dir / "run.json").read_text())["summary"]
        letters = summary["letters"]
        assert set(letters) == {d.split("=")[0] for d in deliveries}
        claimed = _delivered_by_facts(run_dir)
        assert {k for k, v in letters.items() if v["delivered"]} == set(claimed)
        assert summary["false_claims"] == []
        for entry in letters.values():
            assert entry["delivered"] or entry["why"]  # every miss has its reason
        assert rc == (0 if succeeded(summary) else 1)
        assert rc == (0 if len(claimed) == len(deliveries) else 1)


def test_most_errands_are_done(runs):
    done = sum(rc == 0 for rc, _, _ in runs)
    assert done >= len(runs) - 1, [(rc, str(d)) for rc, d, _ in runs]


def test_the_tools_read_the_runs_and_replay_finds_what_the_run_recognized(
    runs, capsys, monkeypatch
):
    # a run's own directory is input to replay (with its belief facts) and to the shell;
    # offline replay finds every InRoom the live run recognized, at the same tick
    chronicle = str(OFFICE.parents[1] / "chronicles" / "inroom_at.chr")
    for _, run_dir, _ in runs:
        live = set()
        for line in (run_dir / "facts.jsonl").read_text().splitlines():
            e = json.loads(line)
            if e["event"] == "recognized" and e["chronicle"] == "InRoomAt":
                live.add((e["fact"], e["tick"]))
        assert live, run_dir  # every errand enters a room through its door at least once
        assert main(["replay", str(run_dir), "-c", chronicle, "--json"]) == 0
        replayed = {
            (
                json.loads(x)["fact"]["name"]
                + "("
                + ", ".join(json.loads(x)["fact"]["args"])
                + ")",
                json.loads(x)["tick"],
            )
            for x in capsys.readouterr().out.splitlines()
        }
        assert live <= replayed, (run_dir, live - replayed)
        monkeypatch.setattr("sys.stdin", io.StringIO("?- InRoom(X).\n"))
        assert main(["shell", str(run_dir)]) == 0
        assert capsys.readouterr().err == ""


def test_a_room_the_floor_does_not_have_is_an_error_at_the_option(tmp_path, capsys):
    floor = tmp_path / "floor.toml"
    floor.write_text(floor_toml(FloorSpec(2, 1, seed=9)))
    out = tmp_path / "run"
    args = ["run", str(OFFICE), "--arena", str(floor), "--out", str(out)]
    rc = main([*args, "--deliver", "letter1=roomz"])
    err = capsys.readouterr().err
    assert rc == 2 and err.startswith("--deliver:1:1: ") and "no room 'roomz'" in err
    assert "Traceback" not in err and not out.exists()  # nothing written for bad input
