"""`uavwpt bench sorties`: fewer airframes than routes.

The paper's layout (500 IoTDs around 100 centres, K=100, the default UAV: storage binds)
planned whole by the pipeline for 2 and 3 airframes (turnaround 120 s, packs unlimited)
under both objectives (the makespan objective at its default tolerance and at none), and
once more with 4 packs recharged in 1200 s; every plan
recounted independently (recount.py, its schedule too). The yardstick is the plan's own
lower bound, max(longest sortie, (sum of sorties + turnarounds) / airframes); energy is
compared with the energy objective's plan of the same layout (today's routes, which
airframes do not change)."""

from __future__ import annotations

import argparse
import importlib.util
import json
import time
from typing import Any

import numpy as np

from ..recount import recount
from ..schema.request import HoverPointSpec, LayoutRequest
from ..solvers.generate import generate_layout
from ..solvers.pipeline import plan_layout
from .machine import machine
from .report import publish

CASES: list[tuple[str, dict[str, Any]]] = [
    ("2 airframes", {"airframes": 2}),
    ("3 airframes", {"airframes": 3}),
    ("3 airframes, 4 packs, recharge 1200 s", {"airframes": 3, "packs": 4, "recharge_s": 1200.0}),
]


def paper_request(seed: int, time_limit: float) -> LayoutRequest:
    req = generate_layout(500, 100, seed=seed)
    return req.model_copy(
        update={"hover_points": HoverPointSpec(count=100), "time_limit_s": time_limit}
    )


# the rows per case: the energy objective, the makespan objective at its default
# tolerance and at none (the makespan strictly first)
OBJECTIVES: list[tuple[str, dict[str, Any]]] = [
    ("energy", {"objective": "energy"}),
    ("makespan", {"objective": "makespan"}),
    ("makespan, tolerance 0", {"objective": "makespan", "makespan_tolerance_pct": 0.0}),
]


def row_of(
    req: LayoutRequest,
    case: str,
    objective: str,
    crew: dict[str, Any],
    seed: int,
    update: dict[str, Any] | None = None,
) -> dict:
    req = req.model_copy(
        update={"uav": req.uav.model_copy(update=crew), **(update or {"objective": objective})}
    )
    req = LayoutRequest.model_validate(json.loads(req.model_dump_json()))
    t = time.perf_counter()
    plan = plan_layout(req)
    dt = time.perf_counter() - t
    rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
    s = plan.summary
    assert s.makespan_s is not None and s.makespan_bound_s is not None
    return {
        "seed": seed,
        "case": case,
        "objective": objective,
        "sorties": len(plan.routes),
        "makespan_s": s.makespan_s,
        "bound_s": s.makespan_bound_s,
        "gap": s.makespan_s / s.makespan_bound_s - 1,
        "energy_wh": s.total_energy_wh,
        "packs_used": s.packs_used,
        "time_s": dt,
        "feasible": s.feasible and rc.feasible,
        "problems": rc.problems[:3],
    }


def to_markdown(rows: list[dict], args: argparse.Namespace, reference: bool) -> str:
    pyvrp = (
        "PyVRP multi-trip (the depot a reload depot, the turnaround its service time; "
        "`bench/sorties_reference.py`) minimises the flight length with one vehicle an "
        "airframe, alone and within a shift of the makespan objective's makespan; its "
        "makespan is its own assignment of trips to vehicles, its trips recounted "
        "against the battery; within the makespan: a shift of the makespan objective's "
        "makespan (plus the turnaround PyVRP spends at the start). "
        if reference
        else "PyVRP (the bench extra) was not installed: no reference rows. "
    )
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench sorties --instances {args.instances} --time-limit "
        f"{args.time_limit:g} --reference-time {args.reference_time:g}`.",
        "The paper's layout (500 IoTDs, K=100, the default UAV), planned whole; "
        "turnaround 120 s. Gap: the makespan over the plan's lower bound max(longest "
        "sortie, (sum of sorties + turnarounds) / airframes). Energy +: over the energy "
        "objective's plan of the same layout (today's routes). Feasible: the plan and "
        "the independent recount, its schedule included. " + pyvrp,
        "",
        "| seed | airframes | objective | sorties | makespan s | bound s | gap | energy Wh "
        "| energy + | packs used | time s | feasible |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if not r["sorties"]:
            lines.append(
                f"| {r['seed']} | {r['case']} | {r['objective']} | none found in "
                f"{r['time_s']:.0f} s | | | | | | | | False |"
            )
            continue
        lines.append(
            f"| {r['seed']} | {r['case']} | {r['objective']} | {r['sorties']} | "
            f"{r['makespan_s']:.0f} | {r['bound_s']:.0f} | {100 * r['gap']:.2f}% | "
            f"{r['energy_wh']:.3f} | {100 * r['energy_plus']:.2f}% | "
            f"{r['packs_used']} | {r['time_s']:.2f} | {r['feasible']} |"
        )
    lines += [
        "",
        "| airframes | objective | gap mean | gap max | energy + mean | energy + max | feasible |",
        "|---|---|---|---|---|---|---|",
    ]
    for case, _ in CASES:
        for objective in dict.fromkeys(r["objective"] for r in rows):
            g = [r for r in rows if r["case"] == case and r["objective"] == objective]
            if g and not any(r["sorties"] for r in g):
                lines.append(f"| {case} | {objective} | none found | | | | 0/{len(g)} |")
            elif g:
                lines.append(
                    f"| {case} | {objective} | "
                    f"{100 * np.nanmean([r['gap'] for r in g]):.2f}% | "
                    f"{100 * np.nanmax([r['gap'] for r in g]):.2f}% | "
                    f"{100 * np.nanmean([r['energy_plus'] for r in g]):.2f}% | "
                    f"{100 * np.nanmax([r['energy_plus'] for r in g]):.2f}% | "
                    f"{sum(r['feasible'] for r in g)}/{len(g)} |"
                )
    return "\n".join([*lines, ""])


def main(args: argparse.Namespace) -> int:
    from ..solvers.warmup import warm_up

    warm_up()
    from .sorties_reference import reference_rows

    reference = importlib.util.find_spec("pyvrp") is not None  # the bench extra
    rows: list[dict] = []
    for seed in range(1, args.instances + 1):
        req = paper_request(seed, args.time_limit)
        base = plan_layout(req).summary.total_energy_wh
        for case, crew in CASES:
            got = [row_of(req, case, label, crew, seed, update) for label, update in OBJECTIVES]
            if reference and "packs" not in crew:  # PyVRP has no packs nor recharge
                got += [
                    reference_rows(req, case, crew, seed, args.reference_time, shift)
                    for shift in (None, got[1]["makespan_s"])
                ]
            for r in got:
                r["energy_plus"] = r["energy_wh"] / base - 1
                rows.append(r)
                print(
                    f"seed={seed} {case:38s} {r['objective']:21s} sorties={r['sorties']} "
                    f"makespan={r['makespan_s']:.0f} s gap={100 * r['gap']:.2f}% "
                    f"energy+={100 * r['energy_plus']:.2f}% {r['time_s']:.2f} s "
                    f"feasible={r['feasible']} {r['problems']}",
                    flush=True,
                )
    publish(to_markdown(rows, args, reference), args.output, rows)
    return 0
