"""openapi.yaml is the app's own, and the running app answers every generated request
without a server error (schemathesis against a real uvicorn)."""

from pathlib import Path

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from hypothesis.errors import FlakyStrategyDefinition
from schemathesis.specs.openapi.checks import positive_data_acceptance, use_after_free
from servers import api

from uavwpt.service.openapi import openapi_yaml

SPEC = Path(__file__).resolve().parents[2] / "openapi.yaml"
# the deprecated aliases are the same handlers as their /v1 paths: fuzzed once
schema = schemathesis.openapi.from_path(str(SPEC)).exclude(deprecated=True)


def test_openapi_yaml_is_in_sync():
    """openapi.yaml is the document of a service with API keys."""
    assert SPEC.read_text() == openapi_yaml(), "run: uavwpt openapi -o openapi.yaml"


def _auth_of(document: str) -> tuple[dict, dict]:
    """The document's security schemes and each operation's security."""
    import yaml

    spec = yaml.safe_load(document)
    ops = {
        op["operationId"]: op.get("security")
        for path in spec["paths"].values()
        for op in path.values()
    }
    return spec["components"].get("securitySchemes", {}), ops


def test_bearer_auth_is_declared_only_where_the_service_enforces_it():
    """With API keys every data operation requires Bearer auth (health, readiness and the
    view take none); an open service declares no auth at all, as it takes none."""
    schemes, ops = _auth_of(openapi_yaml(with_keys=True))
    assert schemes == {
        "HTTPBearer": {
            "type": "http",
            "scheme": "bearer",
            "description": "an API key, when the service has them (UAVWPT_API_KEYS)",
        }
    }
    unauthenticated = {"getHealth", "getReadiness", "getView"}  # /metrics: not in the spec
    assert unauthenticated <= set(ops)
    for op, security in ops.items():
        assert security == (None if op in unauthenticated else [{"HTTPBearer": []}]), op
    schemes, ops = _auth_of(openapi_yaml(with_keys=False))
    assert schemes == {} and all(security is None for security in ops.values())


def test_an_open_service_serves_the_document_without_auth():
    from fastapi.testclient import TestClient

    from uavwpt.service.app import create_app
    from uavwpt.service.settings import Settings

    app = create_app(Settings(redis_url=None, api_keys=None, api_keys_file=None))
    spec = TestClient(app).get("/openapi.json").json()  # no lifespan: the document alone
    assert "securitySchemes" not in spec["components"]
    assert not any("security" in op for path in spec["paths"].values() for op in path.values())


FUZZ_KEY = "fuzz-key-0123456789"
AUTH = {"Authorization": f"Bearer {FUZZ_KEY}"}


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    with api(
        tmp_path_factory.mktemp("fuzz"),
        max_iotds="60",
        fast_max_time_s="0.1",
        quality_time_limit_s="0.2",
        max_job_time_s="0.5",
        api_keys=f"fuzz={FUZZ_KEY}",
    ) as url:
        yield url


@schema.parametrize()
@settings(
    max_examples=40,
    deadline=None,  # per operation: 80 took 25 s each of the suite
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.filter_too_much,
        HealthCheck.function_scoped_fixture,
    ],
)
def test_every_schemathesis_check_passes(case, server):
    """All of schemathesis's checks: no server error, status codes, content types and
    bodies as the spec says, authentication enforced, schema-violating input refused, and
    so on. One is left out: that schema-valid input is accepted, since some 422s are rules
    JSON Schema cannot state (more hover points than IoTDs, a callback without a secret,
    the work limit)."""
    case.call_and_validate(
        base_url=server, timeout=60, headers=AUTH, excluded_checks=[positive_data_acceptance]
    )


def test_the_example_plan_is_what_the_service_gives_for_the_example_request():
    """The /docs example is not a stale hand-written one: the same plan (timings aside),
    as `plans.py` defines it across machines."""
    from plans import assert_same_plan

    from uavwpt.service.examples import PLAN_EXAMPLE, example_plan

    now = example_plan()
    for plan in (now, PLAN_EXAMPLE):
        plan["summary"].pop("timings_ms")
    assert_same_plan(now, PLAN_EXAMPLE, hint="run: python -m uavwpt.service.examples")


def test_the_spec_names_every_error_code_and_reason_code():
    import yaml

    from uavwpt.schema.reasons import REASONS, VIOLATIONS
    from uavwpt.service.problems import ERRORS

    schemas = yaml.safe_load(SPEC.read_text())["components"]["schemas"]
    assert set(schemas["Problem"]["properties"]["code"]["enum"]) == set(ERRORS)
    assert set(schemas["Unassigned"]["properties"]["code"]["enum"]) == set(REASONS)
    assert set(schemas["Violation"]["properties"]["kind"]["enum"]) == set(VIOLATIONS)
    codes = (SPEC.parent / "docs" / "codes.md").read_text()
    for code in (*ERRORS, *REASONS, *VIOLATIONS):
        assert f"`{code}`" in codes, f"docs/codes.md: no {code}"


def test_stateful_links_from_a_job_to_its_status_and_cancel(server):
    """Schemathesis's stateful phase: POST /v1/plan's 202 links to GET and DELETE
    /v1/jobs/{job_id}; every sequence of calls passes all checks."""
    base = schema.as_state_machine()
    assert any("getJob" in name for name in dir(base))  # the link is in the spec

    class Workflow(base):
        def get_call_kwargs(self, case):
            return {"base_url": server, "timeout": 60, "headers": AUTH}

        def validate_response(self, response, case, additional_checks=None, **kwargs):
            # and use_after_free: DELETE cancels a job, which stays readable as cancelled
            case.validate_response(
                response,
                additional_checks=additional_checks,
                excluded_checks=[positive_data_acceptance, use_after_free],
                transport_kwargs=kwargs or None,
                recorder=self.recorder,
            )

    # the bundles hold what the server answered, and a job's answers change as it runs: a
    # replayed sequence can find a bundle empty that was not (hypothesis then calls the
    # data generation flaky); such a run is run again, a failed check fails at once
    for attempt in range(3):
        try:
            Workflow.run(
                settings=settings(
                    max_examples=15,
                    stateful_step_count=5,
                    deadline=None,
                    suppress_health_check=list(HealthCheck),
                    database=None,
                )
            )
            break
        except FlakyStrategyDefinition:
            if attempt == 2:
                raise
