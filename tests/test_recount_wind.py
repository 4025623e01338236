"""The independent recount in wind and on power curves, from hand-made plans: each plan's
figures are worked out here from the case's own arithmetic (a headwind's P^F / (v - w), a
crosswind's P^F / sqrt(v^2 - w^2), a fine grid search for a curve's airspeed, a linear
field summed over 50 m pieces, a lat/lon point's wind turned by pyproj's meridian
convergence), the recount finds them right, and finds a wrong energy, a wrong arrival, an
airspeed over the maximum, a route of a grounded type and a still-air figure in a wind. The
pipeline's plans in a wind and in a lat/lon field recount clean."""

from __future__ import annotations

import copy
import itertools
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
from pyproj import Proj, Transformer
from scipy.interpolate import PchipInterpolator

from uavwpt.recount import cheapest_airspeed, power_curve, recount
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.geo.frame import LocalFrame, placed
from uavwpt.solvers.pipeline import plan_layout

Point = tuple[float, float]
J_PER_WH = 3600.0
CHARGE_S, COLLECT_S = 5.0, 2.0  # every hover point's, long enough for its IoTD's 0.1 MB
ROTARY = {"kind": "rotary_wing"}
# two minima of the cost per metre in a wind along the track (either side of 20 m/s)
TWO_DIPS = {
    "kind": "table",
    "airspeed_mps": [0.0, 5.0, 10.0, 15.0, 20.0, 25.0],
    "power_w": [160.0, 130.0, 110.0, 120.0, 160.0, 230.0],
}


@dataclass(frozen=True)
class Piece:
    """A straight piece as this test flies it: joules, seconds, airspeed, heading."""

    joules: float
    seconds: float
    airspeed_mps: float
    heading_deg: float


Flight = Callable[[Point, Point], Piece]


def request(uav: dict | None = None, wind: dict | None = None, **extra: Any) -> dict:
    """A request with defaults (one IoTD a hover point is added by `mission`)."""
    body: dict[str, Any] = {
        "depot": {"x": 0.0, "y": 0.0},
        "iotds": [{"id": "i0", "x": 1.0, "y": 1.0, "data_mb": 0.1}],
        "uav": uav or {},
        "wind": wind,
        **extra,
    }
    return body


def mission(
    body: dict,
    hover_xy: list[Point],
    flight: Flight,
    hover_w: float,
    frame: dict | None = None,
) -> tuple[dict, dict]:
    """The request (its IoTDs one under each hover point, parsed with its defaults) and a
    one-route plan depot -> hover points -> depot whose every figure follows from
    `flight` (each leg) and `hover_w` (the hover power)."""
    body = copy.deepcopy(body)
    body["iotds"] = [
        {"id": f"i{k}", **_at(xy, frame), "data_mb": 0.1} for k, xy in enumerate(hover_xy)
    ]
    req = json.loads(parse_layout(body).model_dump_json())
    uav = req["uav"]
    hover_j = (hover_w + uav["transmit_power_w"]) * CHARGE_S + hover_w * COLLECT_S
    stops = [(0.0, 0.0), *hover_xy, (0.0, 0.0)]
    steps, flown = _timeline(stops, flight, uav, hover_j)
    flight_j = sum(p.joules for p in flown)
    total = flight_j + hover_j * len(hover_xy)
    transfer = uav["transmit_power_w"] * CHARGE_S * len(hover_xy)
    route = {
        "uav": 0,
        "hover_point_ids": list(range(len(hover_xy))),
        "length_m": sum(math.dist(a, b) for a, b in itertools.pairwise(stops)),
        "flight_s": sum(p.seconds for p in flown),
        "duration_s": steps[-1]["arrival_s"],
        "data_mb": 0.1 * len(hover_xy),
        "energy_j": {
            "flight": flight_j,
            "hover": total - flight_j - transfer,
            "transfer": transfer,
            "total": total,
        },
        "battery_used": total / (uav["battery_wh"] * J_PER_WH),
        "steps": steps,
    }
    return req, _plan(req, hover_xy, hover_j, route, frame)


def _at(xy: Point, frame: dict | None) -> dict:
    """A position as the request gives it: x, y, or for a lat/lon frame its lat, lon."""
    if frame is None:
        return {"x": xy[0], "y": xy[1]}
    lon, lat = Transformer.from_crs(frame["crs"], "EPSG:4326", always_xy=True).transform(*xy)
    return {"lat": lat, "lon": lon}


