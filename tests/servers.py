"""Real processes on loopback for the service tests: uvicorn API and RQ workers."""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import sys
import time
import uuid
from collections.abc import Iterator
from pathlib import Path

import httpx

from uavwpt.procs import descendants

REDIS_URL = os.environ.get("UAVWPT_TEST_REDIS_URL", "redis://127.0.0.1:6379/15")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def redis_available() -> bool:
    import redis

    try:
        return bool(redis.Redis.from_url(REDIS_URL, socket_connect_timeout=1).ping())
    except redis.RedisError:
        return False


class Proc:
    def __init__(self, args: list[str], env: dict[str, str], log: Path) -> None:
        self.log = log
        self.handle = log.open("w")
        self.popen = subprocess.Popen(
            args, env=env, stdout=self.handle, stderr=subprocess.STDOUT, start_new_session=True
        )

    def kill(self, sig: int = signal.SIGKILL) -> None:
        """Signal the process, its group and every descendant (an RQ work horse starts a
        session of its own), as when a container or machine goes away."""
        for pid in [*descendants(self.popen.pid), self.popen.pid]:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, sig)
        with contextlib.suppress(ProcessLookupError):
            os.killpg(self.popen.pid, sig)
        with contextlib.suppress(subprocess.TimeoutExpired):
            self.popen.wait(10)

    def stop(self) -> None:
        self.kill(signal.SIGTERM)
        if self.popen.poll() is None:
            self.kill(signal.SIGKILL)
        self.handle.close()

    def output(self) -> str:
        self.handle.flush()
        return self.log.read_text()


def env_with(**settings: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("UAVWPT_")}
    env.update({f"UAVWPT_{k.upper()}": v for k, v in settings.items()})
    return env


def wait_ready(url: str, proc: Proc, timeout: float = 90.0, status: int = 200) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.popen.poll() is not None:
            raise RuntimeError(f"server exited:\n{proc.output()}")
        with contextlib.suppress(httpx.HTTPError):
            # readyz may be 503 by design (queue down); healthz says the app is up
            if (
                httpx.get(url + "/healthz", timeout=2).status_code == 200
                and httpx.get(url + "/readyz", timeout=5).status_code == status
            ):
                return
        time.sleep(0.2)
    raise RuntimeError(f"server not ready in {timeout} s:\n{proc.output()}")


class Url(str):
    """The base URL of a running API; .pid is its process, .log its output."""

    pid: int
    log: Path


@contextlib.contextmanager
def api(
    tmp: Path, ready_status: int = 200, log_level: str = "warning", **settings: str
) -> Iterator[Url]:
    port = free_port()
    proc = Proc(
        [
            sys.executable,
            "-m",
            "uavwpt.cli",
            "serve",
            "--port",
            str(port),
            "--log-level",
            log_level,
        ],
        env_with(**settings),
        tmp / f"api-{port}.log",
    )
    url = Url(f"http://127.0.0.1:{port}")
    url.pid = proc.popen.pid
    url.log = proc.log
    try:
        wait_ready(url, proc, status=ready_status)
        yield url
    finally:
        proc.stop()


def worker(tmp: Path, name: str, **settings: str) -> Proc:
    return Proc(
        [sys.executable, "-m", "uavwpt.cli", "worker", "--name", name],
        env_with(**settings),
        tmp / f"worker-{name}.log",
    )


def wait_job(url: str, job_id: str, until: set[str], timeout: float = 120.0) -> dict:
    deadline = time.monotonic() + timeout
    view: dict = {}
    while time.monotonic() < deadline:
        view = httpx.get(f"{url}/v1/jobs/{job_id}", timeout=10).json()
        if view["status"] in until:
            return view
        time.sleep(0.2)
    raise AssertionError(f"job {job_id} still {view.get('status')} after {timeout} s: {view}")


@contextlib.contextmanager
def service_of(backend: str, tmp: Path, **settings: str) -> Iterator[Url]:
    """An API with in-process jobs (`local`) or on Redis with one RQ worker (`redis`)."""
    if backend == "local":
        with api(tmp, **settings) as url:
            yield url
        return
    queue = f"test-{uuid.uuid4().hex[:8]}"
    settings = settings | {"redis_url": REDIS_URL, "queue_name": queue}
    w = worker(tmp, f"w-{queue}", **settings)
    try:
        with api(tmp, **settings) as url:
            yield url
    finally:
        w.stop()
