import math

import numpy as np
import pytest

from uavwpt.schema.params import DEFAULT_PARAMS as P
from uavwpt.schema.params import Params, UavParams
from uavwpt.solvers.channel import (
    expected_gain,
    harvested_energy_j,
    hover_energy_j,
    los_probability,
    upload_rate_bps,
)


def test_defaults_follow_the_design_table():
    assert P.uav.battery_wh == pytest.approx(2.55 * 11.1)
    assert P.uav.battery_j == pytest.approx(28.305 * 3600)
    assert P.uav.storage_bits == 50 * 8e6
    assert P.channel.beta0 == pytest.approx(1e-3)
    assert P.channel.noise_w == pytest.approx(1e-11)
    assert P.uav.flight_j_per_m == 7.5


def test_los_straight_below_the_uav():
    # theta = 90 deg: p = -0.63 + 1.63 / (1 + exp(-(-0.45 + 3.6)))
    expected = -0.63 + 1.63 / (1 + math.exp(-3.15))
    assert los_probability(np.array([0.0]), 20.0, P.channel)[0] == pytest.approx(expected)
    assert expected == pytest.approx(0.93302, abs=1e-5)


def test_gain_straight_below_the_uav():
    p = -0.63 + 1.63 / (1 + math.exp(-3.15))
    expected = p * 1e-3 * 20**-2.5 + (1 - p) * 0.8e-3 * 20**-3.5
    assert expected_gain(np.array([0.0]), P)[0] == pytest.approx(expected, rel=1e-12)
    assert expected == pytest.approx(5.2307e-7, rel=1e-4)


def test_los_probability_is_clipped_and_falls_with_distance():
    p = los_probability(np.array([0.0, 10.0, 100.0, 1e5]), 20.0, P.channel)
    assert np.all(np.diff(p) < 0)
    assert p.min() >= 0.0 and p.max() <= 1.0
    horizon = math.degrees(math.atan2(20, 1e5))
    assert p[-1] == pytest.approx(-0.63 + 1.63 / (1 + math.exp(0.45 - 0.04 * horizon)))
    low = P.channel.model_copy(update={"b3": -0.7})
    assert los_probability(np.array([1e5]), 20.0, low)[0] == 0.0  # clipped at 0


def test_gain_at_a_slant_uses_the_3d_distance():
    theta = math.degrees(math.atan2(20, 15))
    p = -0.63 + 1.63 / (1 + math.exp(-(-0.45 + 0.04 * theta)))
    d = 25.0
    expected = 1e-3 * (p * d**-2.5 + (1 - p) * 0.8 * d**-3.5)
    assert expected_gain(np.array([15.0]), P)[0] == pytest.approx(expected, rel=1e-12)


def test_harvest_rate_and_hover_energy():
    h = 1e-6
    assert harvested_energy_j(np.array([h]), 2.0, P)[0] == pytest.approx(0.9 * h * 10 * 2)
    rate = upload_rate_bps(np.array([h]), np.array([1e-5]), np.array([1.0]), P)[0]
    assert rate == pytest.approx(2e6 * math.log2(1 + h * 1e-5 / 1e-11))
    assert hover_energy_j(np.array([3.0]), np.array([2.0]), P)[0] == pytest.approx(60 * 3 + 100)


def test_params_reject_bad_values():
    with pytest.raises(ValueError):
        UavParams(battery_wh=-1)
    with pytest.raises(ValueError):
        UavParams(speed_mps=float("nan"))
    assert Params(uav=UavParams(altitude_m=30)).uav.altitude_m == 30
