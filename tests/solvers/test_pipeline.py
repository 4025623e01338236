import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uavwpt.recount import recount
from uavwpt.schema.request import HoverPointSpec, LayoutRequest, parse_layout
from uavwpt.solvers.evaluate import evaluate
from uavwpt.solvers.hover_points import choose_hover_points
from uavwpt.solvers.pipeline import plan_layout
from uavwpt.solvers.prepare import layout_of


def as_dicts(req: LayoutRequest, plan) -> tuple[dict, dict]:
    return json.loads(req.model_dump_json()), json.loads(plan.model_dump_json())


def check_accounting(req: LayoutRequest, plan) -> None:
    ids = [d.id for d in req.iotds]
    allocated = [a.iotd_id for a in plan.allocations]
    left = [u.id for u in plan.unassigned]
    assert sorted(allocated + left, key=str) == sorted(ids, key=str)  # none lost, none twice
    assert all(u.reason for u in plan.unassigned)
    in_hovers = sorted((i for h in plan.hover_points for i in h.iotd_ids), key=str)
    assert in_hovers == sorted(allocated, key=str)
    s = plan.summary
    assert s.total_length_m == pytest.approx(sum(r.length_m for r in plan.routes))
    assert s.total_energy_wh * 3600 == pytest.approx(sum(r.energy_j.total for r in plan.routes))
    e = s.energy_wh
    assert e.total == pytest.approx(e.flight + e.hover + e.transfer)
    for r in plan.routes:
        parts = r.energy_j
        assert parts.total == pytest.approx(parts.flight + parts.hover + parts.transfer)
    visited = sum(r.energy_j.hover + r.energy_j.transfer for r in plan.routes)
    assert visited == pytest.approx(sum(h.energy_j for h in plan.hover_points))
    assert s.feasible == (not s.violations and not plan.unassigned)


def test_paper_layout_plan_is_feasible_and_recounts(paper_layout):
    plan = plan_layout(paper_layout, time_limit_s=0.3)
    check_accounting(paper_layout, plan)
    assert plan.summary.feasible
    assert 90 <= plan.summary.hover_point_count <= 100
    assert plan.summary.uav_count >= 4  # 173 MB of data, 50 MB per UAV
    rc = recount(*as_dicts(paper_layout, plan))
    assert rc.feasible, rc.problems
    assert rc.total_energy_j == pytest.approx(plan.summary.total_energy_wh * 3600, rel=1e-9)
    assert set(plan.summary.timings_ms) >= {"cluster", "allocate", "route", "evaluate"}


def test_heuristic_beats_the_baseline(paper_layout):
    """Counted in work (the search converges well inside the cap), not in speed."""
    ours = plan_layout(paper_layout, method="heuristic", time_limit_s=60)
    assert ours.summary.solver.stopped_by == "converged"
    base = plan_layout(paper_layout, method="nn2opt")
    assert base.summary.feasible
    assert ours.summary.total_length_m < base.summary.total_length_m * 0.97


def test_a_uav_cap_too_small_is_reported(paper_layout):
    req = paper_layout.model_copy(update={"max_uavs": 2})
    plan = plan_layout(req, time_limit_s=0.2)
    assert not plan.summary.feasible
    assert plan.summary.uav_count <= 2
    assert plan.unassigned and all("max_uavs=2" in u.reason for u in plan.unassigned)
    assert {u.code for u in plan.unassigned} == {"uav_limit"}
    assert all(u.hover_point_id is not None for u in plan.unassigned)
    check_accounting(req, plan)


