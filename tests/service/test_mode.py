"""The mode choice (fast or quality, and why) and the settings' fixed sets of values."""

import pytest
from pydantic import ValidationError

from uavwpt.schema.request import HoverPointSpec, Iotd, LayoutRequest
from uavwpt.service.mode import AUTO_FAST_MAX_K, choose_mode
from uavwpt.service.settings import Settings


def request(**kw) -> LayoutRequest:
    iotds = [Iotd(id=i, x=float(i), y=0.0, data_mb=0.3) for i in range(20)]
    return LayoutRequest(iotds=iotds, **kw)


@pytest.mark.parametrize(
    ("kw", "mode", "why"),
    [
        ({"mode": "fast"}, "fast", "requested"),
        ({"mode": "quality"}, "quality", "requested"),
        ({"time_limit_s": 0.5}, "fast", "time_limit_s 0.5 < 2 s"),
        ({"time_limit_s": 2.0}, "quality", "time_limit_s 2 >= 2 s"),
        ({"hover_points": HoverPointSpec(count=10)}, "fast", "K=10 <= 200"),
    ],
)
def test_auto_and_requested_modes(kw, mode, why):
    choice = choose_mode(request(**kw))
    assert choice.mode == mode and why in choice.reason


def test_many_hover_points_go_to_quality():
    iotds = [Iotd(id=i, x=float(i), y=0.0, data_mb=0.3) for i in range(5 * AUTO_FAST_MAX_K + 5)]
    choice = choose_mode(LayoutRequest(iotds=iotds))
    assert choice.mode == "quality" and f"> {AUTO_FAST_MAX_K}" in choice.reason


def test_the_plan_is_built_with_its_mode(small_layout):
    from uavwpt.solvers.pipeline import plan_layout

    plan = plan_layout(small_layout, time_limit_s=1, mode=("fast", "requested"))
    assert (plan.summary.solver.mode, plan.summary.solver.mode_reason) == ("fast", "requested")
    plain = plan_layout(small_layout, time_limit_s=1)
    assert (plain.summary.solver.mode, plain.summary.solver.mode_reason) == (None, None)


def test_settings_take_only_known_values(monkeypatch):
    monkeypatch.setenv("UAVWPT_FAST_PLANNER", "slm")
    assert Settings().fast_planner == "slm"
    for name, bad in (
        ("UAVWPT_FAST_PLANNER", "genetic"),
        ("UAVWPT_LLM_BACKEND", "gpt"),
        ("UAVWPT_QUALITY_METHOD", "nearest"),
        ("UAVWPT_LLM_OUTPUT_METHOD", "xml"),
    ):
        monkeypatch.setenv(name, bad)
        with pytest.raises(ValidationError):
            Settings()
        monkeypatch.delenv(name)
