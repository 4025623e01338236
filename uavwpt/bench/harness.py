"""What the service benchmarks share: a uvicorn on loopback, its settings in the
environment, and percentiles."""

from __future__ import annotations

import contextlib
import os
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator

import httpx


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def service_env(**settings: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("UAVWPT_")}
    env.update({f"UAVWPT_{k.upper()}": v for k, v in settings.items()})
    return env


@contextlib.contextmanager
def background_process(args: list[str], env: dict[str, str]) -> Iterator[subprocess.Popen]:
    """A process with its output in a temporary file, ended when the block ends."""
    with tempfile.TemporaryFile() as log:
        proc = subprocess.Popen(args, env=env, stdout=log, stderr=subprocess.STDOUT)
        try:
            yield proc
        finally:
            proc.terminate()
            try:
                proc.wait(10)
            except subprocess.TimeoutExpired:
                proc.kill()


@contextlib.contextmanager
def api(**settings: str) -> Iterator[str]:
    with api_with_pid(**settings) as (url, _):
        yield url


@contextlib.contextmanager
def api_with_pid(**settings: str) -> Iterator[tuple[str, int]]:
    """A uvicorn on loopback, ready: its URL and process id."""
    port = free_port()
    cmd = [
        sys.executable,
        "-m",
        "uavwpt.cli",
        "serve",
        "--port",
        str(port),
        "--log-level",
        "warning",
    ]
    with background_process(cmd, service_env(**settings)) as proc:
        url = f"http://127.0.0.1:{port}"
        wait_ready(url)
        yield url, proc.pid


def wait_ready(url: str, timeout_s: float = 120.0) -> None:
    """Until the API at url answers /readyz with 200."""
    deadline = time.monotonic() + timeout_s
    while True:
        with contextlib.suppress(httpx.HTTPError):
            if httpx.get(url + "/readyz", timeout=2).status_code == 200:
                return
        if time.monotonic() > deadline:
            raise RuntimeError("the API did not start")
        time.sleep(0.2)


def percentile(values: list[float], q: float) -> float:
    """The q-quantile of values, the nearest rank (q in [0, 1])."""
    values = sorted(values)
    return values[min(len(values) - 1, round(q * (len(values) - 1)))]