def test_explicit_hover_points_skip_clustering(small_layout):
    req = small_layout
    pts = [{"id": f"h{k}", "x": 100.0 * k, "y": 500.0} for k in range(1, 10)]
    body = json.loads(req.model_dump_json()) | {"hover_points": {"points": pts}}
    plan = plan_layout(parse_layout(body), time_limit_s=0.2)
    assert {h.id for h in plan.hover_points} <= {p["id"] for p in pts}
    check_accounting(req, plan)
    assigned = [{"id": "only", "x": 500.0, "y": 500.0, "iotd_ids": [d.id for d in req.iotds]}]
    body["hover_points"] = {"points": assigned}
    plan = plan_layout(parse_layout(body), time_limit_s=0.2)
    # one hover point for IoTDs hundreds of metres away cannot be served by one battery
    assert not plan.summary.feasible
    assert plan.unassigned and "exceeds one battery" in plan.unassigned[0].reason
    assert {u.code for u in plan.unassigned} == {"battery_exceeded_alone"}
    assert {u.hover_point_id for u in plan.unassigned} == {"only"}


def test_auto_k_picks_hover_points_and_says_how(small_layout):
    plan = plan_layout(small_layout, time_limit_s=0.2)
    assert plan.summary.feasible
    assert "auto K" in plan.summary.notes[0]
    check_accounting(small_layout, plan)


def test_same_request_same_hover_points(small_layout):
    req = small_layout.model_copy(update={"hover_points": HoverPointSpec(count=12)})
    a = choose_hover_points(layout_of(req))
    b = choose_hover_points(layout_of(req))
    np.testing.assert_array_equal(a.xy, b.xy)
    np.testing.assert_array_equal(a.labels, b.labels)


def test_the_evaluator_lists_every_violation(small_layout):
    req = small_layout.model_copy(update={"hover_points": HoverPointSpec(count=12)})
    layout = layout_of(req)
    hp = choose_hover_points(layout)
    k = hp.xy.shape[0]
    labels = hp.labels.copy()
    labels[0] = -1
    routes = [list(range(k))[: k - 1], [0]]  # hover 0 twice, the last one never
    ev = evaluate(layout, req.params, hp.xy, hp.ids, labels, routes)
    kinds = {v.kind for v in ev.violations}
    assert {"iotd_unserved", "hover_visited_twice", "hover_not_visited"} <= kinds
    tiny = req.params.model_copy(
        update={"uav": req.uav.model_copy(update={"battery_wh": 0.5, "storage_mb": 1.0})}
    )
    ev = evaluate(layout, tiny, hp.xy, hp.ids, hp.labels, [list(range(k))])
    assert {"battery", "storage"} <= {v.kind for v in ev.violations}
    short = np.full(k, 1e-3)
    ev = evaluate(layout, req.params, hp.xy, hp.ids, hp.labels, [list(range(k))], short)
    assert "charge_too_short" in {v.kind for v in ev.violations}


iotd = st.tuples(st.floats(0, 600), st.floats(0, 600), st.floats(0.05, 3.0))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.lists(iotd, min_size=1, max_size=40),
    st.floats(2.0, 40.0),
    st.floats(2.0, 60.0),
    st.one_of(st.none(), st.integers(1, 4)),
    st.one_of(st.none(), st.integers(1, 15)),
    st.sampled_from(["heuristic", "nn2opt"]),
)
def test_random_layouts_are_planned_or_explained(pts, battery, storage, max_uavs, k, method):
    body = {
        "depot": {"x": 300.0, "y": 300.0},
        "iotds": [{"id": i, "x": x, "y": y, "data_mb": d} for i, (x, y, d) in enumerate(pts)],
        "uav": {"battery_wh": battery, "storage_mb": storage},
        "max_uavs": max_uavs,
    }
    if k is not None:
        body["hover_points"] = {"count": min(k, len(pts))}
    try:
        req = parse_layout(body)
        plan = plan_layout(req, method=method, time_limit_s=0.05)
    except ValueError as exc:  # only the documented bad-input case here
        assert "uav.battery_wh" in str(exc)
        return
    check_accounting(req, plan)
    rc = recount(*as_dicts(req, plan))
    assert rc.feasible == plan.summary.feasible, rc.problems
    if not plan.summary.feasible:
        assert plan.unassigned or plan.summary.violations
