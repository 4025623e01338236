"""The convergence stop at its iteration against the stop at the end of a batch.

Until 2026-12-14 a run's stop was read only between kernel batches (8, 16, 32, then 64
iterations), and counted from the end of the batch that found a better plan, so a run went on
up to 63 iterations past its patience. Now the batch ends where the stop would fire and it
counts from the improving iteration. The search's path is the same (the batches split the same
iterations), so the new run is a prefix of the old one: this script plans the routing bench's
instances both ways (the old way by restoring the batch-end count around the new kernel) and
prints the lengths and iterations. `python docs/scripts/batch_end_stop.py` (about a minute
after the kernels are compiled); the result is in docs/bench-batch-stop.md.
"""

import time

from uavwpt.bench.routing import BATTERY_LAYOUTS, battery_instance, make_instance
from uavwpt.solvers.routing import _ils, search
from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.warmup import warm_up

NEW_LEFT, NEW_ILS = search.iterations_left, search._ils


def old_ils(*args):  # type: ignore[no-untyped-def]
    """The kernel, with its improvement counted at the end of the batch (args[18])."""
    best, _ = _ils.ils(*args)
    return best, args[18]


OLD = type("OldIls", (), {"ils": staticmethod(old_ils),
                          "new_search": staticmethod(_ils.new_search)})


def plan(problem, old: bool) -> tuple[float, int, float]:  # type: ignore[no-untyped-def]
    search.iterations_left = (lambda stop, iterations: None) if old else NEW_LEFT
    search._ils = OLD if old else NEW_ILS
    t = time.perf_counter()
    result = solve_heuristic(problem, 60.0)
    length = sum(problem.route_length(r) for r in result.routes)
    return length, result.iterations, time.perf_counter() - t


def main() -> None:
    warm_up()
    cases = [(f"K={k} seed {s} {case}", lambda k=k, s=s, case=case:
              getattr(make_instance(k, s), case))
             for k in (20, 50, 100, 200) for s in (1, 2) for case in ("multi", "single")]
    cases += [(f"{name} seed {s}", lambda name=name, s=s: battery_instance(name, s).multi)
              for name in BATTERY_LAYOUTS for s in (1, 2)]
    print("| instance | length then m | iterations then | length now m | iterations now "
          "| change |")
    print("|---|---|---|---|---|---|")
    for name, make in cases:
        problem = make()
        (l0, i0, _), (l1, i1, _) = plan(problem, True), plan(problem, False)
        print(f"| {name} | {l0:.1f} | {i0} | {l1:.1f} | {i1} | {100 * (l1 / l0 - 1):+.3f}% |",
              flush=True)


if __name__ == "__main__":
    main()
