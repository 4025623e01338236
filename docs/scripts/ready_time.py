"""Seconds from starting `uavwpt serve` to its first /readyz 200, with the environment's
NUMBA_CACHE_DIR (and NUMBA_CPU_NAME): e.g.

    NUMBA_CACHE_DIR=/tmp/native python docs/scripts/ready_time.py            # warm cache
    cp -r /tmp/generic /tmp/copy && NUMBA_CPU_NAME=generic NUMBA_CACHE_DIR=/tmp/copy \\
        python docs/scripts/ready_time.py                                    # portable copy
    NUMBA_CACHE_DIR=$(mktemp -d) python docs/scripts/ready_time.py           # empty cache
"""

from __future__ import annotations

import socket
import subprocess
import sys
import time

import httpx


def main() -> None:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        [sys.executable, "-m", "uavwpt.cli", "serve", "--port", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        while True:
            if proc.poll() is not None:
                raise SystemExit(proc.stderr.read() if proc.stderr else "server exited")
            try:
                if httpx.get(f"http://127.0.0.1:{port}/readyz", timeout=2).status_code == 200:
                    break
            except httpx.HTTPError:
                pass
            time.sleep(0.05)
        print(f"/readyz 200 after {time.perf_counter() - t0:.1f} s")
    finally:
        proc.terminate()
        proc.wait(10)


if __name__ == "__main__":
    main()
