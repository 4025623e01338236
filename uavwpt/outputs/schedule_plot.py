"""A plan's schedule as a Gantt chart: a row per airframe, a bar per sortie
from take-off to landing (labelled with its uav and pack), the turnarounds and waits
between them blank, the makespan and its lower bound as vertical lines."""

from __future__ import annotations

from pathlib import Path

from ..schema.plan import Plan


def plot_schedule(plan: Plan, path: str | Path, dpi: int = 120) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    frames = plan.schedule or []
    fig, ax = plt.subplots(figsize=(9, 0.6 * len(frames) + 1.6))
    cmap = plt.get_cmap("tab10")
    types = list(dict.fromkeys(a.uav_type for a in frames))
    for row, a in enumerate(frames):
        colour = cmap(types.index(a.uav_type) % 10)
        for x in a.sorties:
            ax.barh(
                row,
                x.end_s - x.start_s,
                left=x.start_s,
                height=0.6,
                color=colour,
                edgecolor="k",
                lw=0.6,
            )
            ax.text(
                (x.start_s + x.end_s) / 2,
                row,
                f"uav {x.uav} / pack {x.pack}",
                ha="center",
                va="center",
                fontsize=7,
            )
    s = plan.summary
    if s.makespan_s is not None:
        ax.axvline(s.makespan_s, color="red", lw=1, label=f"makespan {s.makespan_s:.0f} s")
    if s.makespan_bound_s is not None:
        ax.axvline(
            s.makespan_bound_s,
            color="0.4",
            lw=1,
            ls="--",
            label=f"lower bound {s.makespan_bound_s:.0f} s",
        )
    ax.set_yticks(range(len(frames)), [a.airframe for a in frames])
    ax.invert_yaxis()
    ax.set_xlabel("s from the mission's start")
    ax.set_title(
        f"{len(plan.routes)} sorties on {len(frames)} airframes, {s.total_energy_wh:.2f} Wh"
    )
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
