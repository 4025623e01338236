"""Why the heuristic misses PyVRP on some directed problems of `uavwpt bench wind`: each
quality case of a bench report (its JSON) routed again by our heuristic, with the granular
neighbour lists of each row of the leg matrix sorted (the legs out of a node: how the search
built them before it sorted directed legs by their mean both ways) and sorted on the
symmetrised matrix (D + D^T) / 2, as it does now, against the report's PyVRP
energies; and, with --from-pyvrp, PyVRP run again on each case over 0.5% and our heuristic
started from its plan (a move priced wrongly on directed legs would leave it worse).

    python docs/scripts/wind_neighbour_lists.py [docs/bench-wind.json] [--from-pyvrp]
"""

from __future__ import annotations

import json
import statistics
import sys
from collections.abc import Callable
from functools import cached_property

import numpy as np

from uavwpt.bench.routing import battery_instance
from uavwpt.bench.wind import BATTERY_LAYOUT, case_problem, paper_request, plan_energy_wh
from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.problem import RoutingProblem
from uavwpt.solvers.routing.reference import pyvrp_routes

ORIGINAL = RoutingProblem.__dict__["_nearest_first"]


def nearest_on_legs_out(problem: RoutingProblem) -> np.ndarray:
    """The neighbour lists from the legs out of each node alone (each row of D sorted)."""
    return _sorted(problem.dist.copy(), problem)


def nearest_on_symmetrised(problem: RoutingProblem) -> np.ndarray:
    """`RoutingProblem._nearest_first` as it is: on (D + D^T) / 2."""
    return _sorted((problem.dist + problem.dist.T) / 2, problem)


def _sorted(d: np.ndarray, problem: RoutingProblem) -> np.ndarray:
    np.fill_diagonal(d, np.inf)
    d[:, 0] = np.inf
    d[:, problem.n_hovers + 1 :] = np.inf
    return np.argsort(d, axis=1, kind="stable").astype(np.int64)


def use_neighbours(fn: Callable[[RoutingProblem], np.ndarray] | None) -> None:
    """Build the search's neighbour lists with fn (None: as the code does)."""
    if fn is None:
        RoutingProblem._nearest_first = ORIGINAL  # type: ignore[method-assign]
        return
    prop = cached_property(fn)
    prop.__set_name__(RoutingProblem, "_nearest_first")
    RoutingProblem._nearest_first = prop  # type: ignore[method-assign,assignment]


def main() -> None:
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    with open(args[0] if args else "docs/bench-wind.json") as f:
        rows = [r for r in json.load(f) if r["part"] == "quality"]
    reqs = {
        "paper K=100": paper_request(),
        f"{BATTERY_LAYOUT}, 9.4 Wh": battery_instance(BATTERY_LAYOUT, 1).req,
    }
    for name, fn in (("legs out", nearest_on_legs_out), ("symmetrised", nearest_on_symmetrised)):
        use_neighbours(fn)
        gaps: dict[tuple[str, str], list[float]] = {}
        for r in rows:
            problem, idx, sub, _ = case_problem(
                reqs[r["layout"]], r["model"], (r["wind_mps"], r["from_deg"])
            )
            ours = plan_energy_wh(problem, idx, solve_heuristic(sub, 10.0, 0).routes)
            gaps.setdefault((r["layout"], r["model"]), []).append(ours / r["pyvrp_wh"] - 1)
        for (layout, model), g in gaps.items():
            print(
                f"{name:12s} {layout:22s} {model:12s} mean {100 * statistics.mean(g):+.2f}% "
                f"max {100 * max(g):+.2f}%, {sum(x > 0.005 for x in g)} of {len(g)} over 0.5%"
            )
    use_neighbours(None)
    if "--from-pyvrp" in sys.argv:
        for r in (r for r in rows if r["gap"] > 0.005):
            problem, idx, sub, _ = case_problem(
                reqs[r["layout"]], r["model"], (r["wind_mps"], r["from_deg"])
            )
            ref = pyvrp_routes(sub, 10.0, 0)
            start = solve_heuristic(sub, 10.0, 0, initial=ref)
            print(
                f"{r['layout']} {r['model']} {r['wind_mps']:g} from {r['from_deg']:g}: "
                f"PyVRP {plan_energy_wh(problem, idx, ref):.3f} Wh, ours from its plan "
                f"{plan_energy_wh(problem, idx, start.routes):.3f} Wh ({start.start})"
            )


if __name__ == "__main__":
    main()
