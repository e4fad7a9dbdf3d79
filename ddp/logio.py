"""Activation logs in and out: Parquet, Arrow IPC (file or stream) and CSV, validated.

A log is a ``time`` column (seconds, strictly increasing, uniform period) plus one
Float64 column per signal. Every check is vectorized over the whole table (linear in
its size, however wide); a problem raises :class:`~ddp.errors.InputError` naming the
file, the 1-based data row and the column. Only regular files are read (a FIFO named
``log.csv`` would block), and a reader's panic on a corrupt file (pyo3's
``PanicException``, no ``Exception``) is bad input too.
"""

from __future__ import annotations

import stat
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ddp.errors import InputError

if TYPE_CHECKING:
    import polars as pl
    import pyarrow as pa

IPC_SUFFIXES = (".arrow", ".arrows", ".ipc", ".feather")
SUFFIXES = (".parquet", ".csv", *IPC_SUFFIXES)
UNIFORM_RTOL = 1e-6


@dataclass(frozen=True)
class ActivationLog:
    """A validated activation log: ``time`` plus one Float64 column per signal."""

    frame: pl.DataFrame
    dt_s: float
    path: Path | None = None

    @property
    def signals(self) -> list[str]:
        """Column names except ``time``, in file order."""
        return [c for c in self.frame.columns if c != "time"]

    @property
    def n_ticks(self) -> int:
        return self.frame.height

    def values(self, signal: str) -> np.ndarray:
        """The signal's values as a float64 array (one per tick)."""
        return self.frame.get_column(signal).to_numpy().astype(np.float64, copy=False)


def read_log(path: str | Path) -> ActivationLog:
    """Read and validate a log by suffix (``.parquet``, ``.arrow``/``.arrows``/``.ipc``/``.feather``, ``.csv``)."""
    path = Path(path)
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        raise InputError(path, "no such file") from None
    except OSError as exc:
        raise InputError(path, f"cannot read: {exc.strerror or exc}") from None
    if not stat.S_ISREG(mode):
        raise InputError(path, f"not a regular file (a {_file_kind(mode)}): a log is a file")
    suffix = path.suffix.lower()
    if path.stat().st_size == 0:
        raise InputError(path, "empty file: no header, no data")
    if suffix not in SUFFIXES:
        raise InputError(
            path, f"unknown log format '{suffix}' (expected one of {', '.join(SUFFIXES)})"
        )
    import polars as pl
    from polars.exceptions import PanicException

    errors: tuple[type[Exception], ...] = (pl.exceptions.PolarsError, OSError, UnicodeDecodeError)
    if suffix in IPC_SUFFIXES:  # read through pyarrow (imported only then: start-up)
        import pyarrow as pa

        errors += (pa.ArrowException,)
    try:
        frame = _read_frame(path, suffix)
    except errors as exc:
        # a corrupt or foreign file (what the readers raise for it): bad input
        raise InputError(path, f"cannot read {suffix[1:]} log: {_first_line(exc)}") from None
    except PanicException as exc:  # the Rust reader gave up on a corrupt file
        raise InputError(
            path, f"cannot read {suffix[1:]} log (corrupt?): {_first_line(exc)}"
        ) from None
    return validate_frame(frame, path)


def _file_kind(mode: int) -> str:
    for test, kind in (
        (stat.S_ISDIR, "directory"),
        (stat.S_ISFIFO, "FIFO"),
        (stat.S_ISSOCK, "socket"),
        (stat.S_ISCHR, "character device"),
        (stat.S_ISBLK, "block device"),
    ):
        if test(mode):
            return kind
    return "special file"


def _shown(name: str) -> str:
    """A column name for a one-line message: control characters escaped (``'\\r'``)."""
    if name.isprintable():
        return name
    return name.encode("unicode_escape").decode("ascii")


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return text[0][:300] if text else type(exc).__name__


def _read_frame(path: Path, suffix: str) -> pl.DataFrame:
    import polars as pl

    if suffix == ".parquet":
        return pl.read_parquet(path)
    if suffix == ".csv":
        return pl.read_csv(path, infer_schema_length=None)
    return _read_ipc(path)


def _read_ipc(path: Path) -> pl.DataFrame:
    """An Arrow IPC file or stream; a stream cut short is read up to its last full batch."""
    import polars as pl
    import pyarrow as pa
    import pyarrow.ipc as ipc

    try:
        return pl.from_arrow(ipc.open_file(path).read_all())
    except pa.ArrowInvalid:
        pass
    return pl.from_arrow(read_stream(path))


