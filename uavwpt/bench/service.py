"""`uavwpt bench service`: load on a real uvicorn (fast mode) and on RQ workers (quality).

Fast mode: K=100 layouts (500 IoTDs) from 1, 4 and 16 concurrent clients; latency,
throughput, and the service's own share (latency minus the planner's timings_ms.total).
Quality: a batch of jobs drained by 1 and by 2 workers through Redis.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import threading
import time
import uuid

import httpx

from ..solvers.generate import generate_layout
from .harness import api, background_process, percentile, service_env
from .machine import machine
from .report import publish


def fast_load(url: str, bodies: list[dict], clients: int, per_client: int) -> dict:
    latencies: list[float] = []
    overheads: list[float] = []
    server_share: list[float] = []
    errors = 0
    lock = threading.Lock()

    def client(i: int) -> None:
        nonlocal errors
        with httpx.Client(timeout=120) as http:
            for j in range(per_client):
                body = bodies[(i * per_client + j) % len(bodies)]
                t = time.perf_counter()
                r = http.post(url + "/plan", json=body)
                dt = time.perf_counter() - t
                with lock:
                    if r.status_code != 200:
                        errors += 1
                        continue
                    latencies.append(dt * 1e3)
                    planner = r.json()["summary"]["timings_ms"]["total"]
                    overheads.append(dt * 1e3 - planner)
                    app = float(r.headers["server-timing"].split("dur=")[1])
                    server_share.append(app - planner)

    start = time.perf_counter()
    threads = [threading.Thread(target=client, args=(i,)) for i in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    wall = time.perf_counter() - start
    return {
        "clients": clients,
        "requests": len(latencies),
        "errors": errors,
        "throughput_rps": len(latencies) / wall,
        "p50_ms": percentile(latencies, 0.5),
        "p99_ms": percentile(latencies, 0.99),
        "overhead_p50_ms": percentile(overheads, 0.5),
        "overhead_p99_ms": percentile(overheads, 0.99),
        "server_p50_ms": percentile(server_share, 0.5),
        "server_p99_ms": percentile(server_share, 0.99),
    }


def quality_drain(redis_url: str, bodies: list[dict], workers: int) -> dict:
    queue = f"bench-{uuid.uuid4().hex[:8]}"
    settings = {"redis_url": redis_url, "queue_name": queue}
    with contextlib.ExitStack() as stack:
        for i in range(workers):
            stack.enter_context(
                background_process(
                    [sys.executable, "-m", "uavwpt.cli", "worker", "--name", f"{queue}-{i}"],
                    service_env(**settings),
                )
            )
        url = stack.enter_context(api(**settings))
        time.sleep(3.0)  # let the workers load
        start = time.perf_counter()
        ids = [httpx.post(url + "/plan", json=b, timeout=30).json()["job_id"] for b in bodies]
        done: dict[str, dict] = {}
        while len(done) < len(ids):
            for job_id in ids:
                if job_id not in done:
                    view = httpx.get(f"{url}/jobs/{job_id}", timeout=30).json()
                    if view["status"] in ("succeeded", "failed", "cancelled"):
                        done[job_id] = view
            time.sleep(0.1)
        wall = time.perf_counter() - start
    ok = sum(v["status"] == "succeeded" for v in done.values())
    return {
        "workers": workers,
        "jobs": len(ids),
        "succeeded": ok,
        "wall_s": wall,
        "jobs_per_min": 60 * len(ids) / wall,
    }


def main(args: argparse.Namespace) -> int:
    bodies = []
    for seed in range(1, 5):
        body = generate_layout(500, 100, seed=seed).model_dump(
            mode="json", include={"depot", "iotds"}
        )
        bodies.append(
            body | {"hover_points": {"count": 100}, "mode": "fast", "time_limit_s": args.time_limit}
        )
    rows = []
    with api(fast_threads=str(args.threads)) as url:
        fast_load(url, bodies, 1, 2)  # warm
        for clients in (1, 4, 16):
            per = max(2, args.requests // clients)
            rows.append(fast_load(url, bodies, clients, per))
            print(rows[-1], flush=True)
    drains = []
    redis_url = os.environ.get("UAVWPT_REDIS_URL", "redis://127.0.0.1:6379/14")
    quality = [b | {"mode": "quality", "time_limit_s": args.job_time} for b in bodies] * 2
    for workers in (1, 2):
        drains.append(quality_drain(redis_url, quality, workers))
        print(drains[-1], flush=True)
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench service --requests {args.requests} --time-limit "
        f"{args.time_limit:g} --job-time {args.job_time:g} --threads {args.threads}`. "
        "Client, API and workers share the machine.",
        "",
        f"Fast mode, K=100 hover points from 500 IoTDs, routing limit "
        f"{args.time_limit:g} s, {args.threads} planning threads. Server share = the "
        "app's own time (its Server-Timing header) minus the plan's timings_ms.total; "
        "end-to-end share = the client's latency minus the same (adds the client's JSON "
        "encoding and the loopback transfer). With more clients than planning threads the "
        "share is mostly waiting for a thread.",
        "",
        "| clients | requests | errors | throughput req/s | p50 ms | p99 ms | server share "
        "p50 ms | p99 ms | end-to-end share p50 ms | p99 ms |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['clients']} | {r['requests']} | {r['errors']} | {r['throughput_rps']:.2f} "
        f"| {r['p50_ms']:.1f} | {r['p99_ms']:.1f} | {r['server_p50_ms']:.1f} | "
        f"{r['server_p99_ms']:.1f} | {r['overhead_p50_ms']:.1f} | "
        f"{r['overhead_p99_ms']:.1f} |"
        for r in rows
    ]
    lines += [
        "",
        f"Quality jobs (K=100, {args.job_time:g} s limit each), {len(quality)} jobs "
        "drained through Redis:",
        "",
        "| workers | jobs | succeeded | wall s | jobs/min |",
        "|---|---|---|---|---|",
    ]
    lines += [
        f"| {d['workers']} | {d['jobs']} | {d['succeeded']} | {d['wall_s']:.1f} | "
        f"{d['jobs_per_min']:.1f} |"
        for d in drains
    ]
    text = "\n".join(lines) + "\n"
    publish(text, args.output)
    return 0
