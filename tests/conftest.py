import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # tests/servers.py for the service tests

from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.layout import HoverPointSpec, LayoutRequest


@pytest.fixture(scope="session")
def paper_layout() -> LayoutRequest:
    """The paper's setting with K = 100 hover points."""
    return generate_layout(500, 100, seed=1).model_copy(
        update={"hover_points": HoverPointSpec(count=100)})


@pytest.fixture(scope="session")
def small_layout() -> LayoutRequest:
    return generate_layout(60, 15, seed=3)
