"""Reference solvers of P2 (PyVRP; LKH through elkai), from the `bench` extra. The
benchmarks measure against them and the MCP tool `reference_solver` offers PyVRP."""

from __future__ import annotations

import numpy as np

from .problem import RoutingProblem

SCALE = 1000  # PyVRP works in integers: millimetres and milli-metre-equivalents


class NoFeasiblePlan(RuntimeError):
    """The reference solver found no plan within battery, storage and the UAV cap."""


def pyvrp_routes(problem: RoutingProblem, seconds: float, seed: int) -> list[list[int]]:
    from pyvrp import Model
    from pyvrp.stop import MaxRuntime

    m = Model()
    single = not np.isfinite(problem.cap_data)
    n = problem.n_hovers
    if single:
        m.add_vehicle_type(num_available=1)
    else:
        m.add_vehicle_type(
            num_available=min(n, problem.max_routes or n),
            capacity=[int(problem.cap_data * 1e6)],
            shift_duration=int(problem.cap_len * SCALE),
        )
    locs = [m.add_location(x=float(x), y=float(y)) for x, y in problem.xy]
    m.add_depot(locs[0])
    for i in range(1, n + 1):
        if single:
            m.add_client(locs[i])
        else:
            # ceil the demand and hover time so PyVRP's routes are feasible for us too
            m.add_client(
                locs[i],
                delivery=[int(np.ceil(problem.demand[i] * 1e6))],
                service_duration=int(np.ceil(problem.hover_m[i] * SCALE)),
            )
    d = np.ceil(problem.dist * SCALE).astype(np.int64)
    for i, a in enumerate(locs):
        for j, b in enumerate(locs):
            if i != j:
                m.add_edge(a, b, distance=int(d[i, j]), duration=int(d[i, j]))
    res = m.solve(stop=MaxRuntime(seconds), display=False, seed=seed)
    if not res.is_feasible():
        raise NoFeasiblePlan("PyVRP found no feasible solution")
    # activities name clients by their index among clients, added here as nodes 1..K
    return [[int(a.idx) + 1 for a in r if a.is_client()] for r in res.best.routes()]


def elkai_route(problem: RoutingProblem) -> list[list[int]]:
    import elkai

    tour = elkai.DistanceMatrix(problem.dist.tolist()).solve_tsp(runs=10)
    tour = tour[:-1] if tour[-1] == tour[0] else tour
    start = tour.index(0)
    tour = tour[start:] + tour[:start]
    return [[int(v) for v in tour[1:]]]


def pyvrp_fleet_routes(
    problem: RoutingProblem, seconds: float, seed: int
) -> tuple[list[list[int]], list[int]]:
    """A fleet (several types and depots) in PyVRP: one vehicle type and one routing
    profile per UAV type. A profile's edge distance is the flight energy of the edge plus
    half the hover energy at either end, in metres of the reference type's flight (so a
    route's distance is its energy), its duration the same in that type's own metres
    (so shift_duration is the battery); both rounded so PyVRP's plans fit ours. Returns
    the routes and each route's type."""
    from pyvrp import Model
    from pyvrp.stop import MaxRuntime

    m = Model()
    n = problem.n_hovers
    locs = [m.add_location(x=float(x), y=float(y)) for x, y in problem.xy]
    depot_nodes = [0, *range(n + 1, problem.n_nodes)]
    depots = {node: m.add_depot(locs[node]) for node in depot_nodes}
    ref = problem.types[0].flight_j_per_m
    profiles = []
    for t in problem.types:
        profile = m.add_profile(name=t.name)
        profiles.append(profile)
        m.add_vehicle_type(
            num_available=min(n, t.count or n),
            capacity=[int(t.cap_data * 1e6)],
            start_depot=depots[t.depot],
            end_depot=depots[t.depot],
            shift_duration=int(np.floor(t.cap_len * SCALE)),
            profile=profile,
            name=t.name,
        )
    for i in range(1, n + 1):
        m.add_client(locs[i], delivery=[int(np.ceil(problem.demand[i] * 1e6))])
    for t, profile in zip(problem.types, profiles, strict=True):
        half = t.hover_m / 2.0
        duration = np.ceil((problem.dist + half[:, None] + half[None, :]) * SCALE)
        cost = np.rint(
            (problem.dist + half[:, None] + half[None, :]) * SCALE * t.flight_j_per_m / ref
        )
        for i, a in enumerate(locs):
            for j, b in enumerate(locs):
                if i != j:
                    m.add_edge(
                        a,
                        b,
                        distance=int(cost[i, j]),
                        duration=int(duration[i, j]),
                        profile=profile,
                    )
    res = m.solve(stop=MaxRuntime(seconds), display=False, seed=seed)
    if not res.is_feasible():
        raise NoFeasiblePlan("PyVRP found no feasible solution")
    routes, types = [], []
    for r in res.best.routes():  # clients by their index among clients: nodes 1..K
        routes.append([int(a.idx) + 1 for a in r if a.is_client()])
        types.append(int(r.vehicle_type()))
    return routes, types


def vroom_routes(
    problem: RoutingProblem, exploration_level: int = 0, threads: int = 2
) -> list[list[int]]:
    """One UAV type in VROOM (pyvroom): the battery as the vehicle's time window, each
    hover point's energy (in metres of flight) as its service time, storage as capacity;
    durations are metres of flight, rounded up so VROOM's plans fit ours. VROOM minimises
    travel (the flight), which with one type is the energy up to a constant."""
    import vroom

    n = problem.n_hovers
    durations = np.ceil(problem.dist * SCALE).astype(np.uint32)
    inp = vroom.Input()
    inp.set_durations_matrix(profile="car", matrix_input=durations)
    battery = int(np.floor(problem.cap_len * SCALE)) if np.isfinite(problem.cap_len) else 2**31
    storage = int(problem.cap_data * 1e6) if np.isfinite(problem.cap_data) else 2**31
    for v in range(min(n, problem.max_routes or n)):
        inp.add_vehicle(
            vroom.Vehicle(
                id=v, start=0, end=0, capacity=[storage], time_window=vroom.TimeWindow(0, battery)
            )
        )
    for i in range(1, n + 1):
        inp.add_job(
            vroom.Job(
                id=i,
                location=i,
                delivery=[int(np.ceil(problem.demand[i] * 1e6))],
                default_service=int(np.ceil(problem.hover_m[i] * SCALE)),
            )
        )
    sol = inp.solve(exploration_level=exploration_level, nb_threads=threads)
    if sol.summary.unassigned:
        raise NoFeasiblePlan(f"VROOM left {sol.summary.unassigned} hover points out")
    routes: dict[int, list[int]] = {}
    for _, row in sol.routes.iterrows():
        if row["type"] == "job":
            routes.setdefault(int(row["vehicle_id"]), []).append(int(row["id"]))
    return [routes[v] for v in sorted(routes)]
