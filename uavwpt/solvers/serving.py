"""P1 for every fleet type over chosen hover points, and the charge time of the type serving
each hover point."""

from __future__ import annotations

import numpy as np

from .allocation import Allocation, allocate
from .channel import expected_gain, mb_to_bits
from .hover_points import HoverPoints, p1_key
from .layout import Layout


def allocate_by_type(layout: Layout, hp: HoverPoints) -> list[Allocation]:
    """P1 for every fleet type (its altitude and powers set the times and energies);
    types with the same radio and powers share one solution."""
    served = hp.labels >= 0
    horizontal = np.hypot(*(layout.xy[served] - hp.xy[hp.labels[served]]).T)
    bits = mb_to_bits(layout.data_mb[served])
    done: dict[tuple, Allocation] = {}
    out = []
    for member in layout.fleet:
        key = p1_key(member.params)
        if key not in done and hp.solved is not None:  # choosing the points solved it
            found = hp.solved.for_(key, hp.xy, hp.labels)
            if found is not None:
                done[key] = found
        if key not in done:
            gain = expected_gain(horizontal, member.params)
            done[key] = allocate(gain, bits, hp.labels[served], hp.xy.shape[0], member.params)
        out.append(done[key])
    return out


def serving_charge_s(allocs: list[Allocation], htype: np.ndarray) -> np.ndarray:
    """T^E of each hover point as P1 solved it for the type serving it."""
    if len(allocs) == 1:
        return allocs[0].charge_s
    return np.stack([a.charge_s for a in allocs])[htype, np.arange(htype.shape[0])]
