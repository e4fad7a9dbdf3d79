"""The summary's recall, precision and latency against counts made by hand: on a
constructed case with the answer worked out on paper, and on real runs counted here
from truth.parquet and facts.jsonl with plain loops."""

from __future__ import annotations

import json

import polars as pl
import pytest

from ddp.sweep import Source, score_fact, sweep
from tests.sweep.conftest import OFFICE

DT = 0.5


def _truth(regions: list[str]) -> pl.DataFrame:
    return pl.DataFrame({"time": [k * DT for k in range(len(regions))], "region": regions})


# 0.0-1.5 corridor | 2.0-4.5 rooma (3 s) | 5.0-5.5 corridor (1 s) | 6.0-6.5 roomb (1 s)
# | 7.0-9.5 corridor (3 s)
CONSTRUCTED = _truth(
    ["corridor"] * 4 + ["rooma"] * 6 + ["corridor"] * 2 + ["roomb"] * 2 + ["corridor"] * 6
)
EVENTS = [
    {"event": "recognized", "fact": "InRoom(rooma)", "time": 3.0},  # in rooma: found, 1.0 s
    {"event": "accepted", "fact": "InRoom(rooma)", "time": 3.0},
    {"event": "recognized", "fact": "InRoom(roomb)", "time": 6.5},  # true, but no visit
    {"event": "recognized", "fact": "InRoom(rooma)", "time": 8.0},  # false: corridor
    {"event": "recognized", "fact": "InCorridor", "time": 7.5},  # found, 0.5 s after entry
    {"event": "asserted", "fact": "InCorridor", "time": 0.0},  # the start is no entry
    {"event": "rejected", "fact": "InRoom(roomb)", "time": 6.0},  # not taken on: ignored
]


@pytest.mark.parametrize(
    ("fact", "source", "expected"),
    [
        # visits, found, recs, correct, recall, precision, mean latency
        ("InRoom", Source.CHRONICLE, (1, 1, 3, 2, 1.0, 2 / 3, 1.0)),
        ("InRoom", Source.BELIEF, (1, 1, 1, 1, 1.0, 1.0, 1.0)),
        ("InCorridor", Source.CHRONICLE, (1, 1, 1, 1, 1.0, 1.0, 0.5)),
        ("InCorridor", Source.BELIEF, (1, 0, 1, 1, 0.0, 1.0, None)),
    ],
)
def test_constructed_case(fact, source, expected):
    s = score_fact(CONSTRUCTED, EVENTS, fact, source)
    got = (s.visits, s.found, s.recs, s.correct, s.recall, s.precision, s.latency_mean_s)
    assert got == pytest.approx(expected)


def test_recognition_one_tick_after_the_exit_still_counts():
    events = [{"event": "recognized", "fact": "InRoom(rooma)", "time": 5.0}]
    s = score_fact(CONSTRUCTED, events, "InRoom", Source.CHRONICLE)
    assert (s.found, s.correct, s.latencies_s) == (1, 0, (3.0,))
    late = [{"event": "recognized", "fact": "InRoom(rooma)", "time": 5.5}]
    assert score_fact(CONSTRUCTED, late, "InRoom", Source.CHRONICLE).found == 0


def _hand_count(run_dir, fact: str, names: set[str]) -> tuple[int, int, int, int, list[float]]:
    """Visits, found, takings-on, true takings-on, latencies: counted with plain loops."""
    rows = pl.read_parquet(run_dir / "truth.parquet").select("time", "region").rows()
    dt = rows[1][0] - rows[0][0]

    def place(region: str) -> str | None:
        if fact == "InRoom":
            return None if region == "corridor" else region
        return "corridor" if region == "corridor" else None

    stays = []  # (place, first index, last index)
    for k, (_, region) in enumerate(rows):
        p = place(region)
        if stays and stays[-1][0] == p and stays[-1][2] == k - 1:
            stays[-1] = (p, stays[-1][1], k)
        else:
            stays.append((p, k, k))
    visits = [
        (p, rows[a][0], rows[b][0])
        for p, a, b in stays
        if p is not None and a > 0 and (b - a + 1) * dt >= 1.5 - 1e-9
    ]
    recs = []
    for line in (run_dir / "facts.jsonl").read_text().splitlines():
        e = json.loads(line)
        if e["event"] in names and (e["fact"] == fact or e["fact"].startswith(fact + "(")):
            arg = e["fact"][len(fact) + 1 : -1] if "(" in e["fact"] else None
            recs.append((arg, e["time"]))
    correct = 0
    for arg, t in recs:
        p = place(rows[min(round(t / dt), len(rows) - 1)][1])
        correct += p is not None and (arg is None or arg == p)
    found, latencies = 0, []
    for p, t0, t1 in visits:
        hits = [t for arg, t in recs if (arg is None or arg == p) and t0 <= t <= t1 + dt]
        if hits:
            found += 1
            latencies.append(min(hits) - t0)
    return len(visits), found, len(recs), correct, latencies


def test_summary_agrees_with_a_hand_count(pool_sweep, tmp_path):
    """Example 1 (InRoom, no argument) and an office errand (InRoom(room), InCorridor,
    recognized and believed), every column against the hand count."""
    office = sweep(OFFICE, seeds=[0], seconds=90.0, workers=1, out=tmp_path / "office")
    checked = 0
    for result in (pool_sweep, office):
        frame = result.frame()
        for row in frame.iter_rows(named=True):
            run_dir = result.out / row["run"]
            for prefix, fact, names in (
                ("InRoom", "InRoom", {"recognized"}),
                ("InRoom_believed", "InRoom", {"accepted", "asserted"}),
                ("InCorridor", "InCorridor", {"recognized"}),
                ("InCorridor_believed", "InCorridor", {"accepted", "asserted"}),
            ):
                if f"{prefix}_visits" not in frame.columns:
                    continue
                visits, found, recs, correct, lat = _hand_count(run_dir, fact, names)
                assert row[f"{prefix}_visits"] == visits, (row["run"], prefix)
                assert row[f"{prefix}_found"] == found, (row["run"], prefix)
                assert row[f"{prefix}_recs"] == recs, (row["run"], prefix)
                assert row[f"{prefix}_correct"] == correct, (row["run"], prefix)
                assert row[f"{prefix}_recall"] == (
                    pytest.approx(found / visits) if visits else None
                )
                assert row[f"{prefix}_precision"] == (
                    pytest.approx(correct / recs) if recs else None
                )
                assert row[f"{prefix}_latency_s"] == (
                    pytest.approx(sum(lat) / len(lat)) if lat else None
                )
                checked += visits + recs
    assert checked >= 20  # real visits and recognitions were compared
    assert office.frame()["InCorridor_believed_visits"].to_list() == [1]
