"""A re-plan after several events at once (a UAV lost, another's pack lower than its
timeline says, new IoTDs) is as good as planning the remaining work anew: its energy from
now on within 1% of the re-planner's own search from no routes with no price on changes
(`scratch_search`, a fixed number of rounds: no clock), with at most a tenth of the hover
points left moved between the UAVs that go on."""

from __future__ import annotations

import json

import numpy as np
import pytest

from uavwpt.flight_events import new_iotds
from uavwpt.outputs.fleet_state import fleet_state_at
from uavwpt.recount import recount
from uavwpt.schema.plan import Plan
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.pipeline import plan_layout
from uavwpt.solvers.prepare import prepare
from uavwpt.solvers.replanning.remaining import remaining_work
from uavwpt.solvers.replanning.replanner import scratch_search
from uavwpt.solvers.serving import allocate_by_type

K, SEED = 50, 1  # the paper's layout of 5 K IoTDs around K centres


def compound(body: dict, plan: Plan, seed: int) -> dict:
    """The re-plan request at 40% of the longest route: the flying UAV with the most left
    to fly lost, the next one's pack 25% below its timeline, 6 new IoTDs."""
    state = fleet_state_at(plan, 0.4 * max(r.steps[-1].arrival_s for r in plan.routes))
    flying = [s for s in state if s["status"] == "flying"]
    assert len(flying) >= 2
    left = {r.uav: len(r.hover_point_ids) for r in plan.routes}
    flying.sort(key=lambda s: (len(s["done"]) - left[s["route"]], s["route"]))
    flying[0].update(status="lost", position=None, battery_left_wh=None)
    flying[1]["battery_left_wh"] *= 0.75
    rng = np.random.default_rng(seed)
    return {k: v for k, v in body.items() if k != "hover_points"} | {
        "iotds": body["iotds"] + new_iotds(body["iotds"], 6, rng),
        "previous_plan": json.loads(plan.model_dump_json()),
        "fleet_state": state,
    }


@pytest.fixture(scope="module")
def case() -> tuple[dict, Plan]:
    body = json.loads(generate_layout(5 * K, K, seed=SEED).model_dump_json())
    plan = plan_layout(parse_layout(body), time_limit_s=30.0)
    assert plan.summary.solver.stopped_by == "converged"  # the same plan on any machine
    req = compound(body, plan, SEED)
    return req, plan_layout(parse_layout(req))


def test_a_compound_re_plan_is_within_1pc_of_planning_the_rest_anew(case) -> None:
    req, after = case
    layout = prepare(parse_layout(req))
    assert layout.previous is not None
    rem = remaining_work(layout, layout.previous)
    anew = scratch_search(layout, rem, allocate_by_type(rem.layout, rem.hp), layout.previous)
    assert after.changes is not None
    assert after.changes.energy_j <= 1.01 * anew.energy_j()
    going_on = {v.uav for v in rem.vehicles}
    moved = [m for m in after.changes.moved if m.from_route in going_on]
    assert len(moved) <= rem.hp.xy.shape[0] // 10


def test_a_compound_re_plan_keeps_every_check(case) -> None:
    req, after = case
    check = recount(json.loads(parse_layout(req).model_dump_json()), after.model_dump(mode="json"))
    assert [p for p in check.problems if "unassigned" not in p] == []
    assert not after.summary.violations
    ch = after.changes
    assert ch is not None and len(ch.lost) == 1
    assert ch.released_from_lost and ch.added
    flying = {s["route"]: s for s in req["fleet_state"] if s["status"] == "flying"}
    for r in after.routes:
        if r.uav in flying:
            s = flying[r.uav]
            assert r.status == "flying" and set(s["done"]) <= set(r.served_hover_point_ids)
            assert r.steps[0].battery_left_j == pytest.approx(s["battery_left_wh"] * 3600)
            assert r.steps[-1].battery_left_j >= r.reserve_j - 1e-6
    assert (
        ch.energy_j + ch.disruption_j * ch.change_count
        <= ch.repaired_energy_j + ch.disruption_j * ch.repaired_change_count + 1e-6
    )
