import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from uavwpt.schema.params import DEFAULT_PARAMS as P
from uavwpt.solvers.allocation import allocate, collect_s, min_charge_s
from uavwpt.solvers.channel import expected_gain, hover_energy_j

REFERENCE = Path(__file__).parent / "data" / "p1-vectors.json"  # the design's vectors


def _reference() -> dict:
    return json.loads(REFERENCE.read_text())


@pytest.mark.parametrize("case", range(len(_reference()["clusters"])))
def test_matches_the_reference_vectors(case):
    c = _reference()["clusters"][case]
    off = np.array(c["iotd_offsets_m"], dtype=float)
    gain = expected_gain(np.hypot(off[:, 0], off[:, 1]), P)
    np.testing.assert_allclose(gain, c["gain"], rtol=1e-9)
    a = allocate(gain, np.array(c["data_mb"]) * 8e6, np.zeros(len(gain), int), 1, P)
    assert a.hover_energy_j[0] == pytest.approx(c["hover_energy_j"], rel=1e-6)
    assert a.charge_s[0] == pytest.approx(c["charge_s"], rel=1e-6)
    np.testing.assert_allclose(a.collect_s, c["collect_s"], rtol=1e-6)


def _upload_bits(gain, charge, tc):
    energy = 0.9 * gain * 10 * charge
    return tc * 2e6 * np.log2(1 + gain * energy / (1e-11 * tc))


clusters = st.lists(
    st.tuples(st.floats(0, 25), st.floats(0, 25), st.floats(0.2, 0.5)), min_size=1, max_size=8
)


@settings(max_examples=40, deadline=None)
@given(clusters)
def test_collect_time_solves_the_upload_equation(members):
    arr = np.array(members)
    gain = expected_gain(np.hypot(arr[:, 0], arr[:, 1]), P)
    bits = arr[:, 2] * 8e6
    a = allocate(gain, bits, np.zeros(len(gain), int), 1, P)
    uploaded = _upload_bits(gain, a.charge_s[0], a.collect_s)
    np.testing.assert_allclose(uploaded, bits, rtol=1e-9)
    # at random charge times above the minimum as well
    for factor in (1.001, 1.5, 10.0, 1e3):
        t = min_charge_s(gain, bits, P).max() * factor
        tc = collect_s(gain, bits, np.full(len(gain), t), P)
        np.testing.assert_allclose(_upload_bits(gain, t, tc), bits, rtol=1e-9)


@settings(max_examples=25, deadline=None)
@given(clusters)
def test_charge_time_is_the_grid_minimum(members):
    arr = np.array(members)
    gain = expected_gain(np.hypot(arr[:, 0], arr[:, 1]), P)
    bits = arr[:, 2] * 8e6
    a = allocate(gain, bits, np.zeros(len(gain), int), 1, P)
    t_min = min_charge_s(gain, bits, P).max()
    grid = t_min * np.exp(np.linspace(1e-9, math.log(1e3), 20001))
    tc = collect_s(gain[None, :], bits[None, :], grid[:, None], P)
    energy = hover_energy_j(grid, tc.max(axis=1), P)
    best = energy.min()
    assert a.hover_energy_j[0] <= best * (1 + 1e-6)
    j = int(np.argmin(energy))
    fine = np.linspace(grid[max(j - 1, 0)], grid[min(j + 1, grid.size - 1)], 2001)
    tcf = collect_s(gain[None, :], bits[None, :], fine[:, None], P)
    assert a.hover_energy_j[0] <= hover_energy_j(fine, tcf.max(axis=1), P).min() * (1 + 1e-6)


def test_below_the_minimum_charge_no_upload_is_possible():
    gain = expected_gain(np.array([5.0]), P)
    bits = np.array([0.3 * 8e6])
    t = min_charge_s(gain, bits, P)[0]
    assert np.isinf(collect_s(gain, bits, np.array([t * 0.999]), P)[0])
    assert np.isfinite(collect_s(gain, bits, np.array([t * 1.001]), P)[0])


def test_vectorised_over_hover_points_equals_one_by_one():
    rng = np.random.default_rng(0)
    off = rng.uniform(0, 15, size=(40, 2))
    gain = expected_gain(np.hypot(*off.T), P)
    bits = rng.uniform(0.2, 0.5, 40) * 8e6
    label = rng.integers(0, 9, 40)
    together = allocate(gain, bits, label, 10, P)  # hover 9 has no IoTDs
    assert together.hover_energy_j[9] == 0 and together.charge_s[9] == 0
    for k in range(9):
        m = label == k
        alone = allocate(gain[m], bits[m], np.zeros(m.sum(), int), 1, P)
        assert together.hover_energy_j[k] == pytest.approx(alone.hover_energy_j[0], rel=1e-12)
        np.testing.assert_allclose(together.collect_s[m], alone.collect_s, rtol=1e-12)
