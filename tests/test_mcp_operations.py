"""`uavwpt mcp` over stdio, through the official MCP client: the API's operations (plan,
replan, mission, evaluate) beside the planning core's tools, their inputs the API's
request bodies and their outputs its response bodies, the same as the API's own answers;
bad input is a tool error naming the field."""

import asyncio
import copy
import json
import os
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml
from fastapi.testclient import TestClient
from mcp import Client, StdioServerParameters
from mcp.client.stdio import stdio_client

from uavwpt.mcp_server import EvaluateRequest
from uavwpt.schema.plan import Plan
from uavwpt.schema.request import LayoutRequest
from uavwpt.service.app import create_app
from uavwpt.service.routes.missions import MissionRequest
from uavwpt.service.settings import Settings

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "docs" / "examples"
OPERATIONS = ("plan", "replan", "mission", "evaluate")
CRITIC = (
    "evaluate_plan",
    "improve_routes",
    "optimal_times",
    "cluster",
    "render_map",
    "reference_solver",
)


def geo_body() -> dict[str, Any]:
    """24 IoTDs in lat/lon (a plan with lat/lon: missions can be made of it)."""
    iotds = [
        {
            "id": f"s{i}",
            "lat": 60.0 + 0.0008 * (i % 6),
            "lon": 10.0 + 0.0016 * (i // 6),
            "data_mb": 4.0,
        }
        for i in range(24)
    ]
    return {
        "depot": {"lat": 60.0025, "lon": 10.004},
        "iotds": iotds,
        "mode": "fast",
        "time_limit_s": 1.0,  # the search converges well before it, on a busy machine too
        "seed": 3,
    }


def replan_body() -> dict[str, Any]:
    """docs/replan.md's example: route 1 lost, IoTD 5 gone, 60 and 61 new."""
    body = json.loads((EXAMPLES / "replan-layout-now.json").read_text())
    body["previous_plan"] = json.loads((EXAMPLES / "replan-plan.json").read_text())
    body["fleet_state"] = json.loads((EXAMPLES / "replan-state.json").read_text())
    return body


def bad_body() -> dict[str, Any]:
    body = geo_body()
    body["iotds"][3]["data_mb"] = -1.0
    return body


async def session(log: Path) -> dict[str, Any]:
    """Every call the tests check, on one `uavwpt mcp` process."""
    # the MCP client passes a bare environment by default: give the server this one (the
    # suite's kernel cache, NUMBA_CACHE_DIR and NUMBA_CPU_NAME, and any UAVWPT_ setting)
    params = StdioServerParameters(
        command=sys.executable, args=["-m", "uavwpt.cli", "mcp"], env=dict(os.environ)
    )
    out: dict[str, Any] = {}
    with log.open("w") as errlog:  # the server's log (stderr: stdout is the transport)
        async with Client(stdio_client(params, errlog=errlog)) as client:
            out["tools"] = {t.name: t for t in (await client.list_tools()).tools}
            plan = await client.call_tool("plan", geo_body())
            out["plan"] = plan
            first = plan.structured_content["routes"][0]["uav"]
            for fmt in ("wpl", "qgc"):
                body = {"plan": plan.structured_content, "uav": first, "format": fmt}
                out[f"mission_{fmt}"] = await client.call_tool("mission", body)
            out["mission_no_route"] = await client.call_tool(
                "mission", {"plan": plan.structured_content, "uav": 99}
            )
            out["evaluate"] = await client.call_tool(
                "evaluate", {"layout": geo_body(), "plan": plan.structured_content}
            )
            short = copy.deepcopy(plan.structured_content)
            short["routes"][0]["hover_point_ids"].pop()
            out["evaluate_short"] = await client.call_tool(
                "evaluate", {"layout": geo_body(), "plan": short}
            )
            out["replan"] = await client.call_tool("replan", replan_body())
            out["evaluate_replan"] = await client.call_tool(
                "evaluate", {"layout": replan_body(), "plan": out["replan"].structured_content}
            )
            out["replan_of_nothing"] = await client.call_tool("replan", geo_body())
            out["bad_plan"] = await client.call_tool("plan", bad_body())
            out["quality"] = await client.call_tool("plan", {**geo_body(), "mode": "quality"})
            out["bad_mission"] = await client.call_tool(
                "mission", {"plan": plan.structured_content, "uav": "0"}
            )
    return out


@pytest.fixture(scope="module")
def mcp(tmp_path_factory) -> dict[str, Any]:
    return asyncio.run(session(tmp_path_factory.mktemp("mcp") / "server.log"))


@pytest.fixture(scope="module")
def api():
    app = create_app(Settings(redis_url=None, api_keys=None, api_keys_file=None))
    with TestClient(app) as c:
        yield c


def routes_and_energy(plan: dict[str, Any]) -> list[Any]:
    """What a plan is to the bit: each route's hover points, length and energy, and the
    hover points' times."""
    return [
        [(r["uav"], r["hover_point_ids"], r["length_m"], r["energy_j"]) for r in plan["routes"]],
        [(h["id"], h["x"], h["y"], h["charge_s"], h["energy_j"]) for h in plan["hover_points"]],
        plan["summary"]["total_energy_wh"],
    ]


def text(result: Any) -> str:
    return " ".join(c.text for c in result.content)


def test_the_server_lists_the_operations_and_the_critics_tools(mcp):
    assert set(OPERATIONS) | set(CRITIC) <= set(mcp["tools"])


def test_each_operations_input_is_the_apis_body_and_its_output_the_apis_answer(mcp):
    tools = mcp["tools"]
    assert tools["plan"].input_schema == LayoutRequest.model_json_schema()
    replan = tools["replan"].input_schema
    assert "previous_plan" in replan["required"]
    assert replan["properties"] == LayoutRequest.model_json_schema()["properties"]
    assert tools["mission"].input_schema == MissionRequest.model_json_schema()
    assert tools["evaluate"].input_schema == EvaluateRequest.model_json_schema()
    assert (
        tools["plan"].output_schema["properties"].keys()
        == Plan.model_json_schema()["properties"].keys()
    )
    # the same body as the OpenAPI document's
    openapi = yaml.safe_load((ROOT / "openapi.yaml").read_text())["components"]["schemas"]
    assert set(tools["plan"].input_schema["properties"]) == set(
        openapi["LayoutRequest"]["properties"]
    )
    assert set(tools["mission"].input_schema["properties"]) == set(
        openapi["MissionRequest"]["properties"]
    )


def test_plan_is_the_apis_fast_plan(mcp, api):
    result = mcp["plan"]
    assert not result.is_error, text(result)
    plan = Plan.model_validate(result.structured_content)
    assert plan.routes and plan.summary.solver.mode == "fast"
    assert plan.summary.solver.stopped_by == "converged"  # not the clock: the same plan
    assert {a.iotd_id for a in plan.allocations} == {d["id"] for d in geo_body()["iotds"]}
    r = api.post("/v1/plan", json=geo_body())
    assert r.status_code == 200, r.text
    assert routes_and_energy(result.structured_content) == routes_and_energy(r.json())


def test_mission_is_the_apis_file(mcp, api):
    plan = mcp["plan"].structured_content
    first = plan["routes"][0]["uav"]
    for fmt, media in (("wpl", "text/plain"), ("qgc", "application/json")):
        result = mcp[f"mission_{fmt}"]
        assert not result.is_error, text(result)
        got = result.structured_content
        r = api.post("/v1/missions", json={"plan": plan, "uav": first, "format": fmt})
        assert r.status_code == 200, r.text
        assert got["media_type"] == media
        assert got["content"] == r.text
        assert r.headers["content-disposition"].endswith(f"filename={got['file_name']}")
    assert mcp["mission_wpl"].structured_content["content"].startswith("QGC WPL 110\n")


def test_evaluate_recounts_a_given_plan(mcp):
    result = mcp["evaluate"]
    assert not result.is_error, text(result)
    check = result.structured_content
    plan = mcp["plan"].structured_content
    assert check["feasible"] and check["problems"] == []
    assert check["total_length_m"] == pytest.approx(plan["summary"]["total_length_m"], rel=1e-9)
    assert check["total_energy_wh"] == pytest.approx(plan["summary"]["total_energy_wh"], rel=1e-9)
    short = mcp["evaluate_short"].structured_content
    assert not short["feasible"]
    assert any("visited 0 times" in p for p in short["problems"])


def test_replan_is_the_apis_replan(mcp, api):
    result = mcp["replan"]
    assert not result.is_error, text(result)
    plan = result.structured_content
    assert plan["summary"]["solver"]["method"] == "replan"
    assert [x["route"] for x in plan["changes"]["lost"]] == [1]
    r = api.post("/v1/plan", json=replan_body())
    assert r.status_code == 200, r.text
    assert routes_and_energy(plan) == routes_and_energy(r.json())
    assert plan["changes"] == r.json()["changes"]
    check = mcp["evaluate_replan"].structured_content
    assert check["feasible"], check["problems"]


def test_bad_input_is_a_tool_error_naming_the_field(mcp, api):
    bad = mcp["bad_plan"]
    assert bad.is_error and "iotds.3.data_mb" in text(bad)
    r = api.post("/v1/plan", json=bad_body())
    assert r.status_code == 422
    assert [e["loc"] for e in r.json()["errors"]] == ["iotds.3.data_mb"]
    assert mcp["quality"].is_error and "mode:" in text(mcp["quality"])
    assert mcp["replan_of_nothing"].is_error and "previous_plan:" in text(mcp["replan_of_nothing"])
    assert mcp["mission_no_route"].is_error and "unknown_route: uav:" in text(
        mcp["mission_no_route"]
    )
    # strict as POST /v1/missions: a number sent as a string is an error
    assert mcp["bad_mission"].is_error and "uav:" in text(mcp["bad_mission"])
