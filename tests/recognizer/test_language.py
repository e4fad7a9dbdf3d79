"""The chronicle language: what parses, what it means, and every error at FILE:LINE:COL."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from ddp.cli import main
from ddp.errors import InputError
from ddp.recognizer import load_chronicles, parse_text

ROOT = Path(__file__).resolve().parents[2]

GOOD = """\
# a comment
signal default hi=0.8 lo=0.2 min=0.3s tol=0.05
signal TimeOut hi=0.7 min_hi=250ms

chronicle InRoom
  points t0 < t1 < t
  [t0, t1] hi(InCorridor)   # trailing comment
  [t1, t]  fall(InCorridor), rise(GoThruDoor)
  [t0, t]  lo(TimeOut)
  within t - t0 <= 60s
  trigger rise(GoThruDoor)
  fact Inside at t1
end
"""


def test_good_file_means_what_it_says():
    (c,) = parse_text(GOOD, "g.chr")
    assert c.points == ("t0", "t1", "t")
    assert [(g.start, g.end, [str(i) for i in g.items]) for g in c.gestalts] == [
        ("t0", "t1", ["hi(InCorridor)"]),
        ("t1", "t", ["fall(InCorridor)", "rise(GoThruDoor)"]),
        ("t0", "t", ["lo(TimeOut)"]),
    ]
    assert (c.bounds[0].start, c.bounds[0].end, c.bounds[0].seconds) == ("t0", "t", 60.0)
    assert (c.fact, c.dated_at, str(c.trigger)) == ("Inside", "t1", "rise(GoThruDoor)")
    timeout = c.tick_params("TimeOut", 0.025)
    assert (timeout.hi, timeout.lo, timeout.min_hi, timeout.min_lo) == (0.7, 0.2, 10, 12)
    assert c.tick_params("InCorridor", 0.025).min_hi == 12
    assert c.max_min_duration(0.025) == 12


def test_defaults_fact_and_durations():
    (c,) = parse_text("chronicle C\n points a < b\n [a, b] hi(S)\nend\n")
    assert (c.fact, c.dated_at) == ("C", "b")
    p = c.tick_params("S", 0.025)
    assert (p.hi, p.lo, p.min_hi, p.min_lo, p.tol) == (0.8, 0.2, 1, 1, 0.05)


def test_parameterized_extension():
    text = (
        "chronicle R\n points a < b\n [a, b] hi(S)\n holds At(?d) at a\n"
        " holds DoorOf(?d, ?r)\n fact InRoom(?r) at a\nend\n"
    )
    (c,) = parse_text(text)
    assert [(h.predicate, h.args, h.point) for h in c.holds] == [
        ("At", ("?d",), "a"),
        ("DoorOf", ("?d", "?r"), "b"),
    ]
    assert c.fact_args == ("?r",)


def body(*lines: str) -> str:
    return "chronicle C\n" + "".join(f"  {line}\n" for line in lines) + "end\n"


# (text, line, col, words in the message)
BAD = {
    "unexpected_token": (body("points a b"), 2, 12, "expected '<'"),
    "undeclared_point": (body("points a < b", "[a, c] hi(S)"), 3, 7, "undeclared point 'c'"),
    "backwards": (body("points a < b", "[b, a] hi(S)"), 3, 4, "goes backwards"),
    "same_point": (body("points a < b", "[a, a] hi(S)"), 3, 4, "goes backwards"),
    "missing_points": (body("[a, b] hi(S)"), 1, 11, "no 'points'"),
    "two_points": (body("points a < b", "points a < b", "[a, b] hi(S)"), 3, 3, "second 'points'"),
    "unknown_key": ("signal default hi=0.8 foo=1\n", 1, 23, "unknown key 'foo'"),
    "bad_duration": ("signal default min=3q\n", 1, 20, "bad duration '3q'"),
    "duration_without_unit": (
        body("points a < b", "[a, b] hi(S)", "within b - a <= 60"),
        4,
        19,
        "bad duration",
    ),
    "unbound_variable": (
        body("points a < b", "[a, b] hi(S)", "fact F(?r) at b"),
        4,
        3,
        "'?r' is not bound",
    ),
    "unknown_activation": (
        body("points a < b", "[a, b] up(S)"),
        3,
        10,
        "unknown qualitative activation 'up'",
    ),
    "unclosed": (body("points a < b", "[a, b] hi(S"), 3, 14, "expected ')'"),
    "bad_character": (body("points a < b", "[a, b] hi(S) $"), 3, 16, "unexpected character '$'"),
    "no_end": ("chronicle C\n  points a < b\n  [a, b] hi(S)\n", 3, 15, "expected"),
    "one_point": (body("points a", "[a, a] hi(S)"), 2, 11, "expected '<'"),
    "bad_thresholds": (
        "signal S hi=0.2 lo=0.5\nchronicle C\n points a < b\n [a,b] hi(S)\nend\n",
        1,
        1,
        "lo < hi",
    ),
    "upper_bound_zero": (
        body("points a < b", "[a, b] hi(S)", "within b - a <= 0s"),
        4,
        19,
        "can never hold",
    ),
    "lower_above_upper": (
        body("points a < b", "[a, b] hi(S)", "within 5s <= b - a <= 2s"),
        4,
        10,
        "the lower bound is above the upper one",
    ),
    "within_backwards": (
        body("points a < b", "[a, b] hi(S)", "within a - b <= 1s"),
        4,
        10,
        "backwards",
    ),
    "trigger_not_in_chronicle": (
        body("points a < b", "[a, b] hi(S)", "trigger rise(S)"),
        4,
        3,
        "trigger",
    ),
    "duplicate_in_file": (body("points a < b", "[a, b] hi(S)") * 2, 5, 11, "already defined"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_errors_at_line_and_column(tmp_path, name, capsys):
    text, line, col, words = BAD[name]
    path = tmp_path / f"{name}.chr"
    path.write_text(text)
    with pytest.raises(InputError) as info:
        load_chronicles([path])
    assert (info.value.line, info.value.col) == (line, col), str(info.value)
    assert words in info.value.message
    # the same through `ddp check`: exit 2, FILE:LINE:COL: message, no traceback
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:{line}:{col}: ") and "Traceback" not in err


def test_duplicate_names_across_files(tmp_path):
    a, b = tmp_path / "a.chr", tmp_path / "b.chr"
    for p in (a, b):
        p.write_text(body("points a < b", "[a, b] hi(S)"))
    with pytest.raises(InputError, match=r"already defined at .*a\.chr:1") as info:
        load_chronicles([a, b])
    assert info.value.path == b


def test_check_accepts_the_project_chronicles(capsys):
    files = [str(p) for p in sorted((ROOT / "chronicles").glob("*.chr"))]
    assert main(["check", *files]) == 0
    assert capsys.readouterr().out.count(": ok") == len(files)


def test_check_unknown_kind_exits_2(tmp_path, capsys):
    path = tmp_path / "thing.xyz"
    path.write_text("x")
    assert main(["check", str(path)]) == 2
    assert "unknown file kind" in capsys.readouterr().err


def test_check_through_a_real_process(tmp_path):
    path = tmp_path / "bad.chr"
    path.write_text(body("points a < b", "[a, c] hi(S)"))
    proc = subprocess.run(
        [sys.executable, "-m", "ddp", "check", str(path)], capture_output=True, text=True
    )
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"{path}:3:7: undeclared point 'c'; declared: a, b"


def test_a_file_without_a_chronicle_is_an_error(tmp_path):
    from ddp.errors import InputError
    from ddp.recognizer.language import load_chronicles

    empty = tmp_path / "empty.chr"
    empty.write_text("# nothing yet\nsignal default hi=0.8\n")
    with pytest.raises(InputError) as info:
        load_chronicles([empty])
    assert str(info.value).startswith(f"{empty}:1:1: no chronicle in this file")


def test_the_parser_cache_is_only_kept_where_others_cannot_write(tmp_path, monkeypatch):
    import os
    import tempfile

    from ddp.recognizer.language import _parser_cache

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    folder = tmp_path / f"ddp-cache-{os.getuid()}"
    assert _parser_cache() == str(folder / "chronicle-grammar.lark-cache")
    assert folder.stat().st_mode & 0o077 == 0
    folder.chmod(0o777)  # writable by others: lark would unpickle what they put there
    assert _parser_cache() is False
    folder.rmdir()
    other = tmp_path / "elsewhere"
    other.mkdir(mode=0o700)
    folder.symlink_to(other)  # a link, whoever made it
    assert _parser_cache() is False
