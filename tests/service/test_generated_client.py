"""A client generated from openapi.yaml by openapi-python-client plans, queues a job, polls
it and reads a typed plan, against a real uvicorn: the spec is one a client can live with."""

import importlib
import subprocess
import sys
import time
from pathlib import Path

import pytest
from servers import api

from uavwpt.solvers.generate import generate_layout

SPEC = Path(__file__).resolve().parents[2] / "openapi.yaml"


@pytest.fixture(scope="module")
def client_package(tmp_path_factory):
    out = tmp_path_factory.mktemp("client")
    cfg = out / "config.yaml"
    cfg.write_text("package_name_override: uavwpt_client\npost_hooks: []\n")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "openapi_python_client",
            "generate",
            "--path",
            str(SPEC),
            "--config",
            str(cfg),
            "--meta",
            "none",
            "--output-path",
            str(out / "uavwpt_client"),
        ],
        check=True,
        capture_output=True,
        cwd=out,
    )
    sys.path.insert(0, str(out))
    try:
        yield importlib.import_module("uavwpt_client")
    finally:
        sys.path.remove(str(out))


def body(**extra) -> dict:
    layout = generate_layout(60, 12, seed=3).model_dump(mode="json", include={"depot", "iotds"})
    return layout | {"hover_points": {"count": 12}} | extra


def test_a_generated_client_plans_and_reads_a_typed_job(client_package, tmp_path):
    from uavwpt_client import Client
    from uavwpt_client.api.jobs import get_job, list_jobs
    from uavwpt_client.api.plans import create_plan
    from uavwpt_client.models import JobAccepted, JobList, JobView, LayoutRequest, Plan

    with api(tmp_path) as url:
        client = Client(base_url=str(url), raise_on_unexpected_status=True, timeout=60)
        plan = create_plan.sync(client=client, body=LayoutRequest.from_dict(body(mode="fast")))
        assert isinstance(plan, Plan) and plan.summary.feasible
        steps = plan.routes[0].steps
        assert steps[0].type_.value == "start" and steps[-1].type_.value == "end"
        assert steps[-1].distance_m == pytest.approx(plan.routes[0].length_m)

        accepted = create_plan.sync(
            client=client, body=LayoutRequest.from_dict(body(mode="quality", time_limit_s=0.5))
        )
        assert isinstance(accepted, JobAccepted)
        deadline = time.monotonic() + 60
        while True:
            job = get_job.sync(accepted.job_id, client=client)
            assert isinstance(job, JobView)
            if job.status.value in ("succeeded", "failed") or time.monotonic() > deadline:
                break
            time.sleep(0.3)
        assert job.status.value == "succeeded"
        assert isinstance(job.plan, Plan)
        assert job.plan.summary.total_energy_wh > 0 and job.created_at.tzinfo is not None

        page = list_jobs.sync(client=client, limit=5)
        assert isinstance(page, JobList)
        assert [j.job_id for j in page.jobs] == [accepted.job_id]
