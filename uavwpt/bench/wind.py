"""`uavwpt bench wind`: plans in wind (docs/wind.md) against PyVRP on the same directed legs.

- quality: the paper's K=100 layout and a battery-bound one (`battery_instance`'s corner
  depot with the 9.4 Wh pack) in winds of 0, 3, 6 and 9 m/s from the north, east, south
  and west, with the constant and the rotary-wing power model: our heuristic and PyVRP
  route the same directed problem (`stages_before_routing`, over the hover points one UAV
  can serve alone), each plan's energy counted by the cost model;
- the still-air plan flown in each wind (`pipeline.flown_in`) against the plan made in it:
  routes over their battery and the energy of each;
- speed: a K=100 fast plan from 500 IoTDs in still air, in a constant wind and in a field
  of 100 points (the median over repeats of the whole plan), and `leg_matrix` over 1000
  points in a 100-point field with the rotary-wing model.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import multiprocessing
import os
import statistics
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..schema.request import HoverPointSpec, LayoutRequest, parse_layout
from ..solvers.airspace.legs import Legs
from ..solvers.generate import generate_layout
from ..solvers.pipeline import flown_in, plan_layout, solve, stages_before_routing
from ..solvers.prepare import prepare
from ..solvers.routing.heuristic import solve_heuristic
from ..solvers.routing.problem import RoutingProblem
from ..solvers.routing.reference import SCALE, pyvrp_routes
from ..solvers.threads import pool_threads
from ..solvers.warmup import warm_up
from ..solvers.wind import ConstantWind, RotaryWingPower, WindField, leg_matrix
from ..solvers.wind.layout_air import flight_metres
from ..units import j_to_wh
from .machine import machine
from .report import publish
from .routing import battery_instance

MODELS = ("constant", "rotary_wing")
SPEEDS_MPS = (3.0, 6.0, 9.0)
FROM_DEGS = (0.0, 90.0, 180.0, 270.0)
BATTERY_LAYOUT = "corner depot"  # battery_instance's: K=100, depot at (0, 0), 9.4 Wh pack
SPEED_WIND = {"speed_mps": 6.0, "from_deg": 270.0}  # the fast plan's constant wind
FIELD_SD_MPS = 3.0  # the fast plan's field: each point's u and v normal about 0
MATRIX_SD_MPS = 4.0  # leg_matrix's field (as docs/wind.md measures it)
REFERENCE_S = 60.0  # PyVRP's default time a case (the CLI's --reference-time for this bench)

# (speed m/s, from degrees); speed 0 is still air
WindCase = tuple[float, float]


@dataclass(frozen=True)
class WindBench:
    """What one run of the bench covers."""

    layouts: dict[str, LayoutRequest]
    winds: list[WindCase]
    models: Sequence[str] = MODELS
    heuristic_s: float = 10.0
    reference_s: float = REFERENCE_S
    repeats: int = 5
    speed_request: LayoutRequest | None = None  # the fast plan's layout; None: no speed rows
    matrix_points: int = 1000
    seed: int = 1
    reference_jobs: int = 1  # PyVRP runs at a time (each on one core), before ours
    reference_cache: Path | None = None  # PyVRP's routes by case, JSON; None: none kept


def paper_request(k: int = 100, seed: int = 1) -> LayoutRequest:
    """The paper's layout: 5K IoTDs round K centres, K hover points."""
    return generate_layout(5 * k, k, seed=seed).model_copy(
        update={"hover_points": HoverPointSpec(count=k)}
    )


def every_wind(
    speeds: Sequence[float] = SPEEDS_MPS, from_degs: Sequence[float] = FROM_DEGS
) -> list[WindCase]:
    """Still air once, then each speed from each direction."""
    return [(0.0, 0.0), *((s, d) for s in speeds for d in from_degs)]


