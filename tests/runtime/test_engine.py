"""The DD engine: inventory rules, reads, influence, one step end to end."""

import numpy as np
import pytest

from ddp.domains.office.behaviors import INVENTORY, office_behaviors
from ddp.runtime.behavior import BehaviorDefinitionError, HighLevelBehavior, LowLevelBehavior
from ddp.runtime.engine import Engine


class Go(LowLevelBehavior):
    def on_force(self, p, a):
        return p["go"]

    def target(self, p, a):
        return (0.0, 0.5)


class Turn(LowLevelBehavior):
    reads = ("Mood",)

    def on_force(self, p, a):
        return 4.0 * a["Mood"]

    def target(self, p, a):
        return (1.0, 0.0)


class Mood(HighLevelBehavior):
    def on_force(self, p, a):
        return p["mood"]


class Nosy(HighLevelBehavior):
    reads = ("Go",)  # an HLB modulated by an LLB: not allowed


class Sneaky(LowLevelBehavior):
    def on_force(self, p, a):
        return a["Go"]  # reads without declaring


def test_hlb_may_not_be_modulated_by_a_lower_level():
    with pytest.raises(BehaviorDefinitionError, match="may not modulate"):
        Engine([Go(), Nosy()])


def test_same_and_higher_level_reads_are_allowed():
    engine = Engine([Go(), Turn(), Mood()])  # an LLB reading an HLB: fine
    assert engine.behavior_names == ["Go", "Turn", "Mood"]
    assert engine.levels.tolist() == [0, 0, 1]
    for _ in range(80):  # the HLB rises first, then lifts the LLB that reads it
        engine.step({"go": 0.0, "mood": 5.0})
    assert engine.activation("Mood") > 0.9 and engine.activation("Turn") > 0.9


def test_unknown_read_and_duplicate_names_are_rejected():
    class Lost(LowLevelBehavior):
        reads = ("Nowhere",)

    with pytest.raises(BehaviorDefinitionError, match="unknown behavior"):
        Engine([Lost()])
    with pytest.raises(BehaviorDefinitionError, match="duplicate"):
        Engine([Go(), Go()])


def test_undeclared_read_is_caught_on_the_first_tick():
    engine = Engine([Go(), Sneaky()])
    with pytest.raises(BehaviorDefinitionError, match="without listing it"):
        engine.step({"go": 1.0, "mood": 0.0})


def test_engine_runs_hlbs_slower_and_mixes_llbs():
    engine = Engine([Go(), Turn(), Mood()])
    for _ in range(40):
        cmd = engine.step({"go": 5.0, "mood": 0.0})
    assert engine.activation("Go") > 0.95 and engine.activation("Turn") < 0.05
    assert cmd.v_m_s == pytest.approx(0.5, rel=0.02) and abs(cmd.omega_rad_s) < 0.05
    for _ in range(200):
        cmd = engine.step({"go": 5.0, "mood": 5.0})
    assert engine.activation("Mood") > 0.9 and engine.activation("Turn") > 0.9
    # both LLBs active: the references are blended half-half
    assert cmd.v_m_s == pytest.approx(0.25, abs=0.03)


def test_set_influence_drives_activation_and_none_removes_it():
    engine = Engine([Go(), Turn(), Mood()])
    col = np.zeros(3)
    col[engine.index("Mood")] = 10.0
    engine.set_influence(col)
    for _ in range(40):
        engine.step({"go": 0.0, "mood": 0.0})
    assert engine.activation("Mood") > 0.95
    engine.set_influence(None)
    assert engine.influence is None
    with pytest.raises(ValueError, match="shape"):
        engine.set_influence(np.zeros(5))


def test_office_inventory_is_table_1():
    names = [b.name for b in office_behaviors()]
    assert names == [c.__name__ for c in INVENTORY]
    hlbs = {b.name for b in office_behaviors() if not b.is_llb}
    assert hlbs == {"CloseToDoor", "InCorridor", "TimeOut"}
    Engine(office_behaviors())  # the level rules hold


def test_wander_forces_are_eqs_6_and_7():
    w = next(b for b in office_behaviors() if b.name == "Wander")
    a = {"CloseToDoor": 0.2, "FollowRightWall": 0.1, "FollowLeftWall": 0.5, "AvoidColl": 0.3}
    assert w.on_force(None, a) == pytest.approx(w.k1 * 0.8 * 0.9 * 0.5 * 0.7)
    assert w.off_force(None, a) == pytest.approx(w.k2 * 0.3 + w.k3 * 0.2 + w.k4 * 0.1 + w.k5 * 0.5)


def test_behavior_parameters_can_be_overridden():
    bs = office_behaviors(Wander={"k1": 7.0})
    assert next(b for b in bs if b.name == "Wander").k1 == 7.0
    with pytest.raises(BehaviorDefinitionError, match="unknown parameter"):
        office_behaviors(Wander={"nope": 1})


class Typed(LowLevelBehavior):
    """Forces of the types behaviors return in practice: bool, int, numpy float32."""

    reads = ("Mood",)

    def on_force(self, p, a):
        return np.float32(p["go"]) if p["go"] else p["go"] > 0

    def off_force(self, p, a):
        return int(p["mood"] > 1.0)

    def target(self, p, a):
        return (-0.5 * a["Mood"], 0.3)


