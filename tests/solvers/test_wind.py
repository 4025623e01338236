"""The wind physics of a leg (uavwpt/solvers/wind, docs/wind.md): crabbed ground speed,
the power models, the cheapest airspeed against a fine grid search, wind fields, pieces of
a leg, what cannot be flown, and still air to the bit."""

import math

import numpy as np
import pytest

from uavwpt.schema.params import DEFAULT_PARAMS
from uavwpt.solvers.channel import flight_energy_j
from uavwpt.solvers.routing.problem import RoutingProblem
from uavwpt.solvers.wind import (
    ConstantPower,
    ConstantWind,
    RotaryWingPower,
    TablePower,
    WindField,
    _wind_kernels,
    fly_legs,
    hover_power_w,
    leg_matrix,
)
from uavwpt.solvers.wind.wind_legs import kernel_args, one_minimum

UAV = DEFAULT_PARAMS.uav
CONSTANT = ConstantPower(UAV.flight_power_w, UAV.speed_mps, UAV.hover_power_w)
ROTARY = RotaryWingPower()  # the paper's table, flown at 0 to 30 m/s
# a measured-looking curve with one minimum of P / V_ground, and one with a dent (two)
SMOOTH_TABLE = TablePower((0, 5, 10, 15, 20, 25, 30), (168, 140, 120, 125, 150, 200, 280))
DENTED_TABLE = TablePower((0, 5, 10, 15, 20, 25, 30), (168, 140, 120, 125, 126, 200, 280))
EAST = ([0.0, 0.0], [100.0, 0.0])  # a leg along +x: wind components exactly along/across


def one_leg(wind, model, start=EAST[0], end=EAST[1]):
    return fly_legs([start], [end], wind, model)


def per_metre(wind, model, start=EAST[0], end=EAST[1]) -> float:
    legs = one_leg(wind, model, start, end)
    return float(legs.joules[0] / legs.length_m[0])


def grid_best(model, wpar: float, wperp: float, step: float = 1e-4) -> tuple[float, float]:
    """(airspeed, J/m) of the least P(V) / V_ground on a grid of airspeeds."""
    v = np.arange(model.min_airspeed_mps, model.max_airspeed_mps + step / 2, step)
    v = v[v > abs(wperp)]
    g = np.sqrt(v**2 - wperp**2) + wpar
    cost = np.where(g > 0, model.power_w(v) / np.where(g > 0, g, 1.0), np.inf)
    k = int(np.argmin(cost))
    return float(v[k]), float(cost[k])


# --- the constant model: today's flight power at today's speed, crabbed --------------------


@pytest.mark.parametrize("w", [0.5, 3.0, 7.25, 9.5])
def test_head_tail_and_crosswind_cost_exactly_the_crabbed_ground_speed(w: float) -> None:
    pf, v = UAV.flight_power_w, UAV.speed_mps
    assert per_metre(ConstantWind(-w, 0.0), CONSTANT) == pf / (v - w)  # into the wind
    assert per_metre(ConstantWind(w, 0.0), CONSTANT) == pf / (v + w)
    assert per_metre(ConstantWind(0.0, w), CONSTANT) == pf / math.sqrt(v * v - w * w)
    assert per_metre(ConstantWind(0.0, -w), CONSTANT) == pf / math.sqrt(v * v - w * w)
    legs = one_leg(ConstantWind(-w, 0.0), CONSTANT)
    assert legs.seconds[0] == 100.0 / (v - w) and legs.airspeed_mps[0] == v
    assert legs.ground_speed_mps[0] == pytest.approx(v - w, rel=1e-15)


def test_any_direction_costs_the_same_as_its_wind_components() -> None:
    rng = np.random.default_rng(3)
    pf, v = UAV.flight_power_w, UAV.speed_mps
    for _ in range(50):
        a, b = rng.uniform(-500, 500, 2), rng.uniform(-500, 500, 2)
        wind = ConstantWind(*rng.uniform(-6, 6, 2))
        u = (b - a) / np.hypot(*(b - a))
        w = np.array([wind.u_mps, wind.v_mps])
        wpar, wperp = w @ u, w @ np.array([-u[1], u[0]])
        expected = pf / (math.sqrt(v * v - wperp**2) + wpar)
        assert per_metre(wind, CONSTANT, a, b) == pytest.approx(expected, rel=1e-13)


