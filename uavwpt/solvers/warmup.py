"""Load (or compile) every numba kernel the planners use, before any plan's clock starts.

numba compiles a kernel on its first call and caches it on disk (`NUMBA_CACHE_DIR`, else
`__pycache__` beside the sources); a later process loads them all in a second or two.
`warm_up` plans a tiny layout with a no-fly zone (LS-FCM, P1, savings, the ILS and its
moves, the legs' segment test), again on 2 airframes for the makespan (the held-makespan
search), and runs the route search on a tiny single-type and a tiny fleet problem (the
starts' descent and the fleet versions of every kernel). Then it plans the layout in a wind
field with a rotary-wing type and re-plans that plan (the wind kernels: the leg matrix, a
leg's pieces round the zones, the power curve's tables; and the one-type searches on
directed legs, which numba compiles apart, with the legs' backward sums), and searches the
fleet problem on directed legs (the fleet versions of those). A constant wind, the table
model, fleets and airframes in wind, the SLM's polish and quality mode run these same
kernels.

Each plan here gets a deadline no compile reaches (`UNTIMED_S`), each search an iteration
cap: a plan's clock runs while its kernels compile, and a search that the clock stopped
before it called a kernel leaves that kernel to compile in the next process (a kernel's
argument types follow the kind of problem, one type or several, symmetric or directed legs,
not its data). It reports each kernel it had to compile (numba's compile events fire only
on a cache miss), so a caller can say so while it happens.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from numba.core import event

if TYPE_CHECKING:
    from .routing.problem import RoutingProblem

# a cold compile of every kernel, measured with an empty cache (`uavwpt warm-up`,
# docs/cold-start.md)
COLD_COMPILE_S = 200
# each plan's deadline here: longer than any compile inside it (the tiny problems converge
# long before it)
UNTIMED_S = 3600.0


@dataclass
class WarmUp:
    seconds: float = 0.0
    compiled: list[tuple[str, float]] = field(default_factory=list)  # kernel, seconds

    @property
    def cold(self) -> bool:
        return bool(self.compiled)


class _Compiles(event.Listener):
    """Counts the top-level compiles (a kernel's callees compile inside it)."""

    def __init__(self, out: WarmUp, say: Callable[[str], None] | None) -> None:
        self.out = out
        self.say = say
        self.depth = 0
        self.started = 0.0

    def on_start(self, ev: event.Event) -> None:
        if self.depth == 0:
            if not self.out.compiled and self.say:
                self.say(
                    f"compiling the planning kernels once for this machine, about "
                    f"{COLD_COMPILE_S} s on 2 cores (later starts load them from the "
                    "cache)"
                )
            self.started = time.perf_counter()
        self.depth += 1

    def on_end(self, ev: event.Event) -> None:
        self.depth -= 1
        if self.depth == 0:
            d = ev.data["dispatcher"]
            name = f"{d.py_func.__module__}.{d.py_func.__qualname__}"
            took = time.perf_counter() - self.started
            self.out.compiled.append((name, took))
            if self.say:
                self.say(f"  compiled {name} in {took:.1f} s")


def warm_up(say: Callable[[str], None] | None = None) -> WarmUp:
    """Load or compile every planning kernel; `say` hears of each compile as it ends."""
    out = WarmUp()
    t0 = time.perf_counter()
    with event.install_listener("numba:compile", _Compiles(out, say)):
        _plan_everything_once()
    out.seconds = time.perf_counter() - t0
    return out


def _plan_everything_once() -> None:
    import numpy as np

    from ..schema.request import parse_layout
    from .pipeline import plan_layout
    from .routing.heuristic import solve_heuristic
    from .routing.problem import FleetType, RoutingProblem

    rng = np.random.default_rng(0)
    iotds = [
        {"id": i, "x": float(x), "y": float(y), "data_mb": 0.3}
        for i, (x, y) in enumerate(rng.uniform(0, 400, (40, 2)))
    ]
    zone = {
        "type": "Polygon",
        "coordinates": [[[150, 150], [250, 150], [250, 250], [150, 250], [150, 150]]],
    }
    body = {
        "depot": {"x": 0.0, "y": 0.0},
        "iotds": iotds,
        "hover_points": {"count": 8},
        "no_fly_zones": [{"id": "z", "polygon": zone}],
    }
    plan = plan_layout(parse_layout(body), time_limit_s=UNTIMED_S)
    _replan_once(body, plan)
    # sorties on 2 airframes, the makespan objective: the held-makespan search
    plan_layout(
        parse_layout(body | {"uav": {"airframes": 2}, "objective": "makespan"}),
        time_limit_s=UNTIMED_S,
    )
    # iteration caps, not the clock: a cold call must reach every kernel
    xy = np.vstack([[0.0, 0.0], rng.uniform(0, 100, (12, 2))])
    problem = RoutingProblem(xy, np.r_[0.0, np.ones(12)], np.zeros(13), 5.0, 1e6)
    solve_heuristic(problem, time_limit_s=UNTIMED_S, max_iterations=4)
    hover_j = rng.uniform(0, 100, 12)
    fleet = RoutingProblem.for_fleet(
        np.array([[0.0, 0.0], [100.0, 100.0]]),
        xy[1:],
        np.ones(12),
        [
            FleetType("a", 5.0, 1e6, 7.5, hover_j, 0, 3),
            FleetType("b", 4.0, 1e6, 5.0, hover_j, 1, 3),
        ],
    )
    solve_heuristic(fleet, time_limit_s=UNTIMED_S, max_iterations=4)
    # the fleet on directed legs (longer one way): the fleet versions of the directed
    # kernels, which wind plans of fleets run
    d = fleet.dist * (1 + 0.1 * np.triu(np.ones_like(fleet.dist)))
    solve_heuristic(dataclasses.replace(fleet, dist=d), time_limit_s=UNTIMED_S, max_iterations=4)
    one_way = problem.dist * (1 + 0.1 * np.triu(np.ones_like(problem.dist)))
    for priced in (problem, dataclasses.replace(problem, dist=one_way)):
        _over_the_caps_once(priced)
    _in_wind_once(body)


def _over_the_caps_once(problem: RoutingProblem) -> None:
    """The penalised search (plans over the caps at a price, the route-fewer phase's) on
    one type from a route emptied into the others: its versions of the move kernels and
    the ILS, and the price as Python asks it."""
    import numpy as np

    from .routing.encoding import to_arrays
    from .routing.heuristic import _without_route
    from .routing.search import DEFAULT_HEURISTIC, OverPrice, run_ils
    from .routing.stop import MaxIterations

    nodes = list(range(1, problem.n_hovers + 1))
    over = OverPrice.for_problem(problem)
    rows = _without_route(problem, [nodes[::3], nodes[1::3], nodes[2::3]], 2, over.pen)
    R, size = to_arrays(rows, 3, problem.n_nodes)
    run_ils(
        problem,
        R,
        size,
        nodes,
        np.inf,
        0.0,
        MaxIterations(4),
        0,
        DEFAULT_HEURISTIC,
        None,
        time.perf_counter(),
        over_price=over,
    )


def _in_wind_once(body: dict) -> None:
    """The layout in a wind field with a rotary-wing type, and its re-plan: the wind
    kernels and the one-type searches on directed legs."""
    from ..schema.request import parse_layout
    from .pipeline import plan_layout

    points = [{"x": 0.0, "y": 0.0, "u_mps": 4.0, "v_mps": 1.0}]
    points += [{"x": 400.0, "y": 0.0, "u_mps": 3.0, "v_mps": -1.0}]
    points += [{"x": 0.0, "y": 400.0, "u_mps": 5.0, "v_mps": 0.0}]
    windy = body | {"wind": {"points": points}, "uav": {"power_model": {"kind": "rotary_wing"}}}
    plan = plan_layout(parse_layout(windy), time_limit_s=UNTIMED_S)
    _replan_once(windy, plan)


def _replan_once(body: dict, plan) -> None:
    """A re-plan of that plan with its first route lost before take-off (the re-plan's
    kernels: insertion and its descent)."""
    import json

    from ..schema.request import parse_layout
    from .pipeline import plan_layout

    again = {k: v for k, v in body.items() if k != "hover_points"}
    plan_layout(
        parse_layout(
            again
            | {
                "previous_plan": json.loads(plan.model_dump_json()),
                "fleet_state": [{"route": plan.routes[0].uav, "status": "lost"}],
            }
        )
    )