def wind_spec(case: WindCase) -> dict | None:
    speed, from_deg = case
    return None if speed == 0.0 else {"speed_mps": speed, "from_deg": from_deg}


def in_wind(req: LayoutRequest, model: str, wind: dict | None) -> LayoutRequest:
    """The request with every UAV on `model` (constant | rotary_wing) and in `wind`."""
    body = req.model_dump(exclude_none=True)
    body["uav"] = {**body["uav"], "power_model": {"kind": model}}
    if wind is not None:
        body["wind"] = wind
    return LayoutRequest.model_validate(body)


def _energy_j(
    problem: RoutingProblem, idx: np.ndarray, routes: list[list[int]]
) -> tuple[float, float, bool]:
    """Routes over the sub-problem of nodes idx, counted in the whole problem: their
    energy (J), their legs' energy (J) and whether each fits and every node is served once."""
    full = [[int(idx[i]) for i in r] for r in routes]
    costs = problem.costs
    energy = sum(costs.route_energy_j(r) for r in full)
    legs = sum(costs.route_length(r) for r in full) * problem.types[0].flight_j_per_m
    served = sorted(h for r in full for h in r) == sorted(int(i) for i in idx[1:])
    return energy, legs, served and all(problem.route_fits(r) for r in full)


def case_problem(
    req: LayoutRequest, model: str, wind: WindCase
) -> tuple[RoutingProblem, np.ndarray, RoutingProblem, RoutingProblem]:
    """A case's routing problem on the directed legs of its wind, the nodes one UAV can
    serve alone (idx, the depot first), the problem over those nodes that our search
    routes (routing's legs: in a constant wind with the constant model their mean both
    ways, on which every route costs the same, see `layout_air.flight_metres`) and the
    same nodes on the directed legs, which PyVRP routes."""
    layout = prepare(in_wind(req, model, wind_spec(wind)))
    hp, _, routed = stages_before_routing(layout)
    problem = routed
    if layout.air is not None:
        k = hp.xy.shape[0]
        points = Legs(np.vstack([hp.xy, layout.depots_xy]), None)
        directed = flight_metres(layout.air, [layout.params.uav], points)[0]
        order = np.r_[k + layout.fleet[0].depot, np.arange(k)]
        problem = dataclasses.replace(routed, dist=directed[np.ix_(order, order)])
    idx = np.r_[0, np.flatnonzero(problem.alone_fits()[1:]) + 1]
    return problem, idx, routed.sub(idx, routed.max_routes), problem.sub(idx, problem.max_routes)


def plan_energy_wh(problem: RoutingProblem, idx: np.ndarray, routes: list[list[int]]) -> float:
    """The energy (Wh) of routes over the nodes idx of problem, counted in problem."""
    return j_to_wh(_energy_j(problem, idx, routes)[0])


def problem_digest(problem: RoutingProblem) -> str:
    """What PyVRP is given of a problem (its legs as PyVRP takes them, demands, hover
    energies, caps), hashed: a cached reference stands only for the problem it solved."""
    h = hashlib.sha256()
    h.update(np.ceil(problem.dist * SCALE).astype(np.int64).tobytes())
    h.update(np.ceil(problem.demand * 1e6).astype(np.int64).tobytes())
    h.update(np.ceil(problem.hover_m * SCALE).astype(np.int64).tobytes())
    h.update(np.array([problem.cap_data, problem.cap_len, problem.max_routes or 0]).tobytes())
    return h.hexdigest()[:16]


def case_key(name: str, model: str, wind: WindCase, reference_s: float) -> str:
    return f"{name} | {model} | {wind[0]:g} from {wind[1]:g} | {reference_s:g} s"


def _reference(
    name: str, req: LayoutRequest, model: str, wind: WindCase, reference_s: float
) -> tuple[str, dict]:
    """PyVRP on one case's directed problem (run in a worker process)."""
    _, _, _, directed = case_problem(req, model, wind)
    t = time.perf_counter()
    routes = pyvrp_routes(directed, reference_s, 0)
    entry = {
        "digest": problem_digest(directed),
        "routes": routes,
        "seconds": time.perf_counter() - t,
        "machine": machine(),
    }
    return case_key(name, model, wind, reference_s), entry