def test_a_step_is_the_array_code_of_eqs_1_to_5():
    """The engine's plain-float tick against activation.py's array formulas (the forces
    converted to float64 arrays) and mixer.mix, over random percepts and an influence."""
    from ddp.runtime.activation import Dynamics, activation_rate, euler_step
    from ddp.runtime.mixer import mix

    rng = np.random.default_rng(4)
    behaviors = [Go(), Turn(), Mood(), Typed()]
    engine = Engine(behaviors)
    influence = np.array([0.0, 2.0, -1.5, 0.5])
    engine.set_influence(influence)
    alpha = engine.activations.copy()
    for _ in range(300):
        p = {"go": float(rng.choice([0.0, rng.uniform(0, 5)])), "mood": rng.uniform(0, 3)}
        a = dict(zip(engine.behavior_names, alpha.tolist(), strict=True))
        on = np.array([b.on_force(p, a) for b in behaviors], dtype=np.float64)
        off = np.array([b.off_force(p, a) for b in behaviors], dtype=np.float64)
        rate = activation_rate(alpha, on, off, engine.timescale, Dynamics(), influence)
        alpha = euler_step(alpha, rate, engine.dt_s)
        llb = [0, 1, 3]
        want = mix(alpha[llb].tolist(), [behaviors[i].target(p, a) for i in llb])
        engine.step(p)
        assert engine.activations.tolist() == alpha.tolist()
        assert engine.reference == want
        assert engine.on.tolist() == on.tolist() and engine.off.tolist() == off.tolist()


class Halt(HighLevelBehavior):
    def on_force(self, p, a):
        return p["halt"]


class Obedient(LowLevelBehavior):
    """Go's forces, switched off by Halt."""

    inhibited_by = (("Halt", 12.0),)

    def on_force(self, p, a):
        return 3.0 + p["go"]

    def off_force(self, p, a):
        return 0.5

    def target(self, p, a):
        return (0.0, 0.5)


def test_an_inhibition_scales_the_on_force_and_adds_to_the_off_force():
    """The forces the engine integrates are the behavior's own, on * (1 - α_Halt) and
    off + k α_Halt (written out here, not taken from the engine)."""
    engine = Engine([Obedient(), Halt()])
    rng = np.random.default_rng(1)
    for _ in range(200):
        p = {"go": rng.uniform(0, 2), "halt": rng.choice([0.0, 6.0])}
        halt = engine.activation("Halt")
        engine.step(p)
        assert engine.on[0] == (3.0 + p["go"]) * (1.0 - halt)
        assert engine.off[0] == 0.5 + 12.0 * halt
    engine = Engine([Obedient(), Halt()])
    for _ in range(200):  # a Halt held high switches the behavior off
        engine.step({"go": 1.0, "halt": 0.0})
    assert engine.activation("Obedient") > 0.8
    for _ in range(200):
        engine.step({"go": 1.0, "halt": 6.0})
    assert engine.activation("Halt") > 0.9 and engine.activation("Obedient") < 0.05


@pytest.mark.parametrize(
    ("inhibition", "message"),
    [
        (("Nobody", 1.0), "inhibited by unknown behavior 'Nobody'"),
        (("Obedient", 1.0), "cannot inhibit itself"),
        (("Halt", -1.0), "finite k >= 0"),
        (("Halt", float("inf")), "finite k >= 0"),
        (("Halt", "1"), "finite k >= 0"),
    ],
)
def test_a_bad_inhibition_is_a_definition_error(inhibition, message):
    with pytest.raises(BehaviorDefinitionError, match=message):
        Engine([Obedient(inhibited_by=(inhibition,)), Halt()])


def test_an_hlb_may_not_be_inhibited_by_an_llb():
    class Bossy(HighLevelBehavior):
        inhibited_by = (("Go", 1.0),)

    with pytest.raises(BehaviorDefinitionError, match="may not modulate"):
        Engine([Go(), Bossy()])


class Asked(LowLevelBehavior):
    """Counts the ticks its target is asked for; its target is no number at all."""

    asked = 0

    def on_force(self, p, a):
        return p["asked_on"]

    def off_force(self, p, a):
        return 5.0 * (1.0 - p["asked_on"])

    def target(self, p, a):
        Asked.asked += 1
        return (float("nan"), float("nan"))


def test_an_llb_at_zero_has_no_say_and_is_not_asked_for_its_target():
    engine = Engine([Go(), Asked()])
    engine.step({"go": 4.0, "asked_on": 0.0})  # the first tick checks every behavior's reads
    Asked.asked = 0
    for _ in range(40):
        engine.step({"go": 4.0, "asked_on": 0.0})
    assert engine.activation("Asked") == 0.0
    assert Asked.asked == 0 and engine.targets[1] is None
    assert engine.reference[1] == pytest.approx(0.5, abs=1e-3)  # Go's target alone
    engine.step({"go": 4.0, "asked_on": 3.0})  # active: asked, and its NaN mixes in
    assert Asked.asked == 1 and np.isnan(engine.reference[1])
