"""Recording a run as it goes: rows kept as plain values, flushed to Arrow IPC streams.

Every ``flush_every`` ticks (and on close) a record batch is appended to
``activations.arrows`` and ``truth.arrows``; a crash therefore loses at most the ticks
since the last flush, and an interrupted run (Ctrl-C) loses none. A clean close converts
both streams to Parquet (``activations.parquet``, ``truth.parquet``) and removes them;
a stream is removed only once its Parquet file is complete (written to a temporary name,
then renamed), so a failed conversion (a full disk) keeps the stream.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.ipc as ipc
import pyarrow.parquet as pq

from ddp.logio import read_stream
from ddp.sim.world import Pose, Truth

__all__ = ["Recorder", "read_stream"]


class _Stream:
    def __init__(self, path: Path, schema: pa.Schema) -> None:
        self.path = path
        self.sink = pa.OSFile(str(path), "wb")
        self.writer = ipc.new_stream(self.sink, schema)

    def write(self, batch: pa.RecordBatch) -> None:
        self.writer.write_batch(batch)
        self.sink.flush()

    def close(self) -> None:
        self.writer.close()
        self.sink.close()


class Recorder:
    """Activations (+ optional extra channels) and ground truth, one row per tick."""

    def __init__(
        self,
        run_dir: str | Path,
        signals: Sequence[str],
        regions: Sequence[str],
        flush_every: int = 400,
        robot: str | None = None,
    ) -> None:
        """``robot`` names one robot of a team: its files are ``activations-<robot>.*``
        and ``truth-<robot>.*``."""
        self.run_dir = Path(run_dir)
        self.suffix = f"-{robot}" if robot else ""
        self.run_dir.mkdir(parents=True, exist_ok=True)
        self.signals = list(signals)
        self.regions = np.array(list(dict.fromkeys(["corridor", *regions])), dtype=object)
        self._region_code = {name: i for i, name in enumerate(self.regions)}
        self.flush_every = flush_every
        # this block's rows as plain values (a few list appends a tick; arrays at a flush)
        self._t: list[float] = []
        self._act: list[list[float]] = []
        self._truth: list[tuple[float, ...]] = []  # x, y, theta, odometry, estimate
        self._region: list[int] = []
        self._contact: list[bool] = []
        self.rows = 0
        act_schema = pa.schema([("time", pa.float64())] + [(s, pa.float64()) for s in self.signals])
        truth_schema = pa.schema(
            [
                ("time", pa.float64()),
                ("x", pa.float64()),
                ("y", pa.float64()),
                ("theta", pa.float64()),
                ("region", pa.string()),
                ("contact", pa.bool_()),
                ("odom_x", pa.float64()),
                ("odom_y", pa.float64()),
                ("odom_theta", pa.float64()),
                ("est_x", pa.float64()),
                ("est_y", pa.float64()),
                ("est_theta", pa.float64()),
            ]
        )
        self.act_path = self.run_dir / f"activations{self.suffix}.arrows"
        self.truth_path = self.run_dir / f"truth{self.suffix}.arrows"
        self._act_stream = _Stream(self.act_path, act_schema)
        self._truth_stream = _Stream(self.truth_path, truth_schema)
        self._act_schema = act_schema
        self._truth_schema = truth_schema
        self.closed = False

    def record(
        self,
        time_s: float,
        activations: np.ndarray,
        truth: Truth,
        odom: Pose,
        estimate: Sequence[float] | None = None,
        extra: Sequence[float] | None = None,
    ) -> None:
        """One tick; ``estimate`` is the robot's pose estimate (the odometry if None);
        ``extra``: the values of the signals after the activations (e.g. team variables)."""
        act = activations.tolist() if isinstance(activations, np.ndarray) else list(activations)
        if extra is not None:
            act += extra
        if len(act) != len(self.signals):  # refused now: the block's good rows stay savable
            raise ValueError(
                f"a row of {len(act)} values for {len(self.signals)} signals "
                f"({', '.join(self.signals)})"
            )
        est = odom if estimate is None else estimate
        self._t.append(time_s)
        self._act.append(act)
        self._truth.append(
            (truth.x, truth.y, truth.theta, odom[0], odom[1], odom[2], est[0], est[1], est[2])
        )
        code = self._region_code.get(truth.region)
        if code is None:
            code = self._region_code[truth.region] = len(self.regions)
            self.regions = np.append(self.regions, truth.region)
        self._region.append(code)
        self._contact.append(truth.contact)
        if len(self._t) == self.flush_every:
            self.flush()

    def flush(self) -> None:
        k = len(self._t)
        if k == 0 or self.closed:
            return
        t = pa.array(np.array(self._t, dtype=float))
        act = np.array(self._act, dtype=float).reshape(k, len(self.signals))
        cols = [t] + [pa.array(act[:, j]) for j in range(len(self.signals))]
        self._act_stream.write(pa.RecordBatch.from_arrays(cols, schema=self._act_schema))
        tr = np.array(self._truth, dtype=float)
        tcols = [
            t,
            pa.array(tr[:, 0]),
            pa.array(tr[:, 1]),
            pa.array(tr[:, 2]),
            pa.array(self.regions[self._region].tolist(), type=pa.string()),
            pa.array(np.array(self._contact, dtype=bool)),
            *(pa.array(tr[:, j]) for j in range(3, 9)),
        ]
        self._truth_stream.write(pa.RecordBatch.from_arrays(tcols, schema=self._truth_schema))
        self.rows += k
        self._t, self._act, self._truth, self._region, self._contact = [], [], [], [], []

    def close(self, to_parquet: bool = True) -> None:
        """Flush, close the streams and (by default) convert them to Parquet.

        Each step is tried even if one before it failed (an OSError of a full disk, say);
        the first error is raised at the end, and a stream whose Parquet file could not be
        written stays on disk with every batch flushed before the error.
        """
        if self.closed:
            return
        first: BaseException | None = None
        try:
            self.flush()
        except BaseException as exc:  # re-raised below
            first = exc
        self.closed = True
        for stream in (self._act_stream, self._truth_stream):
            try:
                stream.close()
            except BaseException as exc:
                first = first or exc
        if to_parquet and first is None:
            for stream_path, name in ((self.act_path, "activations"), (self.truth_path, "truth")):
                target = self.run_dir / f"{name}{self.suffix}.parquet"
                partial = target.with_name(f".{target.name}.partial")
                try:
                    pq.write_table(read_stream(stream_path), partial)
                    os.replace(partial, target)
                    stream_path.unlink()
                except BaseException as exc:
                    with contextlib.suppress(OSError):
                        partial.unlink()
                    first = first or exc
        if first is not None:
            raise first
