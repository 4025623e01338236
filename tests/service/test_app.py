"""The service against real processes: uvicorn on loopback, Redis and RQ workers."""

import contextlib
import json
import uuid

import httpx
import pytest
from servers import REDIS_URL, api, redis_available, service_of, wait_job

from uavwpt.solvers.generate import generate_layout

pytestmark = pytest.mark.skipif(not redis_available(), reason="needs Redis at " + REDIS_URL)


def layout(n=100, k=20, seed=4, **extra) -> dict:
    body = generate_layout(n, k, seed=seed).model_dump(mode="json", include={"depot", "iotds"})
    body["hover_points"] = {"count": k}
    return body | extra


@pytest.fixture(scope="module", params=["local", "redis"])
def service(request, tmp_path_factory):
    tmp = tmp_path_factory.mktemp(request.param)
    with service_of(
        request.param,
        tmp,
        max_iotds="400",
        heartbeat_timeout_s="5",
        retry_after_s="1",
        test_hold_file=str(tmp / "hold"),
    ) as url:
        url.hold = tmp / "hold"
        yield url, request.param


@contextlib.contextmanager
def held(url):
    """Quality jobs that start inside this block wait, running, until it ends (so a
    cancel cannot race the job's end on a fast machine)."""
    url.hold.touch()
    try:
        yield
    finally:
        url.hold.unlink(missing_ok=True)


def test_fast_plan_answers_with_the_plan(service):
    url, _ = service
    r = httpx.post(f"{url}/plan", json=layout(mode="fast", time_limit_s=0.2), timeout=60)
    assert r.status_code == 200, r.text
    plan = r.json()
    assert plan["summary"]["feasible"]
    assert plan["summary"]["solver"]["mode"] == "fast"
    assert len(plan["allocations"]) == 100


def test_auto_mode_says_what_it_chose(service):
    url, _ = service
    r = httpx.post(f"{url}/plan", json=layout(mode="auto"), timeout=60)
    assert r.status_code == 200
    assert "K=20 <= 200" in r.json()["summary"]["solver"]["mode_reason"]
    r = httpx.post(f"{url}/plan", json=layout(mode="auto", time_limit_s=2.5), timeout=60)
    assert r.status_code == 202
    assert "2.5 >= 2" in r.json()["mode_reason"]
    wait_job(url, r.json()["job_id"], {"succeeded"})


def test_quality_job_runs_to_a_plan_with_progress(service):
    url, _ = service
    r = httpx.post(f"{url}/plan", json=layout(mode="quality", time_limit_s=1.5), timeout=30)
    assert r.status_code == 202, r.text
    assert r.headers["location"] == f"/jobs/{r.json()['job_id']}"
    assert int(r.headers["retry-after"]) >= 1
    view = wait_job(url, r.json()["job_id"], {"succeeded", "failed"})
    assert view["status"] == "succeeded", view
    assert view["plan"]["summary"]["feasible"]
    assert view["progress"]["best_energy_wh"] == pytest.approx(
        view["plan"]["summary"]["total_energy_wh"], rel=1e-3
    )
    assert view["attempt"] == 1 and view["retried"] == []


def test_idempotency_key(service):
    url, _ = service
    key = {"Idempotency-Key": uuid.uuid4().hex}
    body = layout(mode="quality", time_limit_s=0.5)
    a = httpx.post(f"{url}/plan", json=body, headers=key, timeout=30)
    b = httpx.post(f"{url}/plan", json=body, headers=key, timeout=30)
    assert a.status_code == b.status_code == 202
    assert a.json()["job_id"] == b.json()["job_id"]
    c = httpx.post(f"{url}/plan", json=body | {"seed": 1}, headers=key, timeout=30)
    assert c.status_code == 422 and c.json()["code"] == "idempotency_conflict"
    wait_job(url, a.json()["job_id"], {"succeeded"})


