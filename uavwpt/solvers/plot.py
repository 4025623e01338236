"""A map of a plan: IoTDs, hover points, depots (a marker each) and the routes, coloured
by UAV type (line styles tell a type's UAVs apart). In the plan's metric frame."""

from __future__ import annotations

from pathlib import Path

from .layout import LayoutRequest
from .plan import Plan

DEPOT_MARKERS = "sD^vP*Xph"
LINE_STYLES = ["-", "--", "-.", ":"]


def plot_plan(req: LayoutRequest, plan: Plan, path: str | Path, dpi: int = 120) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 7))
    iotds = [(a.x, a.y) for a in plan.allocations] + [(u.x, u.y) for u in plan.unassigned
                                                      if u.x is not None]
    ax.scatter([p[0] for p in iotds], [p[1] for p in iotds], s=4, c="0.6", label="IoTD")
    hp = {h.id: h for h in plan.hover_points}
    ax.scatter([h.x for h in hp.values()], [h.y for h in hp.values()], s=14, c="k",
               marker="^", label="hover point")
    cmap = plt.get_cmap("tab10")
    types = list(dict.fromkeys(f.id for f in req.fleet_list()))
    nth: dict[str, int] = {}
    for r in plan.routes:
        t = types.index(r.uav_type) if r.uav_type in types else 0
        i = nth[r.uav_type] = nth.get(r.uav_type, -1) + 1
        xs = [s.x for s in r.steps]
        ys = [s.y for s in r.steps]
        ax.plot(xs, ys, LINE_STYLES[i % len(LINE_STYLES)], lw=1.2, color=cmap(t % 10),
                label=f"UAV {r.uav} ({r.uav_type}, {r.depot}): {r.length_m:.0f} m, "
                      f"{r.battery_used:.0%} battery")
    for j, d in enumerate(plan.depots):
        ax.scatter([d.x], [d.y], s=90, c="red", marker=DEPOT_MARKERS[j % len(DEPOT_MARKERS)],
                   edgecolors="k", zorder=5, label=f"depot {d.id}")
    s = plan.summary
    ax.set_title(f"{s.solver.method}: {s.uav_count} UAVs, {s.total_length_m:.0f} m, "
                 f"{s.total_energy_wh:.2f} Wh, {'feasible' if s.feasible else 'INFEASIBLE'}")
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
