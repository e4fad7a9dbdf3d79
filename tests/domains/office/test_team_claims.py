"""A robot's door claims (``DoorCourtesy.exports``) against the rule written out here,
over a random walk that comes near doors and leaves them, and jumps."""

import math
from types import SimpleNamespace

import numpy as np

from ddp.domains.office.team import DoorCourtesy

NAMES = ["InCorridor", "TurnToDoor", "GoThruDoor", "Yield"]


def oracle(doors, x, y, act) -> dict[str, float]:
    """The claim rule of the module's docstring: the nearest door, claimed in its doorway
    or, with the door approach active, within claim_m; never while yielding."""
    dists = [math.hypot(cx - x, cy - y) for cx, cy in doors]
    k = int(np.argmin(dists))
    d = dists[k]
    approach = max(act[1], act[2]) > 0.5
    if act[3] < 0.5 and (d < DoorCourtesy.doorway_m or (d < DoorCourtesy.claim_m and approach)):
        return {"DoorClaim": 1.0, "DoorX": doors[k][0], "DoorY": doors[k][1]}
    return {"DoorClaim": 0.0, "DoorX": 0.0, "DoorY": 0.0}


def test_claims_follow_the_rule_along_a_walk_near_and_far_from_doors():
    rng = np.random.default_rng(7)
    doors = [(2.0, 1.0), (6.0, 1.0), (6.5, 4.0), (12.0, 3.0)]
    setting = SimpleNamespace(
        floor_plan=SimpleNamespace(doors=[SimpleNamespace(center_world=d) for d in doors])
    )
    courtesy = DoorCourtesy(setting, None, "r1", ["r1", "r2"])
    x, y = 0.0, 0.0
    claims = 0
    for t in range(6000):
        if t % 500 == 0:  # a jump (a new estimate far from the last), a few m from a door
            cx, cy = doors[rng.integers(len(doors))]
            x, y = cx + rng.uniform(-3, 3), cy + rng.uniform(-3, 3)
        x += rng.normal(0, 0.03)
        y += rng.normal(0, 0.03)
        act = rng.choice([0.0, 0.3, 0.9], size=4).tolist()
        state = SimpleNamespace(
            pose_estimate=(x, y, 0.0),
            engine=SimpleNamespace(behavior_names=NAMES, activations=np.array(act)),
        )
        got = dict(courtesy.exports(state))
        assert got == oracle(doors, x, y, act), (t, x, y, act)
        claims += got["DoorClaim"] == 1.0
    assert claims > 100  # the walk did come near doors
