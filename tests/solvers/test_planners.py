"""The planner table: the request schema's methods are its names, and what each planner
says it supports is what the pipeline does with it."""

import typing

import pytest

from uavwpt.schema.errors import InvalidInput
from uavwpt.schema.request import Method
from uavwpt.solvers.generate import generate_fleet_layout
from uavwpt.solvers.pipeline import plan_layout
from uavwpt.solvers.planners import (
    DEFAULT_PLANNER,
    FLEET_PLANNER,
    PLANNERS,
    NoPlanner,
    planner_for,
)


def test_the_schema_offers_exactly_the_planners():
    assert list(typing.get_args(Method)) == list(PLANNERS)
    assert PLANNERS[DEFAULT_PLANNER].fleets and PLANNERS[FLEET_PLANNER].fleets


@pytest.mark.parametrize("name", [n for n, p in PLANNERS.items() if not p.fleets])
def test_a_fleet_asked_of_a_one_type_planner_is_refused(name):
    with pytest.raises(NoPlanner) as err:
        planner_for(name, fleet=True, asked=True)
    assert err.value.errors[0].loc == "method" and FLEET_PLANNER in str(err.value)
    assert planner_for(name, fleet=True, asked=False).name == FLEET_PLANNER
    assert planner_for(name, fleet=False, asked=True).name == name


def test_an_unknown_method_names_the_planners():
    with pytest.raises(NoPlanner) as err:
        planner_for("simplex", fleet=False, asked=True)
    assert all(n in str(err.value) for n in PLANNERS)


def test_a_fleet_planned_with_the_default_says_which_planner_ran():
    plan = plan_layout(generate_fleet_layout(1, k=20), method="nn2opt", time_limit_s=2.0)
    assert plan.summary.solver.method == FLEET_PLANNER


def test_planners_that_stop_by_time_say_so():
    for p in PLANNERS.values():
        assert p.time_limit == (p.name != "nn2opt")


def test_a_fleet_request_naming_a_one_type_planner_is_refused_when_prepared():
    from uavwpt.solvers.prepare import prepare

    req = generate_fleet_layout(1, k=20).model_copy(update={"method": "slm"})
    with pytest.raises(InvalidInput) as err:
        prepare(req)
    assert err.value.errors[0].loc == "method"