def load_references(cfg: WindBench) -> dict[str, dict]:
    if cfg.reference_cache is None or not cfg.reference_cache.exists():
        return {}
    return json.loads(cfg.reference_cache.read_text())


def compute_references(cfg: WindBench, echo: bool = True) -> tuple[dict[str, dict], set[str]]:
    """PyVRP's routes for every case the cache lacks, cfg.reference_jobs at a time (in
    spawned processes: PyVRP is single-threaded), the cache rewritten after each; and the
    keys of those this run solved."""
    cache = load_references(cfg)
    todo = [
        (name, req, model, wind, cfg.reference_s)
        for name, req in cfg.layouts.items()
        for model in cfg.models
        for wind in cfg.winds
        if case_key(name, model, wind, cfg.reference_s) not in cache
    ]
    if not todo:
        return cache, set()
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max(1, cfg.reference_jobs), mp_context=ctx) as pool:
        for key, entry in pool.map(_reference, *zip(*todo, strict=True)):
            cache[key] = entry
            if echo:
                print(f"PyVRP {key}: {len(entry['routes'])} routes", flush=True)
            if cfg.reference_cache is not None:
                cfg.reference_cache.write_text(json.dumps(cache, indent=0, sort_keys=True))
    return cache, {case_key(name, model, wind, secs) for name, _, model, wind, secs in todo}


def quality_row(
    name: str,
    req: LayoutRequest,
    model: str,
    wind: WindCase,
    cfg: WindBench,
    references: dict[str, dict] | None = None,
    solved_now: frozenset[str] | set[str] = frozenset(),
) -> dict:
    """Our heuristic and PyVRP on the same directed problem in one wind (PyVRP's routes
    from `references` when it holds this very problem's)."""
    problem, idx, sub, directed = case_problem(req, model, wind)
    t = time.perf_counter()
    ours = solve_heuristic(sub, time_limit_s=cfg.heuristic_s, seed=0)
    ours_s = time.perf_counter() - t
    key = case_key(name, model, wind, cfg.reference_s)
    cached = (references or {}).get(key)
    if cached is not None and cached["digest"] == problem_digest(directed):
        ref, fresh = [list(r) for r in cached["routes"]], False
    else:
        ref, fresh = pyvrp_routes(directed, cfg.reference_s, 0), True
    e_ours, f_ours, ok_ours = _energy_j(problem, idx, ours.routes)
    e_ref, f_ref, ok_ref = _energy_j(problem, idx, ref)
    return {
        "part": "quality",
        "layout": name,
        "model": model,
        "wind_mps": wind[0],
        "from_deg": wind[1],
        "hover_points": problem.n_hovers,
        "routable": int(idx.size - 1),
        "directed": sub.directed,
        "heuristic_wh": j_to_wh(e_ours),
        "pyvrp_wh": j_to_wh(e_ref),
        "gap": e_ours / e_ref - 1,
        "flight_gap": f_ours / f_ref - 1,
        "heuristic_s": ours_s,
        "stopped_by": ours.stopped_by,
        "routes": len(ours.routes),
        "pyvrp_routes": len(ref),
        "fit": ok_ours and ok_ref,
        "reference": "run" if fresh or key in solved_now else "cache",
    }


