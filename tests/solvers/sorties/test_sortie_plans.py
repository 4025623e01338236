"""Plans with sorties, end to end: checked by the independent recount (recount.py, with
its schedule check), against today's plans and against each other."""

import json
from datetime import UTC, datetime

import pytest

from uavwpt.recount import recount
from uavwpt.schema.errors import InvalidInput
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_layout
from uavwpt.solvers.pipeline import plan_layout


def body(n=120, k=24, seed=3, storage_mb=8.0, **top) -> dict:
    """A layout whose storage makes several routes; `uav` keys among top go to `uav`."""
    out = generate_layout(n, k, seed=seed).model_dump(mode="json", include={"depot", "iotds"})
    out["hover_points"] = {"count": k}
    uav = {"storage_mb": storage_mb}
    for key in ("airframes", "turnaround_s", "packs", "recharge_s"):
        if key in top:
            uav[key] = top.pop(key)
    return out | {"uav": uav, "time_limit_s": 5.0} | top


def planned(b: dict):
    req = parse_layout(b)
    plan = plan_layout(req)
    rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
    return plan, rc


def test_without_the_new_fields_the_routes_are_todays_and_each_flies_alone():
    """airframes unlimited: one airframe a route, every sortie at 0, the makespan the
    longest route; the routes, their steps and figures as without sorties (the same plan
    but for the new fields)."""
    plan, rc = planned(body())
    assert rc.feasible, rc.problems
    assert len(plan.routes) >= 3
    assert [r.airframe for r in plan.routes] == [
        f"default-{i + 1}" for i in range(len(plan.routes))
    ]
    assert {r.sortie for r in plan.routes} == {1}
    assert all(r.steps[0].arrival_s == 0.0 for r in plan.routes)
    assert plan.summary.makespan_s == max(r.duration_s for r in plan.routes)
    assert plan.summary.makespan_s == plan.summary.makespan_bound_s
    again, _ = planned(body(objective="energy", turnaround_s=300.0))
    strip = {"airframe", "sortie"}
    assert [r.model_dump(exclude=strip) for r in again.routes] == [
        r.model_dump(exclude=strip) for r in plan.routes
    ]


def test_two_airframes_fly_the_same_routes_one_after_another():
    alone, _ = planned(body())
    plan, rc = planned(body(airframes=2, start_time="2026-12-18T08:00:00Z"))
    assert rc.feasible, rc.problems
    assert [r.hover_point_ids for r in plan.routes] == [r.hover_point_ids for r in alone.routes]
    assert [a.airframe for a in plan.schedule] == ["default-1", "default-2"]
    for a in plan.schedule:
        for x, y in zip(a.sorties, a.sorties[1:], strict=False):
            assert y.start_s >= x.end_s + 120.0 - 1e-9
    late = max(plan.routes, key=lambda r: r.steps[0].arrival_s)
    assert late.sortie >= 2 and late.steps[0].arrival_s > 0
    assert late.duration_s == pytest.approx(late.steps[-1].arrival_s - late.steps[0].arrival_s)
    start = datetime(2026, 12, 18, 8, tzinfo=UTC)
    for step in late.steps:
        assert (step.arrival_time - start).total_seconds() == pytest.approx(step.arrival_s)
    first = plan.schedule[0].sorties[-1]
    assert (first.start_time - start).total_seconds() == pytest.approx(first.start_s)
    assert plan.summary.makespan_s > alone.summary.makespan_s


def test_packs_with_recharge_make_airframes_wait_and_the_recount_checks_them():
    plan, rc = planned(body(airframes=3, packs=2, recharge_s=1500.0))
    assert rc.feasible, rc.problems
    assert plan.summary.packs_used == 2
    free, _ = planned(body(airframes=3))
    assert plan.summary.makespan_s > free.summary.makespan_s


def test_packs_without_recharge_cap_the_sorties():
    """One pack short of the routes the storage needs: a sortie a pack, and what the packs
    cannot carry left out (the cap works as max_uavs does)."""
    free, _ = planned(body(airframes=1))
    packs = len(free.routes) - 1
    plan, rc = planned(body(airframes=1, packs=packs))
    assert len(plan.routes) == packs and plan.summary.packs_used == packs
    assert plan.unassigned and {u.code for u in plan.unassigned} == {"uav_limit"}
    assert [p for p in rc.problems if "unassigned" not in p] == []


@pytest.mark.parametrize("airframes", [2, 3])
def test_the_makespan_objective_lands_sooner_than_the_energy_objectives_schedule(airframes):
    energy, _ = planned(body(airframes=airframes))
    plan, rc = planned(
        body(airframes=airframes, objective="makespan", makespan_tolerance_pct=0.0)
    )  # strictly makespan first
    assert rc.feasible, rc.problems
    assert plan.summary.makespan_s < energy.summary.makespan_s
    assert plan.summary.makespan_s <= plan.summary.makespan_bound_s * 1.05
    assert plan.summary.total_energy_wh >= energy.summary.total_energy_wh * (1 - 1e-9)


