"""Layouts unlike the paper's, one type and fleets: uniform and wide-spread sensors, a remote
sensor, a depot at the edge, small batteries, three depots 6 km apart. No plan carries a
violation or a route over its own type's battery or storage, the recount agrees, and what
fits alone is served when the fleet has room for it."""

import json

import pytest

from uavwpt.recount import recount
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_layout, generate_uniform
from uavwpt.solvers.pipeline import plan_layout

WING = {
    "battery_wh": 12.0,
    "storage_mb": 8.0,
    "speed_mps": 16.0,
    "altitude_m": 30.0,
    "flight_power_w": 60.0,
    "hover_power_w": 120.0,
    "transmit_power_w": 10.0,
}
TWO_DEPOTS = [{"id": "a", "x": 0.0, "y": 0.0}, {"id": "b", "x": 1000.0, "y": 1000.0}]


def as_fleet(body: dict, depots: list[dict], fleet: list[dict]) -> dict:
    out = {k: v for k, v in body.items() if k not in ("uav", "max_uavs", "depot")}
    return out | {"depots": depots, "fleet": fleet}


def layouts() -> dict[str, dict]:
    uni = json.loads(generate_uniform(200, seed=1).model_dump_json(exclude_none=True))
    wide = json.loads(
        generate_uniform(300, seed=1, side_m=6000.0).model_dump_json(exclude_none=True)
    )
    remote = json.loads(
        generate_uniform(200, seed=1, remote=[(5500.0, 500.0)]).model_dump_json(exclude_none=True)
    )
    edge = json.loads(
        generate_layout(400, 80, seed=1, depot=(0.0, 0.0)).model_dump_json(exclude_none=True)
    )
    small = [
        {"id": "quad", "depot": "a", "count": 3, "uav": {"battery_wh": 9.435}},
        {"id": "wing", "depot": "b", "count": 4, "uav": WING},
    ]
    return {
        "remote sensor": remote,
        "edge depot, 9.4 Wh": edge | {"uav": {"battery_wh": 9.435}},
        "small battery, max 3": uni | {"uav": {"battery_wh": 9.0}, "max_uavs": 3},
        "fleet, edge": as_fleet(edge, TWO_DEPOTS, small),
        "fleet, remote": as_fleet(
            remote, TWO_DEPOTS, [{**small[0], "uav": {"battery_wh": 60.0}}, small[1]]
        ),
        "fleet, 6 km, 3 depots": as_fleet(
            wide,
            [
                {"id": "a", "x": 0.0, "y": 0.0},
                {"id": "b", "x": 6000.0, "y": 6000.0},
                {"id": "c", "x": 0.0, "y": 6000.0},
            ],
            [
                {"id": "q", "depot": "a", "count": 5, "uav": {"battery_wh": 60.0}},
                {"id": "w", "depot": "b", "count": 5, "uav": {**WING, "battery_wh": 80.0}},
                {
                    "id": "h",
                    "depot": "c",
                    "count": 2,
                    "uav": {"battery_wh": 100.0, "storage_mb": 100.0, "altitude_m": 40.0},
                },
            ],
        ),
    }


@pytest.mark.parametrize("name", list(layouts()))
def test_no_plan_holds_a_route_a_drone_cannot_fly(name):
    body = layouts()[name] | {"time_limit_s": 30.0}  # a cap: the search converges first
    req = parse_layout(body)
    plan = plan_layout(req)
    assert plan.summary.solver.stopped_by == "converged"
    assert plan.summary.violations == []
    storage = {f.id: f.uav.storage_mb for f in req.fleet_list()}
    for r in plan.routes:
        assert r.battery_used <= 1 + 1e-9 and r.data_mb <= storage[r.uav_type] + 1e-9
    rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
    assert [p for p in rc.problems if "unassigned" not in p] == []
    if name in (
        "remote sensor",
        "edge depot, 9.4 Wh",
        "fleet, remote",
        "fleet, 6 km, 3 depots",
    ):  # room for everything: nothing is left out
        assert plan.unassigned == []


def test_the_fleet_start_leaves_out_nothing_that_fits():
    """A random-order greedy insertion filled every battery with detours and left three
    hover points out of the 6 km, three-depot fleet; a search stopped by the clock then
    reported them as uav_limit. The start reinserts them after its descent."""
    import numpy as np

    from uavwpt.solvers.pipeline import stages_before_routing
    from uavwpt.solvers.prepare import layout_of
    from uavwpt.solvers.routing import seed_rng
    from uavwpt.solvers.routing.encoding import kernel_args
    from uavwpt.solvers.routing.fleet import fleet_rows, greedy_start, split_fleet

    problem = stages_before_routing(layout_of(parse_layout(layouts()["fleet, 6 km, 3 depots"])))[2]
    nodes, unroutable = split_fleet(problem)
    assert not unroutable
    rtype = fleet_rows(problem, nodes)
    depots = np.array([problem.types[t].depot for t in rtype])
    seed_rng(0)
    _, _, out = greedy_start(problem, nodes, rtype, depots, kernel_args(problem), 16)
    assert out == 0