def test_cancel_a_running_job(service):
    url, _ = service
    body = layout(400, 80, seed=2, mode="quality", time_limit_s=60)
    with held(url):
        job = httpx.post(f"{url}/plan", json=body, timeout=30).json()["job_id"]
        wait_job(url, job, {"running"})
        r = httpx.delete(f"{url}/jobs/{job}", timeout=30)
        assert r.status_code == 200
        view = wait_job(url, job, {"cancelled"}, timeout=20)
    assert view["plan"] is None
    # the slot or worker is free again: a new job runs to the end
    nxt = httpx.post(f"{url}/plan", json=layout(mode="quality", time_limit_s=0.3)).json()
    assert wait_job(url, nxt["job_id"], {"succeeded", "failed"})["status"] == "succeeded"


def test_cancel_a_queued_job(service):
    url, _ = service
    with held(url):  # the one slot or worker is busy with `long` until it is cancelled
        long = httpx.post(
            f"{url}/plan", json=layout(400, 80, seed=3, mode="quality", time_limit_s=60)
        ).json()["job_id"]
        queued = httpx.post(f"{url}/plan", json=layout(mode="quality", seed=2)).json()["job_id"]
        wait_job(url, long, {"running"})
        assert httpx.get(f"{url}/jobs/{queued}").json()["status"] == "queued"
        assert httpx.delete(f"{url}/jobs/{queued}").json()["status"] == "cancelled"
        httpx.delete(f"{url}/jobs/{long}", timeout=30)
        assert wait_job(url, long, {"cancelled"})["status"] == "cancelled"


def test_validation_errors_list_every_field(service):
    url, _ = service
    body = layout()
    body["iotds"][0]["data_mb"] = -1
    body["iotds"][1]["id"] = body["iotds"][2]["id"]
    body["max_uavs"] = 0
    text = json.dumps(body).replace('"x": ' + json.dumps(body["iotds"][3]["x"]), '"x": NaN', 1)
    r = httpx.post(f"{url}/plan", content=text, headers={"content-type": "application/json"})
    assert r.status_code == 422
    assert r.headers["content-type"].startswith("application/problem+json")
    p = r.json()
    assert p["code"] == "invalid_layout"
    locs = {e["loc"] for e in p["errors"]}
    assert {"iotds.0.data_mb", "iotds.3.x", "max_uavs"} <= locs
    assert "Traceback" not in r.text


def test_more_hover_points_than_iotds_and_too_many_iotds(service):
    url, _ = service
    r = httpx.post(f"{url}/plan", json=layout(10, 3) | {"hover_points": {"count": 11}})
    assert r.status_code == 422 and "11 hover points for 10 IoTDs" in r.text
    r = httpx.post(f"{url}/plan", json=layout(401, 50))
    assert r.status_code == 422
    assert r.json()["code"] == "too_many_iotds" and "limit of 400" in r.json()["detail"]


def test_body_too_large_and_unknown_job(service):
    url, _ = service
    big = b"{" + b" " * (9 * 1024 * 1024) + b"}"
    r = httpx.post(f"{url}/plan", content=big, headers={"content-type": "application/json"})
    assert r.status_code == 413 and r.json()["code"] == "body_too_large"
    assert httpx.get(f"{url}/jobs/{uuid.uuid4().hex}").status_code == 404
    assert httpx.delete(f"{url}/jobs/nope").status_code == 404


