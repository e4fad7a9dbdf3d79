"""Localization in the real closed loop (Example 1), then the run in the shell."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from support import OFFICE_RULES, ROOT

import ddp
from ddp.beliefbase import BeliefBase
from ddp.domains.office.localization import Door, OfficeLocalization
from ddp.executive.localization import LocalizationHook
from ddp.scenario import load_scenario
from ddp.sim.arena import load_arena


@pytest.mark.scenario
def test_example1_run_localization_and_shell(tmp_path):
    example = ROOT / "examples" / "example1"
    scenario = load_scenario(example)
    doors = [Door.from_arena(d) for d in load_arena(scenario.arena_file).doors]
    base = BeliefBase([OFFICE_RULES])
    hook = LocalizationHook(base, OfficeLocalization(doors, corridor=None), seed_static=True)
    run = ddp.run_scenario(example, seed=3, seconds=30, out=tmp_path / "run", hooks=[hook])
    at_door = [e for e in hook.events if e.fact == "At(doora)"]
    assert [e.event for e in at_door] == ["asserted", "retracted"]
    entered, left = at_door[0].time, at_door[1].time
    # the odometry pose is within the radius of the door's centre
    assert at_door[0].source.detail["distance_m"] <= 0.6
    script = f"at {entered} ?- CloseTo(R).\nat {left} ?- CloseTo(R).\n?- InRoom.\n"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "ddp.cli",
            "shell",
            str(Path(run.run_dir)),
            "--rules",
            str(OFFICE_RULES),
        ],
        input=script,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == ["R = rooma", "false.", "true."]
