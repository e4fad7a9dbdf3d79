"""Two robots on one floor (examples/two_robots): both errands done, never touching, by
ground truth; team variables recorded as they reached each robot; a robot yields at a
door the other claims. Real physics, clingo and Fast Downward."""

from __future__ import annotations

import io
import json
import math
from pathlib import Path

import numpy as np
import polars as pl
import pytest

from ddp.cli import main
from ddp.errors import InputError
from ddp.scenario import ScenarioRun, succeeded
from ddp.sim.robot import RobotSpec

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "two_robots"
SEEDS = (0, 1, 2, 3, 4)
SPEC = RobotSpec()
DELAY_TICKS = 4  # examples/two_robots: delay_s = 0.1 at 40 Hz

pytestmark = pytest.mark.scenario


def corners(x: np.ndarray, y: np.ndarray, th: np.ndarray) -> np.ndarray:
    """T x 4 x 2 corners of the robot's rectangle at each tick."""
    hl, hw = SPEC.length_m / 2, SPEC.width_m / 2
    local = np.array([[-hl, -hw], [hl, -hw], [hl, hw], [-hl, hw]])
    c, s = np.cos(th)[:, None], np.sin(th)[:, None]
    return np.stack(
        [
            x[:, None] + c * local[:, 0] - s * local[:, 1],
            y[:, None] + s * local[:, 0] + c * local[:, 1],
        ],
        axis=-1,
    )


