"""LS-FCM: fuzzy c-means whose dissimilarity is the large-scale path loss 1/h(d).

With fuzzifier m the membership of IoTD j in cluster k is proportional to
D_kj^(-1/(m-1)); the centre that minimises sum_j u_kj^m D_kj(c) satisfies a
fixed point c = sum_j w_kj x_j / sum_j w_kj with w_kj = u_kj^m dD/ds (s the squared
horizontal distance), which is iterated (one step per FCM sweep).

A sweep is one numba loop over IoTDs x hover points that keeps only one IoTD's K
affinities at a time (memory O(N + K), no N x K matrix), and reads h and the slope of 1/h
from a table over the horizontal distance r (`LossTable`: linear interpolation on a grid
of 65536 steps up to the layout's diameter, rounded up to a power of two metres, cached),
so a pair costs a few nanoseconds (and no division) instead of a logarithm, three
exponentials and an arctan. Within NEAR_STEPS of the UAV, where the slope grows like 1/r,
it is read as r x slope and divided by r (at least 1 cm, as in `_loss_and_slope`), so
that no pair pays a division (docs/measured.md: a sweep's time with and without).
Against the formula, for a table reaching 2048 m (layouts up to 1.4 km square): under
1e-5 relative error for both at the paper's altitude (tests/solvers/test_clustering.py);
the error grows with the square of the step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from ..schema.params import Params
from .channel import expected_gain


@dataclass(frozen=True)
class Clustering:
    centres: np.ndarray  # (K, 2) hover points
    labels: np.ndarray  # (n,) hover index of each IoTD
    iterations: int


def path_loss(s: np.ndarray, params: Params) -> np.ndarray:
    """1/h as a function of the squared horizontal distance s."""
    return 1.0 / expected_gain(np.sqrt(s), params)


def _loss_and_slope(s: np.ndarray, params: Params) -> tuple[np.ndarray, np.ndarray]:
    """1/h(s) and d(1/h)/ds in one pass (the same formula as channel.expected_gain)."""
    ch, alt = params.channel, params.uav.altitude_m
    r = np.sqrt(np.maximum(s, 1e-4))
    d2 = r * r + alt * alt
    log_d2 = np.log(d2)
    los = np.exp(-0.5 * ch.alpha_los * log_d2)
    nlos = ch.nlos_attenuation * np.exp(-0.5 * ch.alpha_nlos * log_d2)
    theta = np.degrees(np.arctan2(alt, r))
    sig = 1.0 / (1.0 + np.exp(-(ch.b1 + ch.b2 * theta)))
    p_raw = ch.b3 + ch.b4 * sig
    p = np.clip(p_raw, 0.0, 1.0)
    inside = (p_raw > 0.0) & (p_raw < 1.0)
    dtheta_ds = -np.degrees(alt / (2.0 * r * d2))
    dp_ds = np.where(inside, ch.b4 * ch.b2 * sig * (1.0 - sig) * dtheta_ds, 0.0)
    h = ch.beta0 * (p * los + (1.0 - p) * nlos)
    dh_ds = ch.beta0 * (
        dp_ds * (los - nlos)
        - (p * 0.5 * ch.alpha_los * los + (1.0 - p) * 0.5 * ch.alpha_nlos * nlos) / d2
    )
    return 1.0 / h, -dh_ds / (h * h)


@dataclass(frozen=True)
class LossTable:
    """Rows (1/h, r x d(1/h)/ds) at horizontal distances r = 0, step, 2 step, ...; and
    for the sweep rows (h, d(1/h)/ds, r x d(1/h)/ds), so that a pair needs no division
    (the slope is read as r x slope / r below NEAR_STEPS steps, where it grows like 1/r),
    each followed by its step to the next row (row i+1 - row i, zero on the last), so that
    a pair reads one row: the same subtraction as reading two, done once per row."""

    step_m: float
    values: np.ndarray  # (steps + 2, 2)
    sweep_values: np.ndarray  # (steps + 2, 6): 3 columns, then their steps to the next row


MIN_R_M = 1e-2  # the slope's distance floor (s >= 1e-4 in _loss_and_slope)
NEAR_STEPS = 2048  # (64 m at a 2048 m reach): the direct slope's error is ~(1/i)^2 / 8


def loss_table(params: Params, r_max_m: float, steps: int = 65536) -> LossTable:
    step = max(float(r_max_m), 1.0) / steps
    r = np.arange(steps + 2) * step  # one step past r_max for the interpolation
    loss, slope = _loss_and_slope(r * r, params)
    r_slope = np.maximum(r, MIN_R_M) * slope
    sweep = np.column_stack([1.0 / loss, slope, r_slope])
    return LossTable(
        step,
        np.column_stack([loss, r_slope]),
        np.hstack([sweep, np.diff(sweep, axis=0, append=sweep[-1:])]),
    )


def table_loss_and_slope(table: LossTable, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The table's 1/h and slope at distances r (numpy; the kernels use `_lookup`)."""
    out = np.array([_lookup(float(x), table.step_m, table.values) for x in np.ravel(r)])
    return out[:, 0], out[:, 1]


