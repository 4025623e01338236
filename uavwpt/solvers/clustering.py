"""LS-FCM: fuzzy c-means whose dissimilarity is the large-scale path loss 1/h(d).

With fuzzifier m the membership of IoTD j in cluster k is proportional to
D_kj^(-1/(m-1)); the centre that minimises sum_j u_kj^m D_kj(c) satisfies a
fixed point c = sum_j w_kj x_j / sum_j w_kj with w_kj = u_kj^m dD/ds (s the squared
horizontal distance), which is iterated (one step per FCM sweep).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .channel import expected_gain
from .params import Params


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
    dh_ds = ch.beta0 * (dp_ds * (los - nlos) - (p * 0.5 * ch.alpha_los * los
                                               + (1.0 - p) * 0.5 * ch.alpha_nlos * nlos) / d2)
    return 1.0 / h, -dh_ds / (h * h)


def _sq_dist(centres: np.ndarray, xy: np.ndarray) -> np.ndarray:
    return ((centres[:, None, :] - xy[None, :, :]) ** 2).sum(axis=2)


def _seed_centres(xy: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    """k-means++ seeding on plain squared distance."""
    n = xy.shape[0]
    idx = [int(rng.integers(n))]
    best = ((xy - xy[idx[0]]) ** 2).sum(axis=1)
    for _ in range(1, k):
        total = best.sum()
        j = int(rng.integers(n)) if total <= 0 else int(rng.choice(n, p=best / total))
        idx.append(j)
        best = np.minimum(best, ((xy - xy[j]) ** 2).sum(axis=1))
    return xy[idx].copy()


def _weighted_centres(weights: np.ndarray, xy: np.ndarray, old: np.ndarray) -> np.ndarray:
    total = weights.sum(axis=1)
    new = (weights @ xy) / np.where(total > 0, total, 1.0)[:, None]
    return np.where(total[:, None] > 0, new, old)


def ls_fcm(xy: np.ndarray, k: int, params: Params, seed: int = 0, fuzzifier: float = 2.0,
           tol_m: float = 1e-2, max_iter: int = 100) -> Clustering:
    """Cluster IoTDs at xy (n, 2) into at most k hover points; empty clusters are dropped."""
    n = xy.shape[0]
    k = max(1, min(k, n))
    rng = np.random.default_rng(seed)
    centres = _seed_centres(xy, k, rng)
    expo = 1.0 / (fuzzifier - 1.0)
    iterations = 0
    for it in range(1, max_iter + 1):
        iterations = it
        loss, slope = _loss_and_slope(_sq_dist(centres, xy), params)
        affinity = loss**-expo  # (k, n)
        u = affinity / affinity.sum(axis=0, keepdims=True)
        new = _weighted_centres(u**fuzzifier * slope, xy, centres)
        shift = float(np.sqrt(((new - centres) ** 2).sum(axis=1)).max())
        centres = new
        if shift < tol_m:
            break
    labels = np.argmin(path_loss(_sq_dist(centres, xy), params), axis=0)  # top membership
    centres, labels = _compact(centres, labels)
    return Clustering(polish_centres(xy, labels, centres, params), labels, iterations)


def _compact(centres: np.ndarray, labels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    used, labels = np.unique(labels, return_inverse=True)
    return centres[used], labels


def polish_centres(xy: np.ndarray, labels: np.ndarray, centres: np.ndarray, params: Params,
                   steps: int = 5) -> np.ndarray:
    """With the association fixed, move each centre to minimise its members' path loss."""
    k = centres.shape[0]
    onehot = np.zeros((k, xy.shape[0]))
    onehot[labels, np.arange(xy.shape[0])] = 1.0
    for _ in range(steps):
        _, slope = _loss_and_slope(_sq_dist(centres, xy), params)
        centres = _weighted_centres(onehot * slope, xy, centres)
    return centres