def read_stream(path: str | Path) -> pa.Table:
    """Every complete batch of an Arrow IPC stream, even one cut short by a crash.

    This is how a run's logs survive a crash: the recorder appends batches as it goes,
    and whatever was flushed before the crash reads back here.
    """
    import pyarrow as pa
    import pyarrow.ipc as ipc

    batches = []
    with pa.OSFile(str(path), "rb") as source:
        try:
            reader = ipc.open_stream(source)
        except pa.ArrowInvalid as exc:
            raise InputError(path, f"not an Arrow IPC file or stream: {exc}") from None
        schema = reader.schema
        while True:
            try:
                batches.append(reader.read_next_batch())
            except StopIteration:
                break
            except (pa.ArrowInvalid, OSError):  # truncated: keep the complete batches
                break
    return pa.Table.from_batches(batches, schema=schema)


def validate_frame(frame: pl.DataFrame, path: str | Path | None = None) -> ActivationLog:
    """Check a table against the log contract and return it as an :class:`ActivationLog`."""
    import polars as pl

    if "time" not in frame.columns:
        raise InputError(path, "missing 'time' column", 1, 1)
    if frame.height == 0:
        raise InputError(path, "empty log: no data rows", 1, 1)
    index = {col: i for i, col in enumerate(frame.columns, start=1)}
    texts = []
    for col, dtype in frame.schema.items():
        if dtype.is_numeric():
            continue
        if dtype == pl.String:
            texts.append(col)
        elif dtype == pl.Null:
            name = _shown(col)
            raise InputError(path, f"missing value in column '{name}'", 1, index[col], name)
        else:  # categorical, list, struct, boolean, dates: not an activation
            name = _shown(col)
            raise InputError(path, f"column '{name}' is not numeric ({dtype})", 1, index[col], name)
    if texts:
        # CSV text that is all numbers ("nan" and "inf" included) is taken as the numbers,
        # so that a non-finite value is reported at its own row below: one pass for all
        numbers = frame.select(pl.col(texts).cast(pl.Float64, strict=False))
        bad = frame.select(
            (pl.col(c).is_not_null() & pl.col(c).cast(pl.Float64, strict=False).is_null())
            for c in texts
        )
        bad_any = bad.select(pl.all().any()).row(0)
        if any(bad_any):
            col = texts[bad_any.index(True)]
            row = int(np.flatnonzero(bad.get_column(col).to_numpy())[0]) + 1
            value = f" ({frame.get_column(col)[row - 1]!r})"
            name = _shown(col)
            raise InputError(
                path, f"column '{name}' is not numeric (String){value}", row, index[col], name
            )
        frame = frame.with_columns(numbers)
    frame = frame.select(pl.all().cast(pl.Float64))
    nulls = frame.null_count().row(0)
    values = frame.to_numpy()  # rows x columns, nulls as NaN
    bad = ~np.isfinite(values)
    bad_columns = np.flatnonzero(bad.any(axis=0))
    if bad_columns.size:
        j = int(bad_columns[0])
        col = frame.columns[j]
        name = _shown(col)
        if nulls[j]:
            row = int(np.flatnonzero(frame.get_column(col).is_null().to_numpy())[0])
            raise InputError(path, f"missing value in column '{name}'", row + 1, j + 1, name)
        row = int(np.flatnonzero(bad[:, j])[0])
        raise InputError(
            path, f"non-finite value {values[row, j]} in column '{name}'", row + 1, j + 1, name
        )
    time = frame.get_column("time").to_numpy()
    time_col = frame.columns.index("time") + 1
    steps = np.diff(time)
    if steps.size:
        back = steps <= 0
        if back.any():
            row = int(np.flatnonzero(back)[0]) + 1
            raise InputError(
                path, f"time not strictly increasing at {time[row]}", row + 1, time_col, "time"
            )
        typical = float(np.median(steps))
        off = np.abs(steps - typical) > UNIFORM_RTOL * typical
        if off.any():
            row = int(np.flatnonzero(off)[0]) + 1
            raise InputError(
                path,
                f"time not uniform: step {steps[row - 1]:.9g} s, expected {typical:.9g} s",
                row + 1,
                time_col,
                "time",
            )
        dt_s = float(f"{(time[-1] - time[0]) / (time.size - 1):.12g}")
    else:
        dt_s = 1.0
    return ActivationLog(frame, dt_s, Path(path) if path is not None else None)


def as_log(log: ActivationLog | pl.DataFrame) -> ActivationLog:
    """Accept a validated log or a bare polars table (validated here)."""
    return log if isinstance(log, ActivationLog) else validate_frame(log)


def write_log(frame: pl.DataFrame, path: str | Path) -> None:
    """Write a log by suffix: ``.parquet`` (default), Arrow IPC file (``.arrow``/``.ipc``/``.feather``), stream (``.arrows``) or ``.csv``."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".csv":
        frame.write_csv(path)
    elif suffix == ".arrows":
        import pyarrow.ipc as ipc

        table = frame.to_arrow()
        with ipc.new_stream(str(path), table.schema) as writer:
            writer.write_table(table)
    elif suffix in IPC_SUFFIXES:
        frame.write_ipc(path)
    else:
        frame.write_parquet(path)
