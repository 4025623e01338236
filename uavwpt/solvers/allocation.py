"""P1: optimal charge time T^E per hover point and the collect time T^C_i of each IoTD.

For IoTD i with gain h_i and data D_i (bits), charging for T^E gives it
E_i = eta h_i P^T T^E. With a_i = h_i E_i / sigma^2 the upload needs T with
T B log2(1 + a_i / T) = D_i. Writing x = a_i / T and c = D_i ln2 / (a_i B) this is
ln(1 + x) = c x, whose positive root is x = -W_{-1}(-c e^-c) / c - 1 (c < 1).
No finite T exists when c >= 1: the IoTD then lacks the energy to send its data, so
T^E has a lower bound per hover point. e(T^E) = (P^H + P^T) T^E + P^H max_i T^C_i is
convex; it is minimised by a golden-section search over log T^E, all hovers at once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import lambertw

from .channel import hover_energy_j
from .params import Params

_LN2 = float(np.log(2.0))
_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0
_SEARCH_SPAN = float(np.log(1e3))  # search T^E in [T_min, 1e3 T_min]
_ITERATIONS = 40  # bracket 6.9 * 0.618^40 = 3e-8 in log T^E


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


def collect_s(gain: np.ndarray, data_bits: np.ndarray, charge_s: np.ndarray,
              params: Params) -> np.ndarray:
    """Exact T^C_i for the given T^E (inf where T^E is below the IoTD's minimum)."""
    gain, data_bits = np.asarray(gain, float), np.asarray(data_bits, float)
    a = _snr_scale(gain, params) * charge_s
    need = data_bits * _LN2 / params.channel.bandwidth_hz  # nats
    out = np.full(np.broadcast(a, need).shape, np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        c = need / a
    ok = (c < 1.0) & (c > 0.0)
    if not np.any(ok):
        return np.where(need == 0, 0.0, out)
    a_ok = np.broadcast_to(a, out.shape)[ok]
    c_ok = np.broadcast_to(c, out.shape)[ok]
    n_ok = np.broadcast_to(need, out.shape)[ok]
    arg = np.maximum(-c_ok * np.exp(-c_ok), -np.exp(-1.0))
    x = -lambertw(arg, k=-1).real / c_ok - 1.0
    near_branch = ~np.isfinite(x) | (x <= 0.0)  # c -> 1: ln(1+x) = cx gives x ~ 2(1-c)
    x = np.where(near_branch, 2.0 * (1.0 - c_ok), x)
    t = a_ok / x
    for _ in range(4):  # Newton on f(T) = T ln(1 + a/T) - need: polishes W near c -> 1
        ln = np.log1p(a_ok / t)
        f = t * ln - n_ok
        df = ln - a_ok / (t + a_ok)
        with np.errstate(invalid="ignore", divide="ignore"):
            step = t - f / df
        t = np.where((df > 0) & np.isfinite(step) & (step > 0), step, t)
    out[ok] = t
    return np.where(need == 0, 0.0, out)


def _cluster_energy(log_t: np.ndarray, member: np.ndarray, gain: np.ndarray, data: np.ndarray,
                    starts: np.ndarray, params: Params) -> np.ndarray:
    t = np.exp(log_t)
    tc = collect_s(gain, data, t[member], params)
    return hover_energy_j(t, np.maximum.reduceat(tc, starts), params)


def allocate(gain: np.ndarray, data_bits: np.ndarray, hover_index: np.ndarray,
             n_hovers: int, params: Params) -> Allocation:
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
    t_min = np.maximum.reduceat(min_charge_s(g, d, params), starts)
    lo = np.log(t_min) + 1e-12
    hi = lo + _SEARCH_SPAN
    x1 = hi - _GOLDEN * (hi - lo)
    x2 = lo + _GOLDEN * (hi - lo)
    f1 = _cluster_energy(x1, member, g, d, starts, params)
    f2 = _cluster_energy(x2, member, g, d, starts, params)
    for _ in range(_ITERATIONS):
        left = f1 < f2  # minimum in [lo, x2]
        hi = np.where(left, x2, hi)
        lo = np.where(left, lo, x1)
        new_x = np.where(left, hi - _GOLDEN * (hi - lo), lo + _GOLDEN * (hi - lo))
        f_new = _cluster_energy(new_x, member, g, d, starts, params)
        x2, f2, x1, f1 = (np.where(left, x1, new_x), np.where(left, f1, f_new),
                          np.where(left, new_x, x2), np.where(left, f_new, f2))
    t_best = np.exp(np.where(f1 < f2, x1, x2))
    tc_sorted = collect_s(g, d, t_best[member], params)
    charge[used] = t_best
    max_tc[used] = np.maximum.reduceat(tc_sorted, starts)
    energy[used] = hover_energy_j(t_best, max_tc[used], params)
    tc[order] = tc_sorted
    return Allocation(charge, tc, max_tc, energy)
