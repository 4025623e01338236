"""Same request, same seed, same plan: from the CLI, from fast mode with two planning
threads busy at once, and from a quality job; and what `stopped_by` says."""

import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import httpx
import numpy as np
from servers import api, wait_job

from uavwpt.schema.request import parse_layout
from uavwpt.solvers.pipeline import plan_layout


def random_layout(seed: int) -> dict:
    """Uniform, clustered or along a line; depot in the centre or at the edge; K 10..60."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(60, 240))
    kind = ("uniform", "clustered", "line")[seed % 3]
    if kind == "uniform":
        xy = rng.uniform(0, 1000, (n, 2))
    elif kind == "clustered":
        centres = rng.uniform(0, 1000, (n // 5, 2))
        xy = np.clip(centres[rng.integers(0, len(centres), n)] + rng.normal(0, 4, (n, 2)), 0, 1000)
    else:
        t = rng.uniform(0, 1000, n)
        xy = np.c_[t, 500 + 0.3 * (t - 500) + rng.normal(0, 10, n)]
    depot = {"x": 500.0, "y": 500.0} if seed % 2 else {"x": 0.0, "y": 500.0}
    return {
        "depot": depot,
        "seed": seed,
        "hover_points": {"count": int(rng.integers(10, 61))},
        "iotds": [
            {"id": i, "x": float(x), "y": float(y), "data_mb": float(rng.uniform(0.2, 0.5))}
            for i, (x, y) in enumerate(xy)
        ],
    }


BODIES = [random_layout(s) for s in range(24)]


def routes(plan: dict) -> list:
    return [r["hover_point_ids"] for r in plan["routes"]]


def plan_json(body: dict, **kw) -> dict:
    return json.loads(plan_layout(parse_layout(body), **kw).model_dump_json())


def test_two_threads_at_once_give_the_same_routes():
    with ThreadPoolExecutor(2) as pool:
        first = list(pool.map(lambda b: plan_json(b, time_limit_s=30), BODIES))
        again = list(pool.map(lambda b: plan_json(b, time_limit_s=30), BODIES[::-1]))[::-1]
    for a, b in zip(first, again, strict=True):
        assert a["summary"]["solver"]["stopped_by"] == "converged"
        assert routes(a) == routes(b)
        assert a["hover_points"] == b["hover_points"]


def test_a_time_limit_stop_says_so():
    from uavwpt.solvers.generate import generate_layout

    # K=150: routing converges in tens of ms, over the 10 ms the pipeline leaves it here
    big = json.loads(generate_layout(750, 150, seed=4).model_dump_json())
    capped = plan_json(big | {"hover_points": {"count": 150}}, time_limit_s=1e-4)
    assert capped["summary"]["solver"]["stopped_by"] == "time_limit"
    assert capped["summary"]["feasible"]  # a cap stops early, never leaves a bad plan
    counted = plan_json(BODIES[4] | {"seed": 3}, time_limit_s=30)
    assert counted["summary"]["solver"]["stopped_by"] == "converged"
    assert counted["summary"]["solver"]["iterations"] > 0


def test_cli_service_and_quality_job_agree(tmp_path):
    bodies = BODIES[:3]
    cli = []
    for i, body in enumerate(bodies):
        path = tmp_path / f"layout-{i}.json"
        path.write_text(json.dumps(body | {"time_limit_s": 30}))
        out = subprocess.run(
            [
                sys.executable,
                "-m",
                "uavwpt.cli",
                "plan",
                str(path),
                "--method",
                "heuristic",
                "-o",
                "-",
                "--quiet",
            ],
            capture_output=True,
            text=True,
            check=True,
            timeout=300,
        )
        cli.append(json.loads(out.stdout))
    with api(tmp_path, fast_threads="2") as url:

        def fast(body: dict) -> dict:
            r = httpx.post(
                f"{url}/plan", json=body | {"mode": "fast", "time_limit_s": 30}, timeout=120
            )
            assert r.status_code == 200, r.text
            return r.json()

        with ThreadPoolExecutor(2) as pool:  # both planning threads busy
            served = list(pool.map(fast, bodies + bodies))
            every = list(pool.map(fast, BODIES + BODIES[::-1]))
        job = httpx.post(
            f"{url}/plan",
            json=bodies[0] | {"mode": "quality", "time_limit_s": 30, "method": "heuristic"},
            timeout=30,
        )
        assert job.status_code == 202, job.text
        view = wait_job(url, job.json()["job_id"], {"succeeded", "failed"})
    for i in range(3):
        assert routes(cli[i]) == routes(served[i]) == routes(served[i + 3])
    n = len(BODIES)
    for i in range(n):  # a few dozen layouts, twice, through the live service
        assert routes(every[i]) == routes(every[2 * n - 1 - i])
    assert view["status"] == "succeeded", view
    assert routes(view["plan"]) == routes(cli[0])


def test_slm_and_the_agentic_loop_follow_the_same_rule(small_layout):
    """The SLM's decoding is greedy and its polish converges; the offline agents stop after
    rounds without a better plan: the same request twice gives the same routes."""
    from pathlib import Path

    from uavwpt.registry import default_runtime

    runtime = default_runtime(Path(__file__).resolve().parents[1] / "models")
    body = json.loads(small_layout.model_dump_json())
    a, b = (plan_json(body, method="slm", time_limit_s=30, slm=runtime) for _ in range(2))
    assert routes(a) == routes(b) and a["summary"]["solver"]["stopped_by"] == "converged"
    a, b = (
        plan_json(body | {"agentic_config": "A6"}, method="agentic", time_limit_s=60)
        for _ in range(2)
    )
    assert routes(a) == routes(b)
    assert a["summary"]["solver"]["stopped_by"] == "converged"


def test_a_quality_job_on_an_rq_worker_gives_the_cli_plan(tmp_path):
    import uuid

    from servers import REDIS_URL, redis_available, worker

    if not redis_available():
        import pytest

        pytest.skip("needs Redis at " + REDIS_URL)
    body = BODIES[5] | {"time_limit_s": 30}
    local = plan_json(body, method="heuristic", time_limit_s=30)
    settings = {"redis_url": REDIS_URL, "queue_name": f"det-{uuid.uuid4().hex[:8]}"}
    w = worker(tmp_path, "det", **settings)
    try:
        with api(tmp_path, **settings) as url:
            job = httpx.post(
                f"{url}/plan", json=body | {"mode": "quality", "method": "heuristic"}, timeout=30
            )
            assert job.status_code == 202, job.text
            view = wait_job(url, job.json()["job_id"], {"succeeded", "failed"})
    finally:
        w.stop()
    assert view["status"] == "succeeded", view
    assert routes(view["plan"]) == routes(local)
