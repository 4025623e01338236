"""PyVRP's multi-trip plan of the sorties bench's layouts, as a reference: one vehicle a
airframe, the depot a reload depot (a reload resets the load, storage, never a battery:
github.com/PyVRP/PyVRP/issues/642), the turnaround its service time; minimum flight
length (energy: the hovers are fixed), optionally within a shift (a makespan). Its trips
are the sorties, each checked against the battery by the evaluator and the recount like
any plan."""

from __future__ import annotations

import json
import time
from typing import Any

import numpy as np

from ..recount import recount
from ..schema.plan import Solver
from ..schema.request import LayoutRequest
from ..solvers.assemble import routes_plan
from ..solvers.evaluate import evaluate
from ..solvers.pipeline import serving_charge_s, stages_before_routing
from ..solvers.prepare import layout_of
from ..solvers.routing.problem import RoutingProblem
from ..solvers.sorties.crew import Crew
from ..solvers.sorties.schedule import schedule_routes

SCALE = 1000  # millimetres and milliseconds


def pyvrp_trips(
    problem: RoutingProblem,
    hover_s: np.ndarray,
    speed_mps: float,
    airframes: int,
    turnaround_s: float,
    seconds: float,
    seed: int = 0,
    shift_s: float | None = None,
) -> list[list[list[int]]] | None:
    """Per airframe its trips (nodes 1..K of `problem`), or None when PyVRP finds no
    feasible plan. hover_s: per node (0 at the depot)."""
    from pyvrp import Model
    from pyvrp.stop import MaxRuntime

    m = Model()
    locs = [m.add_location(x=float(x), y=float(y)) for x, y in problem.xy]
    depot = m.add_depot(locs[0], service_duration=round(turnaround_s * SCALE))
    # PyVRP spends the depot's service time at the start too (at each reload after it):
    # its shift is the makespan plus one turnaround
    shift: dict[str, Any] = (
        {} if shift_s is None else {"shift_duration": int((shift_s + turnaround_s) * SCALE)}
    )
    m.add_vehicle_type(
        num_available=airframes,
        capacity=[int(problem.cap_data * 1e6)],
        reload_depots=[depot],
        **shift,
    )
    for i in range(1, problem.n_hovers + 1):
        m.add_client(
            locs[i],
            delivery=[int(np.ceil(problem.demand[i] * 1e6))],
            service_duration=int(np.ceil(hover_s[i] * SCALE)),
        )
    dist = np.ceil(problem.dist * SCALE).astype(np.int64)
    dur = np.ceil(problem.dist / speed_mps * SCALE).astype(np.int64)
    for i, a in enumerate(locs):
        for j, b in enumerate(locs):
            if i != j:
                m.add_edge(a, b, distance=int(dist[i, j]), duration=int(dur[i, j]))
    res = m.solve(stop=MaxRuntime(seconds), display=False, seed=seed)
    if not res.is_feasible():
        return None
    out = []
    for route in res.best.routes():
        trips: dict[int, list[int]] = {}
        for visit in route.schedule():
            if visit.is_client():  # clients by their index among clients: nodes 1..K
                trips.setdefault(int(visit.trip), []).append(int(visit.idx) + 1)
        out.append([trips[t] for t in sorted(trips)])
    return out


def reference_rows(
    req: LayoutRequest,
    case: str,
    crew: dict[str, Any],
    seed: int,
    seconds: float,
    shift_s: float | None,
) -> dict:
    """The row of PyVRP's plan (figures nan when it finds none): its trips as sorties on its own
    airframes (its makespan is that assignment's), evaluated, scheduled and recounted."""
    req = req.model_copy(update={"uav": req.uav.model_copy(update=crew)})
    req = LayoutRequest.model_validate(json.loads(req.model_dump_json()))
    layout = layout_of(req)
    hp, allocs, problem = stages_before_routing(layout)
    stay = np.r_[0.0, allocs[0].charge_s + allocs[0].max_collect_s]
    t = time.perf_counter()
    trips = pyvrp_trips(
        problem,
        stay,
        req.uav.speed_mps,
        crew["airframes"],
        req.uav.turnaround_s,
        seconds,
        seed,
        shift_s,
    )
    dt = time.perf_counter() - t
    name = "pyvrp multi-trip" + ("" if shift_s is None else " within the makespan")
    if trips is None:
        nan = float("nan")
        return {
            "seed": seed,
            "case": case,
            "objective": name,
            "sorties": 0,
            "makespan_s": nan,
            "bound_s": nan,
            "gap": nan,
            "energy_wh": nan,
            "packs_used": 0,
            "time_s": dt,
            "feasible": False,
            "problems": [f"no feasible plan in {seconds:g} s"],
        }
    routes = [[n - 1 for n in trip] for v in trips for trip in v]  # nodes 1..K: hover k-1
    ev = evaluate(
        layout,
        layout.params,
        hp.xy,
        hp.ids,
        hp.labels,
        routes,
        serving_charge_s(allocs, np.zeros(hp.xy.shape[0], dtype=np.int64)),
    )
    ids = iter(range(len(routes)))
    frames = [[next(ids) for _ in v] for v in trips]
    frames += [[] for _ in range(crew["airframes"] - len(frames))]
    durations = ev.durations_s()
    own = max(
        sum(durations[r] for r in seq) + max(0, len(seq) - 1) * req.uav.turnaround_s
        for seq in frames
    )
    schedule = schedule_routes(
        [0] * len(routes), durations, [Crew.of(m.params.uav) for m in layout.fleet], [frames]
    )
    plan = routes_plan(
        layout, hp, routes, ev, Solver(method="pyvrp", version="bench"), schedule=schedule
    )
    rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
    s = plan.summary
    assert s.makespan_bound_s is not None
    return {
        "seed": seed,
        "case": case,
        "objective": name,
        "sorties": len(routes),
        "makespan_s": own,
        "bound_s": s.makespan_bound_s,
        "gap": own / s.makespan_bound_s - 1,
        "energy_wh": s.total_energy_wh,
        "packs_used": s.packs_used,
        "time_s": dt,
        "feasible": s.feasible and rc.feasible,
        "problems": rc.problems[:3],
    }
