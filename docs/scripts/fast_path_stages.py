"""The fast path's time by stage: in process, and (--http) over HTTP as `uavwpt bench fast`
measures it; a default fast request of 500 IoTDs (K=100, the four layouts of the bench)
and VROOM at exploration level 0 routing the same hover points, each the median of
repeats.

    PYTHONPATH=. python docs/scripts/fast_path_stages.py [REPEATS] [--http]

In process, from the body's JSON text to the plan's JSON text: `parse` (the body parsed
and validated, as the service does it), `prepare` (the checks, the Layout), then the
plan's own `timings_ms`: `cluster` (the hover points) as `LS-FCM`, then `P1` for them
(both timed inside it) and `cluster, rest` (the checks of what one UAV can serve),
`allocate` (P1 by UAV type: the one above, reused), `legs` (round no-fly zones: none in
this request), `route` (the search and its checks), `evaluate`; then `assemble` (the
Plan from the solution) and `dump` (the plan's JSON text).

Over HTTP (--http): the service started as the bench starts it (`uavwpt serve` on
loopback), the bodies posted as the bench posts them (httpx, `json=`), one at a time, a
request and a VROOM run in turn. Per request: the client's latency, the service's
Server-Timing (`app;dur=`: from the request's arrival at the app to the first byte of its
answer) and the plan's `timings_ms.total` (from clustering to the end of the assembly);
`client + loopback` = latency - Server-Timing (httpx's JSON of the body, the loopback
both ways, uvicorn's HTTP, the answer's body sent and read), `service, outside the plan`
= Server-Timing - total (middleware, the body parsed and validated, prepare, the hops to
the threads, the metrics, the plan's JSON), each the median of that request's
differences. Prints markdown tables.
"""

from __future__ import annotations

import json
import statistics
import sys
import time
from collections.abc import Callable

import httpx

from uavwpt.bench.fast_plans import bodies, same_hover_points
from uavwpt.bench.harness import api
from uavwpt.schema.request import parse_layout
from uavwpt.solvers import hover_points, pipeline
from uavwpt.solvers.assemble import to_plan
from uavwpt.solvers.prepare import prepare
from uavwpt.solvers.routing.reference import vroom_routes

STAGES = (
    "parse",
    "prepare",
    "LS-FCM",
    "P1",
    "cluster, rest",
    "allocate",
    "legs",
    "route",
    "evaluate",
    "assemble",
    "dump",
)
INSIDE: dict[str, float] = {}  # LS-FCM's and P1's milliseconds inside `cluster`


def timed(name: str, fn: Callable) -> Callable:
    def run(*args: object, **kwargs: object) -> object:
        t = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            INSIDE[name] = INSIDE.get(name, 0.0) + (time.perf_counter() - t) * 1e3

    return run


HTTP = ("latency", "server", "total", "client + loopback", "service, outside the plan")
hover_points.ls_fcm = timed("LS-FCM", hover_points.ls_fcm)
hover_points.allocate_for = timed("P1", hover_points.allocate_for)


def one_run(text: str) -> dict[str, float]:
    """Each stage's milliseconds for one fast plan of the body `text`."""
    out: dict[str, float] = {}
    t = time.perf_counter()
    req = parse_layout(text)
    out["parse"] = (time.perf_counter() - t) * 1e3
    t = time.perf_counter()
    layout = prepare(req)
    out["prepare"] = (time.perf_counter() - t) * 1e3
    INSIDE.clear()
    solution = pipeline.solve(layout, method="heuristic")
    out.update(solution.timings_ms)
    out.update(INSIDE)
    out["cluster, rest"] = out["cluster"] - sum(INSIDE.values())
    t = time.perf_counter()
    plan = to_plan(layout, solution)
    out["assemble"] = (time.perf_counter() - t) * 1e3
    t = time.perf_counter()
    dumped = plan.model_dump_json()
    out["dump"] = (time.perf_counter() - t) * 1e3
    out["whole"] = sum(v for k, v in out.items() if k in STAGES)
    out["_plan"] = dumped  # type: ignore[assignment]
    return out


def vroom_ms(problem: object) -> float:
    t = time.perf_counter()
    vroom_routes(problem, exploration_level=0, threads=2)
    return (time.perf_counter() - t) * 1e3


def in_process(repeats: int) -> None:
    rows = []
    for i, body in enumerate(bodies(4), start=1):
        text = json.dumps(body)
        one_run(text)  # loads what the first call loads
        runs = [one_run(text) for _ in range(repeats)]
        med = {k: statistics.median(r.get(k, 0.0) for r in runs) for k in (*STAGES, "whole")}
        problem = same_hover_points(body, json.loads(str(runs[-1]["_plan"])))
        vroom = statistics.median(vroom_ms(problem) for _ in range(repeats))
        rows.append((i, med, vroom))
    print("| layout | " + " | ".join(STAGES) + " | whole | VROOM-0 | ratio |")
    print("|---" * (len(STAGES) + 4) + "|")
    for i, med, vroom in rows:
        cells = " | ".join(f"{med[s]:.1f}" for s in STAGES)
        print(f"| {i} | {cells} | {med['whole']:.1f} | {vroom:.1f} | {med['whole'] / vroom:.2f} |")


def over_http(repeats: int) -> None:
    rows = []
    with api() as url, httpx.Client(timeout=120) as client:
        for body in bodies(4)[:1] * 3:  # warm the process, as the bench does
            client.post(url + "/v1/plan", json=body).raise_for_status()
        for i, body in enumerate(bodies(4), start=1):
            r = client.post(url + "/v1/plan", json=body)
            r.raise_for_status()
            problem = same_hover_points(body, r.json())
            runs, vroom = [], []
            for _ in range(repeats):  # in turn: a slow spell slows both alike
                t = time.perf_counter()
                r = client.post(url + "/v1/plan", json=body)
                latency = (time.perf_counter() - t) * 1e3
                r.raise_for_status()
                server = float(r.headers["server-timing"].split("dur=")[1])
                total = r.json()["summary"]["timings_ms"]["total"]
                runs.append((latency, server, total, latency - server, server - total))
                vroom.append(vroom_ms(problem))
            med = {k: statistics.median(r[j] for r in runs) for j, k in enumerate(HTTP)}
            rows.append((i, med, statistics.median(vroom)))
    print(
        "| layout | HTTP p50 | Server-Timing | plan total | client + loopback | "
        "service, outside the plan | VROOM-0 | ratio |"
    )
    print("|---" * (len(HTTP) + 3) + "|")
    for i, med, vroom in rows:
        cells = " | ".join(f"{med[k]:.1f}" for k in HTTP)
        print(f"| {i} | {cells} | {vroom:.1f} | {med['latency'] / vroom:.2f} |")


def main(argv: list[str]) -> None:
    numbers = [a for a in argv if not a.startswith("--")]
    repeats = int(numbers[0]) if numbers else 20
    in_process(repeats)
    if "--http" in argv:
        print()
        over_http(repeats)


if __name__ == "__main__":
    main(sys.argv[1:])
