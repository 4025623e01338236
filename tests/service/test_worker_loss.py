"""A job whose worker dies mid-run is never lost silently: retried, or failed with the reason."""

import time
import uuid
from pathlib import Path

import httpx
import pytest
from servers import REDIS_URL, api, descendants, redis_available, wait_job, worker

from uavwpt.service.job_backends import JobSpec
from uavwpt.service.jobs_redis import RedisJobs
from uavwpt.service.settings import Settings
from uavwpt.solvers.generate import generate_layout

pytestmark = pytest.mark.skipif(not redis_available(), reason="needs Redis at " + REDIS_URL)


def long_body() -> dict:
    body = generate_layout(750, 150, seed=5).model_dump(mode="json", include={"depot", "iotds"})
    return body | {"hover_points": {"count": 150}, "mode": "quality"}


def test_redis_job_without_retries_fails_with_the_reason(tmp_path):
    queue = f"test-loss-{uuid.uuid4().hex[:8]}"
    settings = {
        "redis_url": REDIS_URL,
        "queue_name": queue,
        "job_retries": "0",
        "heartbeat_timeout_s": "4",
    }
    jobs = RedisJobs(Settings(**{k: v for k, v in settings.items()}))
    w = worker(tmp_path, f"w-{queue}", **settings)
    try:
        view, created = jobs.submit(JobSpec(long_body(), 20.0, "requested"))
        assert created
        deadline = time.monotonic() + 60
        while (view := jobs.get(view.job_id)).status != "running":
            assert time.monotonic() < deadline, view
            time.sleep(0.2)
        w.kill()
        deadline = time.monotonic() + 60
        while (view := jobs.get(view.job_id)).status == "running":
            assert time.monotonic() < deadline, view
            time.sleep(0.5)
        assert view.status == "failed"
        assert "heartbeats" in (view.reason or "")
        assert view.retried == []
        assert jobs.outcomes()["lost"] >= 1
    finally:
        w.stop()
        jobs.close()


def _slot_pids(api_pid: int) -> list[int]:
    out = []
    for pid in descendants(api_pid):
        cmd = Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ")
        if b"spawn_main" in cmd and b"resource_tracker" not in cmd:
            out.append(pid)
    return out


def test_local_job_whose_process_dies_is_retried(tmp_path):
    import os
    import signal

    with api(tmp_path, job_retries="1") as url:
        job = httpx.post(f"{url}/plan", json=long_body() | {"time_limit_s": 4}).json()["job_id"]
        wait_job(url, job, {"running"})
        time.sleep(0.5)
        pids = _slot_pids(url.pid)
        assert pids, "no slot process found"
        for pid in pids:
            os.kill(pid, signal.SIGKILL)
        view = wait_job(url, job, {"succeeded", "failed"}, timeout=120)
        assert view["status"] == "succeeded", view
        assert view["attempt"] == 2
        assert len(view["retried"]) == 1 and "died" in view["retried"][0]