def flown_rows(name: str, req: LayoutRequest, model: str, winds: list[WindCase]) -> list[dict]:
    """The still-air plan (this model) flown in each wind, beside the plan made in it."""
    still = solve(prepare(in_wind(req, model, None)))
    rows = []
    for wind in winds:
        if wind[0] == 0.0:
            continue
        windy = prepare(in_wind(req, model, wind_spec(wind)))
        planned = solve(windy)
        flown = flown_in(windy, still)
        uav = windy.params.uav
        limit = uav.usable_j / uav.battery_j * (1 + 1e-9)
        rows.append(
            {
                "part": "flown",
                "layout": name,
                "model": model,
                "wind_mps": wind[0],
                "from_deg": wind[1],
                "still_routes": len(still.routes),
                "still_over": int((flown.battery_used > limit).sum()),
                "still_worst": float(flown.battery_used.max()),
                "still_wh": j_to_wh(flown.total.total),
                "still_feasible": flown.feasible,
                "wind_routes": len(planned.routes),
                "wind_over": int((planned.evaluation.battery_used > limit).sum()),
                "wind_worst": float(planned.evaluation.battery_used.max()),
                "wind_wh": j_to_wh(planned.evaluation.total.total),
                "wind_unassigned": len(planned.unassigned),
                "wind_feasible": planned.evaluation.feasible,
            }
        )
    return rows


def field_points(seed: int, n: int, lo: float, hi: float, sd_mps: float) -> list[dict]:
    """n wind points uniform in [lo, hi]^2, each u and v normal about 0 with sd_mps."""
    rng = np.random.default_rng(seed)
    xy = rng.uniform(lo, hi, (n, 2))
    uv = rng.normal(0.0, sd_mps, (n, 2))
    return [
        {"x": float(x), "y": float(y), "u_mps": float(u), "v_mps": float(v)}
        for (x, y), (u, v) in zip(xy.tolist(), uv.tolist(), strict=True)
    ]


def speed_bodies(req: LayoutRequest, seed: int) -> dict[str, dict]:
    """The fast plan's requests: still air, a constant wind, a 100-point field over the
    layout; each with the constant and the rotary-wing model."""
    xy = np.array([[d.x, d.y] for d in req.iotds])
    lo, hi = float(xy.min()), float(xy.max())
    winds: dict[str, dict | None] = {
        "still air": None,
        "constant wind": SPEED_WIND,
        "field of 100 points": {"points": field_points(seed, 100, lo, hi, FIELD_SD_MPS)},
    }
    return {
        f"{model}, {name}": in_wind(req, model, wind).model_dump(mode="json", exclude_none=True)
        for model in MODELS
        for name, wind in winds.items()
    }


def _timed_plan(body: dict) -> tuple[float, Any]:
    t = time.perf_counter()
    plan = plan_layout(parse_layout(body), method="heuristic")
    return time.perf_counter() - t, plan


def speed_rows(req: LayoutRequest, repeats: int, seed: int) -> list[dict]:
    """Each fast plan's first time, then the median of `repeats` (the requests in turn)."""
    bodies = speed_bodies(req, seed)
    first = {name: _timed_plan(body)[0] for name, body in bodies.items()}
    times: dict[str, list[float]] = {name: [] for name in bodies}
    plans: dict[str, Any] = {}
    for _ in range(repeats):
        for name, body in bodies.items():
            dt, plans[name] = _timed_plan(body)
            times[name].append(dt)
    rows = []
    for name in bodies:
        plan = plans[name]
        still = name.split(",")[0] + ", still air"
        rows.append(
            {
                "part": "speed",
                "case": name,
                "median_ms": 1e3 * statistics.median(times[name]),
                "added_ms": 1e3
                * (statistics.median(times[name]) - statistics.median(times[still])),
                "first_ms": 1e3 * first[name],
                "route_ms": plan.summary.timings_ms.get("route", 0.0),
                "stopped_by": plan.summary.solver.stopped_by,
                "routes": len(plan.routes),
                "energy_wh": plan.summary.total_energy_wh,
                "feasible": plan.summary.feasible,
            }
        )
    return rows


