"""Suite-wide policy: a skipped test is a failure unless it is listed here with its reason.

A test that skips when something is missing cannot fail, so the session exits non-zero
when any test outside ``ALLOWED_SKIPS`` was skipped (or xfailed). Hypothesis keeps no
example database (``.hypothesis/``): tests write nothing into the checkout.
"""

from __future__ import annotations

import tempfile

import pytest
from hypothesis import settings
from hypothesis.configuration import set_hypothesis_home_dir

settings.register_profile("ddp", database=None, deadline=None)
settings.load_profile("ddp")
# hypothesis also caches what it learns about the code (``.hypothesis/constants``): in the
# system's temporary directory, not in the checkout
set_hypothesis_home_dir(tempfile.mkdtemp(prefix="ddp-hypothesis-"))

# test node id -> why skipping it is right (none today)
ALLOWED_SKIPS: dict[str, str] = {}

_skipped: list[str] = []


def pytest_runtest_logreport(report: pytest.TestReport) -> None:
    if report.skipped and report.nodeid not in ALLOWED_SKIPS:
        _skipped.append(report.nodeid)


def pytest_collectreport(report: pytest.CollectReport) -> None:
    """A module skipped while it is collected (a module-level skip guard) counts too."""
    if report.skipped and report.nodeid not in ALLOWED_SKIPS:
        _skipped.append(report.nodeid)


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    if _skipped and exitstatus == 0:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter) -> None:  # noqa: ANN001
    if _skipped:
        terminalreporter.section("skipped tests are failures here (tests/conftest.py)")
        for nodeid in _skipped:
            terminalreporter.line(f"SKIPPED {nodeid}")
        terminalreporter.line(f"{len(_skipped)} failed")
