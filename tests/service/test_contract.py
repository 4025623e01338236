"""The integrator's contract against a real uvicorn (in-process jobs and Redis + RQ): /v1
paths and their deprecated aliases, RFC 3339 times, typed plans in jobs, the job list
with its cursor, and signed callbacks to a real receiver on loopback."""

import json
import threading
import uuid
from datetime import datetime
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import httpx
import pytest
from servers import REDIS_URL, api, redis_available, service_of, wait_job

from uavwpt.schema.plan import SCHEMA_VERSION, Plan
from uavwpt.service.callbacks import SIGNATURE_HEADER, verify
from uavwpt.solvers.generate import generate_layout

pytestmark = pytest.mark.skipif(not redis_available(), reason="needs Redis at " + REDIS_URL)
SECRET = "test-secret-" + uuid.uuid4().hex[:6]


class Receiver:
    """A callback endpoint: answers 500 to the first `fail_first` POSTs, then 200."""

    def __init__(self, fail_first: int = 1) -> None:
        self.calls: list[tuple[dict, bytes]] = []
        self.fail_first = fail_first
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self):
                body = self.rfile.read(int(self.headers["Content-Length"]))
                outer.calls.append((dict(self.headers), body))
                self.send_response(500 if len(outer.calls) <= outer.fail_first else 200)
                self.end_headers()

            def log_message(self, *args):
                pass

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_port}/hook"
        threading.Thread(target=self.server.serve_forever, daemon=True).start()

    def close(self) -> None:
        self.server.shutdown()


def layout(seed: int = 4, **extra) -> dict:
    body = generate_layout(60, 12, seed=seed).model_dump(mode="json", include={"depot", "iotds"})
    return body | {"hover_points": {"count": 12}} | extra


@pytest.fixture(scope="module", params=["local", "redis"])
def service(request, tmp_path_factory):
    with service_of(
        request.param,
        tmp_path_factory.mktemp(request.param),
        retry_after_s="1",
        callback_secret=SECRET,
        callback_allowed_hosts="127.0.0.1",
        callback_backoff_s="0.2",
    ) as url:
        yield url


def wait(url: str, path: str, until: set[str]) -> dict:
    return wait_job(url, path.rsplit("/", 1)[1], until, timeout=60)


def test_v1_fast_plan_and_the_deprecated_alias(service):
    for path in ("/v1/plan", "/plan"):
        r = httpx.post(f"{service}{path}", json=layout(mode="fast"), timeout=60)
        assert r.status_code == 200, r.text
        plan = Plan.model_validate(r.json())
        assert plan.schema_version == SCHEMA_VERSION and plan.routes[0].steps
    spec = httpx.get(f"{service}/openapi.json").json()
    assert spec["paths"]["/plan"]["post"]["deprecated"] is True
    assert "deprecated" not in spec["paths"]["/v1/plan"]["post"]
    assert spec["paths"]["/v1/plan"]["post"]["operationId"] == "createPlan"


def test_v1_quality_job_is_typed_and_timed_in_rfc3339(service):
    r = httpx.post(f"{service}/v1/plan", json=layout(mode="quality", time_limit_s=0.5), timeout=30)
    assert r.status_code == 202, r.text
    loc = r.headers["location"]
    assert loc == f"/v1/jobs/{r.json()['job_id']}" and int(r.headers["retry-after"]) >= 1
    view = wait(service, loc, {"succeeded", "failed"})
    assert view["status"] == "succeeded", view
    assert view["schema_version"] == SCHEMA_VERSION
    Plan.model_validate(view["plan"])
    times = [datetime.fromisoformat(view[k]) for k in ("created_at", "started_at", "ended_at")]
    assert all(t.tzinfo is not None for t in times) and times == sorted(times)
    assert datetime.fromisoformat(view["progress"]["updated_at"]).tzinfo is not None