def test_the_nose_crabs_into_a_crosswind() -> None:
    # northwards at 10 m/s airspeed in 6 m/s towards the east: the nose points at
    # (-6, 8), the ground speed is 8
    legs = one_leg(ConstantWind(6.0, 0.0), CONSTANT, [0.0, 0.0], [0.0, 100.0])
    assert legs.heading_deg[0] == pytest.approx(360.0 - math.degrees(math.atan2(6, 8)))
    assert legs.ground_speed_mps[0] == pytest.approx(8.0, rel=1e-15)
    east = one_leg(ConstantWind(0.0, 0.0), CONSTANT)
    assert east.heading_deg[0] == 90.0


def test_a_leg_in_wind_is_directed() -> None:
    rng = np.random.default_rng(4)
    pts = rng.uniform(0, 1000, (12, 2))
    wind = ConstantWind.blowing_from(5.0, 230.0)
    for model in (CONSTANT, ROTARY, SMOOTH_TABLE):
        m = leg_matrix(pts, wind, model)
        off = ~np.eye(12, dtype=bool)
        assert np.all(np.abs(m.joules - m.joules.T)[off] > 1e-6)
        assert np.all(np.diag(m.joules) == 0) and np.all(np.diag(m.seconds) == 0)
        # the matrix holds the same legs as fly_legs, to the bit in a constant wind
        i, j = np.nonzero(off)
        legs = fly_legs(pts[i], pts[j], wind, model)
        for name in ("joules", "seconds", "airspeed_mps", "heading_deg"):
            assert np.array_equal(getattr(m, name)[i, j], getattr(legs, name))


@pytest.mark.parametrize(
    "wind",
    [ConstantWind(0.0, 0.0), WindField([[0, 0], [900, 0], [0, 900], [900, 900]], np.zeros((4, 2)))],
)
def test_still_air_costs_todays_legs_to_the_bit(wind) -> None:
    rng = np.random.default_rng(5)
    xy = rng.uniform(0, 1000, (40, 2))
    dist = RoutingProblem(xy, np.ones(40), np.zeros(40), 50.0, 1e6).dist
    m = leg_matrix(xy, wind, CONSTANT)
    assert np.array_equal(m.length_m, dist)
    assert np.array_equal(m.joules, flight_energy_j(dist, DEFAULT_PARAMS))
    assert np.array_equal(m.seconds, dist / UAV.speed_mps)
    assert m.flyable.all()


# --- what cannot be flown -----------------------------------------------------------------


@pytest.mark.parametrize("model", [CONSTANT, ROTARY, SMOOTH_TABLE])
def test_a_head_or_crosswind_at_the_max_airspeed_is_not_flown(model) -> None:
    top = model.max_airspeed_mps
    for wind in (ConstantWind(-top, 0.0), ConstantWind(0.0, top), ConstantWind(0.0, -top * 1.1)):
        legs = one_leg(wind, model)
        assert not legs.flyable[0]
        assert legs.joules[0] == np.inf and legs.seconds[0] == np.inf
        assert np.isnan(legs.airspeed_mps[0]) and np.isnan(legs.ground_speed_mps[0])
    assert one_leg(ConstantWind(-0.99 * top, 0.0), model).flyable[0]
    assert one_leg(ConstantWind(0.0, 0.99 * top), model).flyable[0]
    # a headwind and a crosswind together: the wind's speed must stay under the airspeed
    w = top / math.sqrt(2.0) * 1.0001
    assert not one_leg(ConstantWind(-w, w), model).flyable[0]
    # the same wind from behind: crabbing slowly, the tailwind carries the UAV
    assert one_leg(ConstantWind(w, 0.9 * top), model).flyable[0]


def test_a_leg_of_length_zero_costs_nothing() -> None:
    legs = fly_legs([[5.0, 5.0]], [[5.0, 5.0]], ConstantWind(3.0, 1.0), ROTARY)
    assert legs.joules[0] == 0 and legs.seconds[0] == 0 and legs.flyable[0]


# --- the rotary-wing curve and the cheapest airspeed ------------------------------------