def test_a_makespan_limit_is_said_by_the_energy_objective_and_kept_by_the_makespan_one():
    free, _ = planned(body(airframes=2, objective="makespan"))
    limit = free.summary.makespan_s * 0.8
    plan, rc = planned(body(airframes=2, makespan_limit_s=limit))
    assert [v.kind for v in plan.summary.violations] == ["makespan_limit"]
    assert not plan.summary.feasible and not plan.unassigned
    assert rc.feasible, rc.problems  # over the limit, and the plan says so
    kept, rc = planned(body(airframes=2, objective="makespan", makespan_limit_s=limit))
    assert kept.summary.makespan_s <= limit
    assert kept.unassigned and {u.code for u in kept.unassigned} == {"makespan_limit"}
    assert not kept.summary.violations
    assert [p for p in rc.problems if "unassigned" not in p] == []


@pytest.mark.parametrize(
    ("field", "value", "loc"),
    [
        ("airframes", 0, "uav.airframes"),
        ("turnaround_s", -1.0, "uav.turnaround_s"),
        ("recharge_s", -5.0, "uav.recharge_s"),
        ("packs", 0, "uav.packs"),
        ("makespan_limit_s", -1.0, "makespan_limit_s"),
        ("objective", "speed", "objective"),
    ],
)
def test_bad_sortie_input_names_the_field(field, value, loc):
    with pytest.raises(InvalidInput) as exc:
        parse_layout(body(**{field: value}))
    assert loc in {e.loc for e in exc.value.errors}


def test_a_fleet_type_has_its_own_airframes():
    b = body()
    uav = b.pop("uav")
    b["fleet"] = [{"id": "quad", "count": 50, "uav": uav | {"airframes": 2}}]
    plan, rc = planned(b)
    assert rc.feasible, rc.problems
    assert {a.airframe for a in plan.schedule} == {"quad-1", "quad-2"}


def test_two_types_each_with_airframes_under_the_makespan_objective():
    """A fleet of two types at two depots, each with its own airframes and turnaround: the
    makespan objective's plan recounts (battery, storage, schedule) and lands no later
    than the energy objective's."""
    b = body(n=100, k=20)
    uav = b.pop("uav")
    b["depots"] = [{"id": "north", "x": 500.0, "y": 950.0}, {"id": "south", "x": 50.0, "y": 50.0}]
    b.pop("depot", None)
    b["fleet"] = [
        {"id": "quad", "depot": "north", "count": 20, "uav": uav | {"airframes": 1}},
        {
            "id": "wing",
            "depot": "south",
            "count": 20,
            "uav": uav | {"airframes": 2, "turnaround_s": 60.0, "speed_mps": 16.0},
        },
    ]
    energy, rc = planned(b)
    assert rc.feasible, rc.problems
    plan, rc = planned(b | {"objective": "makespan"})
    assert rc.feasible, rc.problems
    assert {a.airframe for a in plan.schedule} <= {"quad-1", "wing-1", "wing-2"}
    assert plan.summary.makespan_s <= energy.summary.makespan_s + 1e-6


def test_a_sortie_no_pack_is_left_for_is_a_schedule_violation():
    """Routes planned for unlimited packs, scheduled with one pack and no recharge: the
    second sortie cannot fly and the plan says so."""
    import dataclasses

    from uavwpt.solvers.assemble import to_plan
    from uavwpt.solvers.pipeline import solve
    from uavwpt.solvers.prepare import prepare
    from uavwpt.solvers.sorties.crew import Crew
    from uavwpt.solvers.sorties.schedule import schedule_routes

    solution = solve(prepare(parse_layout(body(airframes=1))))
    assert len(solution.routes) >= 2
    one_pack = prepare(parse_layout(body(airframes=1, packs=1)))
    schedule = schedule_routes(
        solution.route_types,
        solution.evaluation.durations_s(),
        [Crew.of(m.params.uav) for m in one_pack.fleet],
    )
    plan = to_plan(one_pack, dataclasses.replace(solution, schedule=schedule))
    kinds = [v.kind for v in plan.summary.violations]
    assert kinds.count("schedule") == len(plan.routes) - 1 and not plan.summary.feasible
    assert [len(a.sorties) for a in plan.schedule] == [1]


def two_types(time_limit_s: float) -> dict:
    """Two types at two depots, 2 airframes each, one with 3 packs recharged in 900 s."""
    out = generate_layout(160, 32, seed=3).model_dump(mode="json", include={"iotds"})
    return out | {
        "hover_points": {"count": 32},
        "time_limit_s": time_limit_s,
        "depots": [{"id": "w", "x": 100.0, "y": 500.0}, {"id": "e", "x": 900.0, "y": 500.0}],
        "fleet": [
            {"id": "a", "depot": "w", "count": 6, "uav": {"storage_mb": 8.0, "airframes": 2}},
            {
                "id": "b",
                "depot": "e",
                "count": 6,
                "uav": {"storage_mb": 10.0, "airframes": 2, "packs": 3, "recharge_s": 900.0},
            },
        ],
    }


def test_a_mixed_fleets_makespan_plan_lands_before_its_energy_plan():
    """Two types from two depots, 2 airframes each, one with 3 packs recharged in 900 s:
    the makespan objective lands earlier than the energy objective's schedule (its
    makespan search once saw every mixed fleet's makespan as inf), and recounts clean."""
    out = two_types(10.0)
    energy, _ = planned(out | {"objective": "energy"})
    plan, rc = planned(out | {"objective": "makespan"})
    assert rc.feasible, rc.problems
    assert len({r.uav_type for r in plan.routes}) == 2
    assert plan.summary.makespan_s < energy.summary.makespan_s * 0.97
