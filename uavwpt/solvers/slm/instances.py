"""Training and validation instances: the paper's generator, hover points and P1 energies,
batched. Hover points are the centroids of each latent centre's IoTDs (what LS-FCM finds
on these layouts, at a fraction of the cost), with their P1 hover energies."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...schema.params import DEFAULT_PARAMS, Params
from ..allocation import allocate
from ..channel import expected_gain, mb_to_bits
from ..costs import metres_of_flight


@dataclass
class Batch:
    xy: np.ndarray  # (B, K+1, 2), depot first
    demand: np.ndarray  # (B, K+1) MB
    hover_m: np.ndarray  # (B, K+1) hover energy in metres of flight
    cap_data: np.ndarray  # (B,)
    cap_len: np.ndarray  # (B,)

    def __len__(self) -> int:
        return self.xy.shape[0]


def sample_batch(
    batch: int,
    k: int,
    rng: np.random.Generator,
    params: Params = DEFAULT_PARAMS,
    iotds_per_hover: float = 5.0,
    side_m: float = 1000.0,
    spread_m: float = 4.0,
    constrained: bool = True,
) -> Batch:
    n = max(k, round(k * iotds_per_hover))
    centres = rng.uniform(0, side_m, size=(batch, k, 2))
    owner = np.concatenate(
        [np.tile(np.arange(k), (batch, 1)), rng.integers(0, k, size=(batch, n - k))], axis=1
    )
    iotd_xy = np.clip(
        np.take_along_axis(centres, owner[..., None], axis=1)
        + rng.normal(0, spread_m, size=(batch, n, 2)),
        0,
        side_m,
    )
    data = rng.uniform(0.2, 0.5, size=(batch, n))
    flat = (owner + np.arange(batch)[:, None] * k).ravel()
    counts = np.bincount(flat, minlength=batch * k)
    hover = (
        np.stack(
            [
                np.bincount(flat, weights=iotd_xy[..., a].ravel(), minlength=batch * k)
                for a in (0, 1)
            ],
            axis=1,
        )
        / counts[:, None]
    )
    horizontal = np.hypot(*(iotd_xy.reshape(-1, 2) - hover[flat]).T)
    alloc = allocate(
        expected_gain(horizontal, params), mb_to_bits(data.ravel()), flat, batch * k, params
    )
    fj = params.uav.flight_j_per_m
    depot = np.full((batch, 1, 2), side_m / 2)
    xy = np.concatenate([depot, hover.reshape(batch, k, 2)], axis=1)
    demand = np.concatenate(
        [
            np.zeros((batch, 1)),
            np.bincount(flat, weights=data.ravel(), minlength=batch * k).reshape(batch, k),
        ],
        axis=1,
    )
    hover_m = np.concatenate(
        [np.zeros((batch, 1)), metres_of_flight(alloc.hover_energy_j, fj).reshape(batch, k)], axis=1
    )
    if constrained:
        cap_data = np.full(batch, params.uav.storage_mb)
        cap_len = np.full(batch, metres_of_flight(params.uav.battery_j, fj))
    else:
        cap_data = np.full(batch, np.inf)
        cap_len = np.full(batch, np.inf)
    return Batch(xy, demand, hover_m, cap_data, cap_len)