def _timeline(
    stops: list[Point], flight: Flight, uav: dict, hover_j: float
) -> tuple[list[dict], list[Piece]]:
    """The steps start, hover..., end, and each leg flown."""
    steps, flown = [], []
    t = energy = dist = data = 0.0
    for j, here in enumerate(stops):
        if j > 0:
            piece = flight(stops[j - 1], here)
            flown.append(piece)
            t += piece.seconds
            energy += piece.joules
            dist += math.dist(stops[j - 1], here)
        hover = 0 < j < len(stops) - 1
        arrival = t
        if hover:
            t += CHARGE_S + COLLECT_S
            energy += hover_j
            data += 0.1
        leaving = flight(here, stops[j + 1]) if j + 1 < len(stops) else None
        air = (
            {}
            if leaving is None
            else {
                "airspeed_mps": leaving.airspeed_mps,
                "ground_speed_mps": math.dist(here, stops[j + 1]) / leaving.seconds,
                "heading_deg": leaving.heading_deg,
            }
        )
        steps.append(
            {
                "type": "hover" if hover else ("start" if j == 0 else "end"),
                "hover_point_id": j - 1 if hover else None,
                "x": here[0],
                "y": here[1],
                "altitude_m": uav["altitude_m"] if hover else 0.0,
                "arrival_s": arrival,
                "departure_s": t,
                "distance_m": dist,
                "energy_used_j": energy,
                "battery_left_j": uav["battery_wh"] * J_PER_WH - energy,
                "data_mb": data,
                **air,
            }
        )
    return steps, flown


def _plan(req: dict, hover_xy: list[Point], hover_j: float, route: dict, frame: dict | None):
    hovers = [
        {
            "id": k,
            "x": xy[0],
            "y": xy[1],
            "iotd_ids": [f"i{k}"],
            "data_mb": 0.1,
            "charge_s": CHARGE_S,
            "collect_s": COLLECT_S,
            "energy_j": hover_j,
        }
        for k, xy in enumerate(hover_xy)
    ]
    allocations = [
        {
            "iotd_id": f"i{k}",
            "hover_point_id": k,
            "x": xy[0],
            "y": xy[1],
            "charge_s": CHARGE_S,
            "collect_s": COLLECT_S,
        }
        for k, xy in enumerate(hover_xy)
    ]
    return {
        "depots": [{"id": "depot", "x": 0.0, "y": 0.0}],
        "hover_points": hovers,
        "routes": [route],
        "allocations": allocations,
        "unassigned": [],
        "summary": {"frame": frame or {"kind": "local"}, "wind": req["wind"]},
    }


def crabbed(w: Point, speed: Callable[[float, float], float], power: Callable) -> Flight:
    """Legs flown in a constant wind w at the airspeed speed(w_par, w_perp) chooses."""

    def flight(a: Point, b: Point) -> Piece:
        return _piece(a, b, [w], speed, power)

    return flight


def _piece(
    a: Point, b: Point, winds: list[Point], speed: Callable[[float, float], float], power
) -> Piece:
    """a -> b in len(winds) equal parts, the k-th flown in winds[k]."""
    length = math.dist(a, b)
    tx, ty = (b[0] - a[0]) / length, (b[1] - a[1]) / length
    joules = seconds = airspeed = east = north = 0.0
    for u, v in winds:
        w_par, w_perp = u * tx + v * ty, -u * ty + v * tx
        va = speed(w_par, w_perp)
        s = math.sqrt(va**2 - w_perp**2)
        dt = length / len(winds) / (s + w_par)
        joules += float(power(va)) * dt
        seconds += dt
        airspeed += va * dt
        east += (s * tx + w_perp * ty) * dt  # air velocity s t - w_perp n, n = (-ty, tx)
        north += (s * ty - w_perp * tx) * dt
    return Piece(joules, seconds, airspeed / seconds, math.degrees(math.atan2(east, north)) % 360)


def rotary_power(v: Any) -> Any:
    """Zeng 2019 eq. 12 with its table's parameters, as the paper writes it."""
    v = np.asarray(v, dtype=float)
    v0 = 4.03
    induced = np.sqrt(np.sqrt(1 + v**4 / (4 * v0**4)) - v**2 / (2 * v0**2))
    return (
        79.86 * (1 + 3 * v**2 / 120.0**2) + 88.63 * induced + 0.6 * 1.225 * 0.05 * 0.503 * v**3 / 2
    )