def table_for(xy: np.ndarray, params: Params, centres: np.ndarray | None = None) -> LossTable:
    """A table reaching every distance between points of xy's (and centres') bounding box:
    up to the next power of two metres, so that layouts of a size share one (cached)."""
    pts = xy if centres is None else np.vstack([xy, centres])
    reach = float(np.hypot(*np.ptp(pts, axis=0))) + 1.0
    key = (params.uav.altitude_m, tuple(sorted(params.channel.model_dump().items())))
    return _cached_table(key, 2.0 ** max(6, int(np.ceil(np.log2(reach)))), params)


_TABLES: dict[tuple, LossTable] = {}


def _cached_table(key: tuple, r_max_m: float, params: Params) -> LossTable:
    found = _TABLES.get((key, r_max_m))
    if found is None:
        if len(_TABLES) >= 64:  # a bound, for services that see many channel models
            _TABLES.clear()
        found = _TABLES[(key, r_max_m)] = loss_table(params, r_max_m)
    return found


@njit(cache=True, nogil=True)
def _lookup(r, step, table):
    """(1/h, slope) at distance r by linear interpolation."""
    x = r / step
    i = min(int(x), table.shape[0] - 2)
    f = x - i
    loss = table[i, 0] + f * (table[i + 1, 0] - table[i, 0])
    r_slope = table[i, 1] + f * (table[i + 1, 1] - table[i, 1])
    return loss, r_slope / max(r, MIN_R_M)


@njit(cache=True, nogil=True)
def _sweep_sums(xy, centres, step, table, fuzzifier, num, den):
    """Add every IoTD's terms of the centres' fixed-point step to num (k, 2), den (k,).
    table: `LossTable.sweep_values`. An IoTD's distances to the centres come first, in a
    loop of their own (which the compiler vectorises), then the table's rows."""
    k = centres.shape[0]
    expo = 1.0 / (fuzzifier - 1.0)
    inv_step = 1.0 / step
    top = table.shape[0] - 2
    cx = np.ascontiguousarray(centres[:, 0])
    cy = np.ascontiguousarray(centres[:, 1])
    dist = np.empty(k)
    aff = np.empty(k)
    slp = np.empty(k)
    for j in range(xy.shape[0]):
        x = xy[j, 0]
        y = xy[j, 1]
        for c in range(k):
            dx = cx[c] - x
            dy = cy[c] - y
            dist[c] = np.sqrt(dx * dx + dy * dy)
        total = 0.0
        for c in range(k):
            r = dist[c]
            q = r * inv_step
            i = min(int(q), top)
            f = q - i
            h = table[i, 0] + f * table[i, 3]
            a = h if expo == 1.0 else h**expo  # the affinity (1/h(d))^(-1/(m-1))
            if i >= NEAR_STEPS:
                slp[c] = table[i, 1] + f * table[i, 4]
            else:
                slp[c] = (table[i, 2] + f * table[i, 5]) / max(r, MIN_R_M)
            aff[c] = a
            total += a
        inv_total = 1.0 / total
        for c in range(k):
            u = aff[c] * inv_total
            wgt = (u * u if fuzzifier == 2.0 else u**fuzzifier) * slp[c]
            num[c, 0] += wgt * x
            num[c, 1] += wgt * y
            den[c] += wgt


def _sweep(xy: np.ndarray, centres: np.ndarray, table: LossTable, fuzzifier: float) -> np.ndarray:
    """One FCM sweep: the centres' fixed-point step from the memberships of every IoTD
    (an empty cluster keeps its centre). One thread: a sweep is too short for a second
    thread to pay for its wake-up (docs/measured.md)."""
    k = centres.shape[0]
    num, den = np.zeros((k, 2)), np.zeros(k)
    _sweep_sums(xy, centres, table.step_m, table.sweep_values, fuzzifier, num, den)
    out = centres.copy()
    full = den > 0
    out[full] = num[full] / den[full, None]
    return out


