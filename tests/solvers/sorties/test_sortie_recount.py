"""The independent schedule check catches what a wrong schedule gets wrong."""

import copy
import json

import pytest
from test_sortie_plans import body

from uavwpt.recount import schedule_problems
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout


@pytest.fixture(scope="module")
def planned():
    req = parse_layout(body(airframes=2, packs=3, recharge_s=600.0))
    plan = json.loads(plan_layout(req).model_dump_json())
    request = json.loads(req.model_dump_json())
    assert schedule_problems(request, plan) == []
    assert any(len(a["sorties"]) > 1 for a in plan["schedule"])
    return request, plan


def _second(plan):
    """An airframe with two sorties or more, and its second sortie."""
    a = next(a for a in plan["schedule"] if len(a["sorties"]) > 1)
    return a, a["sorties"][1]


def _shift(plan, sortie, by):
    sortie["start_s"] += by
    sortie["end_s"] += by
    route = next(r for r in plan["routes"] if r["uav"] == sortie["uav"])
    for step in route["steps"]:
        step["arrival_s"] += by
        step["departure_s"] += by


def test_a_sortie_before_the_turnaround_is_over(planned):
    request, plan = copy.deepcopy(planned)
    a, second = _second(plan)
    gap = second["start_s"] - a["sorties"][0]["end_s"]
    _shift(plan, second, 60.0 - gap)  # 60 s after the landing, the turnaround is 120 s
    assert any("turnaround" in p for p in schedule_problems(request, plan))


def test_a_route_flown_twice_or_never(planned):
    request, plan = copy.deepcopy(planned)
    a, second = _second(plan)
    second["uav"] = a["sorties"][0]["uav"]
    problems = schedule_problems(request, plan)
    assert any("flown in 2 sorties" in p for p in problems)
    assert any("flown in 0 sorties" in p for p in problems)


def test_a_pack_flown_again_before_its_recharge(planned):
    request, plan = copy.deepcopy(planned)
    request["uav"]["recharge_s"] = 1e6
    assert any("recharge" in p for p in schedule_problems(request, plan))
    request["uav"]["recharge_s"] = None
    assert any("not recharged" in p for p in schedule_problems(request, plan))


def test_more_airframes_or_packs_than_the_request_has(planned):
    request, plan = copy.deepcopy(planned)
    request["uav"]["airframes"] = 1
    request["uav"]["packs"] = 1
    problems = schedule_problems(request, plan)
    assert any("airframes of type default" in p for p in problems)
    assert any("pack 2 of 1" in p for p in problems)


def test_steps_off_the_schedules_clock_and_a_wrong_makespan(planned):
    request, plan = copy.deepcopy(planned)
    _, second = _second(plan)
    route = next(r for r in plan["routes"] if r["uav"] == second["uav"])
    route["steps"][0]["arrival_s"] = 0.0
    plan["summary"]["makespan_s"] += 10
    problems = schedule_problems(request, plan)
    assert any("steps run" in p for p in problems)
    assert any("summary.makespan_s" in p for p in problems)


def test_a_makespan_over_the_limit_that_the_plan_does_not_say(planned):
    request, plan = copy.deepcopy(planned)
    request["makespan_limit_s"] = plan["summary"]["makespan_s"] / 2
    assert any("makespan_limit_s" in p for p in schedule_problems(request, plan))