def matrix_rows(n: int, repeats: int, seed: int) -> list[dict]:
    """leg_matrix over n points uniform in 1000 x 1000 m, rotary-wing model, in a
    constant wind and in a field of 100 points (uniform in -100..1100 m): wall and CPU
    time, the best and the median of `repeats` calls."""
    rng = np.random.default_rng(seed)
    pts = rng.uniform(0.0, 1000.0, (n, 2))
    spec = field_points(seed + 1, 100, -100.0, 1100.0, MATRIX_SD_MPS)
    t = time.perf_counter()
    wind_field = WindField(
        np.array([[p["x"], p["y"]] for p in spec]),
        np.array([[p["u_mps"], p["v_mps"]] for p in spec]),
    )
    build_s = time.perf_counter() - t
    rows = []
    for name, wind in (
        ("constant wind", ConstantWind.blowing_from(6.0, 270.0)),
        ("field of 100 points", wind_field),
    ):
        wall, cpu = [], []
        for _ in range(repeats):
            t, c = time.perf_counter(), time.process_time()
            leg_matrix(pts, wind, RotaryWingPower())
            wall.append(time.perf_counter() - t)
            cpu.append(time.process_time() - c)
        rows.append(
            {
                "part": "matrix",
                "case": name,
                "points": n,
                "threads": pool_threads(),
                "field_build_s": build_s if wind is wind_field else 0.0,
                "best_s": min(wall),
                "median_s": statistics.median(wall),
                "cpu_best_s": min(cpu),
            }
        )
    return rows


def run(cfg: WindBench, echo: bool = True) -> list[dict]:
    """Every row of the bench: the speed rows first (minutes of PyVRP at full load leave a
    2-core machine slower for a while), then PyVRP's routes for every case the cache
    lacks, then ours (alone) against them, then the still-air plans flown."""
    rows: list[dict] = []

    def add(new: list[dict]) -> None:
        for r in new:
            if echo:
                print(r, flush=True)
            rows.append(r)

    if cfg.speed_request is not None:
        add(speed_rows(cfg.speed_request, cfg.repeats, cfg.seed))
        add(matrix_rows(cfg.matrix_points, cfg.repeats, cfg.seed))
    references, solved_now = compute_references(cfg, echo)
    for name, req in cfg.layouts.items():
        for model in cfg.models:
            for wind in cfg.winds:
                add([quality_row(name, req, model, wind, cfg, references, solved_now)])
    for name, req in cfg.layouts.items():
        for model in cfg.models:
            add(flown_rows(name, req, model, cfg.winds))
    return rows


def _wind_cell(r: dict) -> str:
    return "still" if r["wind_mps"] == 0.0 else f"{r['wind_mps']:g} from {r['from_deg']:g}"


def reference_note(rows: list[dict], cfg: WindBench) -> str:
    """Where PyVRP's routes came from: this run, or the cache (and when they were made)."""
    cached = [r for r in rows if r.get("reference") == "cache"]
    if not cached:
        return f"PyVRP ran {cfg.reference_jobs} case(s) at a time, each in its own process."
    return (
        f"PyVRP's routes of {len(cached)} of {len(rows)} cases from `{cfg.reference_cache}` "
        f"(each solved once, {cfg.reference_s:g} s, seed 0, and kept with the digest of "
        "the problem it solved; a case whose problem changed is solved again)."
    )