def grid_airspeed(power: Callable, hi: float) -> Callable[[float, float], float]:
    """The airspeed in [0, hi] with the least P / V_g: a 1e-4 m/s grid, then a 1e-8 m/s
    grid about its best."""

    def speed(w_par: float, w_perp: float) -> float:
        lo = abs(w_perp) + 1e-9
        v = np.linspace(lo, hi, int((hi - lo) / 1e-4) + 1)
        for _ in range(2):
            ground = np.sqrt(np.maximum(v**2 - w_perp**2, 0.0)) + w_par
            cost = np.where(ground > 0, power(v) / np.where(ground > 0, ground, 1.0), np.inf)
            k = int(np.argmin(cost))
            best = float(v[k])
            v = np.linspace(v[max(k - 2, 0)], v[min(k + 2, len(v) - 1)], 40_001)
        return best

    return speed


def fixed(speed: float) -> Callable[[float, float], float]:
    return lambda w_par, w_perp: speed


def problems(req: dict, plan: dict) -> list[str]:
    return recount(req, plan).problems


PF, V, PH = 75.0, 10.0, 50.0  # the default UAV's flight power, speed and hover power


def test_a_headwind_leg_costs_the_flight_power_over_the_airspeed_less_the_wind():
    body = request(wind={"speed_mps": 4.0, "from_deg": 90.0})  # from the east, u = -4

    def flight(a: Point, b: Point) -> Piece:
        length = math.dist(a, b)
        ground = V - 4.0 if b[0] > a[0] else V + 4.0  # east: into it
        return Piece(PF * length / ground, length / ground, V, 90.0 if b[0] > a[0] else 270.0)

    req, plan = mission(body, [(500.0, 0.0)], flight, PH)
    assert plan["routes"][0]["energy_j"]["flight"] == pytest.approx(PF * 500 / 6 + PF * 500 / 14)
    assert problems(req, plan) == []
    _, still = mission(request(), [(500.0, 0.0)], crabbed((0.0, 0.0), fixed(V), lambda v: PF), PH)
    assert still["routes"][0]["energy_j"]["flight"] == pytest.approx(PF * 1000 / V)
    said = problems(req, {**still, "summary": plan["summary"]})
    assert any("energy_j.flight" in p for p in said)
    assert any("arrival_s" in p for p in said)


def test_a_crosswind_leg_costs_the_flight_power_over_the_crabbed_ground_speed():
    body = request(wind={"speed_mps": 6.0, "from_deg": 0.0})  # from the north, v = -6

    def flight(a: Point, b: Point) -> Piece:
        length = math.dist(a, b)
        east = b[0] > a[0]
        # the nose turned into the wind: air velocity (+-8, 6) for a ground track of +-x
        heading = math.degrees(math.atan2(8.0 if east else -8.0, 6.0)) % 360
        return Piece(PF * length / 8.0, length / 8.0, V, heading)

    req, plan = mission(body, [(400.0, 0.0)], flight, PH)
    assert problems(req, plan) == []
    wrong = copy.deepcopy(plan)
    wrong["routes"][0]["steps"][0]["heading_deg"] = 90.0
    assert any("heading_deg" in p for p in problems(req, wrong))


@pytest.mark.parametrize(
    ("w_par", "w_perp"), [(0.0, 0.0), (-5.0, 0.0), (5.0, 0.0), (-3.0, 7.0), (9.0, -12.0)]
)
def test_the_rotary_wing_airspeed_is_a_fine_grid_searchs(w_par, w_perp):
    curve = power_curve({"power_model": ROTARY})
    mine = cheapest_airspeed(curve, w_par, w_perp)
    best = grid_airspeed(rotary_power, 30.0)(w_par, w_perp)

    def cost(v: float) -> float:
        return float(rotary_power(v)) / (math.sqrt(v**2 - w_perp**2) + w_par)

    assert abs(mine - best) < 1e-5
    assert cost(mine) == pytest.approx(cost(best), rel=1e-9)
    assert cost(mine) <= cost(best) * (1 + 1e-12)


def test_the_tables_cheaper_of_two_minima_is_flown():
    curve = power_curve({"power_model": TWO_DIPS})
    table = PchipInterpolator(TWO_DIPS["airspeed_mps"], TWO_DIPS["power_w"])
    w_par, w_perp = -3.2, 4.9  # into the wind and across it

    def cost(v: Any) -> Any:
        return table(v) / (np.sqrt(np.square(v) - w_perp**2) + w_par)

    costs = cost(np.linspace(6.0, 25.0, 190_001))
    dips = (costs[1:-1] < costs[:-2]) & (costs[1:-1] <= costs[2:])
    assert dips.sum() == 2  # the case has two minima
    mine = cheapest_airspeed(curve, w_par, w_perp)
    best = grid_airspeed(table, 25.0)(w_par, w_perp)
    assert abs(mine - best) < 1e-5 and cost(mine) <= cost(best) * (1 + 1e-12)