@njit(cache=True, nogil=True)
def _lowest_loss(xy, centres, step, table):
    """Each point's centre of lowest path loss (first of equals)."""
    labels = np.empty(xy.shape[0], np.int64)
    for j in range(xy.shape[0]):
        best = np.inf
        labels[j] = 0
        for c in range(centres.shape[0]):
            r = np.sqrt((centres[c, 0] - xy[j, 0]) ** 2 + (centres[c, 1] - xy[j, 1]) ** 2)
            d, _ = _lookup(r, step, table)
            if d < best:
                best = d
                labels[j] = c
    return labels


def lowest_loss_labels(xy: np.ndarray, centres: np.ndarray, params: Params) -> np.ndarray:
    """The hover point of lowest path loss for every point of xy (top membership)."""
    table = table_for(xy, params, centres)
    return _lowest_loss(
        np.ascontiguousarray(xy, dtype=float),
        np.ascontiguousarray(centres, dtype=float),
        table.step_m,
        table.values,
    )


@njit(cache=True, nogil=True)
def _kmeans_pp(xy, first, u):
    """k-means++ seeding on plain squared distance: the first centre given, each further
    one drawn with probability proportional to its squared distance (u: the uniforms)."""
    n = xy.shape[0]
    k = u.shape[0] + 1
    idx = np.empty(k, np.int64)
    idx[0] = first
    best = np.empty(n)
    for i in range(n):
        best[i] = (xy[i, 0] - xy[first, 0]) ** 2 + (xy[i, 1] - xy[first, 1]) ** 2
    for c in range(1, k):
        total = best.sum()
        j = min(int(u[c - 1] * n), n - 1)  # all points taken: any
        if total > 0:
            target = u[c - 1] * total
            acc = 0.0
            for i in range(n):
                acc += best[i]
                if acc > target:
                    j = i
                    break
        idx[c] = j
        for i in range(n):
            d = (xy[i, 0] - xy[j, 0]) ** 2 + (xy[i, 1] - xy[j, 1]) ** 2
            if d < best[i]:
                best[i] = d
    return idx


def _seed_centres(xy: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    first = int(rng.integers(xy.shape[0]))
    return xy[_kmeans_pp(xy, first, rng.random(k - 1))].copy()


def ls_fcm(
    xy: np.ndarray,
    k: int,
    params: Params,
    seed: int = 0,
    fuzzifier: float = 2.0,
    tol_m: float = 5e-2,
    max_iter: int = 100,
) -> Clustering:
    """Cluster IoTDs at xy (n, 2) into at most k hover points; empty clusters are dropped.
    Sweeps until no centre moves tol_m (5 cm: fewer sweeps than 1 cm for about the same
    plans, where 20 cm costs energy; docs/measured.md)."""
    n = xy.shape[0]
    k = max(1, min(k, n))
    xy = np.ascontiguousarray(xy, dtype=float)
    rng = np.random.default_rng(seed)
    centres = _seed_centres(xy, k, rng)
    table = table_for(xy, params)  # centres stay inside the IoTDs' convex hull
    iterations = 0
    for it in range(1, max_iter + 1):
        iterations = it
        new = _sweep(xy, centres, table, float(fuzzifier))
        shift = float(np.sqrt(((new - centres) ** 2).sum(axis=1)).max())
        centres = new
        if shift < tol_m:
            break
    labels = _lowest_loss(xy, centres, table.step_m, table.values)
    centres, labels = _compact(centres, labels)
    return Clustering(polish_centres(xy, labels, centres, params), labels, iterations)


def _compact(centres: np.ndarray, labels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    used, labels = np.unique(labels, return_inverse=True)
    return centres[used], labels


def polish_centres(
    xy: np.ndarray, labels: np.ndarray, centres: np.ndarray, params: Params, steps: int = 5
) -> np.ndarray:
    """With the association fixed, move each centre to minimise its members' path loss
    (the fixed-point step over each centre's own members: O(n) per step)."""
    k = centres.shape[0]
    for _ in range(steps):
        s = ((centres[labels] - xy) ** 2).sum(axis=1)
        _, slope = _loss_and_slope(s, params)
        total = np.bincount(labels, weights=slope, minlength=k)
        new = np.column_stack(
            [
                np.bincount(labels, weights=slope * xy[:, 0], minlength=k),
                np.bincount(labels, weights=slope * xy[:, 1], minlength=k),
            ]
        )
        centres = np.where(
            total[:, None] > 0, new / np.where(total > 0, total, 1.0)[:, None], centres
        )
    return centres
