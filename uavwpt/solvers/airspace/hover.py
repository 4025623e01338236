"""Hover points out of the no-fly zones: each one inside a zone (with the margin) moves to
the nearest allowed position and keeps its IoTDs (P1 is then solved there); an IoTD so deep
in a zone that even alone, from the nearest allowed position, its hover would need more
than a battery is left out with the code `in_no_fly_zone`."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import shapely

from ...schema.params import Params
from ...schema.reasons import Reason
from ...units import j_to_wh
from ..allocation import allocate
from ..channel import expected_gain, mb_to_bits
from ..costs import over_alone
from ..hover_points import HoverPoints, p1_key
from ..layout import Layout


def keep_clear(hp: HoverPoints, layout: Layout, params: Params) -> HoverPoints:
    """hp with its points outside the zones that apply to the fleet (unchanged without);
    params: the design type's, for the reasons' figures."""
    ob = layout.obstacles
    if ob is None:
        return hp
    inside = ob.inside(hp.xy)
    labels = hp.labels.copy()
    unassigned = dict(hp.unassigned)
    deep = np.flatnonzero(ob.inside(layout.xy) & (labels >= 0))
    dropped = 0
    if deep.size:
        nearest = ob.nearest_allowed(layout.xy[deep])
        far = np.hypot(*(nearest - layout.xy[deep]).T)
        bits = mb_to_bits(layout.data_mb[deep])

        # over every type's battery (its altitude, powers and reserve), the design type's
        # figures in the reason
        def alone_j(p: Params) -> np.ndarray:
            return allocate(
                expected_gain(far, p), bits, np.arange(deep.size), deep.size, p
            ).hover_energy_j

        alone_of = [alone_j(m.params) for m in layout.fleet]
        over = np.logical_and.reduce(
            [
                over_alone(0.0, a, 0.0, m.params.uav)[1]
                for a, m in zip(alone_of, layout.fleet, strict=True)
            ]
        )
        design = layout.fleet[layout.design].params
        alone = alone_of[layout.design] if params == design else alone_j(params)
        battery = params.uav.usable_j
        for i, d, e, out in zip(
            deep.tolist(), far.tolist(), alone.tolist(), over.tolist(), strict=True
        ):
            if out:
                unassigned[i] = Reason(
                    "in_no_fly_zone",
                    f"{d:.0f} m from the nearest allowed "
                    f"hover position (zone {_zone_of(layout, i)}): alone "
                    f"its hover there needs {j_to_wh(e):.1f} Wh of a "
                    f"{j_to_wh(battery):.1f} Wh battery",
                )
                labels[i] = -1
                dropped += 1
    if not inside.any() and not dropped:
        return hp
    notes = list(hp.notes)
    if inside.any():
        notes.append(
            f"{int(inside.sum())} hover points moved out of no-fly zones (to the "
            f"nearest position {layout.margin_m:g} m clear)"
        )
    if dropped:
        notes.append(f"{dropped} IoTDs too deep in no-fly zones to serve (in_no_fly_zone)")
    xy = ob.nearest_allowed(hp.xy)
    solved = None
    if (
        hp.solved is not None
        and hp.solved.key == p1_key(params)
        and hp.solved.for_(hp.solved.key, hp.xy, hp.labels) is not None
    ):
        # P1 again only where it changed: the moved points, and those that lost IoTDs
        changed = np.r_[np.flatnonzero(inside), hp.labels[labels != hp.labels]]
        solved = hp.solved.after_moves(layout, xy, labels, changed, params)
    return replace(hp, xy=xy, labels=labels, unassigned=unassigned, notes=notes, solved=solved)


def _zone_of(layout: Layout, i: int) -> str:
    point = shapely.points(layout.xy[i])
    near = [
        z for z in layout.flown_zones if shapely.distance(point, z.shape) <= layout.margin_m + 1.0
    ]
    return ", ".join(repr(z.id) for z in near) or "?"
