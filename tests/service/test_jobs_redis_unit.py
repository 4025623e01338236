"""Small properties of the Redis job back end and the task, in process: a failed progress
write does not fail the job, "lost" is judged by Redis's clock, and a server error is
counted in the request metrics."""

import json

import pytest
from redis.exceptions import ConnectionError as RedisConnectionError
from servers import REDIS_URL, redis_available

from uavwpt.service import tasks
from uavwpt.solvers.generate import generate_layout

pytestmark = pytest.mark.skipif(not redis_available(), reason="needs Redis at " + REDIS_URL)


class FlakyJob:
    """An RQ job whose meta writes all fail (Redis gone for them)."""

    id = "flaky"

    def __init__(self):
        self.meta = {}
        self.connection = type(
            "Conn",
            (),
            {"incr": lambda s, k: 1, "get": lambda s, k: b"1", "expire": lambda s, k, t: None},
        )()
        self.writes = 0

    def save_meta(self):
        self.writes += 1
        raise RedisConnectionError("meta write lost")


def test_a_failed_progress_write_does_not_fail_the_job(monkeypatch):
    job = FlakyJob()
    monkeypatch.setattr("rq.get_current_job", lambda: job)
    body = generate_layout(60, 12, seed=1).model_dump(mode="json")
    plan = json.loads(tasks.rq_plan_job(body | {"method": "heuristic"}, 0.5, "quality", "r"))
    assert plan["routes"] and job.writes >= 2  # the attempt and progress writes all failed


def test_lost_is_judged_by_the_redis_clock(monkeypatch):
    from uavwpt.service import jobs_redis
    from uavwpt.service.settings import Settings

    backend = jobs_redis.RedisJobs(Settings(redis_url=REDIS_URL, queue_name="clock-test"))
    seen = {}
    monkeypatch.setattr(
        jobs_redis.StartedJobRegistry,
        "cleanup",
        lambda self, timestamp=None: seen.setdefault("cutoff", timestamp),
    )
    monkeypatch.setattr(jobs_redis.time, "time", lambda: 0.0)  # this host's clock is wrong
    backend.sweep_lost()
    seconds, micros = backend.redis.time()
    s = backend.settings
    expected = (
        seconds
        + micros / 1e6
        + jobs_redis.RQ_HEARTBEAT_SLACK_S
        + s.worker_heartbeat_s
        - s.heartbeat_timeout_s
    )
    assert seen["cutoff"] == pytest.approx(expected, abs=2.0)
    assert seen["cutoff"] > 1e9  # not from the host's clock (0 here)
    backend.close()


def test_a_server_error_is_counted_in_the_request_metrics():
    from fastapi.testclient import TestClient

    from uavwpt.service.app import create_app
    from uavwpt.service.settings import Settings

    app = create_app(Settings())

    @app.get("/boom")
    async def boom():
        raise RuntimeError("a bug")

    with TestClient(app, raise_server_exceptions=False) as client:
        r = client.get("/boom")
        assert r.status_code == 500 and r.json()["code"] == "internal_error"
        assert r.headers["x-request-id"] in r.json()["detail"]
        metrics = client.get("/metrics").text
    assert 'status="500"' in metrics and "uavwpt_http_request_duration_seconds" in metrics
