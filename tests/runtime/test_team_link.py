"""Team variables over the radio link: only the exporter writes, readers get values
after the delay, lost messages leave the last value that arrived."""

import pytest

from ddp.runtime.team import LinkSettings, TeamLink

DT = 0.025


def link(delay_s: float = 0.1, loss: float = 0.0, seed: int = 0) -> TeamLink:
    return TeamLink(
        {"r1": ("DoorClaim", "DoorX"), "r2": ("DoorClaim", "DoorX")},
        LinkSettings(delay_s, loss),
        DT,
        seed,
    )


def test_a_value_arrives_after_the_delay_and_not_before():
    lk = link(delay_s=0.1)  # four ticks
    lk.publish("r1", 10, {"DoorClaim": 1.0, "DoorX": 2.5})
    seen = {t: dict(lk.receive("r2", t)) for t in range(10, 16)}
    assert [seen[t]["r1_DoorClaim"] for t in range(10, 16)] == [0, 0, 0, 0, 1, 1]
    assert seen[14]["r1_DoorX"] == 2.5


def test_a_robot_receives_only_the_others_values():
    lk = link()
    assert lk.received_names("r1") == ["r2_DoorClaim", "r2_DoorX"]
    lk.publish("r1", 0, {"DoorClaim": 1.0, "DoorX": 3.0})
    assert lk.receive("r1", 100) == {"r2_DoorClaim": 0.0, "r2_DoorX": 0.0}
    assert lk.receive("r2", 100) == {"r1_DoorClaim": 1.0, "r1_DoorX": 3.0}


def test_only_declared_names_can_be_published_and_all_of_them():
    lk = link()
    with pytest.raises(KeyError, match="no team variable 'Speed'"):
        lk.publish("r1", 0, {"DoorClaim": 1.0, "DoorX": 0.0, "Speed": 1.0})
    with pytest.raises(KeyError, match="missing DoorX"):
        lk.publish("r1", 0, {"DoorClaim": 1.0})
    assert lk.board.owner("r1_DoorClaim") == "r1"


def test_lost_messages_keep_the_last_value_that_arrived_and_the_rate_is_the_loss():
    lk = link(delay_s=0.0, loss=0.3, seed=5)
    n = 4000
    views = []
    for t in range(n):
        lk.publish("r1", t, {"DoorClaim": float(t), "DoorX": 0.0})
        views.append(lk.receive("r2", t + 1)["r1_DoorClaim"])
    # every value seen was sent at most one tick before (zero delay: the next tick), or is
    # an older one kept while the newer were lost; never one from the future
    assert all(v <= t for t, v in enumerate(views))
    fresh = sum(1 for t, v in enumerate(views) if v == t)
    assert lk.sent == n and abs(lk.lost / n - 0.3) < 0.03
    assert fresh == n - lk.lost


def test_the_link_is_seeded():
    def trace(seed):
        lk = link(loss=0.5, seed=seed)
        out = []
        for t in range(300):
            lk.publish("r2", t, {"DoorClaim": float(t % 7), "DoorX": 0.0})
            out.append(lk.receive("r1", t)["r2_DoorClaim"])
        return out

    assert trace(3) == trace(3)
    assert trace(3) != trace(4)


@pytest.mark.parametrize("settings", [LinkSettings(0.1, 1.5), LinkSettings(-1.0, 0.0)])
def test_settings_out_of_range_are_refused(settings):
    with pytest.raises(ValueError):
        TeamLink({"r1": ("A",), "r2": ("A",)}, settings, DT)
