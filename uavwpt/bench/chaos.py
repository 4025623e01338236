"""`uavwpt bench chaos`: quality jobs on Redis while workers and the API are killed.

Two RQ workers and one API run on loopback; `--jobs` quality jobs are queued; every
`--kill-every` s a worker is killed with SIGKILL (its work horse too) and started again,
and once, midway, the API is killed and started again on the same port. At the end every
job must have succeeded (retried where its worker died): jobs lost = 0.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
import uuid
from dataclasses import dataclass
from typing import Any

import httpx

from ..procs import descendants
from ..solvers.generate import generate_layout
from .harness import free_port, service_env, wait_ready
from .machine import machine
from .report import publish


def _start(args: list[str], env: dict[str, str], log: Any) -> subprocess.Popen:
    return subprocess.Popen(
        args, env=env, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
    )


def _kill(proc: subprocess.Popen) -> None:
    """SIGKILL to the process and every descendant (an RQ work horse has a session of its
    own), as when a machine goes away."""
    for pid in [*descendants(proc.pid), proc.pid]:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)
    proc.wait(10)


def _worker_cmd(name: str) -> list[str]:
    return [sys.executable, "-m", "uavwpt.cli", "worker", "--name", name]


@dataclass
class _Cluster:
    """The RQ workers and the API on one environment and one log, and how often each was
    killed."""

    env: dict[str, str]
    log: Any
    api_cmd: list[str]
    url: str
    workers: dict[str, subprocess.Popen]
    api: subprocess.Popen
    worker_kills: int = 0
    api_kills: int = 0

    @classmethod
    def start(
        cls, env: dict[str, str], log: Any, api_cmd: list[str], url: str, queue: str
    ) -> _Cluster:
        """Two workers on `queue`, then the API."""
        workers = {f"{queue}-{i}": _start(_worker_cmd(f"{queue}-{i}"), env, log) for i in range(2)}
        return cls(env, log, api_cmd, url, workers, _start(api_cmd, env, log))

    def kill_a_worker(self, rng: random.Random) -> None:
        """SIGKILL to a worker drawn by `rng`, and a new one started in its place."""
        name = rng.choice(sorted(self.workers))
        _kill(self.workers[name])
        self.worker_kills += 1
        self.workers[name] = _start(_worker_cmd(f"{name}-{self.worker_kills}"), self.env, self.log)
        self.workers[f"{name}-{self.worker_kills}"] = self.workers.pop(name)

    def restart_api(self) -> None:
        """SIGKILL to the API, then the API again on the same port."""
        _kill(self.api)
        self.api_kills += 1
        self.api = _start(self.api_cmd, self.env, self.log)
        wait_ready(self.url)

    def stop(self) -> None:
        for proc in [*self.workers.values(), self.api]:
            with contextlib.suppress(Exception):
                _kill(proc)


def _queue_jobs(url: str, args: argparse.Namespace) -> list[str]:
    """`args.jobs` quality jobs (300 IoTDs, K=60), their job ids."""
    bodies = [
        generate_layout(300, 60, seed=s).model_dump(mode="json", include={"depot", "iotds"})
        | {"hover_points": {"count": 60}, "mode": "quality", "time_limit_s": args.job_time}
        for s in range(args.jobs)
    ]
    return [httpx.post(f"{url}/v1/plan", json=b, timeout=30).json()["job_id"] for b in bodies]


def _poll(url: str, ids: list[str], views: dict[str, dict]) -> None:
    """Each job that has ended since the last poll, into `views`."""
    for job_id in ids:
        if job_id in views:
            continue
        with contextlib.suppress(httpx.HTTPError):
            view = httpx.get(f"{url}/v1/jobs/{job_id}", timeout=10).json()
            if view.get("status") in ("succeeded", "failed", "cancelled"):
                views[job_id] = view


def _run_with_kills(
    cluster: _Cluster, ids: list[str], args: argparse.Namespace
) -> tuple[dict[str, dict], float]:
    """Wait for the jobs while a worker is killed every `args.kill_every` s and the API
    once, midway: the jobs' last views and the wall time."""
    rng = random.Random(0)
    start = time.monotonic()
    views: dict[str, dict] = {}
    next_kill = start + args.kill_every
    api_killed = False
    while len(views) < len(ids) and time.monotonic() - start < args.max_time:
        now = time.monotonic()
        if now >= next_kill:
            cluster.kill_a_worker(rng)
            next_kill = now + args.kill_every
        if not api_killed and now - start > args.kill_every * 1.5:
            cluster.restart_api()
            api_killed = True
        _poll(cluster.url, ids, views)
        time.sleep(0.2)
    return views, time.monotonic() - start


def _report(args: argparse.Namespace, redis_url: str, row: dict[str, Any]) -> None:
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench chaos --jobs {args.jobs} --job-time {args.job_time:g} "
        f"--kill-every {args.kill_every:g}` (Redis {redis_url.rsplit('/', 1)[0]}/..., "
        "two RQ workers and the API on loopback).",
        "",
        "Quality jobs (300 IoTDs, K=60) while a worker is killed with SIGKILL every "
        f"{args.kill_every:g} s and started again, and the API is killed once and "
        "started again. Lost = jobs that did not end succeeded.",
        "",
        "| jobs | succeeded | lost | worker kills | API kills | retries | wall s |",
        "|---|---|---|---|---|---|---|",
        f"| {row['jobs']} | {row['succeeded']} | {row['lost']} | {row['worker_kills']} | "
        f"{row['api_kills']} | {row['retries']} | {row['wall_s']} |",
    ]
    publish("\n".join(lines) + "\n", args.output, [row])


def main(args: argparse.Namespace) -> int:
    redis_url = os.environ.get("UAVWPT_REDIS_URL", "redis://127.0.0.1:6379/14")
    queue = f"chaos-{uuid.uuid4().hex[:8]}"
    settings = {
        "redis_url": redis_url,
        "queue_name": queue,
        "heartbeat_timeout_s": "6",
        "job_retries": "5",
    }
    env = service_env(**settings)
    port = free_port()
    url = f"http://127.0.0.1:{port}"
    api_cmd = [
        sys.executable,
        "-m",
        "uavwpt.cli",
        "serve",
        "--port",
        str(port),
        "--log-level",
        "warning",
    ]
    with tempfile.TemporaryFile() as log:
        cluster = _Cluster.start(env, log, api_cmd, url, queue)
        try:
            wait_ready(url)
            time.sleep(3.0)  # the workers load their kernels
            ids = _queue_jobs(url, args)
            views, wall = _run_with_kills(cluster, ids, args)
        finally:
            cluster.stop()
    succeeded = sum(v["status"] == "succeeded" for v in views.values())
    retried = sum(len(v.get("retried", [])) for v in views.values())
    lost = len(ids) - succeeded
    row = {
        "jobs": len(ids),
        "succeeded": succeeded,
        "lost": lost,
        "worker_kills": cluster.worker_kills,
        "api_kills": cluster.api_kills,
        "retries": retried,
        "wall_s": round(wall, 1),
    }
    print(row, flush=True)
    _report(args, redis_url, row)
    return 0 if lost == 0 else 1
