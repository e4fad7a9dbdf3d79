"""Hostile activation logs against ``ddp qa`` and ``ddp plot`` (and so ``ddp.logio``):
each is answered with exit 2 and ``FILE:LINE:COL: message``, never a traceback, a hang
or a bug report. The expected rows and columns are counted off the files made here."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import polars as pl
import pytest

from ddp.cli import main


def log_frame(n: int = 40, **columns) -> pl.DataFrame:
    data = {"time": np.arange(n) * 0.025, "a": np.linspace(0.0, 1.0, n)}
    data.update(columns)
    return pl.DataFrame(data)


def bad_input(args: list[str], capsys) -> str:
    rc = main(args)
    out, err = capsys.readouterr()
    assert rc == 2, (out, err)
    assert err.count("\n") == 1 and "Traceback" not in err and "internal error" not in err
    return err


def test_a_fifo_named_log_csv_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "log.csv"
    os.mkfifo(fifo)
    # in a child with a generous bound: reading the FIFO would block forever
    proc = subprocess.run(
        [sys.executable, "-m", "ddp.cli", "qa", str(fifo)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2
    assert proc.stderr == f"{fifo}:1:1: not a regular file (a FIFO): a log is a file\n"


@pytest.mark.parametrize(
    ("column", "shown"),
    [
        (pl.Series(["x"] * 40).cast(pl.Categorical), "Categorical"),
        (pl.Series([[0.5]] * 40), "List(Float64)"),
        (pl.Series([{"v": 0.5}] * 40), "Struct"),
        (pl.Series([True] * 40), "Boolean"),
    ],
    ids=["categorical", "list", "struct", "boolean"],
)
def test_columns_that_are_not_numbers_are_located(tmp_path, capsys, column, shown):
    path = tmp_path / "log.parquet"
    log_frame(b=column).write_parquet(path)
    err = bad_input(["qa", str(path)], capsys)
    assert err.startswith(f"{path}:1:3: column 'b' is not numeric ({shown}")


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf")])
@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_non_finite_times_are_located_at_their_row(tmp_path, capsys, value, suffix):
    frame = log_frame()
    time = frame.get_column("time").to_numpy().copy()
    time[7] = value
    path = tmp_path / f"log{suffix}"
    frame.with_columns(pl.Series("time", time)).write_parquet(path) if suffix == ".parquet" else (
        frame.with_columns(pl.Series("time", time)).write_csv(path)
    )
    err = bad_input(["qa", str(path)], capsys)
    assert err.startswith(f"{path}:8:1: non-finite value {value} in column 'time'"), err


def test_a_wide_csv_is_validated_and_its_bad_cell_located(tmp_path, capsys):
    """20,000 columns (the issue's case took 93 s; benchmarks/wide_logs.py times it)."""
    n = 20_000
    header = "time," + ",".join(f"s{i}" for i in range(n))
    rows = [f"{r * 0.025}," + ",".join(["0.5"] * n) for r in range(3)]
    rows[2] = rows[2][: rows[2].rindex(",")] + ",oops"
    path = tmp_path / "wide.csv"
    path.write_text("\n".join([header, *rows]) + "\n")
    err = bad_input(["qa", "--json", str(path)], capsys)
    assert err.startswith(f"{path}:3:{n + 1}: column 's{n - 1}' is not numeric (String) ('oops')")


def test_a_byte_flipped_parquet_is_bad_input_never_a_bug(tmp_path, capsys):
    good = tmp_path / "good.parquet"
    log_frame(200).write_parquet(good)
    data = good.read_bytes()
    rng = np.random.default_rng(7)
    codes = set()
    for index in rng.choice(len(data), size=25, replace=False):
        flipped = bytearray(data)
        flipped[int(index)] ^= 0xFF
        path = tmp_path / "flipped.parquet"
        path.write_bytes(bytes(flipped))
        rc = main(["qa", "--json", str(path)])
        err = capsys.readouterr().err
        assert rc in (0, 2) and "Traceback" not in err and "internal error" not in err, err
        if rc == 2:
            assert err.startswith(f"{path}:")
        codes.add(rc)
    assert 2 in codes  # some flips are caught by the reader or the validation


def test_a_reader_panic_is_located_bad_input(tmp_path, monkeypatch, capsys):
    """pyo3's PanicException derives from BaseException; read_log turns it into exit 2."""
    from polars.exceptions import PanicException

    def panics(*args, **kwargs):
        raise PanicException("called `Option::unwrap()` on a `None` value")

    monkeypatch.setattr(pl, "read_parquet", panics)
    path = tmp_path / "log.parquet"
    path.write_bytes(b"PAR1" + b"\0" * 12 + b"PAR1")
    err = bad_input(["qa", str(path)], capsys)
    assert err == (
        f"{path}:1:1: cannot read parquet log (corrupt?): "
        "called `Option::unwrap()` on a `None` value\n"
    )


# -- ddp plot ------------------------------------------------------------------------------


def test_plot_of_a_log_with_only_time_is_exit_2(tmp_path, capsys):
    path = tmp_path / "log.parquet"
    pl.DataFrame({"time": np.arange(10) * 0.025}).write_parquet(path)
    err = bad_input(["plot", str(path)], capsys)
    assert err == f"{path}:1:1: nothing to plot: the log has no signal, only 'time'\n"
    assert not (tmp_path / "log.png").exists()


def test_plot_names_are_text_not_mathtext(tmp_path, capsys):
    path = tmp_path / "log.parquet"
    log_frame(**{"$\\frac$": np.zeros(40), "x_$^": np.ones(40)}).write_parquet(path)
    assert main(["plot", str(path)]) == 0
    assert capsys.readouterr().out == f"{tmp_path / 'log.png'}: 3 signals, 0 occurrences\n"
    assert (tmp_path / "log.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_of_2000_signals_draws_a_bounded_number_and_says_so(tmp_path, capsys):
    from ddp.cli.plot import MAX_PANELS

    path = tmp_path / "log.parquet"
    log_frame(20, **{f"s{i}": np.zeros(20) for i in range(1999)}).write_parquet(path)
    assert main(["plot", str(path), "--out", str(tmp_path / "p.svg")]) == 0
    out = capsys.readouterr().out
    assert out == (
        f"{tmp_path / 'p.svg'}: {MAX_PANELS} of 2000 signals (at most {MAX_PANELS} panels; "
        "choose them with --signal), 0 occurrences\n"
    )
    svg = (tmp_path / "p.svg").read_text()
    assert ">s38<" not in svg or svg.count('<g id="axes_') == MAX_PANELS
    assert svg.count('<g id="axes_') == MAX_PANELS


def test_plot_signals_chosen_by_name(tmp_path, capsys):
    path = tmp_path / "log.parquet"
    log_frame(b=np.ones(40)).write_parquet(path)
    assert main(["plot", str(path), "--signal", "b", "--out", str(tmp_path / "p.svg")]) == 0
    assert "1 of 2 signals" in capsys.readouterr().out
    assert Path(tmp_path / "p.svg").read_text().count('<g id="axes_') == 1
    err = bad_input(["plot", str(path), "--signal", "nosuch"], capsys)
    assert err == f"{path}:1:1: --signal 'nosuch': the log has no such column\n"
