"""`uavwpt bench fast`: the default fast plan, end to end, against VROOM routing alone.

Four layouts of 500 IoTDs (the paper's generator, K=100 hover points), posted to a real
uvicorn as a default fast request (no time limit: the search stops when it converges).
Measured side by side in one run, a fast request and a VROOM run in turn: the client's
latency (validation, LS-FCM, P1, routing, evaluation, JSON, loopback), and VROOM (pyvroom,
exploration level 0, 2 threads) routing the same hover points alone in-process. The ratio
is p50 latency over VROOM's median time.
The gap: the fast plan's length over the best length any solver here found on the same
hover points (PyVRP at --reference-time beside them). Throughput with 1, 2 and 4 clients;
the SLM's decode time (`method: slm`) from the same service.
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

import httpx
import numpy as np

from ..schema.request import parse_layout
from ..solvers.generate import generate_layout
from ..solvers.routing.reference import pyvrp_routes, vroom_routes
from .fleet_routing import problem_of
from .harness import api, percentile
from .machine import machine
from .report import publish
from .service import fast_load


def bodies(n_layouts: int = 4) -> list[dict]:
    out = []
    for seed in range(1, n_layouts + 1):
        body = generate_layout(500, 100, seed=seed).model_dump(
            mode="json", include={"depot", "iotds"}
        )
        out.append(body | {"hover_points": {"count": 100}, "mode": "fast"})
    return out


def same_hover_points(body: dict, plan: dict) -> Any:
    """The routing problem of the plan's own hover points (and association)."""
    points = [
        {"id": h["id"], "x": h["x"], "y": h["y"], "iotd_ids": h["iotd_ids"]}
        for h in plan["hover_points"]
    ]
    return problem_of(parse_layout(body | {"hover_points": {"points": points}}))[3]


def latencies(url: str, body: dict, n: int) -> tuple[list[float], dict]:
    out, plan = [], {}
    with httpx.Client(timeout=120) as http:
        for _ in range(n):
            t = time.perf_counter()
            r = http.post(url + "/v1/plan", json=body)
            out.append((time.perf_counter() - t) * 1e3)
            r.raise_for_status()
            plan = r.json()
    return out, plan


def main(args: argparse.Namespace) -> int:
    layouts = bodies()
    rows = []
    with api() as url:
        latencies(url, layouts[0], 3)  # warm the kernels and the process
        for i, body in enumerate(layouts):
            _, plan = latencies(url, body, 1)
            problem = same_hover_points(body, plan)
            lat, vroom_s, vroom_len = [], [], 0.0
            for _ in range(args.requests):  # interleaved: a slow spell slows both alike
                one, plan = latencies(url, body, 1)
                lat += one
                t = time.perf_counter()
                routes = vroom_routes(problem, 0, 2)
                vroom_s.append(time.perf_counter() - t)
                vroom_len = sum(problem.route_length(r) for r in routes)
            ref = pyvrp_routes(problem, args.reference_time, 0)
            ref_len = sum(problem.route_length(r) for r in ref)
            fast_len = plan["summary"]["total_length_m"]
            best = min(fast_len, vroom_len, ref_len)
            timings = plan["summary"]["timings_ms"]
            rows.append(
                {
                    "layout": i + 1,
                    "p50_ms": percentile(lat, 0.5),
                    "p99_ms": percentile(lat, 0.99),
                    "vroom_ms": statistics.median(vroom_s) * 1e3,
                    "ratio": percentile(lat, 0.5) / (statistics.median(vroom_s) * 1e3),
                    "gap": fast_len / best - 1,
                    "vroom_gap": vroom_len / best - 1,
                    "stopped_by": plan["summary"]["solver"]["stopped_by"],
                    **{f"{k}_ms": v for k, v in timings.items()},
                }
            )
            print(rows[-1], flush=True)
        slm = [b | {"method": "slm"} for b in layouts]
        slm_lat, slm_plan = latencies(url, slm[0], max(3, args.requests // 2))
        throughput = [
            fast_load(url, layouts, clients, max(2, args.requests // clients))
            for clients in (1, 2, 4)
        ]
    publish(markdown(rows, throughput, slm_lat, slm_plan, args), args.output, rows)
    return 0


def markdown(
    rows: list[dict],
    throughput: list[dict],
    slm_lat: list[float],
    slm_plan: dict,
    args: argparse.Namespace,
) -> str:
    stages = ["cluster", "allocate", "route", "evaluate", "total"]
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench fast --requests {args.requests} --reference-time "
        f"{args.reference_time:g}`.",
        "A default fast request (500 IoTDs, `hover_points.count` 100, no time limit) to "
        "a real uvicorn, 1 client; VROOM level 0 (2 threads) routing the plan's own "
        "hover points alone, a request and a VROOM run in turn; ratio = fast p50 / "
        "VROOM median. Gap: "
        "length over the best length found on those hover points (fast plan, VROOM, "
        f"PyVRP {args.reference_time:g} s).",
        "",
        "| layout | fast p50 ms | p99 ms | VROOM l0 ms | ratio | fast gap | VROOM gap | "
        + " | ".join(f"{s} ms" for s in stages)
        + " | stopped by |",
        "|---|---|---|---|---|---|---|" + "---|" * len(stages) + "---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['layout']} | {r['p50_ms']:.1f} | {r['p99_ms']:.1f} | "
            f"{r['vroom_ms']:.1f} | {r['ratio']:.2f}x | {100 * r['gap']:.2f}% | "
            f"{100 * r['vroom_gap']:.2f}% | "
            + " | ".join(f"{r.get(f'{s}_ms', float('nan')):.1f}" for s in stages)
            + f" | {r['stopped_by']} |"
        )
    lines.append(
        f"| mean | {np.mean([r['p50_ms'] for r in rows]):.1f} | | "
        f"{np.mean([r['vroom_ms'] for r in rows]):.1f} | "
        f"{np.mean([r['ratio'] for r in rows]):.2f}x | "
        f"{100 * np.mean([r['gap'] for r in rows]):.2f}% | "
        f"{100 * np.mean([r['vroom_gap'] for r in rows]):.2f}% |" + " |" * len(stages) + " |"
    )
    inference = slm_plan.get("summary", {}).get("timings_ms", {}).get("inference")
    lines += [
        "",
        "Throughput (the four layouts in turn, default fast requests):",
        "",
        "| clients | requests | errors | req/s | p50 ms | p99 ms |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {t['clients']} | {t['requests']} | {t['errors']} | "
        f"{t['throughput_rps']:.2f} | {t['p50_ms']:.1f} | {t['p99_ms']:.1f} |"
        for t in throughput
    ]
    lines += [
        "",
        "The SLM (`method: slm`, layout 1): p50 "
        f"{percentile(slm_lat, 0.5):.1f} ms end to "
        f"end, decode (timings_ms.inference) "
        f"{'n/a' if inference is None else f'{inference:.1f} ms'}, length "
        f"{slm_plan.get('summary', {}).get('total_length_m', float('nan')):.1f} m.",
        "",
    ]
    return "\n".join(lines)