def test_the_papers_figures() -> None:
    """Zeng, Xu, Zhang 2019, eq. 12 at 15 m/s in 5 m/s along the track: 13.9 J/m into the
    wind, 6.9 J/m with it; choosing the airspeed (0 to 30 m/s) cuts into it to 11.9."""
    at_15 = RotaryWingPower(min_airspeed_mps=15.0, max_airspeed_mps=15.0)
    assert round(per_metre(ConstantWind(-5.0, 0.0), at_15), 1) == 13.9
    assert round(per_metre(ConstantWind(5.0, 0.0), at_15), 1) == 6.9
    assert round(per_metre(ConstantWind(-5.0, 0.0), ROTARY), 1) == 11.9
    assert per_metre(ConstantWind(5.0, 0.0), ROTARY) < per_metre(ConstantWind(5.0, 0.0), at_15)
    assert ROTARY.power_w(0.0) == pytest.approx(168.49)


def test_hover_in_wind_holds_the_airspeed_of_the_wind() -> None:
    assert hover_power_w(ROTARY, 0.0) == pytest.approx(168.49)
    assert round(hover_power_w(ROTARY, 8.0)) == 129
    assert hover_power_w(ROTARY, 8.0) == float(ROTARY.power_w(8.0))
    assert hover_power_w(ROTARY, 31.0) == np.inf  # over the max airspeed: cannot hold
    assert hover_power_w(CONSTANT, 8.0) == UAV.hover_power_w
    assert hover_power_w(SMOOTH_TABLE, 10.0) == 120.0


def test_the_rotary_wing_power_is_the_papers_formula() -> None:
    v = np.linspace(0, 30, 301)
    p0, pi, tip, v0 = 79.86, 88.63, 120.0, 4.03
    paper = (
        p0 * (1 + 3 * v**2 / tip**2)
        + pi * np.sqrt(np.sqrt(1 + v**4 / (4 * v0**4)) - v**2 / (2 * v0**2))
        + 0.5 * 0.6 * 1.225 * 0.05 * 0.503 * v**3
    )
    assert np.allclose(ROTARY.power_w(v), paper, rtol=1e-12)
    p, dp, d2p = _wind_kernels.power_curve(*kernel_args(ROTARY)[:4], v)
    assert np.array_equal(p, ROTARY.power_w(v)) or np.allclose(p, paper, rtol=1e-14)
    h = 1e-4  # the kernel's derivatives against central differences
    up, down = ROTARY.power_w(v[1:] + h), ROTARY.power_w(v[1:] - h)
    assert np.allclose(dp[1:], (up - down) / (2 * h), rtol=1e-6, atol=1e-7)
    assert np.allclose(d2p[1:], (up - 2 * ROTARY.power_w(v[1:]) + down) / h**2, atol=1e-3)


@pytest.mark.parametrize(
    "model",
    [
        ROTARY,
        RotaryWingPower(min_airspeed_mps=6.0, max_airspeed_mps=22.0),
        SMOOTH_TABLE,
        DENTED_TABLE,
    ],
)
def test_the_chosen_airspeed_matches_a_fine_grid_search(model) -> None:
    """Within the grid's step (1e-4 m/s) and never dearer than the grid's best."""
    rng = np.random.default_rng(6)
    winds = [(-5.0, 0.0), (5.0, 0.0), (0.0, 9.0), *rng.uniform(-14, 14, (25, 2))]
    for wpar, wperp in winds:
        legs = one_leg(ConstantWind(wpar, wperp), model)
        v, cost = grid_best(model, wpar, wperp)
        assert legs.airspeed_mps[0] == pytest.approx(v, abs=1.5e-4)
        assert legs.joules[0] / 100.0 <= cost * (1 + 1e-12)
        assert legs.joules[0] / 100.0 == pytest.approx(cost, rel=1e-9)


def test_the_fast_search_agrees_with_the_careful_one() -> None:
    """Newton steps from the guess table against the search over brackets, across winds
    along and across a track up to the max airspeed (docs/wind.md: within 1e-7 m/s)."""
    rng = np.random.default_rng(7)
    for model in (ROTARY, SMOOTH_TABLE):
        args = kernel_args(model)
        assert args[5].size > 0 and one_minimum(model)
        for wpar, wperp in rng.uniform(-30, 30, (3000, 2)):
            va, vg, _ = _wind_kernels.fly_piece(args, wpar, wperp)
            s = _wind_kernels.best_s(*args[:5], wpar, abs(wperp))
            assert math.isnan(va) == math.isnan(s)
            if not math.isnan(s):
                assert vg == pytest.approx(s + wpar, abs=1e-7)
                assert va == pytest.approx(math.hypot(s, wperp), abs=1e-7)
    assert not one_minimum(DENTED_TABLE) and kernel_args(DENTED_TABLE)[5].size == 0


