"""A map of a plan: IoTDs, hover points, depots (a marker each) and the routes, coloured
by UAV type (line styles tell a type's UAVs apart), flown through their via steps (small
dots) round the no-fly zones (red, hatched; dashed: the margin the plan keeps; grey: a
zone above or below the fleet). In the plan's metric frame."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import shapely

from ..schema.plan import Plan, ZoneOut
from ..schema.request import LayoutRequest

DEPOT_MARKERS = "sD^vP*Xph"
LINE_STYLES = ["-", "--", "-.", ":"]
Ring = list[list[float]]


def _signed_area(ring: Ring) -> float:
    return 0.5 * sum(
        a[0] * b[1] - b[0] * a[1] for a, b in zip(ring, ring[1:] + ring[:1], strict=True)
    )


def _zone_path(zone: ZoneOut) -> Any:
    """The zone as one matplotlib path: outer rings anticlockwise, holes clockwise, so the
    non-zero fill leaves the holes open."""
    from matplotlib.path import Path as MplPath

    verts: list[list[float]] = []
    codes: list[Any] = []  # matplotlib's path codes (numpy uint8)
    for rings in zone.xy:
        for k, ring in enumerate(rings):
            ring = [p[:2] for p in ring]
            if (_signed_area(ring) > 0) != (k == 0):
                ring = ring[::-1]
            verts += ring
            codes += [MplPath.MOVETO] + [MplPath.LINETO] * (len(ring) - 2) + [MplPath.CLOSEPOLY]
    return MplPath(verts, codes)


def _draw_zones(ax: Any, plan: Plan) -> None:
    """Every zone of the plan (one legend entry per kind), and the margin round those that
    apply to the fleet."""
    from matplotlib.patches import PathPatch

    if plan.airspace is None:
        return
    margin = plan.airspace.margin_m
    labels = {
        True: f"no-fly zone (dashed: its {margin:g} m margin)",
        False: "zone off the fleet's altitude",
    }
    for zone in plan.airspace.zones:
        rgb = (0.85, 0.1, 0.1) if zone.applies else (0.5, 0.5, 0.5)
        ax.add_patch(
            PathPatch(
                _zone_path(zone),
                facecolor=(*rgb, 0.2),
                edgecolor=(*rgb, 0.8),
                hatch="///",
                lw=0.8,
                label=labels.pop(zone.applies, None),
            )
        )
        if zone.applies and margin > 0:
            for ring in _margin_rings(zone, margin):
                ax.plot(*ring, "--", lw=0.6, color=rgb)


def _margin_rings(zone: ZoneOut, margin: float) -> list[tuple[list[float], ...]]:
    """The rings (xs, ys) of the zone grown by the margin."""
    grown = shapely.MultiPolygon([shapely.Polygon(r[0], r[1:]) for r in zone.xy]).buffer(margin)
    return [
        tuple(map(list, ring.xy))
        for part in getattr(grown, "geoms", [grown])
        for ring in [part.exterior, *part.interiors]
    ]


def plot_plan(req: LayoutRequest, plan: Plan, path: str | Path, dpi: int = 120) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 7))
    _draw_zones(ax, plan)
    iotds: list[tuple[Any, Any]] = [(a.x, a.y) for a in plan.allocations]
    iotds += [(u.x, u.y) for u in plan.unassigned if u.x is not None]
    ax.scatter([p[0] for p in iotds], [p[1] for p in iotds], s=4, c="0.6", label="IoTD")
    hp = {h.id: h for h in plan.hover_points}
    ax.scatter(
        [h.x for h in hp.values()],
        [h.y for h in hp.values()],
        s=14,
        c="k",
        marker="^",
        label="hover point",
    )
    cmap = plt.get_cmap("tab10")
    types = list(dict.fromkeys(f.id for f in req.fleet_list()))
    nth: dict[str, int] = {}
    bent = False
    for r in plan.routes:
        t = types.index(r.uav_type) if r.uav_type in types else 0
        i = nth[r.uav_type] = nth.get(r.uav_type, -1) + 1
        xs = [s.x for s in r.steps]
        ys = [s.y for s in r.steps]
        ax.plot(
            xs,
            ys,
            LINE_STYLES[i % len(LINE_STYLES)],
            lw=1.2,
            color=cmap(t % 10),
            label=f"UAV {r.uav} ({r.uav_type}, {r.depot}): {r.length_m:.0f} m, "
            f"{r.battery_used:.0%} battery",
        )
        vias = [s for s in r.steps if s.type == "via"]
        ax.scatter(
            [s.x for s in vias],
            [s.y for s in vias],
            s=14,
            facecolors="white",
            edgecolors=cmap(t % 10),
            lw=1.0,
            zorder=4,
            label="via (a bend round a zone)" if vias and not bent else None,
        )
        bent = bent or bool(vias)
    for j, d in enumerate(plan.depots):
        ax.scatter(
            [d.x],
            [d.y],
            s=90,
            c="red",
            marker=DEPOT_MARKERS[j % len(DEPOT_MARKERS)],
            edgecolors="k",
            zorder=5,
            label=f"depot {d.id}",
        )
    s = plan.summary
    ax.set_title(
        f"{s.solver.method}: {s.uav_count} UAVs, {s.total_length_m:.0f} m, "
        f"{s.total_energy_wh:.2f} Wh, {'feasible' if s.feasible else 'INFEASIBLE'}"
    )
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
