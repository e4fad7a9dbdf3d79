"""A run that an error ends mid-run: run.json says ``failed`` and why, the logs stay."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ddp.cli import main
from ddp.errors import InputError
from ddp.runtime.loop import RunStatus
from ddp.scenario import ScenarioRun, run_scenario

MISSION = Path(__file__).resolve().parents[2] / "examples" / "mail_delivery"


class FailAt:
    """A hook that raises ``error`` at tick ``tick``."""

    def __init__(self, tick: int, error: Exception) -> None:
        self.tick, self.error = tick, error

    def on_tick(self, tick: int, time_s: float, state) -> None:  # noqa: ANN001
        if tick == self.tick:
            raise self.error


@pytest.mark.parametrize(
    ("error", "reason"),
    [
        (InputError("late.toml", "found late", 3, 4), "error: late.toml:3:4: found late"),
        (RuntimeError("a bug"), "error: RuntimeError: a bug"),
    ],
)
def test_an_error_mid_run_writes_run_json_failed(tmp_path, error, reason) -> None:
    out = tmp_path / "run"
    with pytest.raises(type(error)):
        run_scenario(MISSION, out=out, hooks=[FailAt(20, error)])
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == RunStatus.FAILED
    assert meta["summary"]["stop_reason"] == reason
    assert meta["summary"]["ticks"] == 20
    run = ScenarioRun.load(out)  # the logs written so far stay readable
    assert run.status == RunStatus.FAILED
    assert run.activations.height >= 20
    assert run.plan_events and run.plan_events[0]["event"] == "plan"
    assert not run.finished


def test_cli_reports_an_error_mid_run_and_run_json_says_failed(tmp_path, capsys, monkeypatch):
    import ddp.scenario as scenario

    prepare = scenario.prepare

    def failing(*args, **kwargs):  # noqa: ANN002, ANN003
        kwargs["hooks"] = [*kwargs.get("hooks", ()), FailAt(5, InputError("x.toml", "late"))]
        return prepare(*args, **kwargs)

    monkeypatch.setattr(scenario, "prepare", failing)
    out = tmp_path / "run"
    rc = main(["run", str(MISSION), "--out", str(out), "--no-plots"])
    err = capsys.readouterr().err
    assert rc == 2
    assert "x.toml:1:1: late" in err and "Traceback" not in err
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == "failed"
    assert meta["summary"]["stop_reason"] == "error: x.toml:1:1: late"
