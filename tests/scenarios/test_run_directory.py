"""Run directories are transactions: a run writes into a directory of its own, nothing is
written before the input is valid, an earlier run is never emptied by mistake, two runs
never share a directory, Ctrl-C (however often) and a full disk leave readable records."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import polars as pl
import pytest

from ddp.cli import main
from ddp.logio import read_stream
from ddp.scenario import ScenarioRun, prepare
from ddp.scenario.rundir import LOCK_NAME, claim_named

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "example1"
QUICK = ["--seconds", "1", "--no-plots", "--quiet"]


def run(*args: str) -> int:
    return main(["run", str(EXAMPLE), *QUICK, *args])


def meta(run_dir: Path) -> dict:
    return json.loads((run_dir / "run.json").read_text())


def test_default_run_directories_never_collide(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert run() == 0 and run() == 0 and run("--seed", "1") == 0
    runs = tmp_path / "runs"
    assert sorted(p.name for p in runs.iterdir()) == [
        "example1-seed0",
        "example1-seed0-2",
        "example1-seed1",
    ]
    for d in runs.iterdir():
        assert meta(d)["status"] == "completed"
        assert pl.read_parquet(d / "activations.parquet").height == 41


def test_an_out_that_holds_a_run_is_refused_unless_overwrite(tmp_path, capsys):
    out = tmp_path / "run"
    assert run("--out", str(out)) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    capsys.readouterr()
    assert run("--out", str(out), "--seed", "5") == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{out}:1:1: run directory: holds a run; pass --overwrite")
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert run("--out", str(out), "--seed", "5", "--overwrite") == 0
    assert meta(out)["seed"] == 5 and meta(out)["status"] == "completed"


def test_overwrite_with_bad_input_keeps_the_earlier_run(tmp_path, capsys):
    out = tmp_path / "run"
    assert run("--out", str(out)) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    capsys.readouterr()
    assert run("--out", str(out), "--overwrite", "--start", "nosuch") == 2
    assert "no start pose named 'nosuch'" in capsys.readouterr().err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_overwrite_empties_only_a_run_directory(tmp_path, capsys):
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.tex").write_text("years of work")
    assert run("--out", str(mine), "--overwrite") == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{mine}:1:1: ") and "not a run directory" in err
    assert sorted(os.listdir(mine)) == ["thesis.tex"]
    assert run("--out", str(mine)) == 2
    assert "is not empty (thesis.tex" in capsys.readouterr().err


def test_bad_input_writes_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert run("--start", "nosuch") == 2  # default directory: none is left behind
    assert list(tmp_path.iterdir()) == []
    empty = tmp_path / "empty"
    empty.mkdir()
    assert run("--out", str(empty), "--start", "nosuch") == 2  # an empty one stays empty
    assert list(empty.iterdir()) == []
    assert run("--out", str(empty)) == 0  # and can take a run
    assert meta(empty)["status"] == "completed"


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda d: d / "file", "exists and is not a directory"),
        (lambda d: d / "file" / "below", "a part of the path is a file, not a directory"),
    ],
    ids=["a-file", "below-a-file"],
)
def test_an_out_that_cannot_be_a_directory(tmp_path, capsys, make, message):
    (tmp_path / "file").write_text("keep me")
    out = make(tmp_path)
    assert run("--out", str(out)) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{out}:1:1: run directory: {message}") and "Traceback" not in err
    assert (tmp_path / "file").read_text() == "keep me"


def test_an_empty_out_is_refused(capsys):
    assert run("--out", "") == 2
    assert "'--out': empty path" in capsys.readouterr().err


def test_an_out_without_permission(tmp_path, monkeypatch, capsys):
    """As root a read-only directory is writable: the refusal is injected where mkdir
    fails, as it does for a user without permission."""
    locked = tmp_path / "ro"
    locked.mkdir()
    real_mkdir = Path.mkdir

    def mkdir(self: Path, *args, **kwargs) -> None:
        if locked in self.parents:
            raise PermissionError(errno.EACCES, "Permission denied", str(self))
        real_mkdir(self, *args, **kwargs)

    monkeypatch.setattr(Path, "mkdir", mkdir)
    assert run("--out", str(locked / "run")) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{locked / 'run'}:1:1: run directory: cannot create: Permission denied")


def test_a_locked_directory_is_refused_even_with_overwrite(tmp_path, capsys):
    out = tmp_path / "run"
    holder = claim_named(out)  # another run, writing here
    (out / "facts.jsonl").write_text('{"time": 0.0, "event": "mine"}\n')
    try:
        assert run("--out", str(out), "--overwrite") == 2
        err = capsys.readouterr().err
        assert f"in use by another run (pid {os.getpid()})" in err
        assert (out / "facts.jsonl").read_text() == '{"time": 0.0, "event": "mine"}\n'
    finally:
        holder.release()


def _wait_for(path: Path, timeout_s: float = 120.0) -> None:
    t0 = time.monotonic()
    while not path.exists():
        if time.monotonic() - t0 > timeout_s:
            raise AssertionError(f"{path} did not appear")
        time.sleep(0.05)


def test_two_processes_into_one_out(tmp_path, capsys):
    """A second `ddp run` into the directory a running one writes is refused, and the
    first one's run ends intact."""
    out = tmp_path / "run"
    first = subprocess.Popen(
        [sys.executable, "-m", "ddp", "run", str(EXAMPLE), "--seconds", "3600", "--out", str(out)]
        + ["--no-plots", "--quiet"],
        stderr=subprocess.PIPE,
        cwd=tmp_path,
    )
    try:
        _wait_for(out / "run.json")  # it runs, and says so
        assert meta(out)["status"] == "running"
        for extra in ([], ["--overwrite"]):
            assert run("--out", str(out), *extra) == 2
            assert "in use by another run" in capsys.readouterr().err
    finally:
        first.send_signal(signal.SIGINT)
        _, err = first.communicate(timeout=120)
    assert first.returncode == 130, err.decode()
    done = meta(out)
    assert done["status"] == "interrupted"
    act = pl.read_parquet(out / "activations.parquet")
    assert act.height == done["summary"]["ticks"] + 1


