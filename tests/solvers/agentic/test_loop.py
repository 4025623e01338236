"""Quality mode: MCP tools over real sessions, the moves, the LLM back end's failure paths,
and the loop's guarantees."""

import asyncio
import json
import os
import sys

import httpx
import numpy as np
import pytest
from mcp import Client, StdioServerParameters

from uavwpt.solvers.agentic.agents import diagnose
from uavwpt.solvers.agentic.backends import OfflineBackend, OpenAIBackend, OpenAISettings
from uavwpt.solvers.agentic.loop import CONFIGS, AgenticConfig, solve_agentic
from uavwpt.solvers.agentic.models import Instance, Reflection, Suggestion
from uavwpt.solvers.agentic.moves import apply
from uavwpt.solvers.agentic.tools import build_server, evaluate_routes
from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.problem import RoutingProblem

FJ = 7.5


def problem(n=30, seed=0) -> RoutingProblem:
    rng = np.random.default_rng(seed)
    xy = np.vstack([[500.0, 500.0], rng.uniform(0, 1000, (n, 2))])
    return RoutingProblem(
        xy, np.r_[0.0, rng.uniform(0.5, 2.0, n)], np.r_[0.0, rng.uniform(20, 120, n)], 12.0, 5000.0
    )


def test_tools_over_an_in_memory_mcp_session():
    p = problem()
    inst = Instance.of(p, FJ)
    routes = solve_heuristic(p, time_limit_s=0.1, seed=0, max_iterations=20).routes

    async def main():
        async with Client(build_server()) as client:
            names = {t.name for t in (await client.list_tools()).tools}
            assert {
                "evaluate_plan",
                "improve_routes",
                "optimal_times",
                "cluster",
                "render_map",
                "reference_solver",
            } <= names
            ev = await client.call_tool(
                "evaluate_plan", {"instance": inst.model_dump(), "routes": routes}
            )
            assert ev.structured_content["feasible"] is True
            assert ev.structured_content["total_length_m"] == pytest.approx(
                sum(p.route_length(r) for r in routes)
            )
            broken = [routes[0] + routes[1][:1], *routes[1:]]
            ev = await client.call_tool(
                "evaluate_plan", {"instance": inst.model_dump(), "routes": broken}
            )
            assert ev.structured_content["duplicated"] == [routes[1][0]]
            times = await client.call_tool(
                "optimal_times", {"offsets_m": [[0, 0]], "data_mb": [0.432187]}
            )
            assert times.structured_content["energy_j"] == pytest.approx(498.0733, rel=1e-5)
            img = await client.call_tool(
                "render_map", {"instance": inst.model_dump(), "routes": routes}
            )
            assert img.content[0].type == "image" and img.content[0].mime_type == "image/png"
            bad = await client.call_tool("optimal_times", {"offsets_m": [], "data_mb": []})
            assert bad.is_error

    asyncio.run(main())


def test_the_mcp_command_over_stdio():
    # the MCP client passes a bare environment by default: give the server the suite's
    # kernel cache (NUMBA_CACHE_DIR, NUMBA_CPU_NAME), else it compiles them all first
    params = StdioServerParameters(
        command=sys.executable, args=["-m", "uavwpt.cli", "mcp"], env=dict(os.environ)
    )

    async def main():
        async with Client(params) as client:
            r = await client.call_tool(
                "cluster", {"iotds": [[0, 0], [1, 0], [100, 100], [101, 100]], "k": 2}
            )
            labels = r.structured_content["labels"]
            assert labels[0] == labels[1] != labels[2] == labels[3]

    asyncio.run(main())


def test_moves_apply_or_refuse():
    p = problem(8)
    routes = [[1, 2, 3, 4], [5, 6, 7, 8]]
    assert apply(p, routes, Suggestion(move="swap", node=1, other_node=5)) == [
        [5, 2, 3, 4],
        [1, 6, 7, 8],
    ]
    assert apply(p, routes, Suggestion(move="reverse", route=0, i=1, j=3)) == [
        [1, 4, 3, 2],
        [5, 6, 7, 8],
    ]
    assert apply(p, routes, Suggestion(move="split", route=1, i=1)) == [
        [1, 2, 3, 4],
        [5],
        [6, 7, 8],
    ]
    assert apply(p, routes, Suggestion(move="merge", route=0, other_route=1)) == [
        [1, 2, 3, 4, 5, 6, 7, 8]
    ]
    moved = apply(p, routes, Suggestion(move="relocate", node=4, other_route=1))
    assert sorted(moved[1]) == [4, 5, 6, 7, 8] and moved[0] == [1, 2, 3]
    for bad in (
        Suggestion(move="swap", node=1, other_node=99),
        Suggestion(move="reverse", route=7, i=0, j=1),
        Suggestion(move="relocate", node=3, other_route=-1),
        Suggestion(move="merge", route=0, other_route=0),
    ):
        assert apply(p, routes, bad) is None
    assert routes == [[1, 2, 3, 4], [5, 6, 7, 8]]  # never changed in place