def test_health_models_and_metrics(service):
    url, backend = service
    assert httpx.get(f"{url}/healthz").json()["status"] == "ok"
    ready = httpx.get(f"{url}/readyz").json()
    assert ready["status"] == "ready" and ready["checks"]["queue_backend"] == backend
    models = httpx.get(f"{url}/models").json()
    assert models["fast_planner"] == "heuristic"  # the default setting
    for m in models["models"]:
        assert all(len(h) == 64 for h in m["sha256"].values()) and m["size_bytes"] > 0
    text = httpx.get(f"{url}/metrics").text
    for name in (
        "uavwpt_http_request_duration_seconds_bucket",
        "uavwpt_plan_stage_duration_seconds_bucket",
        "uavwpt_plan_energy_wh_bucket",
        "uavwpt_plan_uavs_bucket",
        f'uavwpt_queue_up{{backend="{backend}"}} 1.0',
        'uavwpt_queue_jobs{backend="' + backend + '",state="queued"}',
        'uavwpt_jobs_total{backend="' + backend + '",outcome="succeeded"}',
    ):
        assert name in text, name
    assert 'route="/jobs/{job_id}"' in text  # templates, not raw paths: bounded labels


def test_redis_down_fast_works_quality_is_503(tmp_path):
    settings = {"redis_url": "redis://127.0.0.1:1/0"}
    with api(tmp_path, ready_status=503, **settings) as url:
        r = httpx.post(f"{url}/plan", json=layout(mode="fast", time_limit_s=0.1), timeout=60)
        assert r.status_code == 200
        r = httpx.post(f"{url}/plan", json=layout(mode="quality"), timeout=30)
        assert r.status_code == 503 and r.json()["code"] == "queue_unavailable"
        assert "127.0.0.1:1" in r.json()["detail"]
        ready = httpx.get(f"{url}/readyz")
        assert ready.status_code == 503 and "unreachable" in ready.json()["checks"]["queue"]
        assert 'uavwpt_queue_up{backend="redis"} 0.0' in httpx.get(f"{url}/metrics").text


def test_a_bad_model_registry_is_reported_and_fast_mode_still_plans(tmp_path):
    models = tmp_path / "models"
    models.mkdir()
    (models / "manifest.json").write_text(
        json.dumps(
            {
                "models": [
                    {
                        "name": "slm-broken",
                        "version": "9",
                        "default": True,
                        "files": ["slm-broken-v9-encoder.onnx", "slm-broken-v9-step.onnx"],
                        "sha256": {
                            "slm-broken-v9-encoder.onnx": "0" * 64,
                            "slm-broken-v9-step.onnx": "0" * 64,
                        },
                    }
                ]
            }
        )
    )
    (models / "slm-broken-v9-encoder.onnx").write_bytes(b"not a model")
    with api(tmp_path, ready_status=503, models_dir=str(models)) as url:
        ready = httpx.get(f"{url}/readyz").json()
        assert "sha256" in ready["checks"]["registry"]
        assert httpx.get(f"{url}/models").status_code == 503
        r = httpx.post(f"{url}/plan", json=layout(mode="fast", time_limit_s=0.1), timeout=60)
        assert r.status_code == 200
        assert r.json()["summary"]["solver"]["method"] == "heuristic"
        r = httpx.post(f"{url}/plan", json=layout(mode="fast", method="slm"), timeout=60)
        assert r.status_code == 422 and "no SLM model is loaded" in r.text


def test_fast_mode_with_the_slm(tmp_path):
    from uavwpt.registry import DEFAULT_MODELS_DIR, load_registry

    registry = load_registry(DEFAULT_MODELS_DIR)
    if registry.default is None:
        pytest.skip("no SLM in the registry")
    name = f"{registry.default.name} v{registry.default.version}"
    with api(tmp_path, fast_planner="slm") as url:
        assert httpx.get(f"{url}/models").json()["fast_planner"] == f"slm {name}"
        r = httpx.post(f"{url}/plan", json=layout(mode="fast", time_limit_s=0.2), timeout=60)
        assert r.status_code == 200, r.text
        s = r.json()["summary"]
        assert s["feasible"] and s["solver"]["method"] == "slm" and s["solver"]["model"] == name
        assert s["timings_ms"]["inference"] > 0
        text = httpx.get(f"{url}/metrics").text
        assert f'uavwpt_model_inference_duration_seconds_count{{model="{name}"}} 1.0' in text
