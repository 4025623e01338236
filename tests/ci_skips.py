"""Under CI (the CI variable set, as the runner of .ci/run sets it) a test that would skip
because something it needs is missing fails instead: .ci/run installs every extra, the
browser and Redis, so there such a skip means an install went wrong. Skips for other
reasons (a solver that found nothing in its time) stay skips, and so does every skip of a
local run without CI set. tests/conftest.py uses these hooks."""

from __future__ import annotations

import os

import pytest

# how the skip reasons of a missing extra, browser, service or model begin
MISSING = (
    "could not import ",  # pytest.importorskip: an extra's package
    "no Chromium at ",  # tests/view/headless.py
    "playwright is not installed",
    "needs Redis at ",  # tests/servers.py's redis_available()
    "needs redis-server",
    "no SLM in the registry",  # models/ ships one
)


def under_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() not in ("", "0", "false", "no")


def missing_reason(report: pytest.CollectReport | pytest.TestReport) -> str | None:
    """The skip reason of a report that skipped for something missing, else None."""
    if not report.skipped or not isinstance(report.longrepr, tuple):
        return None
    reason = str(report.longrepr[2]).removeprefix("Skipped: ")
    return reason if reason.startswith(MISSING) else None


def fail_under_ci(report: pytest.CollectReport | pytest.TestReport) -> None:
    reason = missing_reason(report)
    if reason is not None and under_ci():
        report.outcome = "failed"
        report.longrepr = f"CI must run this, but it skipped: {reason}"


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo) -> pytest.TestReport:
    report = yield
    fail_under_ci(report)
    return report


@pytest.hookimpl(wrapper=True)
def pytest_make_collect_report(collector: pytest.Collector) -> pytest.CollectReport:
    """A module that skips as a whole (importorskip at its top) fails to collect."""
    report = yield
    fail_under_ci(report)
    return report