@pytest.mark.parametrize(
    ("model", "power", "hi"), [(ROTARY, rotary_power, 30.0), (TWO_DIPS, None, 25.0)]
)
def test_a_curves_route_in_a_wind_recounts_at_the_grid_airspeed(model, power, hi):
    power = power or PchipInterpolator(model["airspeed_mps"], model["power_w"])
    wind = {"u_mps": 3.0, "v_mps": -5.0}
    body = request(uav={"power_model": model}, wind=wind)
    flight = crabbed((3.0, -5.0), grid_airspeed(power, hi), power)
    hover_w = float(power(math.hypot(3.0, -5.0)))  # holding against the wind's speed
    req, plan = mission(body, [(300.0, 200.0), (-100.0, 450.0)], flight, hover_w)
    assert problems(req, plan) == []
    _, still_hover = mission(body, [(300.0, 200.0), (-100.0, 450.0)], flight, float(power(0.0)))
    assert any("hover 0: energy" in p for p in problems(req, still_hover))


def linear_wind(x: float, y: float) -> Point:
    """A wind linear in position: a field over any triangle around the route is it."""
    return (2.0 + 0.004 * x, -3.0 + 0.006 * y + 0.002 * x)


FIELD = {
    "points": [
        {"x": x, "y": y, "u_mps": linear_wind(x, y)[0], "v_mps": linear_wind(x, y)[1]}
        for x, y in [(-2000.0, -1000.0), (2000.0, -1000.0), (0.0, 2000.0)]
    ]
}


@pytest.mark.parametrize("model", ["constant", "rotary_wing"])
def test_a_leg_in_a_field_is_the_sum_over_its_50_m_pieces(model):
    if model == "constant":
        speed, power, hover_w = fixed(V), (lambda v: PF), PH
    else:
        speed, power = grid_airspeed(rotary_power, 30.0), rotary_power
        mean = np.mean([math.hypot(p["u_mps"], p["v_mps"]) for p in FIELD["points"]])
        hover_w = float(rotary_power(mean))  # the mean of the points' wind speeds

    def pieces(m_of: Callable[[float], int]) -> Flight:
        def flight(a: Point, b: Point) -> Piece:
            m = m_of(math.dist(a, b))
            at = [
                (a[0] + (k + 0.5) / m * (b[0] - a[0]), a[1] + (k + 0.5) / m * (b[1] - a[1]))
                for k in range(m)
            ]
            return _piece(a, b, [linear_wind(*p) for p in at], speed, power)

        return flight

    body = request(uav={"power_model": {"kind": model}}, wind=FIELD)
    hovers = [(230.0, 40.0), (260.0, 700.0)]  # legs of 233, 661 and 748 m
    req, plan = mission(body, hovers, pieces(lambda d: math.ceil(d / 50.0)), hover_w)
    assert problems(req, plan) == []
    _, whole = mission(body, hovers, pieces(lambda d: 1), hover_w)  # each leg in one piece
    assert any("energy_j.flight" in p for p in problems(req, whole))


def test_a_latlon_field_points_wind_is_turned_into_the_frame():
    origin = {"lat": 60.0, "lon": 10.0}
    crs = "+proj=aeqd +lat_0=60 +lon_0=10 +x_0=0 +y_0=0 +ellps=WGS84 +units=m +no_defs"
    frame = {"kind": "aeqd", "origin": origin, "crs": crs}
    # the route runs north near the origin; the points, 110 km and more east of it, are out
    # of reach of its pieces but for the nearest, (60, 12), whose wind it is flown in
    points = [(60.0, 12.0), (60.0, 14.0), (61.0, 13.0)]
    wind = {"points": [{"lat": lat, "lon": lon, "u_mps": 5.0, "v_mps": 0.0} for lat, lon in points]}
    turn = math.radians(Proj(crs).get_factors(12.0, 60.0).meridian_convergence)
    # the east wind's bearing in the frame is 90 degrees less the meridian convergence
    in_frame = (5.0 * math.cos(turn), 5.0 * math.sin(turn))
    assert abs(in_frame[1]) > 0.1  # north at the point is turned some 1.7 degrees
    body = request(wind=wind, depot={"lat": 60.0, "lon": 10.0})
    hovers = [(0.0, 600.0), (-200.0, 900.0)]
    req, plan = mission(body, hovers, crabbed(in_frame, fixed(V), lambda v: PF), PH, frame)
    assert req["iotds"][0]["lat"] > 60.0
    assert problems(req, plan) == []
    _, unturned = mission(body, hovers, crabbed((5.0, 0.0), fixed(V), lambda v: PF), PH, frame)
    assert any("energy_j.flight" in p for p in problems(req, unturned))


