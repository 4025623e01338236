"""P2, the routing problem, and its planners: the names the rest of the package uses.

The kernels (`_kernels`, `_moves`, `_ils`) are this package's own: only its modules (and
the kernels' tests) import them. Each name loads its module when first asked for, so
that `RoutingProblem` does not import the planners (nor numba) with it.
"""

from __future__ import annotations

import importlib
from typing import Any

_HOME = {
    "RoutingProblem": "problem",
    "RoutingResult": "problem",
    "FleetType": "problem",
    "UavType": "problem",
    "UNREACHABLE_M": "problem",
    "energy_of_metres": "problem",
    "metres_of_flight": "problem",
    "solve_heuristic": "heuristic",
    "sweep": "heuristic",
    "HeuristicParams": "search",
    "DEFAULT_HEURISTIC": "search",
    "solve_nn2opt": "nn2opt",
    "savings": "construction",
    "fleet_flyable": "fleet",
    "make_flyable": "flyable",
    "prefer_priority": "flyable",
    "split_unroutable": "flyable",
    "ruin_recreate_descend": "perturb",
    "FirstOf": "stop",
    "MaxIterations": "stop",
    "MaxRuntime": "stop",
    "NoImprovement": "stop",
    "StoppingCriterion": "stop",
    "seed_rng": "_kernels",  # the kernels' random generator, for a test that replays one
    # the reference solvers, from the `bench` extra
    "pyvrp_routes": "reference",
    "pyvrp_fleet_routes": "reference",
    "vroom_routes": "reference",
    "elkai_route": "reference",
}
__all__ = sorted(_HOME)


def __getattr__(name: str) -> Any:
    if name not in _HOME:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)


def __dir__() -> list[str]:
    return __all__
