"""A map of a plan: IoTDs, hover points and one coloured route per UAV."""

from __future__ import annotations

from pathlib import Path

from .layout import LayoutRequest
from .plan import Plan


def plot_plan(req: LayoutRequest, plan: Plan, path: str | Path, dpi: int = 120) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 7))
    ax.scatter([d.x for d in req.iotds], [d.y for d in req.iotds], s=4, c="0.6", label="IoTD")
    hp = {h.id: h for h in plan.hover_points}
    ax.scatter([h.x for h in hp.values()], [h.y for h in hp.values()], s=14, c="k",
               marker="^", label="hover point")
    cmap = plt.get_cmap("tab10")
    for r in plan.routes:
        xs = [req.depot.x] + [hp[i].x for i in r.hover_point_ids] + [req.depot.x]
        ys = [req.depot.y] + [hp[i].y for i in r.hover_point_ids] + [req.depot.y]
        ax.plot(xs, ys, "-", lw=1.2, color=cmap(r.uav % 10),
                label=f"UAV {r.uav}: {r.length_m:.0f} m, {r.battery_used:.0%} battery")
    ax.scatter([req.depot.x], [req.depot.y], s=80, c="red", marker="s", label="data centre")
    s = plan.summary
    ax.set_title(f"{s.solver.method}: {s.uav_count} UAVs, {s.total_length_m:.0f} m, "
                 f"{s.total_energy_wh:.2f} Wh, {'feasible' if s.feasible else 'INFEASIBLE'}")
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