def quality_markdown(rows: list[dict], cfg: WindBench) -> list[str]:
    lines = [
        f"### Against PyVRP on the same directed legs (ours {cfg.heuristic_s:g} s, PyVRP "
        f"{cfg.reference_s:g} s)",
        "",
        "Energy: each plan's routes counted by the cost model (legs in wind and hover "
        "energies, Wh); gap: ours over PyVRP's; flight gap: the legs alone (the hover "
        "energies, the same in both, left out). Routable: the hover points one UAV can "
        "serve alone in that wind (both solvers route those). " + reference_note(rows, cfg),
        "",
        "| layout | model | wind m/s from deg | routable / K | ours Wh | PyVRP Wh | gap | "
        "flight gap | ours s | stop | routes (PyVRP) | fit |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['layout']} | {r['model']} | {_wind_cell(r)} | {r['routable']}/"
            f"{r['hover_points']} | {r['heuristic_wh']:.3f} | {r['pyvrp_wh']:.3f} | "
            f"{100 * r['gap']:+.2f}% | {100 * r['flight_gap']:+.2f}% | "
            f"{r['heuristic_s']:.2f} | {r['stopped_by']} | {r['routes']} "
            f"({r['pyvrp_routes']}) | {r['fit']} |"
        )
    lines += [
        "",
        "| layout | model | cases | gap mean | gap max | flight gap mean | flight gap max "
        "| ours s (mean) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for layout in dict.fromkeys(r["layout"] for r in rows):
        for model in dict.fromkeys(r["model"] for r in rows):
            g = [r for r in rows if r["layout"] == layout and r["model"] == model]
            if not g:
                continue
            gaps, flight = [r["gap"] for r in g], [r["flight_gap"] for r in g]
            lines.append(
                f"| {layout} | {model} | {len(g)} | {100 * statistics.mean(gaps):+.2f}% | "
                f"{100 * max(gaps):+.2f}% | {100 * statistics.mean(flight):+.2f}% | "
                f"{100 * max(flight):+.2f}% | "
                f"{statistics.mean(r['heuristic_s'] for r in g):.2f} |"
            )
    return [*lines, ""]


def flown_markdown(rows: list[dict]) -> list[str]:
    lines = [
        "### The still-air plan flown in the wind, against the plan made in it",
        "",
        "Both with the pipeline's default time limit; the still-air plan is the same "
        "model's. Over: routes whose energy is over the usable battery; worst: the "
        "largest share of the battery a route uses; left out: IoTDs the wind plan leaves "
        "out (wind_limit: no allowed airspeed flies their hover point's legs there and back).",
        "",
        "| layout | model | wind m/s from deg | still: over / routes | worst | Wh | "
        "in wind: over / routes | worst | Wh | left out |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['layout']} | {r['model']} | {_wind_cell(r)} | {r['still_over']}/"
            f"{r['still_routes']} | {r['still_worst']:.3f} | {r['still_wh']:.3f} | "
            f"{r['wind_over']}/{r['wind_routes']} | {r['wind_worst']:.3f} | "
            f"{r['wind_wh']:.3f} | {r['wind_unassigned']} |"
        )
    return [*lines, ""]


def speed_markdown(rows: list[dict], cfg: WindBench) -> list[str]:
    speed = [r for r in rows if r["part"] == "speed"]
    matrix = [r for r in rows if r["part"] == "matrix"]
    req = cfg.speed_request
    assert req is not None and req.hover_points is not None
    lines = [
        "### Speed",
        "",
        f"A K={req.hover_points.count} fast plan from {len(req.iotds)} IoTDs (`plan_layout`, "
        "method heuristic, the default time limit), the whole plan's wall time: the median "
        f"of {cfg.repeats} plans each "
        f"(the requests in turn, one process). Constant wind: {SPEED_WIND['speed_mps']:g} "
        f"m/s from {SPEED_WIND['from_deg']:g} deg; field: 100 points uniform over the "
        f"IoTDs' square, u and v normal about 0 with a {FIELD_SD_MPS:g} m/s deviation. "
        "Added: against the same model's still air.",
        "",
        "| case | median ms | added ms | first ms | routing ms | stop | routes | Wh | feasible |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in speed:
        lines.append(
            f"| {r['case']} | {r['median_ms']:.1f} | {r['added_ms']:+.1f} | "
            f"{r['first_ms']:.1f} | {r['route_ms']:.1f} | {r['stopped_by']} | "
            f"{r['routes']} | {r['energy_wh']:.3f} | {r['feasible']} |"
        )
    lines += [
        "",
        f"`leg_matrix` over {cfg.matrix_points} points uniform in 1000 x 1000 m, the "
        "rotary-wing defaults: a constant wind (6 m/s from 270 deg) and a field of 100 "
        "points uniform in -100..1100 m, u and v normal about 0 with a "
        f"{MATRIX_SD_MPS:g} m/s deviation; {cfg.repeats} calls each (the field built once, "
        "outside them).",
        "",
        "| wind | points | threads | wall s (best) | wall s (median) | CPU s (best) | "
        "field built s |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in matrix:
        lines.append(
            f"| {r['case']} | {r['points']} | {r['threads']} | {r['best_s']:.3f} | "
            f"{r['median_s']:.3f} | {r['cpu_best_s']:.3f} | {r['field_build_s']:.3f} |"
        )
    return [*lines, ""]


def markdown(rows: list[dict], cfg: WindBench, command: str, load: tuple[float, float]) -> str:
    shared = "; other work shared the cores" if load[0] >= 1.0 else ""
    lines = [
        f"Machine: {machine()}; 1-minute load average {load[0]:.1f} as the bench started "
        f"(before any work of its own) and {load[1]:.1f} as it ended{shared}.",
        f"Command: `{command}`.",
    ]
    if cfg.reference_s != REFERENCE_S:
        lines.append(f"PyVRP got {cfg.reference_s:g} s a case, not the default {REFERENCE_S:g} s.")
    lines.append("")
    if any(r["part"] == "speed" for r in rows):
        lines += speed_markdown(rows, cfg)
    lines += quality_markdown([r for r in rows if r["part"] == "quality"], cfg)
    lines += flown_markdown([r for r in rows if r["part"] == "flown"])
    return "\n".join(lines)


def _warm_up() -> None:
    """Compile or load every kernel a plan in wind uses, outside the timings."""
    warm_up()
    req = paper_request(20, 99)
    for model in MODELS:
        plan_layout(in_wind(req, model, {"speed_mps": 5.0, "from_deg": 45.0}), method="heuristic")
        body = speed_bodies(req, 99)[f"{model}, field of 100 points"]
        plan_layout(parse_layout(body), method="heuristic")


def config(args: argparse.Namespace) -> WindBench:
    """The bench's cases: the full run, or --quick's smoke run."""
    if args.quick:
        small = paper_request(20)
        return WindBench(
            layouts={"paper K=20": small},
            winds=every_wind(speeds=(6.0,), from_degs=(90.0,)),
            models=("rotary_wing",),
            heuristic_s=args.heuristic_time,
            reference_s=args.reference_time,
            repeats=args.repeats,
            reference_jobs=args.reference_jobs,
            reference_cache=args.reference_cache,
            speed_request=small,
            matrix_points=40,
        )
    return WindBench(
        layouts={
            "paper K=100": paper_request(),
            f"{BATTERY_LAYOUT}, 9.4 Wh": battery_instance(BATTERY_LAYOUT, 1).req,
        },
        winds=every_wind(),
        heuristic_s=args.heuristic_time,
        reference_s=args.reference_time,
        repeats=args.repeats,
        reference_jobs=args.reference_jobs,
        reference_cache=args.reference_cache,
        speed_request=paper_request(),
    )


def main(args: argparse.Namespace) -> int:
    cfg = config(args)
    command = (
        f"uavwpt bench wind{' --quick' if args.quick else ''} --heuristic-time "
        f"{args.heuristic_time:g} --reference-time {args.reference_time:g} --repeats "
        f"{args.repeats} --reference-jobs {args.reference_jobs}"
        + (f" --reference-cache {args.reference_cache}" if args.reference_cache else "")
    )
    load0 = os.getloadavg()[0]
    _warm_up()
    rows = run(cfg)
    publish(markdown(rows, cfg, command, (load0, os.getloadavg()[0])), args.output, rows)
    return 0
