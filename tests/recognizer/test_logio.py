"""Activation logs: every format in, every malformed table rejected at its row and column."""

from __future__ import annotations

import numpy as np
import polars as pl
import pyarrow as pa
import pyarrow.ipc as ipc
import pytest

from ddp.cli import main
from ddp.errors import InputError
from ddp.logio import read_log, write_log


def frame(n: int = 50) -> pl.DataFrame:
    t = np.arange(n) * 0.025
    return pl.DataFrame({"time": t, "A": np.linspace(0, 1, n), "B": np.linspace(1, 0, n)})


@pytest.mark.parametrize("suffix", [".parquet", ".csv", ".arrow", ".arrows", ".feather"])
def test_round_trip(tmp_path, suffix):
    path = tmp_path / f"log{suffix}"
    write_log(frame(), path)
    log = read_log(path)
    assert log.signals == ["A", "B"]
    assert log.dt_s == pytest.approx(0.025)
    np.testing.assert_allclose(log.values("A"), np.linspace(0, 1, 50))


def test_truncated_stream_reads_complete_batches(tmp_path):
    path = tmp_path / "log.arrows"
    table = frame(30).to_arrow()
    with ipc.new_stream(str(path), table.schema) as writer:
        for i in range(3):
            writer.write_table(table.slice(10 * i, 10))
    data = path.read_bytes()
    path.write_bytes(data[: len(data) - 40])  # cut into the last batch
    log = read_log(path)
    assert log.n_ticks == 20
    assert log.values("A")[-1] == pytest.approx(np.linspace(0, 1, 30)[19])


def csv(tmp_path, text: str):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    return path


BAD = {
    "no_time": ("t,A\n0,1\n0.1,1\n", 1, "missing 'time'"),
    "backwards": ("time,A\n0,1\n0.1,1\n0.05,1\n", 3, "not strictly increasing"),
    "uneven": ("time,A\n0,1\n0.1,1\n0.2,1\n0.35,1\n", 4, "not uniform"),
    "nan": ("time,A\n0,1\n0.1,NaN\n0.2,1\n", 2, "non-finite"),
    "inf": ("time,A\n0,1\n0.1,1\n0.2,inf\n", 3, "non-finite"),
    "nan_lowercase_only": ("time,A\n0,0.5\n0.1,nan\n", 2, "non-finite"),
    "text": ("time,A\n0,1\n0.1,high\n", 2, "not numeric"),
    "empty": ("time,A\n", 1, "empty log"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_logs_name_file_row_and_column(tmp_path, name):
    text, row, words = BAD[name]
    path = csv(tmp_path, text)
    with pytest.raises(InputError) as info:
        read_log(path)
    err = info.value
    assert err.line == row and words in err.message
    assert str(err).startswith(f"{path}:{row}:")


def test_bad_log_through_the_cli_exits_2_without_traceback(tmp_path, capsys):
    path = csv(tmp_path, BAD["nan"][0])
    assert main(["qa", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:2:2:" in err and "Traceback" not in err and "'A'" in err


def test_polars_frame_accepted_and_checked():
    from ddp.logio import validate_frame

    with pytest.raises(InputError):
        validate_frame(frame().with_columns(pl.lit("x").alias("C")))
    assert validate_frame(frame()).n_ticks == 50


def test_unknown_suffix(tmp_path):
    path = tmp_path / "log.xlsx"
    path.write_text("x")
    with pytest.raises(InputError, match="unknown log format"):
        read_log(path)


def test_unreadable_parquet(tmp_path):
    path = tmp_path / "log.parquet"
    path.write_bytes(b"not parquet at all")
    with pytest.raises(InputError, match="cannot read"):
        read_log(path)


def test_arrow_file_not_a_stream(tmp_path):
    path = tmp_path / "log.arrow"
    with pa.OSFile(str(path), "wb") as sink, ipc.new_file(sink, frame().to_arrow().schema) as w:
        w.write_table(frame().to_arrow())
    assert read_log(path).n_ticks == 50
