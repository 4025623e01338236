import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# One compile for the whole run, shared by every process the tests start: the kernels for
# any x86-64 CPU, as the Docker image carries them (docs/cold-start.md), in a cache of this
# checkout (set before anything imports numba)
os.environ.setdefault("NUMBA_CPU_NAME", "generic")
os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba-cache"))
sys.path.insert(0, str(Path(__file__).parent))  # tests/servers.py for the service tests

# the hooks: under CI a skip for a missing extra, browser or Redis fails (tests/ci_skips.py)
from ci_skips import pytest_make_collect_report, pytest_runtest_makereport  # noqa: E402, F401
from coldstart import ColdStart, plan_twice_from_cold  # noqa: E402

from uavwpt.schema.request import HoverPointSpec, LayoutRequest  # noqa: E402
from uavwpt.solvers.generate import generate_layout  # noqa: E402

COLD_START: list[ColdStart] = []  # the first two plans of a run on an empty cache


@pytest.fixture(scope="session", autouse=True)
def numba_kernels(tmp_path_factory) -> None:
    """Compile (or load) the numba kernels once, before any test starts a server: on an
    empty cache (a fresh clone) that takes minutes on 2 cores, longer than a server's 90 s
    to get ready. The compile is the cold-start test's: `uavwpt plan` twice on the empty
    cache (tests/test_cold_start.py checks them); then every process loads the kernels."""
    from uavwpt.solvers.warmup import warm_up

    cache = Path(os.environ["NUMBA_CACHE_DIR"])
    if not any(cache.rglob("*.nbi")):
        COLD_START.append(plan_twice_from_cold(tmp_path_factory.mktemp("cold-start")))
    warm_up()


@pytest.fixture(scope="session")
def paper_layout() -> LayoutRequest:
    """The paper's setting with K = 100 hover points."""
    return generate_layout(500, 100, seed=1).model_copy(
        update={"hover_points": HoverPointSpec(count=100)}
    )


@pytest.fixture(scope="session")
def small_layout() -> LayoutRequest:
    return generate_layout(60, 15, seed=3)