def test_the_job_list_is_newest_first_with_a_cursor(service):
    ids = []
    for seed in (1, 2, 3):
        r = httpx.post(
            f"{service}/v1/plan", json=layout(seed, mode="quality", time_limit_s=0.3), timeout=30
        )
        ids.append(r.json()["job_id"])
    for job_id in ids:
        wait(service, f"/v1/jobs/{job_id}", {"succeeded", "failed"})
    seen, cursor = [], None
    while True:
        params = {"limit": 2} | ({"cursor": cursor} if cursor else {})
        page = httpx.get(f"{service}/v1/jobs", params=params, timeout=10).json()
        assert len(page["jobs"]) <= 2
        assert all(j["plan"] is None for j in page["jobs"])  # plans stay in GET /jobs/{id}
        seen += page["jobs"]
        cursor = page["next_cursor"]
        if cursor is None:
            break
    order = [j["job_id"] for j in seen]
    assert len(order) == len(set(order))  # no job twice across pages
    mine = [j for j in order if j in ids]
    assert mine == ids[::-1]  # newest first
    created = [datetime.fromisoformat(j["created_at"]) for j in seen]
    assert created == sorted(created, reverse=True)
    done = httpx.get(f"{service}/v1/jobs", params={"status": "succeeded"}).json()["jobs"]
    assert done and {j["status"] for j in done} == {"succeeded"}
    bad = httpx.get(f"{service}/v1/jobs", params={"cursor": "not-a-cursor"})
    assert bad.status_code == 422 and bad.json()["code"] == "invalid_cursor"


def test_a_callback_is_signed_retried_and_delivered(service):
    receiver = Receiver(fail_first=1)
    try:
        r = httpx.post(
            f"{service}/v1/plan",
            json=layout(mode="quality", time_limit_s=0.3, callback_url=receiver.url),
            timeout=30,
        )
        assert r.status_code == 202, r.text
        job_id = r.json()["job_id"]
        view = wait(service, f"/v1/jobs/{job_id}", {"succeeded", "failed"})
        assert view["status"] == "succeeded"
        import time

        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            cb = httpx.get(f"{service}/v1/jobs/{job_id}").json()["callback"]
            if cb["status"] != "pending":
                break
            time.sleep(0.2)
        assert cb["status"] == "delivered" and cb["attempts"] == 2, cb
        assert len(receiver.calls) == 2  # one refused with 500, then the delivery
        headers, body = receiver.calls[-1]
        assert verify(SECRET, headers[SIGNATURE_HEADER], body)
        assert not verify("another-secret", headers[SIGNATURE_HEADER], body)
        assert headers["X-Uavwpt-Event"] == "job.succeeded"
        sent = json.loads(body)
        assert sent["job_id"] == job_id and sent["status"] == "succeeded"
        Plan.model_validate(sent["plan"])
    finally:
        receiver.close()


@pytest.mark.parametrize(
    "url",
    [
        "http://10.1.2.3/hook",
        "http://169.254.169.254/latest",
        "http://[::1]:9/hook",
        "http://192.168.1.20/h",
        "ftp://example.com/x",
    ],
)
def test_callbacks_to_internal_addresses_are_refused(service, url):
    r = httpx.post(f"{service}/v1/plan", json=layout(mode="quality", callback_url=url))
    assert r.status_code == 422, r.text
    body = r.json()
    assert body["code"] in ("callback_not_allowed", "invalid_layout")
    if url.startswith("http"):
        assert body["code"] == "callback_not_allowed"


def test_callbacks_need_a_secret(tmp_path):
    with api(tmp_path, callback_allowed_hosts="127.0.0.1") as url:
        r = httpx.post(
            f"{url}/v1/plan", json=layout(mode="quality", callback_url="http://127.0.0.1:9/x")
        )
        assert r.status_code == 422 and r.json()["code"] == "callback_not_allowed"
        assert "UAVWPT_CALLBACK_SECRET" in r.json()["detail"]
