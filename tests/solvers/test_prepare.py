"""`prepare`: every check that needs the layout's numbers, once per request, and the
numeric layout the planning core takes alone."""

import pytest

from uavwpt.schema.errors import InvalidInput
from uavwpt.schema.request import parse_layout
from uavwpt.solvers import prepare as prepare_module
from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.layout import Layout
from uavwpt.solvers.pipeline import plan, plan_layout
from uavwpt.solvers.prepare import Limits, prepare


@pytest.fixture
def layouts_built(monkeypatch) -> list[int]:
    """The IoTD counts of the Layouts built from a request (only `prepare` builds one; the
    warm-up plans a layout of its own)."""
    built: list[int] = []
    real = prepare_module.layout_of

    def counting(req):  # type: ignore[no-untyped-def]
        built.append(len(req.iotds))
        return real(req)

    monkeypatch.setattr(prepare_module, "layout_of", counting)
    return built


def small_body() -> dict:
    return generate_layout(60, 15, seed=3).model_dump(mode="json")


def test_a_fast_request_is_prepared_once(layouts_built):
    from fastapi.testclient import TestClient

    from uavwpt.service.app import create_app
    from uavwpt.service.settings import Settings

    with TestClient(create_app(Settings(fast_threads=1))) as client:
        layouts_built.clear()  # the lifespan's warm-up plans too
        answer = client.post("/v1/plan", json=small_body() | {"mode": "fast"})
        assert answer.status_code == 200, answer.text
        assert layouts_built == [60]
        bad = small_body() | {"mode": "fast", "uav": {"battery_wh": 0.0001}}
        layouts_built.clear()
        answer = client.post("/v1/plan", json=bad)
        assert answer.status_code == 422 and "battery_wh" in answer.text
        assert layouts_built == [60]


def test_the_cli_prepares_once(layouts_built, tmp_path, monkeypatch, capsys):
    from uavwpt import cli

    path = tmp_path / "layout.json"
    path.write_text(parse_layout(small_body()).model_dump_json())
    assert cli.main(["plan", str(path), "--quiet", "-o", str(tmp_path / "plan.json")]) == 0
    assert layouts_built.count(60) == 1


def test_plan_of_a_prepared_layout_is_plan_layout_of_its_request():
    req = parse_layout(small_body())
    assert plan(prepare(req), time_limit_s=5).model_dump(exclude={"summary"}) == plan_layout(
        req, time_limit_s=5
    ).model_dump(exclude={"summary"})


def test_the_limits_refuse_what_is_over_them():
    req = parse_layout(small_body())
    with pytest.raises(InvalidInput) as err:
        prepare(req, Limits(max_iotds=10))
    assert err.value.code == "too_many_iotds"
    with pytest.raises(InvalidInput) as err:
        prepare(req, Limits(max_work=100))
    assert err.value.code == "too_much_work"
    assert isinstance(prepare(req, Limits(max_iotds=60, max_work=60 * 20)), Layout)
    with pytest.raises(ValueError):
        Limits(max_iotds=-1)


def test_the_layout_carries_what_the_core_reads_of_the_request():
    body = small_body() | {
        "seed": 7,
        "method": "nn2opt",
        "time_limit_s": 2.5,
        "start_time": "2026-12-17T08:00:00Z",
    }
    layout = prepare(parse_layout(body))
    assert layout.options.seed == 7 and layout.options.method == "nn2opt"
    assert layout.options.time_limit_s == 2.5 and layout.options.start_time is not None
    assert layout.hover_count is None and layout.explicit_ids == []  # auto K
    assert layout.explicit_labels is None and not layout.is_fleet
