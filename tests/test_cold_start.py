"""Ready in seconds, the same plan the first time: a plan's deadline never pays for
compiling, and a copy of a cache built with the image's settings serves at once."""

import os
import shutil

import pytest
from conftest import COLD_START
from plans import assert_same_plan
from servers import api


def test_the_first_plan_on_an_empty_cache_is_the_plan_a_warm_run_gives():
    if not COLD_START:
        pytest.skip("the kernels were cached before this run; a fresh clone (as CI) runs it")
    (cold,) = COLD_START
    first, second = cold.stderr
    assert "compiling the planning kernels once for this machine" in first
    assert "compiled uavwpt.solvers.routing._ils.ils" in first
    assert "compiling" not in second
    for plan in cold.plans:
        assert plan["summary"]["solver"]["stopped_by"] == "converged"
        plan["summary"].pop("timings_ms")
    assert_same_plan(cold.plans[0], cold.plans[1])


def test_a_copy_of_the_built_cache_serves_without_compiling(tmp_path, monkeypatch):
    """The image's build compiles into one directory; a container runs with a copy of it
    (other path, same settings): the service loads every kernel and is ready."""
    built = os.environ["NUMBA_CACHE_DIR"]  # built by this run with NUMBA_CPU_NAME=generic
    assert os.environ["NUMBA_CPU_NAME"] == "generic"
    copy = tmp_path / "numba-cache"
    shutil.copytree(built, copy)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(copy))
    with api(tmp_path, log_level="info") as url:
        log = url.log.read_text()
    assert "planning kernels ready" in log and "loaded from the cache" in log, log
    assert "compiling" not in log


def test_warm_up_says_what_it_did():
    import subprocess
    import sys

    run = subprocess.run(
        [sys.executable, "-m", "uavwpt.cli", "warm-up"], capture_output=True, text=True, timeout=600
    )
    assert run.returncode == 0, run.stderr
    assert "planning kernels ready in" in run.stdout
    assert "every kernel loaded from the cache" in run.stdout  # the session compiled them
