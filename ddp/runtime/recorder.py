"""Recording a run as it goes: preallocated numpy buffers flushed to Arrow IPC streams.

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
        n = flush_every
        self._t = np.empty(n)
        self._act = np.empty((n, len(self.signals)))
        self._truth = np.empty((n, 9))  # x, y, theta, odometry x, y, theta, estimate x, y, theta
        self._region = np.empty(n, dtype=np.int32)
        self._contact = np.empty(n, dtype=bool)
        self._k = 0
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
        k = self._k
        self._t[k] = time_s
        if extra is None:
            self._act[k] = activations
        else:
            n = len(activations)
            self._act[k, :n] = activations
            self._act[k, n:] = extra
        est = odom if estimate is None else estimate
        self._truth[k] = (
            truth.x,
            truth.y,
            truth.theta,
            odom[0],
            odom[1],
            odom[2],
            est[0],
            est[1],
            est[2],
        )
        code = self._region_code.get(truth.region)
        if code is None:
            code = self._region_code[truth.region] = len(self.regions)
            self.regions = np.append(self.regions, truth.region)
        self._region[k] = code
        self._contact[k] = truth.contact
        self._k = k + 1
        if self._k == self.flush_every:
            self.flush()

    def flush(self) -> None:
        k = self._k
        if k == 0 or self.closed:
            return
        t = pa.array(self._t[:k].copy())
        cols = [t] + [pa.array(self._act[:k, j].copy()) for j in range(len(self.signals))]
        self._act_stream.write(pa.RecordBatch.from_arrays(cols, schema=self._act_schema))
        tr = self._truth[:k]
        tcols = [
            t,
            pa.array(tr[:, 0].copy()),
            pa.array(tr[:, 1].copy()),
            pa.array(tr[:, 2].copy()),
            pa.array(self.regions[self._region[:k]].tolist(), type=pa.string()),
            pa.array(self._contact[:k].copy()),
            pa.array(tr[:, 3].copy()),
            pa.array(tr[:, 4].copy()),
            pa.array(tr[:, 5].copy()),
            pa.array(tr[:, 6].copy()),
            pa.array(tr[:, 7].copy()),
            pa.array(tr[:, 8].copy()),
        ]
        self._truth_stream.write(pa.RecordBatch.from_arrays(tcols, schema=self._truth_schema))
        self.rows += k
        self._k = 0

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
