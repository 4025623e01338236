"""Fast mode's SLM path through the pipeline, with the registry's real ONNX model."""

from pathlib import Path

import pytest

import uavwpt.solvers.slm.runtime as runtime_module
from uavwpt.registry import default_runtime
from uavwpt.schema.params import UavParams
from uavwpt.solvers.pipeline import plan_layout

MODELS = Path(__file__).resolve().parents[3] / "models"


@pytest.fixture(scope="module")
def runtime():
    return default_runtime(MODELS)


def test_request_altitude_reaches_the_features(runtime, small_layout, monkeypatch):
    seen = []
    original = runtime_module.node_features

    def spy(*args, **kwargs):
        seen.append(args[5])
        return original(*args, **kwargs)

    monkeypatch.setattr(runtime_module, "node_features", spy)
    req = small_layout.model_copy(update={"uav": UavParams(altitude_m=35.0)})
    plan = plan_layout(req, method="slm", time_limit_s=0.5, slm=runtime)
    assert seen == [35.0]
    assert plan.summary.feasible


def test_the_plan_says_which_start_won(runtime, small_layout):
    plan = plan_layout(small_layout, method="slm", time_limit_s=0.5, slm=runtime)
    start = plan.summary.solver.start
    assert start == "slm" or start.startswith(("savings", "sweep"))
    heuristic = plan_layout(small_layout, method="heuristic", time_limit_s=0.5)
    assert heuristic.summary.solver.start.startswith(("savings", "sweep"))


def test_slm_without_a_model_is_a_clear_error(small_layout):
    from uavwpt.solvers.planners import NoPlanner

    with pytest.raises(NoPlanner, match="no SLM model"):
        plan_layout(small_layout, method="slm", time_limit_s=0.2)
