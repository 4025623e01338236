"""Node features shared by training (torch) and inference (onnxruntime)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# [x, y, azimuth/pi, elevation/(pi/2), data/C_max, hover/E_max, is_depot]
N_FEATURES = 7


@dataclass(frozen=True)
class FeatureSpec:
    """What the encoder sees; flags switch parts off for the paper's ablation."""

    angles: bool = True  # the enhanced embedding: azimuth and elevation
    capacities: bool = True  # data and hover energy relative to the UAV


def scale_of(xy: np.ndarray) -> np.ndarray:
    """(B,) the layout's scale: the largest distance of a node from the depot (node 0)."""
    rel = xy - xy[:, :1, :]
    return np.maximum(np.sqrt((rel**2).sum(axis=2)).max(axis=1), 1e-9)


def node_features(
    xy: np.ndarray,
    demand: np.ndarray,
    hover_m: np.ndarray,
    cap_data: np.ndarray,
    cap_len: np.ndarray,
    altitude_m: float,
    spec: FeatureSpec = FeatureSpec(),
) -> np.ndarray:
    """(B, N+1, 7) features. xy (B, N+1, 2) with the depot first; demand and hover_m
    (B, N+1); cap_data and cap_len (B,) (inf for no limit)."""
    scale = scale_of(xy)
    rel = (xy - xy[:, :1, :]) / scale[:, None, None]
    r = np.sqrt((rel**2).sum(axis=2))
    f = np.zeros((*xy.shape[:2], N_FEATURES), dtype=np.float32)
    f[..., 0:2] = rel
    if spec.angles:
        f[..., 2] = np.arctan2(rel[..., 1], rel[..., 0]) / np.pi
        f[..., 3] = np.arctan2(altitude_m / scale[:, None], r) / (np.pi / 2)
    if spec.capacities:
        with np.errstate(divide="ignore", invalid="ignore"):
            f[..., 4] = np.nan_to_num(demand / cap_data[:, None], posinf=0.0)
            f[..., 5] = np.nan_to_num(hover_m / cap_len[:, None], posinf=0.0)
    f[:, 0, 6] = 1.0
    return f


def normalised_dist(xy: np.ndarray) -> np.ndarray:
    """(B, N+1, N+1) distances over the layout's scale."""
    diff = xy[:, :, None, :] - xy[:, None, :, :]
    return (np.sqrt((diff**2).sum(axis=3)) / scale_of(xy)[:, None, None]).astype(np.float32)
