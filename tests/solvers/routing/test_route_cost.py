"""Each UAV type's fixed cost per route (`route_cost_wh`): in the search's objective only.
Without one the plans are of the least energy found (no price on routes paid); with a
large one they fly fewer routes; the plan's energy never includes it. Through the
pipeline, on small layouts whose hover points are given (no clustering: the same points
on any CPU)."""

import dataclasses
import json
import math

import numpy as np
import pytest
from instances import fleet_problem

from uavwpt.recount import recount
from uavwpt.schema.plan import Plan
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_uniform
from uavwpt.solvers.pipeline import plan_layout


def petals(route_cost_wh: float) -> dict:
    """One UAV type at the centre and three clusters of six IoTDs (5 MB each) at 120
    degrees: three out-and-backs are the least energy; two routes (the storage allows
    them) fly from one cluster to the next, about 1.2 Wh more."""
    iotds: list[dict] = []
    for deg in (90.0, 210.0, 330.0):
        cx = 500 + 400 * math.cos(math.radians(deg))
        cy = 500 + 400 * math.sin(math.radians(deg))
        for j in range(6):
            x, y = round(cx + 15 * math.cos(j), 3), round(cy + 15 * math.sin(j), 3)
            iotds.append({"id": len(iotds), "x": x, "y": y, "data_mb": 5.0})
    return {
        "depot": {"x": 500.0, "y": 500.0},
        "iotds": iotds,
        "hover_points": {"points": _points_at(iotds)},
        "uav": {"battery_wh": 60.0, "route_cost_wh": route_cost_wh},
    }


def two_depot_fleet(route_cost_wh: float) -> dict:
    """50 uniform IoTDs, a hover point on each, a quad from the west and a smaller type
    on less power from the east, both on 12 Wh packs or less: the least-energy plan found
    has a route more than a plan whose routes are priced."""
    body = json.loads(generate_uniform(50, seed=5).model_dump_json(exclude_none=True))
    for key in ("uav", "max_uavs", "depot"):
        body.pop(key, None)
    uav = {"battery_wh": 12.0, "route_cost_wh": route_cost_wh}
    body.update(
        hover_points={"points": _points_at(body["iotds"])},
        depots=[{"id": "west", "x": 0.0, "y": 500.0}, {"id": "east", "x": 1000.0, "y": 500.0}],
        fleet=[
            {"id": "quad", "depot": "west", "count": 12, "uav": uav},
            {
                "id": "small",
                "depot": "east",
                "count": 12,
                "uav": {**uav, "battery_wh": 9.6, "flight_power_w": 60.0},
            },
        ],
    )
    return body


def _points_at(iotds: list[dict]) -> list[dict]:
    return [{"id": d["id"], "x": d["x"], "y": d["y"], "iotd_ids": [d["id"]]} for d in iotds]


def planned(body: dict) -> Plan:
    plan = plan_layout(parse_layout(body), method="heuristic", time_limit_s=2.0)
    assert not plan.unassigned  # every IoTD served, whatever the routes cost
    return plan


def test_without_a_route_cost_the_plan_pays_no_price_on_routes():
    """The fleet search on its own finds a plan of less energy and more routes than the
    search whose routes are priced at 0.3% of that energy each (the share the search
    once priced routes at inside, and returned)."""
    free = planned(two_depot_fleet(0.0))
    share = 0.003 * free.summary.total_energy_wh
    priced = planned(two_depot_fleet(round(share, 6)))
    assert len(priced.routes) < len(free.routes)
    assert free.summary.total_energy_wh < priced.summary.total_energy_wh


@pytest.mark.parametrize("layout", [petals, two_depot_fleet])
def test_a_large_route_cost_flies_fewer_routes(layout):
    free = planned(layout(0.0))
    costly = planned(layout(free.summary.total_energy_wh))  # a route costs the plan
    assert len(costly.routes) < len(free.routes)
    assert costly.summary.total_energy_wh > free.summary.total_energy_wh


