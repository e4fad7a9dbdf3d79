"""``ddp check`` on arenas, scenario files and influence matrices."""

from pathlib import Path

from ddp.cli import main

ROOT = Path(__file__).resolve().parents[2]
ARENA = ROOT / "examples" / "example1" / "arena.toml"


def test_good_files_pass(capsys):
    rc = main(["check", str(ARENA), str(ROOT / "examples" / "example1" / "scenario.toml")])
    out = capsys.readouterr().out
    assert rc == 0 and out.count(": ok (") == 2


def test_malformed_arena_fails_at_its_line(tmp_path, capsys):
    bad = tmp_path / "arena.toml"
    bad.write_text(ARENA.read_text().replace("radius = 0.15", "radius = -1"))
    line = bad.read_text().splitlines().index("radius = -1") + 1
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{bad}:{line}:1: ") and "radius" in err


def test_robot_inside_a_wall_fails(tmp_path, capsys):
    bad = tmp_path / "arena.toml"
    bad.write_text(ARENA.read_text().replace("at = [0.75, 0.5]", "at = [2.2, 5.0]"))
    assert main(["check", str(bad)]) == 2
    assert "inside a wall or obstacle" in capsys.readouterr().err


def test_influence_matrix_with_unknown_behavior(tmp_path, capsys):
    bad = tmp_path / "influence.txt"
    bad.write_text("behavior  go-in-rm\nCloseToDoor  5\n  Wandr  -2\n")
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{bad}:3:3: ") and "unknown behavior 'Wandr'" in err


def test_influence_matrix_checked_against_the_domain_next_to_it(tmp_path, capsys):
    (tmp_path / "domain.pddl").write_text(
        "(define (domain d) (:action go-in-rm :parameters (?r) :effect (and)))"
    )
    good = tmp_path / "influence.txt"
    good.write_text("behavior  GO-IN-RM  fly\nCloseToDoor  5  0\n")
    assert main(["check", str(good)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{good}:1:") and "unknown operator 'fly'" in err