# --- the table model --------------------------------------------------------------------


def test_a_table_is_interpolated_monotonically() -> None:
    airspeeds, powers = SMOOTH_TABLE.airspeeds_mps, SMOOTH_TABLE.powers_w
    for a, b, pa, pb in zip(airspeeds, airspeeds[1:], powers, powers[1:], strict=False):
        p = SMOOTH_TABLE.power_w(np.linspace(a, b, 201))
        assert np.all(np.diff(p) * np.sign(pb - pa) >= -1e-12)
        assert p.min() >= min(pa, pb) - 1e-12 and p.max() <= max(pa, pb) + 1e-12
    assert np.array_equal(SMOOTH_TABLE.power_w(np.array(airspeeds)), np.array(powers))
    assert np.isnan(SMOOTH_TABLE.power_w(31.0))


@pytest.mark.parametrize(
    ("airspeeds", "powers"),
    [
        ((0, 10, 10, 20), (100, 90, 95, 120)),  # not strictly increasing
        ((0, 20, 10), (100, 90, 120)),
        ((0, 10), (100,)),
        ((0,), (100,)),
        ((1, 10, 20), (100, 90, 120)),  # no hover power at 0 m/s
        ((0, 10, 20), (100, -90, 120)),
        ((0, 10, float("nan")), (100, 90, 120)),
    ],
)
def test_a_table_that_is_not_a_curve_is_refused(airspeeds, powers) -> None:
    with pytest.raises(ValueError):
        TablePower(airspeeds, powers)


# --- winds and fields -------------------------------------------------------------------


def test_the_meteorological_direction_is_where_the_wind_comes_from() -> None:
    north = ConstantWind.blowing_from(5.0, 0.0)  # from the north: blows towards -y
    assert north.u_mps == pytest.approx(0.0, abs=1e-15) and north.v_mps == -5.0
    east = ConstantWind.blowing_from(5.0, 90.0)
    assert east.u_mps == -5.0 and east.v_mps == pytest.approx(0.0, abs=1e-15)
    sw = ConstantWind.blowing_from(2.0, 225.0)
    assert sw.u_mps == pytest.approx(math.sqrt(2)) and sw.v_mps == pytest.approx(math.sqrt(2))
    # a leg northwards flies into a northerly
    into = per_metre(north, CONSTANT, [0.0, 0.0], [0.0, 100.0])
    assert into == pytest.approx(UAV.flight_power_w / (UAV.speed_mps - 5.0), rel=1e-15)
    with_it = per_metre(north, CONSTANT, [0.0, 100.0], [0.0, 0.0])
    assert with_it == pytest.approx(UAV.flight_power_w / (UAV.speed_mps + 5.0), rel=1e-15)


