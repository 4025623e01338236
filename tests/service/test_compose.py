"""docker/compose.yaml run natively: the same commands and settings on loopback (Docker does
not run here). A quality job goes through a worker; a worker killed mid-job is noticed and
its job retried on the other worker."""

import json
import re
import secrets
import shutil
import sys
import time
import tomllib
from pathlib import Path

import httpx
import pytest
import yaml
from servers import Proc, env_with, free_port, wait_job, wait_ready

from uavwpt.solvers.generate import generate_layout

DOCKER = Path(__file__).resolve().parents[2] / "docker"
COMPOSE = yaml.safe_load((DOCKER / "compose.yaml").read_text())


def substitute(value: str, env: dict[str, str]) -> str:
    """Compose's ${VAR:?message} and ${VAR:-default} with the given variables."""

    def one(m: re.Match) -> str:
        name, op, rest = m.group(1), m.group(2), m.group(3)
        if env.get(name):
            return env[name]
        if op == ":?":
            raise KeyError(f"{name}: {rest}")
        return rest

    return re.sub(r"\$\{(\w+)(:[?-])?([^}]*)\}", one, value)


def test_compose_has_the_stack():
    s = COMPOSE["services"]
    assert {"redis", "api", "worker", "prometheus", "grafana"} <= set(s)
    scrape = yaml.safe_load((DOCKER / "prometheus.yml").read_text())
    static = {
        t
        for job in scrape["scrape_configs"]
        for c in job.get("static_configs", [])
        for t in c["targets"]
    }
    dns = [c for job in scrape["scrape_configs"] for c in job.get("dns_sd_configs", [])]
    assert "api:8000" in static and dns == [{"names": ["worker"], "type": "A", "port": 9100}]


def test_the_image_installs_the_locked_versions():
    dockerfile = (DOCKER / "Dockerfile").read_text()
    assert "--require-hashes -r requirements.lock" in dockerfile and "--no-deps ." in dockerfile
    lock = (DOCKER / "requirements.lock").read_text()
    pinned = {
        m.group(1).lower().replace("_", "-")
        for m in re.finditer(r"^([A-Za-z0-9_.-]+)==", lock, re.M)
    }
    project = tomllib.loads((DOCKER.parent / "pyproject.toml").read_text())["project"]
    needed = {
        re.split(r"[<>=\[ ]", d)[0].lower().replace("_", "-") for d in project["dependencies"]
    }
    assert needed <= pinned, needed - pinned
    assert lock.count("--hash=sha256:") >= len(pinned)


def test_compose_is_fit_to_run_exposed():
    s = COMPOSE["services"]
    for name, svc in s.items():
        assert svc["restart"] == "unless-stopped" and "mem_limit" in svc, name
    redis_cmd = " ".join(s["redis"]["command"])
    assert "--requirepass ${REDIS_PASSWORD:?" in redis_cmd and "--appendonly yes" in redis_cmd
    assert ":${REDIS_PASSWORD:?" in COMPOSE["x-env"]["UAVWPT_REDIS_URL"]
    assert "--name" not in s["worker"]["command"]  # unique names under --scale
    assert "9100" in " ".join(s["worker"]["healthcheck"]["test"])
    assert "8000" not in " ".join(s["worker"]["healthcheck"]["test"])
    for name in ("prometheus", "grafana"):
        assert all(p.startswith("127.0.0.1:") for p in s[name]["ports"]), name
    assert s["api"]["ports"] == ["${UAVWPT_BIND:-127.0.0.1}:8000:8000"]
    g = s["grafana"]["environment"]
    assert g["GF_AUTH_ANONYMOUS_ENABLED"] == "false"
    assert g["GF_SECURITY_ADMIN_PASSWORD"].startswith("${GRAFANA_ADMIN_PASSWORD:?")
    with pytest.raises(KeyError, match="REDIS_PASSWORD"):  # no default password
        substitute(COMPOSE["x-env"]["UAVWPT_REDIS_URL"], {})
    dockerfile = (DOCKER / "Dockerfile").read_text()
    assert "USER uavwpt" in dockerfile and "torch" not in dockerfile.replace("no torch", "")
    dash = json.loads((DOCKER / "grafana" / "dashboards" / "uavwpt.json").read_text())
    exprs = " ".join(t["expr"] for p in dash["panels"] for t in p["targets"])
    for metric in (
        "uavwpt_http_request_duration_seconds_bucket",
        "uavwpt_queue_jobs",
        "uavwpt_jobs_total",
    ):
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
    dot_env = {"REDIS_PASSWORD": secrets.token_urlsafe(16)}
    redis_cmd = [substitute(a, dot_env) for a in s["redis"]["command"]]
    redis_cmd = [a for a in redis_cmd if a != "everysec" and a != "--appendfsync"]
    redis_cmd = [a if a != "yes" else "no" for a in redis_cmd]  # no AOF file in the test
    redis_cmd += ["--port", str(redis_port), "--bind", "127.0.0.1", "--dir", str(tmp_path)]
    procs = [Proc(redis_cmd, env_with(), tmp_path / "redis.log")]
    try:
        env = {
            k.removeprefix("UAVWPT_").lower(): substitute(str(v), dot_env).replace(
                "redis:6379", f"127.0.0.1:{redis_port}"
            )
            for k, v in s["api"]["environment"].items()
        }
        env = {k: v for k, v in env.items() if v}
        api = Proc(
            native(s["api"]["command"], {"8000": api_port}), env_with(**env), tmp_path / "api.log"
        )
        procs.append(api)
        workers = {}
        for name in ("worker-a", "worker-b"):  # two replicas; named here to find them
            command = [*native(s["worker"]["command"], {"9100": free_port()}), "--name", name]
            workers[name] = Proc(command, env_with(**env), tmp_path / f"{name}.log")
            procs.append(workers[name])
        url = f"http://127.0.0.1:{api_port}"
        wait_ready(url, api)

        small = generate_layout(100, 20, seed=1).model_dump(mode="json", include={"depot", "iotds"})
        r = httpx.post(f"{url}/plan", json=small | {"mode": "quality", "time_limit_s": 1})
        assert r.status_code == 202
        view = wait_job(url, r.json()["job_id"], {"succeeded", "failed"})
        assert view["status"] == "succeeded" and view["worker"] in workers

        big = generate_layout(750, 150, seed=2).model_dump(mode="json", include={"depot", "iotds"})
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