def test_a_route_is_dropped_when_its_cost_outweighs_the_energy_it_saves():
    """One type: a route fewer costs `extra` Wh more energy; a route cost under it keeps
    the three routes, one over it flies two."""
    three = planned(petals(0.0))
    two = planned(petals(10.0))
    extra = two.summary.total_energy_wh - three.summary.total_energy_wh
    assert (len(three.routes), len(two.routes)) == (3, 2) and extra > 0
    assert len(planned(petals(round(0.8 * extra, 6))).routes) == 3
    assert len(planned(petals(round(1.25 * extra, 6))).routes) == 2


@pytest.mark.parametrize("layout", [petals, two_depot_fleet])
def test_the_plans_energy_excludes_the_route_cost(layout):
    """A route cost that leaves the routes as they are leaves the energy as it is, and
    the independent recount of a plan with routes costly enough to change them agrees
    with the plan's energy."""
    free = planned(layout(0.0))
    small = planned(layout(1e-4))  # far under what any route saves
    assert sorted(len(r.steps) for r in small.routes) == sorted(len(r.steps) for r in free.routes)
    assert small.summary.total_energy_wh == pytest.approx(free.summary.total_energy_wh, rel=1e-9)
    req = parse_layout(layout(free.summary.total_energy_wh))
    costly = planned(layout(free.summary.total_energy_wh))
    rc = recount(json.loads(req.model_dump_json()), json.loads(costly.model_dump_json()))
    assert rc.feasible, rc.problems
    assert rc.total_energy_j / 3600 == pytest.approx(costly.summary.total_energy_wh, rel=1e-6)
    routes_wh = sum(r.energy_j.total for r in costly.routes) / 3600
    assert routes_wh == pytest.approx(costly.summary.total_energy_wh, rel=1e-9)


@pytest.mark.parametrize("costly", ["a", "b"])
def test_types_at_one_depot_each_pay_their_own_route_cost(costly):
    """Two types alike but for their cost per route, at one depot (the search copies the
    depot so that each type's legs carry its own cost): every route is flown by the type
    whose routes cost nothing."""
    body = petals(0.0)
    uav = body.pop("uav")
    body["depots"] = [{"id": "centre", **body.pop("depot")}]
    body["fleet"] = [
        {
            "id": t,
            "depot": "centre",
            "count": 3,
            "uav": {**uav, "route_cost_wh": 10.0 * (t == costly)},
        }
        for t in ("a", "b")
    ]
    plan = planned(body)
    assert {r.uav_type for r in plan.routes} == {"b" if costly == "a" else "a"}


def test_each_types_own_legs_carry_its_route_cost_and_fit_where_they_fitted():
    """Two types at one depot, each with its own legs (as in wind) and its own cost per
    route: the priced problem copies the depot for the second; a route of type t is its
    cost longer on the type's legs and fits exactly where it fitted."""
    base = fleet_problem(2, 30, 600.0)
    rng = np.random.default_rng(3)
    types = tuple(
        dataclasses.replace(t, depot=0, legs_m=base.dist * rng.uniform(1.0, 1.3, base.dist.shape))
        for t in base.types
    )
    problem = dataclasses.replace(base, types=types)
    costs = [40.0, 90.0]  # metres of each type's flight
    priced = problem.priced(0.0, costs)
    assert priced.n_depots == problem.n_depots + 1
    assert priced.types[0].depot == 0 and priced.types[1].depot == problem.n_nodes
    fitted = []
    for _ in range(200):
        t = int(rng.integers(2))
        route = rng.permutation(np.arange(1, problem.n_hovers + 1))[: int(rng.integers(1, 8))]
        longer = priced.route_length(route, t) - problem.route_length(route, t)
        assert longer == pytest.approx(costs[t], rel=1e-9)
        fitted.append(problem.route_fits(route, t))
        assert priced.route_fits(route, t) == fitted[-1]
    assert 0 < sum(fitted) < len(fitted)  # both kinds tried