def field_points(n: int, seed: int, spread: float = 1000.0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(0, spread, (n, 2)), rng.normal(0, 4, (n, 2))


def test_a_field_whose_points_agree_is_that_wind() -> None:
    xy, _ = field_points(30, 8)
    field = WindField(xy, np.tile([3.0, -2.0], (30, 1)))
    rng = np.random.default_rng(9)
    pts = rng.uniform(-300, 1300, (20, 2))  # inside the hull and outside it
    u, v = field.at(pts)
    assert np.allclose(u, 3.0, atol=1e-12) and np.allclose(v, -2.0, atol=1e-12)
    in_field = leg_matrix(pts, field, ROTARY)
    constant = leg_matrix(pts, ConstantWind(3.0, -2.0), ROTARY)
    assert np.allclose(in_field.joules, constant.joules, rtol=1e-11)
    assert np.allclose(in_field.seconds, constant.seconds, rtol=1e-11)
    assert np.allclose(in_field.airspeed_mps, constant.airspeed_mps, rtol=1e-9, equal_nan=True)


def test_outside_the_hull_a_field_blows_its_nearest_points_wind() -> None:
    xy = np.array([[0.0, 0.0], [100.0, 0.0], [0.0, 100.0], [100.0, 100.0], [50.0, 40.0]])
    uv = np.array([[1.0, 0.0], [2.0, 0.0], [3.0, 0.0], [4.0, 0.0], [0.0, 5.0]])
    field = WindField(xy, uv)
    u, v = field.at(np.array([[-50.0, -20.0], [180.0, 120.0], [50.0, 40.0], [50.0, 0.0]]))
    assert list(u) == pytest.approx([1.0, 4.0, 0.0, 1.5]) and list(v) == pytest.approx([0, 0, 5, 0])
    # a leg far out east of (100, 100) flies in that point's wind only
    a, b = [300.0, 150.0], [300.0, 400.0]
    assert one_leg(field, ROTARY, a, b).joules[0] == pytest.approx(
        one_leg(ConstantWind(4.0, 0.0), ROTARY, a, b).joules[0], rel=1e-12
    )


def test_the_kernels_field_is_scipys() -> None:
    xy, uv = field_points(60, 10)
    field = WindField(xy, uv)
    rng = np.random.default_rng(11)
    pts = rng.uniform(-400, 1400, (3000, 2))
    loc = tuple(field.locator(pts[:2000]))  # the last 1000 may fall outside its grid
    u, v = field.at(pts)
    got = np.array([_wind_kernels.wind_at(x, y, loc, -1)[:2] for x, y in pts])
    assert np.allclose(got[:, 0], u, atol=1e-12) and np.allclose(got[:, 1], v, atol=1e-12)


def test_a_long_leg_in_a_field_is_the_sum_of_its_pieces() -> None:
    xy, uv = field_points(40, 12)
    field = WindField(xy, uv)
    a, b = np.array([30.0, 870.0]), np.array([910.0, 95.0])
    m = math.ceil(np.hypot(*(b - a)) / 50.0)
    ends = a + np.linspace(0, 1, m + 1)[:, None] * (b - a)
    for model in (CONSTANT, ROTARY, SMOOTH_TABLE):
        pieces = fly_legs(ends[:-1], ends[1:], field, model)
        assert np.all(pieces.length_m <= 50.0)
        leg = one_leg(field, model, a, b)
        assert leg.joules[0] == pytest.approx(pieces.joules.sum(), rel=1e-12)
        assert leg.seconds[0] == pytest.approx(pieces.seconds.sum(), rel=1e-12)
        # the field's wind varies: the pieces differ, and so do the two ways
        assert np.ptp(pieces.joules) > 1e-3
        back = one_leg(field, model, b, a)
        assert back.joules[0] != pytest.approx(leg.joules[0], rel=1e-6)
    # airspeed: the pieces' mean over time
    pieces = fly_legs(ends[:-1], ends[1:], field, ROTARY)
    mean = (pieces.airspeed_mps * pieces.seconds).sum() / pieces.seconds.sum()
    assert one_leg(field, ROTARY, a, b).airspeed_mps[0] == pytest.approx(mean, rel=1e-12)


def test_a_field_matrix_holds_its_legs() -> None:
    xy, uv = field_points(25, 13)
    field = WindField(xy, uv)
    pts = np.random.default_rng(14).uniform(-100, 1100, (15, 2))
    m = leg_matrix(pts, field, ROTARY)
    i, j = np.nonzero(~np.eye(15, dtype=bool))
    legs = fly_legs(pts[i], pts[j], field, ROTARY)
    assert np.allclose(m.joules[i, j], legs.joules, rtol=1e-12)
    assert np.allclose(m.seconds[i, j], legs.seconds, rtol=1e-12)
    assert np.allclose(m.heading_deg[i, j], legs.heading_deg, rtol=1e-9)


@pytest.mark.parametrize(
    ("xy", "uv"),
    [
        ([[0, 0], [1, 1]], [[1, 0], [1, 0]]),  # two points
        ([[0, 0], [1, 1], [2, 2]], [[1, 0], [1, 0], [1, 0]]),  # on one line
        ([[0, 0], [1, 0], [0, 1], [0, 1]], [[1, 0], [1, 0], [1, 0], [2, 0]]),  # twice
        ([[0, 0], [1, 0], [0, 1]], [[1, 0], [1, 0]]),  # a wind short
        ([[0, 0], [1, 0], [0, 1]], [[1, 0], [1, 0], [np.nan, 0]]),
    ],
)
def test_a_field_that_cannot_be_triangulated_is_refused(xy, uv) -> None:
    with pytest.raises(ValueError):
        WindField(np.array(xy, dtype=float), np.array(uv, dtype=float))