class CtrlC:
    """Presses Ctrl-C twice at one tick (the second while the first is being handled)
    and once more while the run is finishing."""

    def __init__(self, tick: int) -> None:
        self.tick = tick

    def on_tick(self, tick: int, time_s: float, state) -> None:
        if tick == self.tick:
            os.kill(os.getpid(), signal.SIGINT)
            os.kill(os.getpid(), signal.SIGINT)

    def on_finish(self, state) -> None:
        os.kill(os.getpid(), signal.SIGINT)


def test_ctrl_c_pressed_again_and_again_leaves_a_readable_run(tmp_path):
    parts = prepare(EXAMPLE, out=tmp_path / "run", hooks=[CtrlC(tick=100)])
    try:
        result, written = parts.run(30)
    finally:
        parts.release()
    assert result.status == "interrupted" and result.ticks == 100
    assert written["status"] == "interrupted"
    loaded = ScenarioRun.load(tmp_path / "run")
    assert loaded.truth.height == loaded.activations.height == 101
    assert not (tmp_path / "run" / "activations.arrows").exists()


def _inject(monkeypatch, target: object, name: str, err: int, after: int) -> None:
    """``target.name`` raises OSError(err) from its call number ``after + 1`` on."""
    real = getattr(target, name)
    calls = {"n": 0}

    def failing(self, *args, **kwargs):
        calls["n"] += 1
        if calls["n"] > after:
            raise OSError(err, os.strerror(err), str(getattr(self, "path", "")))
        return real(self, *args, **kwargs)

    monkeypatch.setattr(target, name, failing)


