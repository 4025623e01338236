"""P1: optimal charge time T^E per hover point and the collect time T^C_i of each IoTD.

For IoTD i with gain h_i and data D_i (bits), charging for T^E gives it
E_i = eta h_i P^T T^E. With a_i = h_i E_i / sigma^2 the upload needs T with
T B log2(1 + a_i / T) = D_i. Writing x = a_i / T and c = D_i ln2 / (a_i B) this is
ln(1 + x) = c x, whose positive root is x = -W_{-1}(-c e^-c) / c - 1 (c < 1).
No finite T exists when c >= 1: the IoTD then lacks the energy to send its data, so
T^E has a lower bound per hover point. e(T^E) = (P^H + P^T) T^E + P^H max_i T^C_i is
convex; it is minimised by a golden-section search over log T^E per hover point.
Both run in numba (W_{-1} by Halley's iteration, then Newton on T^C): P1 for 100 hover
points of 500 IoTDs takes about a millisecond (`uavwpt bench core`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from ..schema.params import Params
from .channel import hover_energy_j
from .threads import run_all

_LN2 = float(np.log(2.0))
_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0
_SEARCH_SPAN = float(np.log(1e3))  # search T^E in [T_min, 1e3 T_min]
_ITERATIONS = 40  # bracket 6.9 * 0.618^40 = 3e-8 in log T^E
PARALLEL_HOVERS = 32  # P1 for at least this many hover points runs on two threads


@dataclass(frozen=True)
class Allocation:
    """Per hover point k: charge_s[k] (T^E) and hover energy; per IoTD: collect_s (T^C)."""

    charge_s: np.ndarray
    collect_s: np.ndarray
    max_collect_s: np.ndarray
    hover_energy_j: np.ndarray


def _snr_scale(gain: np.ndarray, params: Params) -> np.ndarray:
    """a_i / T^E = eta h_i^2 P^T / sigma^2."""
    ch = params.channel
    return ch.harvest_efficiency * gain**2 * params.uav.transmit_power_w / ch.noise_w


def min_charge_s(gain: np.ndarray, data_bits: np.ndarray, params: Params) -> np.ndarray:
    """The T^E below which IoTD i cannot upload its data whatever T^C."""
    return data_bits * _LN2 / (params.channel.bandwidth_hz * _snr_scale(gain, params))


@njit(cache=True, nogil=True)
def _lambert_wm1(z):
    """W_{-1}(z) for z in [-1/e, 0): Halley's iteration from the branch-point series
    (z near -1/e) or the asymptotic form (z near 0)."""
    if z <= -math.exp(-1.0):
        return -1.0
    if z < -0.25:
        p = -math.sqrt(2.0 * (1.0 + math.e * z))
        w = -1.0 + p - p * p / 3.0 + 11.0 / 72.0 * p * p * p
    else:
        l1 = math.log(-z)
        l2 = math.log(-l1)
        w = l1 - l2 + l2 / l1
    for _ in range(30):
        ew = math.exp(w)
        f = w * ew - z
        wp1 = w + 1.0
        if wp1 == 0.0:
            break
        dw = f / (ew * wp1 - (w + 2.0) * f / (2.0 * wp1))
        w -= dw
        if abs(dw) <= 1e-12 * (1.0 + abs(w)):  # Newton on T^C polishes the rest
            break
    return w


@njit(cache=True, nogil=True)
def _collect_one(a, need):
    """T^C with T ln(1 + a / T) = need (inf when no finite T does it)."""
    if need == 0.0:
        return 0.0
    c = need / a if a > 0.0 else math.inf
    if not (0.0 < c < 1.0):
        return math.inf
    x = -_lambert_wm1(max(-c * math.exp(-c), -math.exp(-1.0))) / c - 1.0
    if not math.isfinite(x) or x <= 0.0:  # c -> 1: ln(1+x) = cx gives x ~ 2(1-c)
        x = 2.0 * (1.0 - c)
    t = a / x
    for _ in range(4):  # Newton on f(T) = T ln(1 + a/T) - need: polishes W near c -> 1
        ln = math.log1p(a / t)
        df = ln - a / (t + a)
        if df <= 0.0:
            break
        step = t - (t * ln - need) / df
        if not math.isfinite(step) or step <= 0.0:
            break
        done = abs(step - t) <= 1e-15 * t
        t = step
        if done:
            break
    return t


@njit(cache=True, nogil=True)
def _collect_all(a, need):
    out = np.empty(a.shape[0])
    for i in range(a.shape[0]):
        out[i] = _collect_one(a[i], need[i])
    return out


def collect_s(
    gain: np.ndarray, data_bits: np.ndarray, charge_s: np.ndarray, params: Params
) -> np.ndarray:
    """Exact T^C_i for the given T^E (inf where T^E is below the IoTD's minimum)."""
    gain, data_bits = np.asarray(gain, float), np.asarray(data_bits, float)
    a = _snr_scale(gain, params) * charge_s
    need = data_bits * _LN2 / params.channel.bandwidth_hz  # nats
    a, need = np.broadcast_arrays(np.asarray(a, float), need)
    shape = a.shape
    return _collect_all(
        np.ascontiguousarray(a).ravel(), np.ascontiguousarray(need).ravel()
    ).reshape(shape)


@njit(cache=True, nogil=True)
def _hover_j(t, max_tc, p_hover, p_transmit):
    return (p_hover + p_transmit) * t + p_hover * max_tc


@njit(cache=True, nogil=True)
def _cluster_j(log_t, snr, need, lo_i, hi_i, p_hover, p_transmit):
    t = math.exp(log_t)
    worst = 0.0
    for i in range(lo_i, hi_i):
        worst = max(worst, _collect_one(snr[i] * t, need[i]))
    return _hover_j(t, worst, p_hover, p_transmit)


@njit(cache=True, nogil=True)
def _golden_charge(snr, need, starts, p_hover, p_transmit, span, iterations, golden):
    """The T^E of least hover energy for each run snr[starts[k]:starts[k+1]] of IoTDs."""
    k = starts.shape[0] - 1
    out = np.empty(k)
    for c in range(k):
        i0 = starts[c]
        i1 = starts[c + 1]
        t_min = 0.0
        for i in range(i0, i1):
            t_min = max(t_min, need[i] / snr[i] if snr[i] > 0.0 else math.inf)
        lo = math.log(t_min) + 1e-12
        hi = lo + span
        x1 = hi - golden * (hi - lo)
        x2 = lo + golden * (hi - lo)
        f1 = _cluster_j(x1, snr, need, i0, i1, p_hover, p_transmit)
        f2 = _cluster_j(x2, snr, need, i0, i1, p_hover, p_transmit)
        for _ in range(iterations):
            if f1 < f2:  # minimum in [lo, x2]
                hi = x2
                x2, f2 = x1, f1
                x1 = hi - golden * (hi - lo)
                f1 = _cluster_j(x1, snr, need, i0, i1, p_hover, p_transmit)
            else:
                lo = x1
                x1, f1 = x2, f2
                x2 = lo + golden * (hi - lo)
                f2 = _cluster_j(x2, snr, need, i0, i1, p_hover, p_transmit)
        out[c] = math.exp(x1 if f1 < f2 else x2)
    return out


def allocate(
    gain: np.ndarray, data_bits: np.ndarray, hover_index: np.ndarray, n_hovers: int, params: Params
) -> Allocation:
    """Solve P1 for every hover point at once.

    gain, data_bits, hover_index: one entry per IoTD (hover_index in [0, n_hovers)).
    A hover point with no IoTDs gets zero times and zero energy.
    """
    gain = np.asarray(gain, float)
    data_bits = np.asarray(data_bits, float)
    hover_index = np.asarray(hover_index, dtype=np.int64)
    charge = np.zeros(n_hovers)
    tc = np.zeros(gain.shape[0])
    max_tc = np.zeros(n_hovers)
    energy = np.zeros(n_hovers)
    if gain.size == 0:
        return Allocation(charge, tc, max_tc, energy)
    order = np.argsort(hover_index, kind="stable")
    hv = hover_index[order]
    g, d = gain[order], data_bits[order]
    used, starts = np.unique(hv, return_index=True)
    member = np.searchsorted(used, hv)
    snr = _snr_scale(g, params)
    need = d * _LN2 / params.channel.bandwidth_hz
    u = params.uav
    bounds = np.r_[starts, g.size].astype(np.int64)
    # two halves of the hover points on two threads when there are many (each hover
    # point's search is its own: the times do not depend on the split)
    cuts = [0, used.size // 2, used.size] if used.size >= PARALLEL_HOVERS else [0, used.size]

    def part(j: int) -> np.ndarray:
        return _golden_charge(
            snr,
            need,
            bounds[cuts[j] : cuts[j + 1] + 1],
            u.hover_power_w,
            u.transmit_power_w,
            _SEARCH_SPAN,
            _ITERATIONS,
            _GOLDEN,
        )

    t_best = np.concatenate(run_all(part, range(len(cuts) - 1)))
    tc_sorted = _collect_all(snr * t_best[member], need)
    charge[used] = t_best
    max_tc[used] = np.maximum.reduceat(tc_sorted, starts)
    energy[used] = hover_energy_j(t_best, max_tc[used], params)
    tc[order] = tc_sorted
    return Allocation(charge, tc, max_tc, energy)
