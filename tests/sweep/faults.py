"""Fault injection for the sweep tests: a task whose worker process is killed mid-run.

``kill_or_run(case)`` is :func:`ddp.sweep.run_case`, but when
``<sweep_dir>/../kill-once/<case name>`` exists (removed here, so the retry runs) or
``<sweep_dir>/../kill-always/<case name>`` does, the process it runs in is killed with
SIGKILL (as the OOM killer would) once the run has started writing (its run.json
exists), and at the latest before the record is returned. Files, not the environment,
say which: a Ray worker started before the test does not see the test's environment.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

from ddp.sweep import Case, RunRecord, run_case


def _die() -> None:
    os.kill(os.getpid(), signal.SIGKILL)


def _kill_when_started(run_json: Path) -> None:
    while not run_json.exists():
        time.sleep(0.002)
    _die()


def kill_or_run(case: Case) -> RunRecord:
    root = Path(case.sweep_dir).parent
    once = root / "kill-once" / case.name
    try:
        once.unlink()
        doomed = True
    except FileNotFoundError:
        doomed = (root / "kill-always" / case.name).exists()
    if doomed:
        # an earlier attempt's run.json is replaced when the retry claims the directory
        (case.run_dir / "run.json").unlink(missing_ok=True)
        threading.Thread(
            target=_kill_when_started, args=(case.run_dir / "run.json",), daemon=True
        ).start()
    record = run_case(case)
    if doomed:
        _die()
    return record
