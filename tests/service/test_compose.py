"""docker/compose.yaml run natively: the same commands and settings on loopback (Docker does
not run here). A quality job goes through a worker; a worker killed mid-job is noticed and
its job retried on the other worker."""

import json
import shutil
import sys
import time
from pathlib import Path

import httpx
import pytest
import yaml
from servers import Proc, env_with, free_port, wait_job, wait_ready

from uavwpt.solvers.generate import generate_layout

DOCKER = Path(__file__).resolve().parents[2] / "docker"
COMPOSE = yaml.safe_load((DOCKER / "compose.yaml").read_text())


def test_compose_has_the_stack():
    s = COMPOSE["services"]
    assert {"redis", "api", "worker-1", "worker-2", "prometheus", "grafana"} <= set(s)
    scrape = yaml.safe_load((DOCKER / "prometheus.yml").read_text())
    targets = {t for job in scrape["scrape_configs"] for c in job["static_configs"]
               for t in c["targets"]}
    assert {"api:8000", "worker-1:9100", "worker-2:9100"} <= targets
    dockerfile = (DOCKER / "Dockerfile").read_text()
    assert "USER uavwpt" in dockerfile and "torch" not in dockerfile.replace("no torch", "")
    dash = json.loads((DOCKER / "grafana" / "dashboards" / "uavwpt.json").read_text())
    exprs = " ".join(t["expr"] for p in dash["panels"] for t in p["targets"])
    for metric in ("uavwpt_http_request_duration_seconds_bucket", "uavwpt_queue_jobs",
                   "uavwpt_jobs_total"):
        assert metric in exprs


def native(command: list[str], ports: dict[str, int]) -> list[str]:
    """A compose command as it runs here: our interpreter, loopback, free ports."""
    out = []
    for arg in command:
        if arg == "0.0.0.0":
            arg = "127.0.0.1"
        out.append(str(ports.get(arg, arg)))
    if out[0] == "uavwpt":
        out = [sys.executable, "-m", "uavwpt.cli", *out[1:]]
    return out


@pytest.mark.skipif(shutil.which("redis-server") is None, reason="needs redis-server")
def test_compose_stack_natively_survives_a_killed_worker(tmp_path):
    s = COMPOSE["services"]
    redis_port, api_port = free_port(), free_port()
    redis_cmd = s["redis"]["command"] + ["--port", str(redis_port), "--bind", "127.0.0.1"]
    procs = [Proc(redis_cmd, env_with(), tmp_path / "redis.log")]
    try:
        env = {k.removeprefix("UAVWPT_").lower(): str(v).replace(
            "redis:6379", f"127.0.0.1:{redis_port}") for k, v in s["api"]["environment"].items()}
        api = Proc(native(s["api"]["command"], {"8000": api_port}), env_with(**env),
                   tmp_path / "api.log")
        procs.append(api)
        workers = {}
        for name in ("worker-1", "worker-2"):
            w_env = {k.removeprefix("UAVWPT_").lower(): str(v).replace(
                "redis:6379", f"127.0.0.1:{redis_port}")
                for k, v in s[name]["environment"].items()}
            workers[name] = Proc(native(s[name]["command"], {"9100": free_port()}),
                                 env_with(**w_env), tmp_path / f"{name}.log")
            procs.append(workers[name])
        url = f"http://127.0.0.1:{api_port}"
        wait_ready(url, api)

        small = generate_layout(100, 20, seed=1).model_dump(mode="json",
                                                             include={"depot", "iotds"})
        r = httpx.post(f"{url}/plan", json=small | {"mode": "quality", "time_limit_s": 1})
        assert r.status_code == 202
        view = wait_job(url, r.json()["job_id"], {"succeeded", "failed"})
        assert view["status"] == "succeeded" and view["worker"] in workers

        big = generate_layout(750, 150, seed=2).model_dump(mode="json",
                                                           include={"depot", "iotds"})
        big |= {"hover_points": {"count": 150}, "mode": "quality", "time_limit_s": 8}
        job = httpx.post(f"{url}/plan", json=big).json()["job_id"]
        view = wait_job(url, job, {"running"})
        deadline = time.monotonic() + 30
        while view.get("worker") is None and time.monotonic() < deadline:
            view = httpx.get(f"{url}/jobs/{job}").json()
        victim = view["worker"]
        time.sleep(1.0)
        workers[victim].kill()  # SIGKILL to the worker and its work horse
        t_kill = time.monotonic()
        view = wait_job(url, job, {"succeeded", "failed"}, timeout=120)
        assert view["status"] == "succeeded", view
        assert view["attempt"] == 2
        assert view["worker"] != victim
        assert len(view["retried"]) == 1 and "heartbeat" in view["retried"][0]
        assert time.monotonic() - t_kill < 60
        metrics = httpx.get(f"{url}/metrics").text
        assert 'uavwpt_jobs_total{backend="redis",outcome="retried"} 1.0' in metrics
        assert 'uavwpt_jobs_total{backend="redis",outcome="succeeded"} 2.0' in metrics
    finally:
        for p in reversed(procs):
            p.stop()
