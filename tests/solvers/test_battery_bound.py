"""Layouts unlike the paper's, where the battery binds: no returned route of any fast
method (heuristic, nn2opt, slm) is over battery or storage (by the independent recount),
every IoTD is served or unassigned with a reason, and nothing is unassigned where every
hover point fits alone and max_uavs is unset."""

import functools
import json
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uavwpt.recount import recount
from uavwpt.registry import default_runtime
from uavwpt.schema.errors import InvalidInput
from uavwpt.schema.params import UavParams
from uavwpt.schema.request import HoverPointSpec, Iotd, LayoutRequest, Point
from uavwpt.solvers.generate import generate_uniform
from uavwpt.solvers.pipeline import plan_layout
from uavwpt.solvers.routing.heuristic import solve_heuristic


@st.composite
def layouts(draw) -> LayoutRequest:
    rng = np.random.default_rng(draw(st.integers(0, 2**31)))
    n = draw(st.integers(8, 60))
    side = draw(st.sampled_from([300.0, 1000.0, 2500.0]))
    if draw(st.booleans()):  # clustered, spread 4..80 m
        centres = rng.uniform(0, side, (max(1, n // 4), 2))
        xy = centres[rng.integers(0, len(centres), n)] + rng.normal(
            0, draw(st.floats(4.0, 80.0)), (n, 2)
        )
    else:
        xy = rng.uniform(0, side, (n, 2))
    for _ in range(draw(st.integers(0, 2))):  # remote sensors, kilometres out
        xy = np.vstack([xy, rng.uniform(side, side + draw(st.floats(500, 5000)), 2)])
    depot = draw(st.sampled_from(["centre", "corner", "edge", "inside"]))
    d = {
        "centre": (side / 2, side / 2),
        "corner": (0.0, 0.0),
        "edge": (side / 2, 0.0),
        "inside": tuple(rng.uniform(0, side, 2)),
    }[depot]
    iotds = [
        Iotd(id=i, x=float(x), y=float(y), data_mb=float(rng.uniform(0.2, 0.5)))
        for i, (x, y) in enumerate(xy)
    ]
    k = draw(st.integers(1, min(20, len(iotds))))
    return LayoutRequest(
        depot=Point(x=float(d[0]), y=float(d[1])),
        iotds=iotds,
        hover_points=HoverPointSpec(count=k),
        uav=UavParams(
            battery_wh=draw(st.floats(3.0, 60.0)),
            storage_mb=draw(st.sampled_from([2.0, 5.0, 50.0])),
        ),
        max_uavs=draw(st.one_of(st.none(), st.integers(1, 6))),
    )


def fits_alone(req: LayoutRequest, plan) -> bool:
    """Whether every hover point of the plan can be served by one UAV on its own."""
    u = req.uav
    for h in plan.hover_points:
        out_back = 2 * np.hypot(h.x - req.depot.x, h.y - req.depot.y)
        if out_back * u.flight_j_per_m + h.energy_j > u.battery_j or h.data_mb > u.storage_mb:
            return False
    return True


@functools.cache
def slm():
    return default_runtime(Path(__file__).resolve().parents[2] / "models")


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(req=layouts(), method=st.sampled_from(["heuristic", "nn2opt", "slm"]))
def test_no_route_over_battery_or_storage(req, method):
    try:
        plan = plan_layout(
            req, method=method, time_limit_s=2.0, slm=slm() if method == "slm" else None
        )
    except InvalidInput:  # the battery cannot reach the nearest IoTD: a 422, not a plan
        return
    body, out = json.loads(req.model_dump_json()), json.loads(plan.model_dump_json())
    rc = recount(body, out)
    over = [p for p in rc.problems if "over the" in p or "visited" in p or "served" in p]
    assert not over, over
    assert not [v for v in plan.summary.violations if v.kind in ("battery", "storage")]
    served = {a.iotd_id for a in plan.allocations}
    for u in plan.unassigned:
        assert u.reason and u.id not in served
    assert served | {u.id for u in plan.unassigned} == {d.id for d in req.iotds}
    if req.max_uavs is None:
        assert not [u for u in plan.unassigned if "max_uavs" in u.reason]
        if fits_alone(req, plan):
            assert not [u for u in plan.unassigned if "alone" in u.reason]


def test_remote_sensor_layout_is_flown_whole():
    """A sensor far out: 200 uniform IoTDs and one at (6500, 500), auto K. The savings
    start, the first descent and every later step keep each route within the battery."""
    from uavwpt.schema.request import HoverPointSpec
    from uavwpt.solvers.pipeline import stages_before_routing
    from uavwpt.solvers.prepare import layout_of

    req = generate_uniform(200, seed=0, remote=[(6500.0, 500.0)])
    p = stages_before_routing(
        layout_of(req.model_copy(update={"hover_points": HoverPointSpec(count=41)}))
    )[2]
    assert p.alone_fits()[1:].all()
    for n in (0, 200, 1000):
        res = solve_heuristic(p, time_limit_s=60, seed=0, max_iterations=n)
        assert all(p.route_fits(r) for r in res.routes), n
        assert not res.unrouted
        assert sorted(i for r in res.routes for i in r) == list(range(1, p.n_hovers + 1))
