"""Each route's timeline (`routes[].steps`): the figures agree with the route's own, with
the evaluator's, and with the independent recount; start_time gives clock times."""

import json
from datetime import UTC, datetime, timedelta

import pytest

from uavwpt.recount import recount
from uavwpt.solvers.generate import generate_layout, generate_uniform
from uavwpt.solvers.pipeline import plan_layout


@pytest.mark.parametrize(
    "req",
    [generate_layout(150, 30, seed=2), generate_uniform(120, seed=3)],
    ids=["paper", "uniform"],
)
def test_steps_agree_with_the_route_and_the_recount(req):
    plan = plan_layout(req, time_limit_s=0.3)
    assert plan.routes
    hovers = {h.id: h for h in plan.hover_points}
    for r in plan.routes:
        kinds = [s.type for s in r.steps]
        assert kinds == ["start", *["hover"] * len(r.hover_point_ids), "end"]
        assert [s.hover_point_id for s in r.steps[1:-1]] == r.hover_point_ids
        end = r.steps[-1]
        assert end.distance_m == pytest.approx(r.length_m)
        assert end.energy_used_j == pytest.approx(r.energy_j.total)
        assert end.data_mb == pytest.approx(r.data_mb)
        assert end.battery_left_j == pytest.approx(req.uav.battery_wh * 3600 - r.energy_j.total)
        assert end.arrival_s == pytest.approx(r.duration_s)
        hover_s = sum(hovers[h].charge_s + hovers[h].collect_s for h in r.hover_point_ids)
        assert r.duration_s == pytest.approx(r.flight_s + hover_s)
        for a, b in zip(r.steps, r.steps[1:], strict=False):
            assert b.arrival_s >= a.departure_s and b.departure_s >= b.arrival_s
            assert b.distance_m >= a.distance_m and b.energy_used_j >= a.energy_used_j
        for s in r.steps[1:-1]:
            h = hovers[s.hover_point_id]
            assert (s.x, s.y) == (h.x, h.y) and s.altitude_m == req.uav.altitude_m
            assert s.departure_s - s.arrival_s == pytest.approx(h.charge_s + h.collect_s)
        assert r.steps[0].arrival_time is None  # no start_time given
    rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
    assert rc.feasible, rc.problems


def test_the_recount_catches_a_wrong_step():
    req = generate_layout(60, 12, seed=1)
    body, plan = (
        json.loads(m.model_dump_json()) for m in (req, plan_layout(req, time_limit_s=0.2))
    )
    plan["routes"][0]["steps"][1]["arrival_s"] += 1.0
    plan["routes"][0]["steps"][-1]["battery_left_j"] *= 1.01
    problems = recount(body, plan).problems
    assert any("step 1: arrival_s" in p for p in problems)
    assert any("battery_left_j" in p for p in problems)


def test_start_time_gives_rfc3339_times_on_every_step():
    start = datetime(2026, 12, 14, 8, 30, tzinfo=UTC)
    req = generate_layout(60, 12, seed=1).model_copy(update={"start_time": start})
    plan = plan_layout(req, time_limit_s=0.2)
    for r in plan.routes:
        for s in r.steps:
            assert s.arrival_time == start + timedelta(seconds=s.arrival_s)
            assert s.departure_time == start + timedelta(seconds=s.departure_s)
    text = json.loads(plan.model_dump_json())["routes"][0]["steps"][1]["arrival_time"]
    assert datetime.fromisoformat(text).tzinfo is not None and text.startswith("2026-12-14T08:")


def test_a_start_time_without_offset_is_refused():
    from uavwpt.schema.errors import InvalidInput
    from uavwpt.schema.request import parse_layout

    body = json.loads(generate_layout(20, 4, seed=1).model_dump_json())
    body["start_time"] = "2026-12-14T08:30:00"
    with pytest.raises(InvalidInput, match="start_time"):
        parse_layout(body)