def separation(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per tick, the largest gap between two rectangles along their edge normals
    (separating axes): > 0 apart, <= 0 touching or overlapping."""
    gaps = []
    for poly in (a, b):
        for k in range(4):
            edge = poly[:, (k + 1) % 4] - poly[:, k]
            n = np.stack([-edge[:, 1], edge[:, 0]], axis=-1)
            n /= np.linalg.norm(n, axis=-1, keepdims=True)
            pa = np.einsum("tij,tj->ti", a, n)
            pb = np.einsum("tij,tj->ti", b, n)
            gaps.append(np.maximum(pb.min(1) - pa.max(1), pa.min(1) - pb.max(1)))
    return np.max(gaps, axis=0)


def gaps(run_dir: Path) -> np.ndarray:
    """Per tick, the gap between r1's and r2's rectangles by ground truth."""
    a, b = truth(run_dir, "r1"), truth(run_dir, "r2")
    n = min(a.height, b.height)
    return separation(
        corners(a["x"].to_numpy()[:n], a["y"].to_numpy()[:n], a["theta"].to_numpy()[:n]),
        corners(b["x"].to_numpy()[:n], b["y"].to_numpy()[:n], b["theta"].to_numpy()[:n]),
    )


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = {}
    for seed in SEEDS:
        run_dir = tmp_path_factory.mktemp(f"team{seed}") / "run"
        rc = main(["run", str(EXAMPLE), "--seed", str(seed), "--out", str(run_dir), "--quiet"])
        out[seed] = (rc, run_dir)
    return out


def truth(run_dir: Path, robot: str) -> pl.DataFrame:
    return pl.read_parquet(run_dir / f"truth-{robot}.parquet")


@pytest.mark.parametrize("seed", SEEDS)
def test_both_errands_are_done_in_the_right_rooms(runs, seed):
    rc, run_dir = runs[seed]
    meta = json.loads((run_dir / "run.json").read_text())
    assert rc == 0 and succeeded(meta["summary"]), meta["summary"]["stop_reason"]
    for robot, summary in meta["summary"]["robots"].items():
        t = truth(run_dir, robot)
        for letter, entry in summary["letters"].items():
            assert entry["delivered"], (robot, letter, entry)
            # by ground truth, independently of the run's own check: where the robot was
            # when the delivery was believed
            k = int(np.searchsorted(t["time"].to_numpy(), entry["time_s"] - 1e-9))
            assert t["region"][k] == entry["to"], (robot, letter)
        # done, it cleared the doorway into the room it delivered to last, and stayed
        last = max(summary["letters"].values(), key=lambda e: e["time_s"])
        assert t["region"][-1] == last["to"], robot


@pytest.mark.parametrize("seed", SEEDS)
def test_the_robots_never_touch(runs, seed):
    _, run_dir = runs[seed]
    gap = gaps(run_dir)
    t = truth(run_dir, "r1")["time"]
    assert gap.min() > 0.01, f"closest {gap.min():.3f} m at t={t[int(gap.argmin())]}"
    assert json.loads((run_dir / "run.json").read_text())["summary"]["robot_contacts"] == 0


def test_team_variables_are_recorded_as_they_reached_the_other_robot(runs):
    _, run_dir = runs[0]
    r1 = pl.read_parquet(run_dir / "activations-r1.parquet")
    r2 = pl.read_parquet(run_dir / "activations-r2.parquet")
    sent = r1["DoorClaim"].to_numpy()
    got = r2["r1_DoorClaim"].to_numpy()
    assert sent.max() == 1.0  # r1 claimed doors
    n = min(len(sent), len(got))
    # a message sent at tick k arrives at tick k + delay; lost ones leave older values
    exact = got[DELAY_TICKS:n] == sent[: n - DELAY_TICKS]
    assert exact.mean() > 0.97
    assert (got[:DELAY_TICKS] == 0).all()
    # r2's own exports are in its file too, and its Yield behavior
    assert {"DoorClaim", "DoorX", "DoorY", "Yield"} <= set(r2.columns)


def test_tools_take_one_robot_of_a_team_run(runs):
    _, run_dir = runs[0]
    one = ScenarioRun.load(run_dir, robot="r2")
    meta = json.loads((run_dir / "run.json").read_text())
    assert one.summary == meta["summary"]["robots"]["r2"]
    assert [r["fact"] for r in one.recognized("InRoom")] == meta["summary"]["robots"]["r2"][
        "recognized"
    ]
    with pytest.raises(InputError, match="several robots"):
        ScenarioRun.load(run_dir)
    assert (run_dir / "trajectory.png").is_file() and (run_dir / "activations-r1.png").is_file()


DOORWAY = """
[scenario]
name = "doorway"
seconds = 25

[arena]
file = "floor.toml"

[[robots]]
name = "r1"
start = "doorway"

[[robots]]
name = "r2"
start = "approach"

[team]
delay_s = 0.1
"""


def test_a_robot_waits_while_the_other_claims_the_door(tmp_path):
    floor = (EXAMPLE / "floor.toml").read_text()
    # r1 stands in doorb (jambs at x = 0, y 7.992-9.156), facing into roomb; r2 comes up
    # the corridor along the west wall towards it
    floor += '\n[[starts]]\nname = "doorway"\nat = [0.0, 8.574]\nheading_deg = 180\n'
    floor += '\n[[starts]]\nname = "approach"\nat = [0.75, 6.3]\nheading_deg = 90\n'
    (tmp_path / "floor.toml").write_text(floor)
    (tmp_path / "scenario.toml").write_text(DOORWAY)
    assert main(
        ["run", str(tmp_path), "--out", str(tmp_path / "run"), "--quiet", "--no-plots"]
    ) in (0, 1)
    run_dir = tmp_path / "run"
    r1 = pl.read_parquet(run_dir / "activations-r1.parquet")
    r2 = pl.read_parquet(run_dir / "activations-r2.parquet")
    t2 = truth(run_dir, "r2")
    claim = r1["DoorClaim"].to_numpy()
    yielding = r2["Yield"].to_numpy() > 0.5
    assert claim[1] == 1.0  # r1 in the doorway claims it from the first tick
    assert yielding[:40].any()  # r2 yields within a second
    # while r2 yields fully it stands: under 5 cm over the wait, once it has braked
    x, y = t2["x"].to_numpy(), t2["y"].to_numpy()
    full = np.flatnonzero(r2["Yield"].to_numpy() > 0.9)
    assert len(full) > 40  # a wait of more than a second
    moved = math.hypot(x[full[-1]] - x[full[0] + 10], y[full[-1]] - y[full[0] + 10])
    assert moved < 0.05, moved
    # and r2 goes on once r1's claim has ended (as r2 received it)
    got = r2["r1_DoorClaim"].to_numpy() > 0.5
    begun = int(np.argmax(got))
    assert got[begun] and not got[begun:].all(), "r1 never left the doorway"
    ended = begun + int(np.argmin(got[begun:]))
    assert not yielding[ended + 60 : ended + 400].any()
    assert r2["FollowLeftWall"].to_numpy()[ended : ended + 400].max() > 0.9


TEAM = """[scenario]
name = "t"

[arena]
file = "floor.toml"

[[robots]]
name = "r1"
start = "default"

[[robots]]
name = "r2"
start = "north"
"""


@pytest.mark.parametrize(
    ("edit", "line", "message"),
    [
        (('name = "r2"', 'name = "R2"'), 12, "robot name 'R2'"),
        (('name = "r2"', 'name = "r1"'), 12, "two robots named 'r1'"),
        (('start = "north"', 'start = "default"'), 13, "two robots start at 'default'"),
        (('start = "north"', 'start = "attic"'), 13, "no start pose named 'attic'"),
        (('start = "north"', 'start = "north"\nspeed = 2'), 14, "unknown key 'speed'"),
        (('start = "north"', 'start = "north"\nerrand = 3'), 14, "'errand' must be a table"),
        (('start = "north"', 'start = "north"\n\n[team]\nloss = 1.5'), 16, "'loss'"),
        (('start = "north"', 'start = "north"\n\n[team]\ndelay_s = -1'), 16, "'delay_s'"),
        (
            ('start = "north"', 'start = "north"\nfaults = { door_closed = "doorb" }'),
            14,
            "[faults] changes the world all robots share",
        ),
        (('start = "north"\n', ""), 11, "robot 'r2' needs 'start'"),
        (('file = "floor.toml"', 'file = "floor.toml"\nstart = "north"'), 6, "names its start"),
        (('[[robots]]\nname = "r2"', '[[robotz]]\nname = "r2"'), 11, "unknown section [robotz]"),
        (
            ('start = "north"', 'start = "north"\nerrand = { deliver = ["x=roomb"] }\n\n[errand]'),
            16,
            "[errand] and the robots' own 'errand'",
        ),
    ],
)
def test_bad_robots_are_located_errors(tmp_path, capsys, edit, line, message):
    (tmp_path / "floor.toml").write_text((EXAMPLE / "floor.toml").read_text())
    (tmp_path / "scenario.toml").write_text(TEAM.replace(*edit))
    assert main(["check", str(tmp_path / "scenario.toml")]) == 2
    err = capsys.readouterr().err
    assert f"scenario.toml:{line}:" in err and message in err, err


def check_errands(tmp_path, r1: list[str] | None, r2: list[str] | None) -> None:
    """``ddp check`` of TEAM with these errands (None: none) and the office's planning;
    exit 2 asserted (the error is on stderr)."""
    (tmp_path / "floor.toml").write_text((EXAMPLE / "floor.toml").read_text())
    text = TEAM
    for start, errand in (("default", r1), ("north", r2)):
        if errand is not None:
            line = f"errand = {{ deliver = {json.dumps(errand)} }}"
            text = text.replace(f'start = "{start}"', f'start = "{start}"\n{line}')
    office = EXAMPLE.parents[1] / "domains" / "pddl" / "office"
    text += (
        f'\n[deliberation]\ndomain = "{office}/domain.pddl"\ninfluence = "{office}/influence.txt"\n'
    )
    (tmp_path / "scenario.toml").write_text(text)
    assert main(["check", str(tmp_path / "scenario.toml")]) == 2


def test_a_robot_errand_error_points_at_its_entry(tmp_path, capsys):
    check_errands(tmp_path, ["y=roomb"], ["x=attic"])
    err = capsys.readouterr().err
    assert "scenario.toml:15:1: no room 'attic'" in err, err


def test_a_letter_given_to_two_robots_is_an_error_at_the_second(tmp_path, capsys):
    check_errands(tmp_path, ["a=roomb"], ["b=roomc", "a=roomd"])
    err = capsys.readouterr().err
    assert "scenario.toml:15:1: letter 'a' is in the errands of r1 and r2" in err, err
    assert "Traceback" not in err


def test_a_robot_without_an_errand_is_told_at_its_entry(tmp_path, capsys):
    check_errands(tmp_path, None, ["x=roomb"])
    err = capsys.readouterr().err
    assert "scenario.toml:7:1: robot 'r1': " in err and "deliver" in err, err


def test_a_sweep_of_a_team_judges_every_robot(tmp_path, capsys):
    out = tmp_path / "sweep"
    assert main(["sweep", str(EXAMPLE), "--seeds", "0", "--out", str(out), "--workers", "1"]) == 0
    (record,) = [json.loads(line) for line in (out / "records.jsonl").read_text().splitlines()]
    meta = json.loads((out / "seed0" / "run.json").read_text())
    robots = meta["summary"]["robots"]
    assert record["succeeded"] and record["goal"] == "reached"
    assert record["robot_contacts"] == 0 == meta["summary"]["robot_contacts"]
    assert record["letters"] == sum(len(r["letters"]) for r in robots.values()) == 4
    assert record["delivered"] == 4
    inroom = next(f for f in record["facts"] if f["fact"] == "InRoom" and f["source"] == "belief")
    assert inroom["correct"] == inroom["recs"] > 0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--deliver", "letter1=roomb"], "--deliver:1:1: with several robots"),
        (["--start", "north"], "--start:1:1: with several robots"),
        (["--shell"], "--shell and --shell-at take one robot"),
    ],
)
def test_single_robot_options_are_refused_for_a_team_and_nothing_is_written(
    tmp_path, capsys, args, message
):
    out = tmp_path / "run"
    assert main(["run", str(EXAMPLE), "--out", str(out), "--quiet", *args]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_run_scenario_gives_a_team_run(tmp_path):
    from ddp.scenario import TeamRun, run_scenario

    run = run_scenario(EXAMPLE, seed=0, out=tmp_path / "run", seconds=20.0)
    assert isinstance(run, TeamRun)
    assert set(run.robots) == {"r1", "r2"} and run.robot_contacts == 0
    assert run.robots["r1"].truth.height == run.robots["r2"].truth.height == 20 * 40 + 1


CHRONICLE = EXAMPLE.parents[1] / "chronicles" / "inroom_at.chr"


@pytest.mark.parametrize("robot", ["r1", "r2"])
def test_replay_and_shell_take_one_robot(runs, capsys, monkeypatch, robot):
    _, run_dir = runs[1]
    live = json.loads((run_dir / "run.json").read_text())["summary"]["robots"][robot]
    capsys.readouterr()
    assert main(["replay", str(run_dir), "--robot", robot, "-c", str(CHRONICLE), "--json"]) == 0
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    found = [
        o["fact"]["name"] + "(" + ", ".join(o["fact"]["args"]) + ")" for o in lines if "fact" in o
    ]
    assert found == live["recognized"]  # the same InRoom as the live run, from its own facts
    monkeypatch.setattr("sys.stdin", io.StringIO("?- Delivered(L).\n"))
    assert main(["shell", str(run_dir), "--robot", robot]) == 0
    out = capsys.readouterr().out
    assert all(letter in out for letter in live["delivered"]), out


def test_tools_without_a_robot_name_the_robots(runs, capsys):
    _, run_dir = runs[1]
    for args in (
        ["replay", str(run_dir), "-c", str(CHRONICLE)],
        ["shell", str(run_dir)],
        ["plot", str(run_dir)],
    ):
        capsys.readouterr()
        assert main(args) == 2
        assert "several robots (r1, r2): choose one with --robot" in capsys.readouterr().err
    assert main(["replay", str(run_dir), "--robot", "r7", "-c", str(CHRONICLE)]) == 2
    assert "no robot 'r7'" in capsys.readouterr().err


SAME_ROOM_STARTS = """
[[starts]]
name = "south2"
at = [1.65, 0.6]
heading_deg = 90
"""


@pytest.mark.parametrize("seed", [2, 3])
def test_two_robots_sent_to_the_same_room_take_turns(tmp_path, seed):
    """One behind the other to roomb: the first delivers and moves on out of the doorway,
    the second waits while the first passes, then enters; they never touch."""
    (tmp_path / "floor.toml").write_text((EXAMPLE / "floor.toml").read_text() + SAME_ROOM_STARTS)
    text = (EXAMPLE / "scenario.toml").read_text().replace("../../", f"{EXAMPLE.parents[1]}/")
    text = text.replace('["letter1=roome", "letter2=roomc"]', '["letter1=roomb"]')
    text = text.replace('["letter3=roomb", "letter4=roomf"]', '["letter2=roomb"]')
    text = text.replace('start = "north"', 'start = "south2"')
    (tmp_path / "scenario.toml").write_text(text)
    rc = main(
        [
            "run",
            str(tmp_path),
            "--seed",
            str(seed),
            "--out",
            str(tmp_path / "run"),
            "--quiet",
            "--no-plots",
        ]
    )
    meta = json.loads((tmp_path / "run" / "run.json").read_text())
    assert rc == 0, meta["summary"]["stop_reason"]
    assert gaps(tmp_path / "run").min() > 0.01
    for robot in ("r1", "r2"):
        assert truth(tmp_path / "run", robot)["region"][-1] == "roomb"


def test_a_robot_that_yields_on_its_errand_stands(runs):
    """With the deliberation on, an operator still stimulates a driving behavior; the
    wait must hold the robot all the same (at most a creep of a few cm/s)."""
    waits = 0
    for _, run_dir in runs.values():
        for robot in ("r1", "r2"):
            act = pl.read_parquet(run_dir / f"activations-{robot}.parquet")
            t = truth(run_dir, robot)
            speed = np.hypot(np.diff(t["x"].to_numpy()), np.diff(t["y"].to_numpy())) * 40
            # a wait at a door (once its errand is over, a robot yields too, and clears
            # the doorway it delivered through: ClearDoor)
            full = (act["Yield"].to_numpy()[1:] > 0.9) & (act["ClearDoor"].to_numpy()[1:] < 0.1)
            # from half a second into each wait (the robot brakes from 0.35 m/s first)
            settled = full & np.concatenate([np.zeros(20, bool), full[:-20]])
            if settled.sum() >= 40:
                waits += 1
                assert speed[settled].mean() < 0.06, (run_dir, robot, speed[settled].mean())
    assert waits >= 1


def test_plot_never_overwrites_a_run_picture_and_uses_the_run_facts(runs, capsys, tmp_path):
    _, run_dir = runs[0]
    before = (run_dir / "activations-r2.png").read_bytes()
    assert main(["plot", str(run_dir), "--robot", "r2", "-c", str(CHRONICLE)]) == 2
    assert "exists" in capsys.readouterr().err
    assert (run_dir / "activations-r2.png").read_bytes() == before
    out = tmp_path / "r2.png"
    assert (
        main(["plot", str(run_dir), "--robot", "r2", "-c", str(CHRONICLE), "--out", str(out)]) == 0
    )
    live = json.loads((run_dir / "run.json").read_text())["summary"]["robots"]["r2"]
    assert f"{len(live['recognized'])} occurrences" in capsys.readouterr().out
    assert out.is_file()


def test_check_takes_a_scenario_folder(capsys, tmp_path):
    assert main(["check", str(EXAMPLE)]) == 0
    assert "scenario 'two_robots'" in capsys.readouterr().out
    assert main(["check", str(tmp_path)]) == 2
    assert "a folder without scenario.toml" in capsys.readouterr().err


def test_a_run_cut_by_time_is_completed_while_a_robot_done_is_stopped(tmp_path):
    out = tmp_path / "run"
    assert (
        main(
            [
                "run",
                str(EXAMPLE),
                "--seed",
                "0",
                "--seconds",
                "150",
                "--out",
                str(out),
                "--quiet",
                "--no-plots",
            ]
        )
        == 1
    )
    meta = json.loads((out / "run.json").read_text())
    robots = meta["summary"]["robots"]
    assert meta["status"] == "completed" and meta["seconds"] == pytest.approx(150.0)
    done = [r for r, s in robots.items() if s["goal_status"] == "reached"]
    assert done and all(
        robots[r]["status"] == "stopped" and robots[r]["time_s"] < 150 for r in done
    )
    assert any(
        s["goal_status"] != "reached" and s["status"] == "completed" for s in robots.values()
    )
