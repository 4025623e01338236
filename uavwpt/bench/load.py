"""`uavwpt bench load`: the service under locust (headless, loopback, bounded in time).

48 and 96 concurrent clients ask fast K=100 plans for `--duration` s each; the service
must shed what it cannot plan in time (429 with Retry-After), answer everything within
10 s, keep the admitted plans' p99 within 2x their limit and `/healthz` within 1 s. Then
the API's memory over three hostile requests: a 64 MiB chunked body, a K=4500 request and
50 000 explicit hover points.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import httpx

from ..solvers.generate import generate_layout, generate_uniform
from .harness import api_with_pid, percentile
from .machine import machine
from .report import publish

LOCUSTFILE = Path(__file__).with_name("locustfile.py")


def _rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return float("nan")


class HealthProbe(threading.Thread):
    """GET /healthz every 0.25 s; the slowest answer (or a failure) is what counts."""

    def __init__(self, url: str) -> None:
        super().__init__(daemon=True)
        self.url, self.worst_s, self.failures, self.stop = url, 0.0, 0, threading.Event()

    def run(self) -> None:
        while not self.stop.is_set():
            t = time.perf_counter()
            try:
                ok = httpx.get(f"{self.url}/healthz", timeout=5).status_code == 200
            except httpx.HTTPError:
                ok = False
            self.worst_s = max(self.worst_s, time.perf_counter() - t)
            self.failures += not ok
            time.sleep(0.25)


def run_locust(url: str, body: dict, users: int, duration_s: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        prefix, shed_file = os.path.join(tmp, "stats"), os.path.join(tmp, "shed.json")
        env = os.environ | {"UAVWPT_LOAD_BODY": json.dumps(body), "UAVWPT_LOAD_SHED": shed_file}
        subprocess.run(
            [
                sys.executable,
                "-m",
                "locust",
                "-f",
                str(LOCUSTFILE),
                "--headless",
                "-u",
                str(users),
                "-r",
                str(users),
                "-t",
                f"{duration_s}s",
                "--host",
                url,
                "--csv",
                prefix,
                "--only-summary",
                "--loglevel",
                "WARNING",
            ],
            env=env,
            check=False,
            capture_output=True,
        )
        with open(prefix + "_stats.csv") as f:
            row = next(r for r in csv.DictReader(f) if r["Name"] == "POST /v1/plan")
        failures = {}
        if os.path.exists(prefix + "_failures.csv"):
            with open(prefix + "_failures.csv") as f:
                failures = {r["Error"]: int(r["Occurrences"]) for r in csv.DictReader(f)}
        shed = json.loads(Path(shed_file).read_text()) if os.path.exists(shed_file) else {}
    return {
        "users": users,
        "requests": int(row["Request Count"]),
        "failures": int(row["Failure Count"]),
        "failure_kinds": failures,
        "admitted": len(shed.get("admitted_ms", [])),
        "admitted_p99_ms": _pct_or_nan(shed.get("admitted_ms", [])),
        "admitted_server_p99_ms": _pct_or_nan(shed.get("admitted_server_ms", [])),
        "shed": shed.get("count", 0),
        "shed_without_retry_after": shed.get("without_retry_after", 0),
        "p50_ms": float(row["50%"]),
        "p99_ms": float(row["99%"]),
        "max_ms": float(row["Max Response Time"]),
        "rps": float(row["Requests/s"]),
    }


def _pct_or_nan(values: list[float]) -> float:
    return percentile(values, 0.99) if values else float("nan")


def hostile(url: str, pid: int) -> list[dict]:
    """Memory before and after each request that once grew the API by hundreds of MB."""
    out = []
    big = generate_uniform(5000, seed=1).model_dump(mode="json", include={"depot", "iotds"})
    many = [
        {"id": i, "x": 1000.0 * (i % 250) / 250, "y": 1000.0 * (i // 250) / 200}
        for i in range(50_000)
    ]

    def chunked():
        for _ in range(1024):
            yield b"x" * 65536

    cases = [
        (
            "64 MiB chunked body",
            lambda: httpx.post(f"{url}/v1/plan", content=chunked(), timeout=120),
        ),
        (
            "5000 IoTDs, K=4500, fast",
            lambda: httpx.post(
                f"{url}/v1/plan",
                timeout=120,
                json=big | {"mode": "fast", "hover_points": {"count": 4500}},
            ),
        ),
        (
            "50 000 explicit hover points",
            lambda: httpx.post(
                f"{url}/v1/plan",
                timeout=120,
                json=big | {"mode": "fast", "hover_points": {"points": many}},
            ),
        ),
    ]
    for name, send in cases:
        before = _rss_mb(pid)
        t = time.perf_counter()
        r = send()
        out.append(
            {
                "request": name,
                "status": r.status_code,
                "code": r.json().get("code")
                if r.headers.get("content-type", "").endswith("json")
                else None,
                "seconds": round(time.perf_counter() - t, 2),
                "rss_before_mb": round(before, 1),
                "rss_after_mb": round(_rss_mb(pid), 1),
            }
        )
        print(out[-1], flush=True)
    return out


def main(args: argparse.Namespace) -> int:
    body = generate_layout(500, 100, seed=1).model_dump(mode="json", include={"depot", "iotds"})
    body |= {"hover_points": {"count": 100}, "mode": "fast", "time_limit_s": args.time_limit}
    rows = []
    settings = {
        "fast_threads": str(args.threads),
        "max_iotds": "5000",
        "max_body_bytes": str(8 * 2**20),
    }
    with api_with_pid(**settings) as (url, pid):
        httpx.post(f"{url}/v1/plan", json=body, timeout=60)  # warm
        for users in (48, 96):
            probe = HealthProbe(url)
            probe.start()
            row = run_locust(url, body, users, args.duration)
            probe.stop.set()
            probe.join()
            row |= {"healthz_worst_s": round(probe.worst_s, 3), "healthz_failures": probe.failures}
            rows.append(row)
            print(row, flush=True)
        hostile_rows = hostile(url, pid)
    limit_ms = args.time_limit * 1000
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench load --duration {args.duration} --time-limit "
        f"{args.time_limit:g} --threads {args.threads}` (locust headless on loopback; "
        "client and API share the machine).",
        "",
        f"Fast K=100 plans from 500 IoTDs, limit {args.time_limit:g} s, {args.threads} "
        "planning threads, the default waiting room (UAVWPT_FAST_QUEUE=1). Shed = 429 "
        "`overloaded` with Retry-After. Targets: no 5xx, every answer within 10 s, the "
        f"admitted p99 within 2x the limit ({2 * limit_ms:.0f} ms), /healthz within 1 s.",
        "",
        "| clients | requests | failures (5xx, other) | planned (200) | admitted p99 ms "
        "(client) | admitted p99 ms (server) | shed (429) | 429 without Retry-After | "
        "req/s | p50 ms (all) | max ms (all) | /healthz worst s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['users']} | {r['requests']} | {r['failures']} | {r['admitted']} | "
            f"{r['admitted_p99_ms']:.0f} | {r['admitted_server_p99_ms']:.0f} | "
            f"{r['shed']} | "
            f"{r['shed_without_retry_after']} | {r['rps']:.1f} | {r['p50_ms']:.0f} | "
            f"{r['max_ms']:.0f} | {r['healthz_worst_s']:.3f} |"
        )
    lines += [
        "",
        "Each client asks again 0.1 s after a plan, and after Retry-After (2 s) when "
        "shed. Requests the fast path cannot take are refused from their raw bytes, "
        "before any parsing. Client = locust's measure (its own process shares the 2 "
        "cores with the planners); server = the app's Server-Timing (arrival to answer, "
        "the wait for a thread included).",
        "",
        "The API's memory (RSS) around requests that used to grow it:",
        "",
        "| request | status | code | seconds | RSS before MB | RSS after MB |",
        "|---|---|---|---|---|---|",
    ]
    for h in hostile_rows:
        lines.append(
            f"| {h['request']} | {h['status']} | {h['code']} | {h['seconds']} | "
            f"{h['rss_before_mb']} | {h['rss_after_mb']} |"
        )
    publish("\n".join(lines) + "\n", args.output, {"load": rows, "hostile": hostile_rows})
    return 0
