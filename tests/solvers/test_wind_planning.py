"""Plans in wind through the whole pipeline: zero wind plans as still air, legs priced in
the wind's direction, timelines flown at ground speed, grounded types and legs no airspeed
flies left out as wind_limit, and every bad wind or power model a 422 naming its field."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from uavwpt.schema.errors import InvalidInput
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import air_legs, flown_in, plan_layout, solve
from uavwpt.solvers.prepare import prepare
from uavwpt.solvers.wind.power import RotaryWingPower

FIELD_ZEROS = [
    {"x": 0.0, "y": 0.0, "u_mps": 0.0, "v_mps": 0.0},
    {"x": 900.0, "y": 0.0, "u_mps": 0.0, "v_mps": 0.0},
    {"x": 0.0, "y": 900.0, "u_mps": 0.0, "v_mps": 0.0},
]


def layout(**extra: object) -> dict:
    """Forty IoTDs in four clumps round a depot at the centre: the search converges."""
    rng = np.random.default_rng(7)
    centres = [(150.0, 500.0), (850.0, 500.0), (500.0, 150.0), (500.0, 850.0)]
    iotds = [
        {"id": f"{c}-{i}", "x": float(x), "y": float(y), "data_mb": 0.5}
        for c, (cx, cy) in enumerate(centres)
        for i, (x, y) in enumerate(rng.normal((cx, cy), 30.0, (10, 2)))
    ]
    body = {"depot": {"x": 500.0, "y": 500.0}, "iotds": iotds, "time_limit_s": 30.0}
    return body | extra


def plan_of(body: dict):  # type: ignore[no-untyped-def]
    return plan_layout(parse_layout(json.dumps(body)))


def routes_of(plan) -> list[list]:  # type: ignore[no-untyped-def]
    return [r.hover_point_ids for r in plan.routes]


@pytest.mark.parametrize(
    "wind",
    [{"speed_mps": 0.0, "from_deg": 123.0}, {"u_mps": 0.0, "v_mps": 0.0}, {"points": FIELD_ZEROS}],
)
def test_zero_wind_plans_what_still_air_plans(wind: dict) -> None:
    still = plan_of(layout())
    calm = plan_of(layout(wind=wind))
    assert prepare(parse_layout(json.dumps(layout(wind=wind)))).air is None
    assert still.summary.solver.stopped_by == "converged"
    assert routes_of(calm) == routes_of(still)
    assert calm.summary.total_energy_wh == still.summary.total_energy_wh
    assert [s.airspeed_mps for r in calm.routes for s in r.steps] == [None] * sum(
        len(r.steps) for r in calm.routes
    )
    assert calm.summary.wind is not None and still.summary.wind is None


def test_a_leg_costs_its_flight_power_over_its_ground_speed() -> None:
    req = parse_layout(json.dumps(layout(wind={"u_mps": 4.0, "v_mps": 0.0})))
    lay = prepare(req)
    from uavwpt.solvers.hover_points import HoverPoints

    xy = np.array([[0.0, 0.0], [300.0, 0.0], [300.0, 400.0]])
    hp = HoverPoints(xy=xy, labels=np.zeros(lay.n, np.int64), ids=["a", "b", "c"])
    from uavwpt.solvers.airspace.legs import Legs
    from uavwpt.solvers.wind.layout_air import flight_metres

    assert lay.air is not None
    points = Legs(np.vstack([hp.xy, lay.depots_xy]), None)
    metres = flight_metres(lay.air, [lay.params.uav], points)
    v, w = 10.0, 4.0  # the default type's airspeed; the wind blows towards +x
    assert metres[0][0, 1] == pytest.approx(300.0 * v / (v + w), rel=1e-12)
    assert metres[0][1, 0] == pytest.approx(300.0 * v / (v - w), rel=1e-12)
    cross = 400.0 * v / math.sqrt(v * v - w * w)
    assert metres[0][1, 2] == pytest.approx(cross, rel=1e-12)
    assert metres[0][2, 1] == pytest.approx(cross, rel=1e-12)
    # routing's legs: their mean both ways, on which every closed route costs the same
    mean = air_legs(lay, hp, None)
    assert mean is not None
    np.testing.assert_array_equal(mean[0], mean[0].T)
    rng = np.random.default_rng(3)
    for _ in range(50):
        tour = np.r_[3, rng.permutation(3)[: rng.integers(1, 4)], 3]
        flown = metres[0][tour[:-1], tour[1:]].sum()
        assert mean[0][tour[:-1], tour[1:]].sum() == pytest.approx(flown, rel=1e-12)


@pytest.mark.parametrize("from_deg", [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0])
def test_plans_in_wind_from_every_direction_hold_in_it(from_deg: float) -> None:
    plan = plan_of(layout(wind={"speed_mps": 6.0, "from_deg": from_deg}))
    assert plan.summary.feasible
    assert not plan.unassigned
    for r in plan.routes:
        assert r.battery_used <= 1 + 1e-9
        for a, b in zip(r.steps, r.steps[1:], strict=False):
            assert a.airspeed_mps == pytest.approx(10.0)
            leg = math.hypot(b.x - a.x, b.y - a.y)
            assert b.arrival_s - a.departure_s == pytest.approx(leg / a.ground_speed_mps)
        assert r.steps[-1].airspeed_mps is None


def test_the_still_air_plan_runs_short_where_the_wind_plan_holds() -> None:
    tight = {"battery_wh": 5.0}
    still = prepare(parse_layout(layout(uav=tight)))
    windy = prepare(parse_layout(layout(uav=tight, wind={"speed_mps": 8.0, "from_deg": 270.0})))
    planned = solve(windy)
    assert planned.evaluation.feasible and not planned.unassigned
    flown = flown_in(windy, solve(still))
    assert not flown.feasible
    assert {v.kind for v in flown.violations} == {"battery"}
    assert max(flown.battery_used) > 1.0 >= max(planned.evaluation.battery_used) - 1e-9


def test_a_rotary_wing_type_flies_its_cheapest_airspeed_and_hovers_at_p_of_w() -> None:
    model = {"kind": "rotary_wing"}
    plan = plan_of(layout(uav={"power_model": model}, wind={"u_mps": 0.0, "v_mps": 8.0}))
    assert plan.summary.feasible
    speeds = {round(s.airspeed_mps, 6) for r in plan.routes for s in r.steps[:-1]}
    assert len(speeds) > 1 and all(0 < v <= 30.0 for v in speeds)
    # the hover energy is priced at P(8 m/s), not at hover_power_w
    hover = plan.hover_points[0]
    p8 = float(RotaryWingPower().power_w(8.0))
    transmit = 10.0
    expected = (p8 + transmit) * hover.charge_s + p8 * hover.collect_s
    assert hover.energy_j == pytest.approx(expected, rel=1e-9)


def test_a_type_over_its_wind_limit_leaves_its_work_as_wind_limit() -> None:
    plan = plan_of(layout(uav={"max_wind_mps": 5.0}, wind={"speed_mps": 6.0, "from_deg": 10.0}))
    assert not plan.routes
    assert {u.code for u in plan.unassigned} == {"wind_limit"}
    assert len(plan.unassigned) == 40


def test_a_fleet_flies_the_type_the_wind_allows() -> None:
    body = layout(wind={"speed_mps": 6.0, "from_deg": 200.0})
    body.pop("depot")
    body["depots"] = [{"id": "d", "x": 500.0, "y": 500.0}]
    body["fleet"] = [
        {"id": "light", "depot": "d", "count": 4, "uav": {"max_wind_mps": 4.0}},
        {"id": "heavy", "depot": "d", "count": 4, "uav": {"battery_wh": 40.0}},
    ]
    plan = plan_of(body)
    assert plan.routes and not plan.unassigned
    assert {r.uav_type for r in plan.routes} == {"heavy"}
    assert plan.summary.feasible


def test_legs_no_airspeed_can_fly_leave_their_hover_points_out() -> None:
    plan = plan_of(layout(wind={"speed_mps": 12.0, "from_deg": 90.0}))
    assert not plan.routes
    assert {u.code for u in plan.unassigned} == {"wind_limit"}


def test_a_field_that_varies_across_the_layout_is_flown_piece_by_piece() -> None:
    points = [
        {"x": 0.0, "y": 0.0, "u_mps": 6.0, "v_mps": 0.0},
        {"x": 1000.0, "y": 0.0, "u_mps": -2.0, "v_mps": 3.0},
        {"x": 0.0, "y": 1000.0, "u_mps": 0.0, "v_mps": -5.0},
        {"x": 1000.0, "y": 1000.0, "u_mps": 4.0, "v_mps": 4.0},
    ]
    plan = plan_of(layout(wind={"points": points}))
    assert plan.summary.feasible and not plan.unassigned
    grounds = [s.ground_speed_mps for r in plan.routes for s in r.steps[:-1]]
    assert max(grounds) - min(grounds) > 2.0


BAD = [
    ({"wind": {"speed_mps": -1.0, "from_deg": 0.0}}, "wind.speed_mps"),
    ({"wind": {"speed_mps": 101.0, "from_deg": 0.0}}, "wind.speed_mps"),
    ({"wind": {"speed_mps": 5.0, "from_deg": 360.0}}, "wind.from_deg"),
    ({"wind": {"speed_mps": 5.0, "from_deg": -0.5}}, "wind.from_deg"),
    ({"wind": {"u_mps": float("nan"), "v_mps": 0.0}}, "wind.u_mps"),
    ({"wind": {"u_mps": 80.0, "v_mps": 80.0}}, "wind"),
    ({"wind": {"speed_mps": 5.0, "from_deg": 10.0, "u_mps": 1.0, "v_mps": 1.0}}, "wind"),
    ({"wind": {"speed_mps": 5.0}}, "wind"),
    ({"wind": {"points": FIELD_ZEROS[:2]}}, "wind.points"),
    ({"wind": {"points": [FIELD_ZEROS[0], FIELD_ZEROS[0], FIELD_ZEROS[1]]}}, "wind.points"),
    (
        {"wind": {"points": [p | {"x": 300.0 * i, "y": 0.0} for i, p in enumerate(FIELD_ZEROS)]}},
        "wind.points",
    ),
    ({"uav": {"power_model": {"kind": "rotary_wing", "induced_w": 0.0}}}, "uav.power_model"),
    (
        {"uav": {"power_model": {"kind": "rotary_wing", "air_density": -1.0}}},
        "uav.power_model",
    ),
    (
        {
            "uav": {
                "power_model": {
                    "kind": "rotary_wing",
                    "min_airspeed_mps": 20.0,
                    "max_airspeed_mps": 10.0,
                }
            }
        },
        "uav.power_model",
    ),
    (
        {
            "uav": {
                "power_model": {"kind": "table", "airspeed_mps": [0, 5, 5], "power_w": [1, 2, 3]}
            }
        },
        "uav.power_model",
    ),
    (
        {"uav": {"power_model": {"kind": "table", "airspeed_mps": [0, 5], "power_w": [1, 0]}}},
        "uav.power_model",
    ),
    (
        {"uav": {"power_model": {"kind": "table", "airspeed_mps": [0, 5], "power_w": [1]}}},
        "uav.power_model",
    ),
    ({"uav": {"power_model": {"kind": "jet"}}}, "uav.power_model"),
    ({"uav": {"max_wind_mps": 0.0}}, "uav.max_wind_mps"),
]


@pytest.mark.parametrize(("extra", "field"), BAD)
def test_a_bad_wind_or_power_model_is_invalid_input_naming_its_field(
    extra: dict, field: str
) -> None:
    with pytest.raises(InvalidInput) as err:
        prepare(parse_layout(layout(**extra)))
    locs = [e.loc for e in err.value.errors]
    assert any(loc.startswith(field) for loc in locs), locs


@pytest.mark.parametrize("method", ["heuristic", "nn2opt", "slm", "agentic"])
def test_every_planner_plans_round_a_zone_in_the_wind(method: str) -> None:
    from pathlib import Path

    from uavwpt.recount import recount
    from uavwpt.registry import default_runtime

    zone = [[[450.0, 250.0], [550.0, 250.0], [550.0, 420.0], [450.0, 420.0], [450.0, 250.0]]]
    body = layout(
        wind={"speed_mps": 5.0, "from_deg": 300.0},
        uav={"power_model": {"kind": "rotary_wing"}},
        no_fly_zones=[{"id": "z", "polygon": {"type": "Polygon", "coordinates": zone}}],
    )
    models = Path(__file__).resolve().parents[2] / "models"
    slm = default_runtime(models) if method == "slm" else None
    plan = plan_layout(parse_layout(body), method=method, time_limit_s=3, slm=slm)
    assert plan.summary.solver.method == method
    assert plan.summary.feasible and not plan.unassigned
    assert any(s.type == "via" for r in plan.routes for s in r.steps)
    assert all(s.airspeed_mps is not None for r in plan.routes for s in r.steps[:-1])
    request = parse_layout(body).model_dump(mode="json")
    found = recount(request, json.loads(plan.model_dump_json()))
    assert found.feasible, found.problems[:3]


def test_the_mcp_instance_carries_the_directed_legs() -> None:
    from uavwpt.solvers.agentic.models import Instance
    from uavwpt.solvers.pipeline import stages_before_routing

    rotary = {"power_model": {"kind": "rotary_wing"}}
    lay = prepare(parse_layout(layout(wind={"u_mps": 5.0, "v_mps": 2.0}, uav=rotary)))
    _, _, problem = stages_before_routing(lay)
    assert problem.directed
    again = Instance.of(problem, lay.params.uav.flight_j_per_m).problem()
    np.testing.assert_array_equal(again.dist, problem.dist)
    route = list(range(1, problem.n_hovers + 1))[:6]
    assert again.route_length(route) == problem.route_length(route)
    assert again.route_length(route) != again.route_length(route[::-1])


def _replan_body(wind: dict | None, battery_left_wh: float | None = None) -> dict:
    from pathlib import Path

    examples = Path(__file__).resolve().parents[2] / "docs" / "examples"
    body = json.loads((examples / "replan-layout.json").read_text())
    body["previous_plan"] = json.loads((examples / "replan-plan.json").read_text())
    body["fleet_state"] = json.loads((examples / "replan-state.json").read_text())
    if battery_left_wh is not None:
        body["fleet_state"][0]["battery_left_wh"] = battery_left_wh
    return body if wind is None else body | {"wind": wind}


def test_a_replan_in_a_new_wind_costs_the_remaining_legs_in_it() -> None:
    from uavwpt.recount import recount

    still = plan_of(_replan_body(None))
    body = _replan_body({"speed_mps": 9.0, "from_deg": 200.0})
    windy = plan_of(body)
    assert windy.summary.feasible and not windy.unassigned
    assert windy.summary.total_energy_wh > still.summary.total_energy_wh
    flying = [r for r in windy.routes if r.status == "flying"]
    assert flying and all(s.ground_speed_mps for r in flying for s in r.steps[:-1])
    found = recount(parse_layout(body).model_dump(mode="json"), json.loads(windy.model_dump_json()))
    assert found.feasible, found.problems[:3]


def test_a_flying_pack_is_checked_against_the_new_wind() -> None:
    wind = {"speed_mps": 9.0, "from_deg": 200.0}
    home = next(r for r in plan_of(_replan_body(wind)).routes if r.uav == 0)
    need_wh = home.energy_j.total / 3600.0
    # a pack short of that: in the wind it sheds a hover point and still lands
    short = plan_of(_replan_body(wind, battery_left_wh=need_wh * 0.9))
    assert short.summary.feasible and not short.unassigned
    mine = next(r for r in short.routes if r.uav == 0)
    assert len(mine.hover_point_ids) < len(home.hover_point_ids)
    assert mine.battery_used <= 1.0
    # one that cannot bring it home into the wind is a battery violation, not a silent plan
    empty = plan_of(_replan_body(wind, battery_left_wh=need_wh * 0.2))
    assert [v.kind for v in empty.summary.violations] == ["battery"]
    assert empty.summary.violations[0].subject == "uav 0"


def _latlon_layout(lat0: float, lon0: float, wind: dict) -> dict:
    """Thirty IoTDs within about 1 km of (lat0, lon0), in lat/lon."""
    rng = np.random.default_rng(11)
    north = rng.uniform(-900.0, 900.0, 30) / 111_320.0
    east = rng.uniform(-900.0, 900.0, 30) / (111_320.0 * math.cos(math.radians(lat0)))
    lons = (lon0 + east + 180.0) % 360.0 - 180.0
    iotds = [
        {"id": i, "lat": float(lat0 + n), "lon": float(e), "data_mb": 0.4}
        for i, (n, e) in enumerate(zip(north, lons, strict=True))
    ]
    return {"depot": {"lat": lat0, "lon": lon0}, "iotds": iotds, "wind": wind, "seed": 1}


def _field_round(lat0: float, lon0: float, u: float, v: float) -> dict:
    ring = [(-0.02, -0.05), (0.02, -0.05), (0.02, 0.05), (-0.02, 0.05)]
    points = []
    for dlat, dlon in ring:
        lon = (lon0 + dlon / max(0.02, math.cos(math.radians(lat0))) + 180.0) % 360.0 - 180.0
        points.append({"lat": min(89.999, lat0 + dlat), "lon": lon, "u_mps": u, "v_mps": v})
    return {"points": points}


@pytest.mark.parametrize(
    ("lat0", "lon0", "wind"),
    [
        (89.95, 20.0, {"speed_mps": 6.0, "from_deg": 0.0}),
        (-89.9, -120.0, _field_round(-89.9, -120.0, 3.0, -4.0)),
        (10.0, 179.995, {"u_mps": -5.0, "v_mps": 2.0}),
        (-45.0, -179.99, _field_round(-45.0, -179.99, 4.0, 4.0)),
    ],
)
def test_latlon_wind_near_the_poles_and_across_the_antimeridian(
    lat0: float, lon0: float, wind: dict
) -> None:
    from uavwpt.recount import recount

    body = _latlon_layout(lat0, lon0, wind)
    plan = plan_of(body)
    assert plan.summary.feasible and not plan.unassigned
    assert all(s.ground_speed_mps for r in plan.routes for s in r.steps[:-1])
    found = recount(parse_layout(body).model_dump(mode="json"), json.loads(plan.model_dump_json()))
    assert found.feasible, found.problems[:3]


def test_a_field_in_latlon_is_turned_onto_the_frame_at_each_point() -> None:
    from uavwpt.solvers.wind.field import WindField

    body = _latlon_layout(89.9, 0.0, _field_round(89.9, 0.0, 0.0, 5.0))
    lay = prepare(parse_layout(body))
    assert lay.air is not None and isinstance(lay.air.wind, WindField)
    # a wind towards true north everywhere: on the frame, towards the pole from each point
    pole = np.array(lay.frame.to_xy(90.0, 0.0)).ravel()
    towards = pole - lay.air.wind.xy
    towards /= np.hypot(*towards.T)[:, None]
    np.testing.assert_allclose(lay.air.wind.uv / 5.0, towards, atol=1e-4)