def test_a_full_disk_keeps_the_earlier_records(tmp_path, monkeypatch, capsys):
    from ddp.runtime import recorder

    out = tmp_path / "run"
    _inject(monkeypatch, recorder._Stream, "write", errno.ENOSPC, after=2)  # after 1 flush
    rc = main(["run", str(EXAMPLE), "--seconds", "30", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err
    assert err.startswith(f"ddp: cannot write {out / 'activations.arrows'}: No space left")
    assert "(errno 28, ENOSPC)" in err and f"kept in {out}" in err
    assert read_stream(out / "activations.arrows").num_rows == 400  # the first flush
    assert read_stream(out / "truth.arrows").num_rows == 400
    assert meta(out)["status"] == "failed"
    loaded = ScenarioRun.load(out)  # read back from the streams
    assert not loaded.finished and loaded.activations.height == 400


def test_a_file_size_limit_on_the_event_log(tmp_path, monkeypatch, capsys):
    from ddp.runtime.events import EventLog

    out = tmp_path / "run"
    _inject(monkeypatch, EventLog, "write", errno.EFBIG, after=0)
    rc = main(["run", str(EXAMPLE), "--seconds", "40", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err
    assert "File too large (errno 27, EFBIG)" in err
    assert pl.read_parquet(out / "activations.parquet").height > 1  # closed cleanly
    assert meta(out)["status"] == "failed"


def test_the_lock_file_is_the_only_extra(tmp_path):
    out = tmp_path / "run"
    assert run("--out", str(out)) == 0
    names = {p.name for p in out.iterdir()}
    assert names == {LOCK_NAME, "run.json", "facts.jsonl", "activations.parquet", "truth.parquet"}


@pytest.mark.parametrize("extra", [[], ["--overwrite"]], ids=["plain", "overwrite"])
def test_a_run_with_a_users_file_is_never_emptied(tmp_path, capsys, extra):
    out = tmp_path / "run"
    assert run("--out", str(out)) == 0
    (out / "notes.txt").write_text("my notes")
    (out / "figures").mkdir()
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    capsys.readouterr()
    assert run("--out", str(out), "--seed", "5", *extra) == 2
    err = capsys.readouterr().err
    assert err.startswith(
        f"{out}:1:1: run directory: holds a run and files no run writes (figures, notes.txt); "
        "--overwrite removes only the files a run writes"
    )
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before
    assert (out / "figures").is_dir() and meta(out)["seed"] == 0


@pytest.mark.parametrize(
    ("content", "why"),
    [
        ("not json", "its run.json is not a run's"),
        ('{"status": "bogus"}', "its run.json is not a run's"),
        ("[1, 2]", "its run.json is not a run's"),
    ],
)
def test_a_run_json_that_is_not_a_runs_is_no_run(tmp_path, capsys, content, why):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "run.json").write_text(content)
    (out / "facts.jsonl").write_text("my facts\n")
    for extra in ([], ["--overwrite"]):
        assert run("--out", str(out), *extra) == 2
        err = capsys.readouterr().err
        assert err.startswith(
            f"{out}:1:1: run directory: is not a run directory ({why}) and is not empty "
            "(facts.jsonl, run.json); --overwrite removes only the files a run writes"
        )
    assert (out / "run.json").read_text() == content
    assert (out / "facts.jsonl").read_text() == "my facts\n"
    assert sorted(os.listdir(out)) == ["facts.jsonl", "run.json"]  # no lock file left


def test_a_folder_named_like_a_run_file_is_not_one(tmp_path, capsys):
    out = tmp_path / "run"
    assert run("--out", str(out)) == 0
    (out / "trajectory.png").mkdir()
    (out / "trajectory.png" / "mine.png").write_text("mine")
    assert run("--out", str(out), "--overwrite") == 2
    assert "holds a run and files no run writes (trajectory.png)" in capsys.readouterr().err
    assert (out / "trajectory.png" / "mine.png").read_text() == "mine"


def test_overwrite_removes_the_run_files_pictures_and_temporaries(tmp_path):
    out = tmp_path / "run"
    assert run("--out", str(out)) == 0
    for name in ("activations.png", "trajectory.png", "trajectory.gif", "plan.jsonl"):
        (out / name).write_bytes(b"old")
    for name in (".run.json.tmp", ".truth.parquet.partial"):
        (out / name).write_bytes(b"old")
    assert run("--out", str(out), "--seed", "5", "--overwrite") == 0
    assert meta(out)["seed"] == 5
    names = {p.name for p in out.iterdir()}
    assert names == {LOCK_NAME, "run.json", "facts.jsonl", "activations.parquet", "truth.parquet"}


def test_clear_removes_only_run_files(tmp_path):
    from ddp.scenario.rundir import RUN_FILES

    out = tmp_path / "run"
    out.mkdir()
    claim = claim_named(out)
    try:
        for name in RUN_FILES:
            (out / name).write_text("x")
        (out / "late.txt").write_text("appeared after the claim")
        claim.clear()
    finally:
        claim.release()
    assert sorted(os.listdir(out)) == sorted([LOCK_NAME, "late.txt"])
