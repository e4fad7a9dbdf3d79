"""Belief-update latency with about 1,000 believed facts.

A belief base with the office rules and a vocabulary of 50 rooms, 50 doors and 950
letters (each may lie in two rooms): about 1,000 facts believed, 2,100 atoms declared.
Timed: a recognized hypothesis that supersedes another (InRoom), a localization
assertion with a derived fact (At ⇒ CloseTo) and its retraction, and, separately, the
one-off grounding when an atom outside the vocabulary appears.

    python benchmarks/belief_update.py [--repeat N] [--letters N]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from ddp.beliefbase import BeliefBase, Source

ROOT = Path(__file__).resolve().parents[1]
RULES = ROOT / "domains" / "pddl" / "office" / "beliefs.lp"


def build(rooms: int, letters: int) -> BeliefBase:
    doors = [f"DoorOf(door{i}, room{i})" for i in range(rooms)]
    vocabulary = doors + [f"InRoom(room{i})" for i in range(rooms)]
    vocabulary += [f"At(door{i})" for i in range(rooms)] + ["InCorridor"]
    vocabulary += [
        f"LetterAt(letter{k}, room{j})"
        for k in range(letters)
        for j in (k % rooms, (k + 1) % rooms)
    ]
    base = BeliefBase([RULES], vocabulary)
    seeded = (
        doors + ["InCorridor"] + [f"LetterAt(letter{k}, room{k % rooms})" for k in range(letters)]
    )
    base.seed(seeded, 0.0, Source("domain"))
    return base


def timed(call, repeat: int) -> list[float]:
    out = []
    for i in range(repeat):
        start = time.perf_counter()
        call(i)
        out.append((time.perf_counter() - start) * 1e3)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=300)
    parser.add_argument("--letters", type=int, default=950)
    args = parser.parse_args()
    rooms = 50
    start = time.perf_counter()
    base = build(rooms, args.letters)
    build_ms = (time.perf_counter() - start) * 1e3
    print(
        f"believed facts: {len(base.atoms())}, groundings: {base.groundings}, build {build_ms:.0f} ms"
    )
    chronicle = Source.chronicle("inroom", {"t4": 0.0})
    t = iter(range(1, 10**9))
    rows = {
        "hypothesis InRoom (supersedes)": timed(
            lambda i: base.add_hypothesis(f"InRoom(room{i % rooms})", next(t), chronicle),
            args.repeat,
        ),
        "assert At (+ CloseTo derived)": timed(
            lambda i: base.assert_external(f"At(door{i % rooms})", next(t)), args.repeat
        ),
    }
    retract_ms = []
    for i in range(args.repeat):
        door = f"At(door{i % rooms})"
        base.assert_external(door, next(t))
        start = time.perf_counter()
        base.retract(door, next(t))
        retract_ms.append((time.perf_counter() - start) * 1e3)
    rows["retract At (- CloseTo)"] = retract_ms
    groundings = base.groundings
    rows["new atom (grounds again)"] = timed(
        lambda i: base.assert_external(f"Carrying(parcel{i})", next(t)), 20
    )
    assert base.groundings == groundings + 20
    print(f"{'update':<34} {'median ms':>10} {'p90 ms':>8} {'max ms':>8}")
    for name, values in rows.items():
        values = sorted(values)
        p90 = values[int(0.9 * (len(values) - 1))]
        print(f"{name:<34} {statistics.median(values):>10.3f} {p90:>8.3f} {values[-1]:>8.3f}")


if __name__ == "__main__":
    main()
