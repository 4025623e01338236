"""The planning core as MCP tools (official `mcp` SDK 2.x), with pydantic inputs and
outputs so results are structured. `uavwpt mcp` serves them over stdio or streamable HTTP;
the Critic calls them through an in-memory MCP client session."""

from __future__ import annotations

import io
from collections import Counter
from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from mcp.server import MCPServer
from mcp.server.mcpserver.tools import Tool
from mcp.server.mcpserver.utilities.types import Image

from ...schema.params import DEFAULT_PARAMS
from ...units import j_to_wh, wh_to_j
from ..allocation import allocate
from ..channel import expected_gain, mb_to_bits
from ..clustering import ls_fcm
from ..costs import energy_of_metres
from ..evaluate import fleet_violations, route_energy_j, route_violations
from ..routing.heuristic import HeuristicParams, solve_heuristic
from ..routing.problem import RoutingProblem
from .models import ClusterOut, Evaluation, HoverTimes, Instance, RouteFigures, RoutesOut

# improve_routes: one run from the routes given (restarts on request, also from a depot
# off its hover points' centre, as a region's is)
LOCAL = HeuristicParams(restarts=0, small_restarts=0, off_centre_from=None)


def crossings(problem: RoutingProblem, routes: list[list[int]]) -> int:
    """Pairs of route segments that cross (segments sharing a node do not count)."""
    segs = [(a, b) for r in routes for a, b in zip([0, *r], [*r, 0], strict=True)]
    if len(segs) < 2:
        return 0
    s = np.array(segs)
    p, q = problem.xy[s[:, 0]], problem.xy[s[:, 1]]

    def orient(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
        return np.sign(
            (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1])
            - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])
        )

    i, j = np.triu_indices(len(segs), k=1)
    share = (
        (s[i, 0] == s[j, 0]) | (s[i, 0] == s[j, 1]) | (s[i, 1] == s[j, 0]) | (s[i, 1] == s[j, 1])
    )
    o1 = orient(p[i], q[i], p[j])
    o2 = orient(p[i], q[i], q[j])
    o3 = orient(p[j], q[j], p[i])
    o4 = orient(p[j], q[j], q[i])
    cross = (o1 * o2 < 0) & (o3 * o4 < 0) & ~share
    return int(cross.sum())


def evaluate_routes(instance: Instance, routes: list[list[int]]) -> Evaluation:
    problem = instance.problem()
    k = problem.n_hovers
    seen = Counter(i for r in routes for i in r)
    uncovered = [i for i in range(1, k + 1) if seen[i] == 0]
    duplicated = sorted(i for i, c in seen.items() if c > 1)
    bad = sorted(i for i in seen if not 1 <= i <= k)
    violations = [f"hover point {i} not visited" for i in uncovered]
    violations += [f"hover point {i} visited {seen[i]} times" for i in duplicated]
    violations += [f"unknown hover point {i}" for i in bad]
    figures = []
    battery_j = wh_to_j(instance.battery_wh)
    found = []
    for r, route in enumerate(routes):
        route = [i for i in route if 1 <= i <= k]
        length = problem.route_length(route) if route else 0.0
        idx = np.asarray(route, dtype=np.int64)
        hover_j = float(energy_of_metres(problem.hover_m[idx].sum(), instance.flight_j_per_m))
        energy = route_energy_j(length, instance.flight_j_per_m, hover_j)
        data = float(problem.demand[idx].sum())
        figures.append(
            RouteFigures(
                length_m=length,
                energy_wh=j_to_wh(energy),
                data_mb=data,
                battery_used=energy / battery_j,
                storage_used=data / instance.storage_mb,
            )
        )
        found += route_violations(f"route {r}", energy, data, battery_j, instance.storage_mb)
    found += fleet_violations(sum(1 for r in routes if r), instance.max_uavs)
    violations += [f"{v.kind}: {v.subject} {v.detail}" for v in found]
    return Evaluation(
        feasible=not violations,
        total_length_m=sum(f.length_m for f in figures),
        total_energy_wh=sum(f.energy_wh for f in figures),
        routes=figures,
        uncovered=uncovered,
        duplicated=duplicated,
        violations=violations,
        crossings=crossings(problem, [[i for i in r if 1 <= i <= k] for r in routes]),
    )


def improved_routes(
    instance: Instance, routes: list[list[int]], time_limit_s: float, seed: int, restarts: int
) -> RoutesOut:
    """The MCP tool improve_routes: the heuristic from `routes` (time limit capped at 60 s,
    restarts at 8), and `routes` back when it found nothing better than a feasible input."""
    problem = instance.problem()
    runs = max(0, min(restarts, 8))
    params = replace(LOCAL, restarts=runs, small_restarts=runs)
    res = solve_heuristic(
        problem,
        time_limit_s=max(0.0, min(time_limit_s, 60.0)),
        seed=seed,
        initial=routes,
        params=params,
    )
    out = res.routes
    before = evaluate_routes(instance, routes)
    after = evaluate_routes(instance, out)
    if before.feasible and (not after.feasible or after.total_length_m > before.total_length_m):
        out, after = routes, before
    return RoutesOut(routes=out, total_length_m=after.total_length_m, feasible=after.feasible)


