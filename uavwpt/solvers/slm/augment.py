"""The x8 symmetry augmentation (dihedral group D4) as a plain function."""

from __future__ import annotations

import numpy as np


def d4_transforms(rel_xy: np.ndarray) -> np.ndarray:
    """(8, ..., 2) the eight images of depot-relative coordinates (..., 2) under D4:
    identity, the three reflections and four rotations. Distances are unchanged, so a
    tour of one image is a tour of the same length for all."""
    x, y = rel_xy[..., 0], rel_xy[..., 1]
    images = [(x, y), (-x, y), (x, -y), (-x, -y), (y, x), (-y, x), (y, -x), (-y, -x)]
    return np.stack([np.stack(p, axis=-1) for p in images])