@pytest.fixture
def rotary_plan() -> tuple[dict, dict]:
    body = request(uav={"power_model": ROTARY}, wind={"speed_mps": 6.0, "from_deg": 200.0})
    rad = math.radians(200.0)
    w = (-6.0 * math.sin(rad), -6.0 * math.cos(rad))
    flight = crabbed(w, grid_airspeed(rotary_power, 30.0), rotary_power)
    return mission(body, [(350.0, -120.0), (200.0, 300.0)], flight, float(rotary_power(6.0)))


def test_the_rotary_plan_recounts_clean(rotary_plan):
    assert problems(*rotary_plan) == []


def test_a_wrong_flight_energy_is_reported(rotary_plan):
    req, plan = rotary_plan
    plan["routes"][0]["energy_j"]["flight"] *= 1.001
    assert [p for p in problems(req, plan) if "energy_j.flight" in p]


def test_a_wrong_arrival_time_is_reported(rotary_plan):
    req, plan = rotary_plan
    plan["routes"][0]["steps"][2]["arrival_s"] += 0.01
    assert any("step 2: arrival_s" in p for p in problems(req, plan))


def test_an_airspeed_over_the_types_maximum_is_reported(rotary_plan):
    req, plan = rotary_plan
    plan["routes"][0]["steps"][1]["airspeed_mps"] = 30.5
    assert any("step 1: airspeed_mps 30.5, outside 0.0..30.0" in p for p in problems(req, plan))
    plan["routes"][0]["steps"][1]["airspeed_mps"] = 29.9
    assert problems(req, plan) == []


def test_a_route_of_a_type_grounded_by_the_wind_is_reported(rotary_plan):
    req, plan = rotary_plan
    req["uav"]["max_wind_mps"] = 5.0
    assert any("flies in winds up to 5 m/s, the wind is 6 m/s" in p for p in problems(req, plan))
    req["uav"]["max_wind_mps"] = 6.0
    assert problems(req, plan) == []


def test_a_leg_no_airspeed_can_fly_is_reported():
    body = request(wind={"u_mps": -12.0, "v_mps": 0.0})  # from the east, over the 10 m/s
    req, plan = mission(body, [(300.0, 0.0)], crabbed((0.0, 0.0), fixed(V), lambda v: PF), PH)
    said = problems(req, plan)
    assert any("leg 0: no allowed airspeed flies it" in p for p in said)
    assert not any("leg 1: no allowed" in p for p in said)  # home with the wind behind


def test_a_summary_wind_unlike_the_requests_is_reported(rotary_plan):
    req, plan = rotary_plan
    plan["summary"]["wind"] = {"speed_mps": 6.0, "from_deg": 20.0}
    assert any(p.startswith("summary.wind") for p in problems(req, plan))


def _planned_in_wind(geographic: bool) -> tuple[dict, dict, dict]:
    """60 IoTDs planned by the pipeline for a rotary-wing type: in a 6 m/s wind, or (in
    lat/lon) in a field of points given in lat/lon; the request, its plan, and the request
    without its wind."""
    body = json.loads(generate_layout(60, 12, seed=3).model_dump_json())
    body["uav"] = {"power_model": ROTARY}
    body["wind"] = {"speed_mps": 6.0, "from_deg": 250.0}
    if geographic:
        frame = LocalFrame(59.9, 10.7)
        body = placed(body, frame)
        rng = np.random.default_rng(1)
        places = rng.uniform(-600.0, 600.0, (12, 2))
        lat, lon = frame.to_latlon(places[:, 0], places[:, 1])
        winds = rng.normal(0.0, 4.0, (12, 2))
        body["wind"] = {
            "points": [
                {"lat": float(a), "lon": float(o), "u_mps": float(u), "v_mps": float(v)}
                for a, o, (u, v) in zip(lat, lon, winds, strict=True)
            ]
        }
    req = parse_layout(body)
    plan = json.loads(plan_layout(req, time_limit_s=1.0).model_dump_json())
    still = json.loads(parse_layout({**body, "wind": None}).model_dump_json())
    return json.loads(req.model_dump_json()), plan, still


@pytest.mark.parametrize("geographic", [False, True])
def test_the_pipelines_plan_in_wind_recounts_clean(geographic):
    req, plan, still = _planned_in_wind(geographic)
    steps = [s for r in plan["routes"] for s in r["steps"]]
    assert sum(s["airspeed_mps"] is not None for s in steps) >= 10
    assert plan["summary"]["feasible"] and problems(req, plan) == []
    said = problems(still, plan)  # the same plan recounted in still air
    assert any("energy_j.flight" in p for p in said) and any("summary.wind" in p for p in said)
