import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # tests/servers.py for the service tests

from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.layout import HoverPointSpec, LayoutRequest


@pytest.fixture(scope="session", autouse=True)
def numba_kernels() -> None:
    """Compile (or load) the numba kernels once, in this process, before any test starts
    a server: on a fresh machine that takes minutes on 2 cores, longer than a server's
    90 s to get ready; after it, every server and worker loads them from the cache."""
    from uavwpt.solvers.warmup import warm_up

    warm_up()


@pytest.fixture(scope="session")
def paper_layout() -> LayoutRequest:
    """The paper's setting with K = 100 hover points."""
    return generate_layout(500, 100, seed=1).model_copy(
        update={"hover_points": HoverPointSpec(count=100)})


@pytest.fixture(scope="session")
def small_layout() -> LayoutRequest:
    return generate_layout(60, 15, seed=3)
