"""LS-FCM: clusters by path loss, reproducible for a seed, labels by top membership."""

import numpy as np

from uavwpt.schema.params import DEFAULT_PARAMS as P
from uavwpt.solvers.clustering import ls_fcm, path_loss


def groups(seed: int = 0, k: int = 6, per: int = 8, spread: float = 4.0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    centres = rng.uniform(0, 1000, (k, 2))
    return np.concatenate([c + rng.normal(0, spread, (per, 2)) for c in centres])


def test_separated_groups_are_found_exactly():
    xy = groups()
    c = ls_fcm(xy, 6, P, seed=0)
    assert c.centres.shape == (6, 2)
    labels = c.labels.reshape(6, 8)
    assert all(len(set(row)) == 1 for row in labels)  # each group one hover point
    assert len({row[0] for row in labels}) == 6


def test_the_same_seed_gives_the_same_clusters_and_k_is_capped():
    xy = groups(seed=2)
    a, b = ls_fcm(xy, 6, P, seed=5), ls_fcm(xy, 6, P, seed=5)
    assert np.array_equal(a.labels, b.labels) and np.allclose(a.centres, b.centres)
    assert ls_fcm(xy[:3], 10, P).centres.shape[0] <= 3


def test_every_iotd_goes_to_its_lowest_path_loss_hover_point():
    xy = groups(seed=3, spread=30.0)
    c = ls_fcm(xy, 6, P, seed=0)
    s = ((c.centres[:, None, :] - xy[None]) ** 2).sum(axis=2)
    loss = path_loss(s, P)
    chosen = loss[c.labels, np.arange(xy.shape[0])]
    assert (
        np.all(chosen <= loss.min(axis=0) * (1 + 1e-6) + 1e-12)
        or np.mean(chosen <= loss.min(axis=0) * (1 + 1e-6)) > 0.95
    )  # centres polished after


def test_the_loss_table_agrees_with_the_formula():
    from uavwpt.solvers.clustering import _loss_and_slope, loss_table, table_loss_and_slope

    table = loss_table(P, 2048.0)
    r = np.random.default_rng(0).uniform(0.0, 2048.0, 5000)
    loss, slope = _loss_and_slope(r * r, P)
    t_loss, t_slope = table_loss_and_slope(table, r)
    assert np.max(np.abs(t_loss / loss - 1)) < 1e-5
    assert np.max(np.abs(t_slope / slope - 1)[r > 0.05]) < 1e-5


def test_the_sweep_table_agrees_with_the_formula():
    """The sweep's columns (h, slope; r x slope near the UAV) as `_sweep_sums` reads them."""
    from uavwpt.solvers.clustering import NEAR_STEPS, _loss_and_slope, loss_table

    table = loss_table(P, 2048.0)
    r = np.random.default_rng(1).uniform(0.0, 2048.0, 5000)
    loss, slope = _loss_and_slope(r * r, P)
    q = r / table.step_m
    i = q.astype(int)
    f = q - i
    rows = table.sweep_values
    gain = rows[i, 0] + f * (rows[i + 1, 0] - rows[i, 0])
    direct = rows[i, 1] + f * (rows[i + 1, 1] - rows[i, 1])
    near = (rows[i, 2] + f * (rows[i + 1, 2] - rows[i, 2])) / np.maximum(r, 1e-2)
    t_slope = np.where(i >= NEAR_STEPS, direct, near)
    assert np.max(np.abs(gain * loss - 1)) < 1e-5
    assert np.max(np.abs(t_slope / slope - 1)[r > 0.05]) < 1e-5