def test_reflector_diagnoses_violations():
    p = problem(10)
    routes = [list(range(1, 11))]  # 10 hover points with ~12 MB on one UAV of 12 MB
    ev = evaluate_routes(Instance.of(p, FJ), routes)
    assert not ev.feasible
    r = diagnose(p, routes, ev)
    assert isinstance(r, Reflection)
    assert "route 0 breaks its battery or storage" in r.diagnosis
    assert Suggestion(move="split", route=0, why="over capacity") in r.suggestions
    fine = [list(range(1, 6)), list(range(6, 11))]
    calm = diagnose(p, fine, evaluate_routes(Instance.of(p, FJ), fine))
    assert not any(s.move == "split" for s in calm.suggestions)


def scripted(replies: list) -> httpx.MockTransport:
    """An OpenAI-compatible endpoint that answers from a script (a status or a body)."""
    queue = list(replies)

    def handler(request: httpx.Request) -> httpx.Response:
        item = queue.pop(0) if queue else 500
        if isinstance(item, int):
            return httpx.Response(item, json={"error": "scripted"})
        if isinstance(item, Exception):
            raise item
        return httpx.Response(
            200,
            json={
                "choices": [{"message": {"content": item}}],
                "usage": {"prompt_tokens": 10, "completion_tokens": 5},
            },
        )

    return httpx.MockTransport(handler)


OFFLINE = Reflection(diagnosis=["offline"], suggestions=[])


@pytest.mark.parametrize(
    "script, expect_offline",
    [
        (['{"diagnosis": ["ok"], "suggestions": []}'], False),
        (["not json at all"] * 2, True),
        (['{"diagnosis": "not a list"}', '{"diagnosis": ["fixed"], "suggestions": []}'], False),
        (['{"diagnosis": ["x"], "suggestions": [{"move": "teleport"}]}'] * 2, True),
        ([500, 500], True),
        ([httpx.ReadTimeout("scripted timeout")] * 2, True),
        (['{"diagnosis": ["trunc'] * 2, True),
    ],
)
def test_openai_backend_falls_back_on_every_failure(script, expect_offline):
    backend = OpenAIBackend(
        OpenAISettings(base_url="http://llm.invalid/v1", model="m"), transport=scripted(script)
    )
    out = backend.decide("Reflector", {"routes": []}, Reflection, OFFLINE)
    assert (out == OFFLINE) == expect_offline
    assert backend.usage.degraded == expect_offline
    assert backend.usage.transcript


VALID_REFLECTION = json.dumps({"diagnosis": ["from the model"], "suggestions": []})


def test_openai_backend_budget():
    backend = OpenAIBackend(
        OpenAISettings(base_url="http://llm.invalid/v1", model="m", max_calls=1),
        transport=scripted([VALID_REFLECTION, VALID_REFLECTION]),
    )
    first = backend.decide("Reflector", {}, Reflection, OFFLINE)
    assert first != OFFLINE and first.diagnosis == ["from the model"]  # the one call
    assert backend.decide("Reflector", {}, Reflection, OFFLINE) == OFFLINE
    assert any(t.get("fallback") == "call budget spent" for t in backend.usage.transcript)


@pytest.mark.parametrize("config", sorted(CONFIGS))
def test_every_configuration_returns_a_feasible_plan_no_worse_than_its_start(config):
    p = problem(30, seed=3)
    start = solve_heuristic(p, time_limit_s=0.05, seed=0, max_iterations=5).routes
    start_len = sum(p.route_length(r) for r in start)
    res = solve_agentic(
        p,
        FJ,
        AgenticConfig(config=config, rounds=3, time_limit_s=5, tool_time_s=0.1),
        OfflineBackend(),
        start,
    )
    assert evaluate_routes(Instance.of(p, FJ), res.routes).feasible
    assert res.length_m <= start_len + 1e-6
    assert sorted(i for r in res.routes for i in r) == list(range(1, 31))
    if CONFIGS[config]["critic"]:
        assert res.tool_calls.get("evaluate_plan", 0) > 0
    if CONFIGS[config]["local_search"]:
        assert res.tool_calls.get("improve_routes", 0) > 0


def test_a_broken_llm_still_ends_in_a_valid_plan():
    p = problem(25, seed=4)
    backend = OpenAIBackend(
        OpenAISettings(base_url="http://llm.invalid/v1", model="m"),
        transport=scripted(
            [
                "garbage",
                500,
                json.dumps({"candidates": [[{"move": "swap", "node": 1, "other_node": 999}]]}),
            ]
            * 20
        ),
    )
    res = solve_agentic(p, FJ, AgenticConfig(config="A5", rounds=3, time_limit_s=5), backend)
    assert evaluate_routes(Instance.of(p, FJ), res.routes).feasible
    assert res.backend == "openai" and res.degraded and res.llm_calls > 0
