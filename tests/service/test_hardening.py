"""The service made safe to expose, against real processes: API keys and job ownership,
credentials kept out of answers and logs, only uavwpt's own tasks on the workers, load
shed with 429, bodies and work bounded, strict input, request ids in JSON logs."""

import json
import secrets
import subprocess
import sys
import threading
import time
import uuid
from pathlib import Path

import httpx
import pytest
import redis
from rq import Queue
from rq.serializers import JSONSerializer
from servers import REDIS_URL, api, redis_available, wait_job, worker

from uavwpt.solvers.generate import generate_layout, generate_uniform

ENDED = {"succeeded", "failed", "cancelled"}

pytestmark = pytest.mark.skipif(not redis_available(), reason="needs Redis at " + REDIS_URL)
ALICE, BOB = secrets.token_urlsafe(24), secrets.token_urlsafe(24)


def layout(n=60, k=12, seed=4, **extra) -> dict:
    body = generate_layout(n, k, seed=seed).model_dump(mode="json", include={"depot", "iotds"})
    return body | {"hover_points": {"count": k}} | extra


def auth(key: str) -> dict:
    return {"Authorization": f"Bearer {key}"}


def rss_kb(pid: int) -> int:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    raise AssertionError("no VmRSS")


@pytest.fixture(scope="module")
def keyed(tmp_path_factory):
    """An API with two keys (one from the hashed file), jobs on Redis."""
    tmp = tmp_path_factory.mktemp("keys")
    line = subprocess.run(
        [sys.executable, "-m", "uavwpt.cli", "hash-key", "bob"],
        input=BOB,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert BOB not in line
    keys_file = tmp / "keys.txt"
    keys_file.write_text("# the service's keys\n" + line)
    queue = f"test-{uuid.uuid4().hex[:8]}"
    settings = {
        "api_keys": f"alice={ALICE}",
        "api_keys_file": str(keys_file),
        "redis_url": REDIS_URL,
        "queue_name": queue,
        "retry_after_s": "1",
    }
    w = worker(tmp, f"w-{queue}", **settings)
    try:
        with api(tmp, log_level="info", **settings) as url:
            yield url, queue, w
    finally:
        w.stop()


def test_data_endpoints_need_a_valid_key_and_ops_ones_do_not(keyed):
    url, _, _ = keyed
    for headers in ({}, auth("not-a-key"), {"Authorization": f"Basic {ALICE}"}):
        r = httpx.post(f"{url}/v1/plan", json=layout(mode="fast"), headers=headers)
        assert r.status_code == 401 and r.headers["www-authenticate"] == "Bearer"
        assert r.json()["code"] == "unauthorized"
    for path in ("/v1/jobs", "/v1/jobs/abc", "/v1/models", "/jobs/abc"):
        assert httpx.get(f"{url}{path}").status_code == 401
    assert httpx.delete(f"{url}/v1/jobs/abc").status_code == 401
    for path in ("/healthz", "/readyz", "/metrics"):
        assert httpx.get(f"{url}{path}").status_code == 200
    assert (
        httpx.post(
            f"{url}/v1/plan", json=layout(mode="fast"), headers=auth(ALICE), timeout=60
        ).status_code
        == 200
    )
    assert (
        httpx.post(
            f"{url}/v1/plan", json=layout(mode="fast"), headers=auth(BOB), timeout=60
        ).status_code
        == 200
    )


def test_a_job_belongs_to_its_key(keyed):
    url, _, _ = keyed
    same = uuid.uuid4().hex
    r = httpx.post(
        f"{url}/v1/plan",
        json=layout(mode="quality", time_limit_s=0.3),
        headers=auth(ALICE) | {"Idempotency-Key": same},
        timeout=30,
    )
    assert r.status_code == 202
    job = r.json()["job_id"]
    assert httpx.get(f"{url}/v1/jobs/{job}", headers=auth(BOB)).status_code == 404
    assert httpx.delete(f"{url}/v1/jobs/{job}", headers=auth(BOB)).status_code == 404
    assert job not in [
        j["job_id"] for j in httpx.get(f"{url}/v1/jobs", headers=auth(BOB)).json()["jobs"]
    ]
    assert job in [
        j["job_id"] for j in httpx.get(f"{url}/v1/jobs", headers=auth(ALICE)).json()["jobs"]
    ]
    # idempotency keys are per API key: bob's is another job
    other = httpx.post(
        f"{url}/v1/plan",
        json=layout(mode="quality", time_limit_s=0.3),
        headers=auth(BOB) | {"Idempotency-Key": same},
        timeout=30,
    )
    assert other.status_code == 202 and other.json()["job_id"] != job
    again = httpx.post(
        f"{url}/v1/plan",
        json=layout(mode="quality", time_limit_s=0.3),
        headers=auth(ALICE) | {"Idempotency-Key": same},
        timeout=30,
    )
    assert again.json()["job_id"] == job
    deadline = time.monotonic() + 60
    while (
        httpx.get(f"{url}/v1/jobs/{job}", headers=auth(ALICE)).json()["status"]
        in ("queued", "running")
        and time.monotonic() < deadline
    ):
        time.sleep(0.2)
    # a finished job cannot be cancelled, and keeps its status
    r = httpx.delete(f"{url}/v1/jobs/{job}", headers=auth(ALICE))
    assert r.status_code == 409 and r.json()["code"] == "job_finished"
    assert httpx.get(f"{url}/v1/jobs/{job}", headers=auth(ALICE)).json()["status"] == "succeeded"


def test_keys_never_reach_the_logs_and_requests_carry_their_id(keyed):
    url, _, _ = keyed
    r = httpx.get(f"{url}/v1/jobs", headers=auth(ALICE) | {"X-Request-ID": "trace-42"})
    assert r.headers["x-request-id"] == "trace-42"
    made = httpx.get(f"{url}/v1/jobs", headers=auth(ALICE) | {"X-Request-ID": "bad id\\n"})
    assert made.headers["x-request-id"] != "bad id\\n" and len(made.headers["x-request-id"]) == 32
    time.sleep(0.3)
    text = url.log.read_text()
    assert ALICE not in text and BOB not in text
    lines = [json.loads(line) for line in text.splitlines() if line.startswith("{")]
    mine = [x for x in lines if x.get("request_id") == "trace-42"]
    assert mine and mine[-1]["status"] == 200 and mine[-1]["key"] == "alice"
    assert mine[-1]["path"] == "/v1/jobs"


def test_workers_run_only_uavwpt_tasks(keyed, tmp_path):
    url, queue, w = keyed
    conn = redis.Redis.from_url(REDIS_URL)
    proof_json, proof_pickle = tmp_path / "json-owned", tmp_path / "pickle-owned"
    foreign = Queue(queue, connection=conn, serializer=JSONSerializer).enqueue(
        "os.system", f"touch {proof_json}"
    )
    pickled = Queue(queue, connection=conn).enqueue("os.system", f"touch {proof_pickle}")
    r = httpx.post(
        f"{url}/v1/plan",
        json=layout(mode="quality", time_limit_s=0.3),
        headers=auth(ALICE),
        timeout=30,
    )
    job = r.json()["job_id"]
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        view = httpx.get(f"{url}/v1/jobs/{job}", headers=auth(ALICE)).json()
        if view["status"] not in ("queued", "running"):
            break
        time.sleep(0.2)
    assert view["status"] == "succeeded"  # the real job after the foreign ones still runs
    time.sleep(0.5)
    assert not proof_json.exists() and not proof_pickle.exists()
    assert foreign.get_status(refresh=True) == "failed"
    assert pickled.get_status(refresh=True) == "failed"
    assert "refused" in w.output()


def test_a_redis_password_is_never_shown(tmp_path):
    pw = "pw-" + secrets.token_hex(8)
    with api(tmp_path, ready_status=503, redis_url=f"redis://:{pw}@127.0.0.1:1/0") as url:
        ready = httpx.get(f"{url}/readyz")
        assert ready.status_code == 503 and pw not in ready.text
        assert "***" in ready.json()["checks"]["queue"]
        r = httpx.post(f"{url}/v1/plan", json=layout(mode="quality"))
        assert r.status_code == 503 and pw not in r.text
        time.sleep(0.2)
        assert pw not in url.log.read_text()


def test_a_chunked_body_over_the_limit_is_refused_without_being_held(tmp_path):
    with api(tmp_path, max_body_bytes="1048576") as url:
        before = rss_kb(url.pid)
        chunk = b"x" * 65536

        def body():
            for _ in range(1024):  # 64 MiB, no Content-Length
                yield chunk

        r = httpx.post(
            f"{url}/v1/plan",
            content=body(),
            timeout=60,
            headers={"content-type": "application/json"},
        )
        assert r.status_code == 413 and r.json()["code"] == "body_too_large"
        assert r.request.headers["transfer-encoding"] == "chunked"
        assert rss_kb(url.pid) - before < 30_000  # KiB: the 64 MiB were never held
        assert httpx.get(f"{url}/healthz", timeout=1).status_code == 200


def test_work_is_bounded_before_it_starts(tmp_path):
    big = generate_uniform(5000, seed=1).model_dump(mode="json", include={"depot", "iotds"})
    with api(tmp_path, max_iotds="5000", fast_max_time_s="2") as url:
        t = time.monotonic()
        r = httpx.post(
            f"{url}/v1/plan", json=big | {"mode": "fast", "hover_points": {"count": 4500}}
        )
        assert r.status_code == 422 and r.json()["code"] == "too_much_work"
        assert time.monotonic() - t < 5
        r = httpx.post(
            f"{url}/v1/plan", json=big | {"mode": "fast", "hover_points": {"count": 800}}
        )
        assert r.status_code == 422 and "fast limit" in r.json()["detail"]
        auto = httpx.post(
            f"{url}/v1/plan", json=big | {"hover_points": {"count": 800}, "time_limit_s": 1.0}
        )
        assert auto.status_code == 202 and "hover points takes" in auto.json()["mode_reason"]
        httpx.delete(f"{url}{auto.headers['location']}")
        small = layout()
        pts = [{"id": i, "x": 500.0, "y": 500.0} for i in range(len(small["iotds"]) + 1)]
        r = httpx.post(f"{url}/v1/plan", json=small | {"hover_points": {"points": pts}})
        assert r.status_code == 422


@pytest.mark.parametrize(
    "field,value", [("seed", False), ("seed", 1.5), ("seed", "3"), ("time_limit_s", 0.001)]
)
def test_lax_values_are_refused(tmp_path_factory, field, value):
    from uavwpt.schema.errors import InvalidInput
    from uavwpt.schema.request import parse_layout

    with pytest.raises(InvalidInput, match=field):
        parse_layout(layout() | {field: value})


def test_fast_plans_beyond_the_waiting_room_are_shed_with_429(tmp_path):
    with api(tmp_path, fast_threads="1", fast_queue="1", retry_after_s="3") as url:
        body = generate_uniform(400, seed=2).model_dump(mode="json", include={"depot", "iotds"})
        body |= {"mode": "fast", "hover_points": {"count": 150}, "time_limit_s": 2.0}
        answers: list[httpx.Response] = []

        def ask():
            answers.append(httpx.post(f"{url}/v1/plan", json=body, timeout=60))

        threads = [threading.Thread(target=ask) for _ in range(4)]
        for t in threads:
            t.start()
            time.sleep(0.05)
        for t in threads:
            t.join()
        codes = sorted(r.status_code for r in answers)
        assert codes.count(200) >= 2 and 429 in codes, codes
        shed = next(r for r in answers if r.status_code == 429)
        assert shed.json()["code"] == "overloaded" and shed.headers["retry-after"] == "3"


def test_a_rate_limit_per_key(tmp_path):
    with api(tmp_path, api_keys=f"alice={ALICE}", rate_limit="3/minute") as url:
        codes = [httpx.get(f"{url}/v1/jobs", headers=auth(ALICE)).status_code for _ in range(4)]
        assert codes == [200, 200, 200, 429]
        r = httpx.get(f"{url}/v1/jobs", headers=auth(ALICE))
        assert r.json()["code"] == "rate_limited" and int(r.headers["retry-after"]) >= 1


def test_the_in_process_watchdog_stops_a_job_past_its_limit(tmp_path):
    body = generate_uniform(800, seed=3).model_dump(mode="json", include={"depot", "iotds"})
    with api(tmp_path, job_grace_s="0") as url:
        r = httpx.post(f"{url}/v1/plan", json=body | {"mode": "quality", "time_limit_s": 0.05})
        job = r.json()["job_id"]
        view = wait_job(url, job, ENDED, timeout=60)
        assert view["status"] == "failed" and "watchdog" in view["reason"]
        ok = httpx.post(
            f"{url}/v1/plan", json=layout(mode="quality", method="heuristic", time_limit_s=1.0)
        )  # done in time
        job = ok.json()["job_id"]
        deadline = time.monotonic() + 60
        while httpx.get(f"{url}/v1/jobs/{job}").json()["status"] in ("queued", "running"):
            assert time.monotonic() < deadline
            time.sleep(0.2)
        assert httpx.get(f"{url}/v1/jobs/{job}").json()["status"] == "succeeded"


def test_one_idempotency_key_is_one_job_across_two_api_processes(tmp_path):
    queue = f"test-{uuid.uuid4().hex[:8]}"
    settings = {"redis_url": REDIS_URL, "queue_name": queue}
    key = uuid.uuid4().hex
    body = layout(mode="quality", time_limit_s=0.3)
    with api(tmp_path, **settings) as one, api(tmp_path, **settings) as two:
        answers: list[httpx.Response] = []
        barrier = threading.Barrier(8)

        def ask(url):
            barrier.wait()
            answers.append(
                httpx.post(
                    f"{url}/v1/plan", json=body, timeout=30, headers={"Idempotency-Key": key}
                )
            )

        threads = [threading.Thread(target=ask, args=(u,)) for u in [one, two] * 4]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    assert [r.status_code for r in answers] == [202] * 8
    assert len({r.json()["job_id"] for r in answers}) == 1
    indexed = redis.Redis.from_url(REDIS_URL).zcard(f"uavwpt:jobs:{queue}")
    assert indexed == 1  # one job enqueued, not one per process


def test_a_plan_that_fails_is_not_retried_only_a_lost_worker_is(tmp_path):
    """A job whose planning raises (here: the worker has no SLM model) fails at its first
    attempt with the reason; retries are kept for workers that die."""
    queue = f"test-{uuid.uuid4().hex[:8]}"
    settings = {"redis_url": REDIS_URL, "queue_name": queue, "job_retries": "2"}
    w = worker(tmp_path, f"w-{queue}", **settings, models_dir=str(tmp_path / "no-models"))
    try:
        with api(tmp_path, **settings) as url:
            r = httpx.post(
                f"{url}/v1/plan",
                json=layout(mode="quality", method="slm", time_limit_s=0.5),
                timeout=30,
            )
            job = r.json()["job_id"]
            view = wait_job(url, job, ENDED, timeout=60)
            assert view["status"] == "failed" and view["attempt"] == 1, view
            assert view["retried"] == [] and view["reason"]
    finally:
        w.stop()


def test_an_attempt_superseded_by_a_later_one_stores_nothing(tmp_path):
    """A worker judged lost that still finishes (a partition, not a kill) must not write
    over the attempt that replaced it: here a later attempt is announced while it runs."""
    from rq.job import Job

    queue = f"test-{uuid.uuid4().hex[:8]}"
    settings = {"redis_url": REDIS_URL, "queue_name": queue, "worker_heartbeat_s": "1"}
    conn = redis.Redis.from_url(REDIS_URL)
    w = worker(tmp_path, f"w-{queue}", **settings)
    try:
        with api(tmp_path, **settings) as url:
            big = generate_layout(750, 150, seed=2).model_dump(
                mode="json", include={"depot", "iotds"}
            )
            r = httpx.post(
                f"{url}/v1/plan",
                json=big
                | {
                    "mode": "quality",
                    "method": "heuristic",
                    "hover_points": {"count": 150},
                    "time_limit_s": 3.0,
                },
                timeout=30,
            )
            job_id = r.json()["job_id"]
            deadline = time.monotonic() + 60
            while conn.get(f"uavwpt:attempt:{job_id}") is None:
                assert time.monotonic() < deadline
                time.sleep(0.05)
            conn.incr(f"uavwpt:attempt:{job_id}")  # attempt 2 began elsewhere
            while "superseded" not in w.output():
                assert time.monotonic() < deadline, w.output()[-2000:]
                time.sleep(0.2)
            job = Job.fetch(job_id, connection=conn, serializer=JSONSerializer)
            assert job.get_status(refresh=True) != "finished"
            assert job.return_value() is None  # attempt 1's plan was not stored
            assert httpx.get(f"{url}/v1/jobs/{job_id}").json()["attempt"] == 2
    finally:
        w.stop()
