"""The one evaluator: route-level checks shared by the plan evaluator and the MCP tool."""

import numpy as np

from uavwpt.schema.params import J_PER_WH
from uavwpt.solvers.agentic.models import Instance
from uavwpt.solvers.agentic.tools import evaluate_routes
from uavwpt.solvers.evaluate import evaluate, fleet_violations, route_violations
from uavwpt.solvers.hover_points import choose_hover_points
from uavwpt.solvers.prepare import layout_of
from uavwpt.solvers.routing.problem import RoutingProblem


def test_route_violations_name_battery_and_storage():
    assert route_violations("uav 0", 10 * J_PER_WH, 5.0, 10 * J_PER_WH, 5.0) == []
    kinds = [v.kind for v in route_violations("uav 0", 11 * J_PER_WH, 6.0, 10 * J_PER_WH, 5.0)]
    assert kinds == ["battery", "storage"]


def test_too_many_uavs_is_a_violation_of_both_evaluators(small_layout):
    assert fleet_violations(3, None) == [] and fleet_violations(3, 3) == []
    assert [v.kind for v in fleet_violations(4, 3)] == ["too_many_uavs"]
    layout = layout_of(small_layout)
    hp = choose_hover_points(layout)
    routes = [[k] for k in range(hp.xy.shape[0])]
    ev = evaluate(layout, small_layout.params, hp.xy, hp.ids, hp.labels, routes, max_uavs=2)
    assert "too_many_uavs" in [v.kind for v in ev.violations]
    xy = np.array([[0, 0], [10, 0], [0, 10], [10, 10]], dtype=float)
    p = RoutingProblem(xy, np.r_[0.0, 1, 1, 1], np.zeros(4), 10.0, 1000.0, 2)
    tool = evaluate_routes(Instance.of(p, 7.5), [[1], [2], [3]])
    assert not tool.feasible
    assert any(v.startswith("too_many_uavs") for v in tool.violations)
    assert evaluate_routes(Instance.of(p, 7.5), [[1, 2], [3]]).feasible