CORE_INSTRUCTIONS = (
    "Tools of the uavwpt planning core: evaluate a plan, improve routes by local search, "
    "P1 times, LS-FCM clustering, a map rendering and a reference solver."
)


def build_server(tools: Sequence[Tool] = (), instructions: str = CORE_INSTRUCTIONS) -> MCPServer:
    """The planning core's tools, after `tools` (built elsewhere: the API's operations)."""
    server = MCPServer("uavwpt", version="0.1.0", instructions=instructions, tools=list(tools))

    @server.tool()
    def evaluate_plan(instance: Instance, routes: list[list[int]]) -> Evaluation:
        """Every route's length, energy, data and battery use; every violated constraint;
        uncovered and duplicated hover points; segment crossings."""
        return evaluate_routes(instance, routes)

    @server.tool()
    def improve_routes(
        instance: Instance,
        routes: list[list[int]],
        time_limit_s: float = 0.5,
        seed: int = 0,
        inter_route: bool = True,
        restarts: int = 0,
    ) -> RoutesOut:
        """Local search from the given routes: 2-opt and Or-opt inside routes, relocate,
        swap and 2-opt* between them (inter_route), in an iterated search until it
        converges or the time limit; `restarts` further runs from sweep partitions. Never
        returns worse than a feasible input."""
        return improved_routes(instance, routes, time_limit_s, seed, restarts)

    @server.tool()
    def optimal_times(offsets_m: list[tuple[float, float]], data_mb: list[float]) -> HoverTimes:
        """P1 for one hover point: IoTDs at these horizontal offsets with these data; the
        optimal charge time, each collect time and the hover energy (default UAV)."""
        if len(offsets_m) != len(data_mb) or not offsets_m:
            raise ValueError("give one offset per data size, at least one")
        off = np.asarray(offsets_m, dtype=float)
        gain = expected_gain(np.hypot(off[:, 0], off[:, 1]), DEFAULT_PARAMS)
        a = allocate(
            gain, mb_to_bits(np.asarray(data_mb)), np.zeros(len(gain), int), 1, DEFAULT_PARAMS
        )
        return HoverTimes(
            charge_s=float(a.charge_s[0]),
            collect_s=a.collect_s.tolist(),
            energy_j=float(a.hover_energy_j[0]),
        )

    @server.tool()
    def cluster(iotds: list[tuple[float, float]], k: int, seed: int = 0) -> ClusterOut:
        """LS-FCM: k hover points for IoTDs at these positions, and each IoTD's hover point."""
        res = ls_fcm(np.asarray(iotds, dtype=float), k, DEFAULT_PARAMS, seed=seed)
        return ClusterOut(
            hover_points=[tuple(c) for c in res.centres.tolist()], labels=res.labels.tolist()
        )

    @server.tool()
    def render_map(instance: Instance, routes: list[list[int]]) -> Image:
        """The hover points and routes as a PNG (for multimodal models)."""
        return Image(data=render_png(instance, routes), format="png")

    @server.tool()
    def reference_solver(instance: Instance, time_limit_s: float = 5.0) -> RoutesOut:
        """PyVRP (hybrid genetic search) on the instance; needs the bench extra."""
        from ..routing.reference import pyvrp_routes

        problem = instance.problem()
        routes = pyvrp_routes(problem, max(0.1, min(time_limit_s, 120.0)), 0)
        ev = evaluate_routes(instance, routes)
        return RoutesOut(routes=routes, total_length_m=ev.total_length_m, feasible=ev.feasible)

    return server


def render_png(instance: Instance, routes: list[list[int]]) -> bytes:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    problem = instance.problem()
    fig, ax = plt.subplots(figsize=(5, 5))
    ax.scatter(problem.xy[1:, 0], problem.xy[1:, 1], s=10, c="k")
    for i in range(1, problem.n_hovers + 1):
        ax.annotate(str(i), problem.xy[i], fontsize=6)
    for r, route in enumerate(routes):
        pts = problem.xy[[0, *route, 0]]
        ax.plot(pts[:, 0], pts[:, 1], "-", lw=1, label=f"route {r}")
    ax.scatter(problem.xy[0, 0], problem.xy[0, 1], s=60, c="red", marker="s")
    ax.set_aspect("equal")
    ax.legend(fontsize=6)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=80)
    plt.close(fig)
    return buf.getvalue()
