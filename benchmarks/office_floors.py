"""Office errands on generated floors, judged by ground truth.

    python benchmarks/office_floors.py [--floors 4] [--errands 3] [--seeds 3]
        [--first-floor 100] [--letters 2 3] [--workers 2] [--seconds 600]
        [--verbose] [--keep DIR] [--only FLOOR:SEED]

Floors come from ``ddp.domains.office.floors`` with seeds from ``--first-floor`` on (the
behaviors were tuned on floors 0-9, so the default 100+ are floors never tuned on):
rooms on both sides, door widths 0.9-1.2 m, corridors 1.8-3 m, some with pillars. Each
errand carries 2 or 3 letters to distinct rooms. A delivery counts only when, by ground
truth, the robot was in the destination room when the belief base first held
``Delivered(letter)``; a false claim is a delivery believed anywhere else. Also printed:
the pose error of the robot's estimate (p50, p95, max over all ticks), InRoom recall
(true visits of at least 1.5 s with an ``InRoom(room)`` during the visit), precision
(InRoom(room) taken on while the robot was in that room) and latency (entry to
recognition), and wall time. InRoom is counted twice: as believed (the belief base took
it on, from a chronicle or from localization: what the robot knows) and as recognized by
the chronicles alone (entries through the door approach; an entry by mistake, e.g.
pushed in by an obstacle, has no door approach to recognize).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OFFICE = ROOT / "examples" / "office"
MIN_VISIT_S = 1.5


@dataclass(frozen=True)
class Case:
    floor_seed: int
    left: int
    right: int
    corridor_m: float
    pillars: int
    deliveries: tuple[str, ...]
    seed: int


def make_cases(args: argparse.Namespace) -> list[Case]:
    from ddp.domains.office.floors import FloorSpec, floor_toml  # noqa: F401

    cases = []
    rng = np.random.default_rng(args.first_floor)
    for f in range(args.floors):
        floor_seed = args.first_floor + f
        left, right = int(rng.integers(1, 5)), int(rng.integers(1, 4))
        corridor = float(rng.uniform(1.8, 3.0))
        pillars = int(rng.integers(0, 3))
        rooms = [f"room{chr(ord('a') + k)}" for k in range(left + right)]
        for e in range(args.errands):
            n = int(rng.choice(args.letters))
            n = min(n, len(rooms))
            chosen = rng.choice(len(rooms), size=n, replace=False)
            deliveries = tuple(f"letter{i + 1}={rooms[int(k)]}" for i, k in enumerate(chosen))
            for s in range(args.seeds):
                cases.append(
                    Case(
                        floor_seed,
                        left,
                        right,
                        round(corridor, 2),
                        pillars,
                        deliveries,
                        100 * e + s,
                    )
                )
    return cases


def run_case(case: Case, seconds: float, keep: Path | None = None) -> dict:
    import polars as pl

    from ddp.domains.office.floors import FloorSpec, floor_toml
    from ddp.scenario import load_scenario, prepare

    with tempfile.TemporaryDirectory() as scratch:
        tmp = Path(scratch)
        if keep is not None:  # keep the run (floor, logs, pictures) for a closer look
            tmp = keep / f"floor{case.floor_seed}-seed{case.seed}"
            tmp.mkdir(parents=True, exist_ok=True)
        floor = tmp / "floor.toml"
        spec = FloorSpec(
            case.left, case.right, case.corridor_m, pillars=case.pillars, seed=case.floor_seed
        )
        floor.write_text(floor_toml(spec))
        scenario = load_scenario(OFFICE)
        scenario.arena_file = floor
        scenario.override("errand", "deliver", list(case.deliveries))
        t0 = time.perf_counter()
        parts = prepare(scenario, seed=case.seed, out=tmp / "run")
        result, meta = parts.run(seconds)
        wall = time.perf_counter() - t0
        truth = pl.read_parquet(parts.run_dir / "truth.parquet")
        facts = [json.loads(x) for x in (parts.run_dir / "facts.jsonl").read_text().splitlines()]
    s = meta["summary"]
    letters = s.get("letters", {})
    est = ["est_x", "est_y"] if "est_x" in truth.columns else ["odom_x", "odom_y"]
    err = np.hypot(truth["x"] - truth[est[0]], truth["y"] - truth[est[1]]).to_numpy()
    return {
        "case": case,
        "delivered": len(s.get("delivered", [])),
        "letters": len(letters),
        "false_claims": len(s.get("false_claims", [])),
        "goal": s.get("goal_status"),
        "why": s.get("goal_reason", ""),
        "sim_s": result.time_s,
        "wall_s": wall,
        "pose_err": err,
        **inroom(truth, facts),
    }


def inroom(truth, facts: list[dict]) -> dict:
    """InRoom against the true region (see the module docstring): ``chronicle`` counts the
    chronicles' recognitions, ``belief`` every ``InRoom`` the belief base took on (from a
    chronicle or from localization)."""
    t = truth["time"].to_numpy()
    region = truth["region"].to_numpy()
    dt = float(t[1] - t[0])
    change = np.flatnonzero(region[1:] != region[:-1]) + 1
    starts = np.r_[0, change]
    ends = np.r_[change, len(region)]
    visits = [
        (str(region[a]), t[a], t[b - 1])
        for a, b in zip(starts, ends, strict=True)
        if region[a] != "corridor" and (b - a) * dt >= MIN_VISIT_S
    ]
    out: dict = {"visits": len(visits)}
    events = {"chronicle": ("recognized",), "belief": ("accepted", "asserted")}
    for kind, names in events.items():
        recs = [
            (e["fact"][len("InRoom(") : -1], e["time"])
            for e in facts
            if e["event"] in names and e["fact"].startswith("InRoom(")
        ]
        at = [region[min(int(round(x / dt)), len(t) - 1)] for _, x in recs]
        correct = sum(1 for (room, _), there in zip(recs, at, strict=True) if there == room)
        found, latency = 0, []
        for room, t0, t1 in visits:
            hits = [x for r, x in recs if r == room and t0 <= x <= t1 + dt]
            if hits:
                found += 1
                latency.append(hits[0] - t0)
        out[kind] = {"found": found, "recs": len(recs), "correct": correct, "latency": latency}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--floors", type=int, default=4)
    ap.add_argument("--errands", type=int, default=3)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--first-floor", type=int, default=100)
    ap.add_argument("--letters", type=int, nargs="+", default=[2, 3])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--seconds", type=float, default=600.0)
    ap.add_argument("--verbose", action="store_true", help="one line per run")
    ap.add_argument("--keep", type=Path, help="keep every run under this directory")
    ap.add_argument("--only", help="run only FLOOR:SEED (e.g. 3:100), with --keep to inspect it")
    args = ap.parse_args()
    cases = make_cases(args)
    if args.only:
        floor, seed = (int(v) for v in args.only.split(":"))
        cases = [c for c in cases if (c.floor_seed, c.seed) == (floor, seed)]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        n = len(cases)
        rows = list(pool.map(run_case, cases, [args.seconds] * n, [args.keep] * n))
    wall = time.perf_counter() - t0
    letters = sum(r["letters"] for r in rows)
    delivered = sum(r["delivered"] for r in rows)
    complete = sum(r["delivered"] == r["letters"] for r in rows)
    false = sum(r["false_claims"] for r in rows)
    err = np.concatenate([r["pose_err"] for r in rows])
    visits = sum(r["visits"] for r in rows)
    sim = sum(r["sim_s"] for r in rows)
    run_wall = sum(r["wall_s"] for r in rows)
    if args.verbose:
        for r in rows:
            c = r["case"]
            print(
                f"floor {c.floor_seed} ({c.left}l{c.right}r, {c.corridor_m} m, {c.pillars} pillars) "
                f"seed {c.seed} {' '.join(c.deliveries)}: {r['delivered']}/{r['letters']} "
                f"{r['goal']} at {r['sim_s']:.0f} s; pose err max {r['pose_err'].max():.2f} m"
                + (f"; {r['why']}" if r["goal"] != "reached" else "")
            )
    print(
        f"office errands: {len(rows)} runs on {args.floors} floors (seeds {args.first_floor}+), "
        f"{wall:.1f} s wall with {args.workers} workers"
    )
    print(f"  errands complete:     {complete}/{len(rows)} ({complete / len(rows):.1%})")
    print(f"  letters delivered:    {delivered}/{letters} ({delivered / letters:.1%})")
    print(f"  false claims:         {false}")
    print(
        f"  pose error (m):       p50 {np.percentile(err, 50):.2f}, p95 {np.percentile(err, 95):.2f}, "
        f"max {err.max():.2f}"
    )
    for kind, label in (("belief", "InRoom believed"), ("chronicle", "InRoom by chronicle")):
        found = sum(r[kind]["found"] for r in rows)
        recs = sum(r[kind]["recs"] for r in rows)
        correct = sum(r[kind]["correct"] for r in rows)
        lat = np.array([x for r in rows for x in r[kind]["latency"]])
        print(
            f"  {label + ':':22s}recall {found}/{visits} ({found / visits if visits else float('nan'):.1%}), "
            f"precision {correct}/{recs} ({correct / recs if recs else float('nan'):.1%})"
            + (f", latency mean {lat.mean():.2f} s, max {lat.max():.2f} s" if len(lat) else "")
        )
    print(f"  closed loop:          {sim / run_wall:.0f}x real time ({sim:.0f} s simulated)")


if __name__ == "__main__":
    main()
