"""Re-planning in flight: each event alone and together, in metres and lat/lon,
with a fleet of two depots; what is served stays served, flying UAVs get home, nothing is
lost silently, and the no-change re-plan is the previous plan."""

from __future__ import annotations

import copy
import json

import pytest

from uavwpt.flight_events import EVENTS, event_body, mid_mission
from uavwpt.outputs.fleet_state import fleet_state_at
from uavwpt.outputs.mission import mission_of
from uavwpt.recount import recount
from uavwpt.schema.errors import InvalidInput
from uavwpt.schema.plan import Plan
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_fleet_layout, generate_layout
from uavwpt.solvers.pipeline import plan_layout


def _paper(k: int = 30, seed: int = 1) -> dict:
    return json.loads(generate_layout(5 * k, k, seed=seed).model_dump_json())


def _geo(body: dict) -> dict:
    """The layout in lat/lon near Tromsø (70 N): 1 m is 1e-5 degrees of latitude."""
    out = copy.deepcopy(body)
    for p in [out["depot"], *out["iotds"]]:
        x, y = p.pop("x"), p.pop("y")
        p["lat"], p["lon"] = 69.6 + y * 9e-6, 18.9 + x * 2.6e-5
    return out


def _fleet() -> dict:
    req = generate_fleet_layout(3, k=30)
    return json.loads(req.model_dump_json(exclude_unset=True, exclude={"hover_points"}))


@pytest.fixture(scope="module")
def planned() -> dict[str, tuple[dict, Plan]]:
    out = {}
    for name, body in (("metres", _paper()), ("lonlat", _geo(_paper(seed=2))), ("fleet", _fleet())):
        out[name] = (body, plan_layout(parse_layout(body), time_limit_s=5.0))
    return out


def _replan(body: dict) -> Plan:
    return plan_layout(parse_layout(body))


def _check(req: dict, before: Plan, after: Plan) -> None:
    """Feasible by the recount; served stays served; flying UAVs get home within what is
    left; every IoTD served, unassigned with a code, or served before; never worse than
    the repaired previous plan."""
    got = json.loads(after.model_dump_json())
    check = recount(json.loads(parse_layout(req).model_dump_json()), got)  # with defaults
    unassigned = {u.id for u in after.unassigned}
    assert [p for p in check.problems if "unassigned" not in p] == []
    assert not after.summary.violations
    served = {a.iotd_id for a in after.allocations}
    assert served | unassigned == {d["id"] for d in req["iotds"]}
    assert not served & unassigned
    state = {s["route"]: s for s in req.get("fleet_state", [])}
    routes = {r.uav: r for r in after.routes}
    for uav, s in state.items():
        if s["status"] == "flying":
            r = routes[uav]
            assert r.status == "flying"
            assert set(s["done"]) <= set(r.served_hover_point_ids)
            assert r.steps[-1].type == "end" and r.steps[-1].battery_left_j >= r.reserve_j - 1e-6
            assert r.steps[0].battery_left_j == pytest.approx(s["battery_left_wh"] * 3600)
    before_depot = {r.uav: r.depot for r in before.routes}
    for r in after.routes:
        if r.uav in before_depot:
            assert r.depot == before_depot[r.uav]
    ch = after.changes
    assert ch is not None
    assert (
        ch.energy_j + ch.disruption_j * ch.change_count
        <= ch.repaired_energy_j + ch.disruption_j * ch.repaired_change_count + 1e-6
    )


@pytest.mark.parametrize("frame", ["metres", "lonlat", "fleet"])
def test_no_change_is_the_previous_plan(planned, frame) -> None:
    body, before = planned[frame]
    again = {**body, "previous_plan": json.loads(before.model_dump_json())}
    after = _replan(again)
    assert after.changes is not None and after.changes.change_count == 0
    assert not (after.changes.moved or after.changes.added or after.changes.dropped)
    assert [r.hover_point_ids for r in after.routes] == [r.hover_point_ids for r in before.routes]
    assert [r.uav for r in after.routes] == [r.uav for r in before.routes]
    for a, b in zip(before.routes, after.routes, strict=True):
        assert [s.model_dump() for s in a.steps] == [s.model_dump() for s in b.steps]
    assert after.summary.total_energy_wh == before.summary.total_energy_wh


@pytest.mark.parametrize("frame", ["metres", "lonlat", "fleet"])
def test_mid_mission_without_an_event_changes_nothing(planned, frame) -> None:
    body, before = planned[frame]
    state = fleet_state_at(before, mid_mission(before))
    assert any(s["status"] == "flying" for s in state)
    req = {**body, "previous_plan": json.loads(before.model_dump_json()), "fleet_state": state}
    after = _replan(req)
    _check(req, before, after)
    assert after.changes is not None and after.changes.change_count == 0
    old = {r.uav: r for r in before.routes}
    for r in after.routes:
        assert r.served_hover_point_ids + r.hover_point_ids == old[r.uav].hover_point_ids
        assert r.end_shift_s == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("event", EVENTS)
@pytest.mark.parametrize("frame", ["metres", "lonlat", "fleet"])
def test_each_event(planned, frame, event) -> None:
    body, before = planned[frame]
    req = event_body(body, before, event, seed=4)
    after = _replan(req)
    _check(req, before, after)
    ch = after.changes
    assert ch is not None
    if event == "lost":
        assert len(ch.lost) == 1 and ch.released_from_lost
        assert any(r.data_lost for r in ch.released_from_lost)
        assert ch.lost[0].route not in {r.uav for r in after.routes}
    if event == "added":
        new = {d["id"] for d in req["iotds"]} - {d["id"] for d in body["iotds"]}
        placed = {i for a in ch.added for i in a.iotd_ids} | {j.iotd_id for j in ch.joined}
        assert new <= placed | {u.id for u in after.unassigned}
    if event == "removed":
        gone = {d["id"] for d in body["iotds"]} - {d["id"] for d in req["iotds"]}
        assert gone <= set(ch.iotds_gone)


@pytest.mark.parametrize("frame", ["metres", "lonlat", "fleet"])
def test_every_event_together(planned, frame) -> None:
    body, before = planned[frame]
    req = event_body(body, before, "added", seed=5)
    removed = event_body(body, before, "removed", seed=5)
    gone = {d["id"] for d in body["iotds"]} - {d["id"] for d in removed["iotds"]}
    req["iotds"] = [d for d in req["iotds"] if d["id"] not in gone]
    flying = [s for s in req["fleet_state"] if s["status"] == "flying"]
    flying[0].update(status="lost", position=None, battery_left_wh=None)
    if len(flying) > 1:
        flying[1]["battery_left_wh"] *= 0.7
    after = _replan(req)
    _check(req, before, after)
    assert after == _replan(copy.deepcopy(req)).model_copy(
        update={"summary": after.summary}
    )  # deterministic, timings aside


def test_a_lost_uavs_data_is_served_again_or_listed(planned) -> None:
    body, before = planned["metres"]
    req = event_body(body, before, "lost", seed=1)
    after = _replan(req)
    ch = after.changes
    assert ch is not None
    lost_iotds = {i for r in ch.released_from_lost if r.data_lost for i in r.iotd_ids}
    served = {a.iotd_id for a in after.allocations}
    unassigned = {u.id: u.code for u in after.unassigned}
    assert lost_iotds and all(i in served or unassigned.get(i) == "data_lost" for i in lost_iotds)


def test_a_big_disruption_cost_moves_nothing_a_free_one_may(planned) -> None:
    body, before = planned["metres"]
    req = event_body(body, before, "lost", seed=1)
    stiff = _replan({**req, "replan": {"disruption_j": 1e9}})
    free = _replan({**req, "replan": {"disruption_j": 0.0}})
    assert stiff.changes is not None and free.changes is not None
    assert stiff.changes.change_count == 0
    assert free.changes.energy_j <= stiff.changes.energy_j + 1e-6
    assert not stiff.changes.disruption_default


def test_a_flying_uavs_mission_has_no_take_off(planned) -> None:
    body, before = planned["lonlat"]
    req = event_body(body, before, "battery", seed=1)
    after = _replan(req)
    flying = [r for r in after.routes if r.status == "flying" and r.hover_point_ids]
    m = mission_of(after, flying[0].uav)
    from pymavlink.dialects.v20 import common as mavlink

    assert m.items[0].command == mavlink.MAV_CMD_NAV_WAYPOINT
    first = next(s for s in flying[0].steps if s.type in ("hover", "via"))
    assert (m.items[0].lat, m.items[0].lon) == pytest.approx((first.lat, first.lon))
    assert m.items[-1].command == mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH


@pytest.mark.parametrize(
    "change, where",
    [
        (
            lambda b: b["fleet_state"].append({"route": 99, "status": "landed"}),
            "fleet_state.2.route",
        ),
        (
            lambda b: b["previous_plan"]["routes"][0].update(uav_type="nope"),
            "previous_plan.routes.0.uav_type",
        ),
        (
            lambda b: b["previous_plan"]["routes"][0]["hover_point_ids"].append("ghost"),
            "previous_plan.routes.0.hover_point_ids",
        ),
        (lambda b: b["previous_plan"].update(schema_version="2.0"), "previous_plan"),
        (lambda b: b["fleet_state"][0].update(done=["ghost"]), "fleet_state.0.done"),
    ],
)
def test_a_previous_plan_that_does_not_fit_is_named(planned, change, where) -> None:
    body, before = planned["metres"]
    req = {
        **copy.deepcopy(body),
        "previous_plan": json.loads(before.model_dump_json()),
        "fleet_state": [{"route": r.uav, "status": "landed"} for r in before.routes[:2]],
    }
    change(req)
    with pytest.raises(InvalidInput) as err:
        _replan(req)
    assert err.value.code == "invalid_previous_plan"
    assert where in [e.loc for e in err.value.errors]


def test_another_frame_is_refused(planned) -> None:
    _, before = planned["lonlat"]
    metres, _ = planned["metres"]
    with pytest.raises(InvalidInput) as err:
        _replan({**metres, "previous_plan": json.loads(before.model_dump_json())})
    assert err.value.code == "invalid_previous_plan"


def test_re_plan_fields_need_a_previous_plan() -> None:
    body = _paper()
    with pytest.raises(InvalidInput) as err:
        parse_layout({**body, "fleet_state": []})
    assert "fleet_state" in [e.loc for e in err.value.errors]


def test_fleet_state_at_follows_the_timeline(planned) -> None:
    _, before = planned["metres"]
    r = before.routes[0]
    hover = next(s for s in r.steps if s.type == "hover")
    leaving = fleet_state_at(before, hover.departure_s + 1e-9)[0]
    assert leaving["done"] == [hover.hover_point_id]
    assert leaving["battery_left_wh"] * 3600 == pytest.approx(hover.battery_left_j, rel=1e-6)
    assert fleet_state_at(before, 0.0) == []
    done = fleet_state_at(before, r.steps[-1].arrival_s + 1)
    assert {s["status"] for s in done if s["route"] == r.uav} == {"landed"}


def test_a_flying_uav_short_of_battery_goes_home_and_others_take_its_work(planned) -> None:
    body, before = planned["fleet"]
    state = fleet_state_at(before, mid_mission(before))
    flying = [s for s in state if s["status"] == "flying"]
    routes = {r.uav: r for r in before.routes}
    short = max(flying, key=lambda s: len(routes[s["route"]].hover_point_ids) - len(s["done"]))
    left = [h for h in routes[short["route"]].hover_point_ids if h not in set(short["done"])]
    assert left
    r = routes[short["route"]]
    depot = next(d for d in before.depots if d.id == r.depot)
    x, y = short["position"]["x"], short["position"]["y"]
    home_j = ((x - depot.x) ** 2 + (y - depot.y) ** 2) ** 0.5 * r.energy_j.flight / r.length_m
    short["battery_left_wh"] = (1.2 * home_j + r.reserve_j) / 3600  # home, and a little more
    req = {**body, "previous_plan": json.loads(before.model_dump_json()), "fleet_state": state}
    after = _replan(req)
    _check(req, before, after)
    mine = next(r for r in after.routes if r.uav == short["route"])
    assert len(mine.hover_point_ids) < len(left)
    assert mine.steps[-1].battery_left_j >= mine.reserve_j - 1e-6
    assert after.changes is not None and after.changes.moved


def test_a_flying_uav_that_cannot_get_home_is_a_violation_not_a_secret(planned) -> None:
    body, before = planned["metres"]
    state = fleet_state_at(before, mid_mission(before))
    short = next(s for s in state if s["status"] == "flying")
    short["battery_left_wh"] = 0.01
    after = _replan(
        {**body, "previous_plan": json.loads(before.model_dump_json()), "fleet_state": state}
    )
    mine = next(r for r in after.routes if r.uav == short["route"])
    assert mine.hover_point_ids == []  # everything it had went to others, or is listed
    assert [v.kind for v in after.summary.violations] == ["battery"]
    assert not after.summary.feasible


def test_new_iotds_by_a_no_fly_zone_get_hover_points_clear_of_it() -> None:
    zone = {
        "id": "airport",
        "polygon": {
            "type": "Polygon",
            "coordinates": [[[400, 400], [600, 400], [600, 600], [400, 600], [400, 400]]],
        },
    }
    body = {
        **_paper(),
        "no_fly_zones": [zone],
        "depot": {"x": 0.0, "y": 500.0},
        "uav": {"reserve_pct": 20},
    }
    before = plan_layout(parse_layout(body), time_limit_s=5.0)
    state = fleet_state_at(before, mid_mission(before))
    new = [
        {"id": 1000 + i, "x": 420.0 + 40 * i, "y": 590.0 + 3 * i, "data_mb": 0.3} for i in range(5)
    ]  # inside the zone's edge and just beside it
    req = {
        **body,
        "iotds": body["iotds"] + new,
        "fleet_state": state,
        "previous_plan": json.loads(before.model_dump_json()),
    }
    after = _replan(req)
    _check(req, before, after)
    assert after.changes is not None and after.changes.added
    assert not after.unassigned  # moved out of the zone, with their IoTDs, and flown
    import shapely

    grown = shapely.box(400, 400, 600, 600).buffer(10 - 1e-6)
    for h in after.hover_points:
        assert not grown.contains(shapely.Point(h.x, h.y)), h.id


def test_a_mission_flown_to_its_end_has_nothing_left() -> None:
    body = _paper(k=12)
    before = plan_layout(parse_layout(body), time_limit_s=5.0)
    end = max(r.steps[-1].arrival_s for r in before.routes) + 1
    req = {
        **body,
        "previous_plan": json.loads(before.model_dump_json()),
        "fleet_state": fleet_state_at(before, end),
    }
    after = _replan(req)
    _check(req, before, after)
    assert after.routes == [] and after.changes is not None
    assert {r.route for r in after.changes.landed} == {r.uav for r in before.routes}
    assert all(h.served_before for h in after.hover_points)


@pytest.fixture(scope="module")
def sorties() -> tuple[dict, Plan, float]:
    """Two airframes flying more routes than two, flown to just before the first sortie
    lands (every first sortie in the air, no later one begun)."""
    body = _paper() | {"uav": {"storage_mb": 8.0, "airframes": 2, "turnaround_s": 120.0}}
    plan = plan_layout(parse_layout(body), time_limit_s=5.0)
    assert len(plan.routes) >= 3 and any(r.sortie and r.sortie > 1 for r in plan.routes)
    return body, plan, min(r.steps[-1].arrival_s for r in plan.routes if r.sortie == 1) - 10.0


def test_a_sortie_not_yet_flown_has_no_state(sorties) -> None:
    """`uavwpt fly` once raised on a sortie whose airframe takes off later."""
    _, plan, at = sorties
    state = fleet_state_at(plan, at)
    begun = {r.uav for r in plan.routes if r.steps[0].arrival_s <= at}
    assert {s["route"] for s in state} == begun != {r.uav for r in plan.routes}


@pytest.mark.parametrize("event", ["none", "lost"])
def test_a_re_plan_of_sorties_keeps_the_flying_ones_on_their_airframes(sorties, event) -> None:
    """The routes in flight stay first on their airframes, from now; the others are
    sortied after them (turnarounds kept, by the recount's schedule check), never on a
    lost UAV's airframe; a later sortie not yet flown has no end shift."""
    body, plan, at = sorties
    req = {
        **body,
        "previous_plan": json.loads(plan.model_dump_json()),
        "fleet_state": fleet_state_at(plan, at),
    }
    flying = [s for s in req["fleet_state"] if s["status"] == "flying"]
    assert flying
    if event == "lost":
        flying[0].update(status="lost", position=None, battery_left_wh=None)
    after = _replan(req)
    _check(req, plan, after)
    was = {r.uav: r.airframe for r in plan.routes}
    lost = {was[s["route"]] for s in req["fleet_state"] if s["status"] == "lost"}
    assert after.schedule is not None and after.summary.makespan_s is not None
    for r in after.routes:
        if r.status == "flying":
            assert (r.airframe, r.sortie, r.steps[0].arrival_s) == (was[r.uav], 1, 0.0)
        else:
            assert r.airframe not in lost and r.end_shift_s is None
            assert r.steps[0].arrival_s >= 120.0 - 1e-6
    assert {r.status for r in after.routes} == {"flying", "planned"}
    if event == "lost":  # one airframe left flies everything in turn: the bound is met
        assert after.summary.makespan_bound_s == pytest.approx(after.summary.makespan_s)


def test_routes_in_flight_take_the_packs_first() -> None:
    """3 airframes and 2 packs recharged in 900 s, flown to when two sorties are in the
    air and an airframe numbered below one of theirs waits with work left: the re-plan
    keeps both in flight from 0 (the waiting airframe once took a pack first and pushed
    a flying route a recharge later)."""
    body = _paper() | {"uav": {"storage_mb": 8.0, "airframes": 3, "packs": 2, "recharge_s": 900.0}}
    plan = plan_layout(parse_layout(body), time_limit_s=5.0)

    def waiting_below(t: float) -> bool:
        up = [r.airframe for r in plan.routes if r.steps[0].arrival_s < t < r.steps[-1].arrival_s]
        later = {r.airframe for r in plan.routes if r.steps[0].arrival_s > t}
        return len(up) == 2 and any(a not in up and a < max(up) for a in later)

    at = next(t for t in sorted(r.steps[0].arrival_s + 5 for r in plan.routes) if waiting_below(t))
    req = {
        **body,
        "previous_plan": json.loads(plan.model_dump_json()),
        "fleet_state": fleet_state_at(plan, at),
    }
    assert sum(s["status"] == "flying" for s in req["fleet_state"]) == 2
    after = _replan(req)
    _check(req, plan, after)
    flying = [r for r in after.routes if r.status == "flying"]
    assert len(flying) == 2 and all(r.steps[0].arrival_s == 0.0 for r in flying)
    assert any(r.status == "planned" for r in after.routes)


def test_a_sorties_re_plan_from_the_start_shifts_each_end_by_its_schedule(sorties) -> None:
    """Nothing flown yet: every route planned; a first sortie's end_shift_s counts when
    the re-plan's schedule has it take off (new landing minus the previous one), a later
    sortie's is null (its previous landing is on the mission's clock)."""
    body, plan, _ = sorties
    after = _replan({**body, "previous_plan": json.loads(plan.model_dump_json())})
    was = {r.uav: (r.steps[0].arrival_s, r.steps[-1].arrival_s) for r in plan.routes}
    assert after.schedule is not None
    for r in after.routes:
        assert r.status == "planned"
        began, ended = was[r.uav]
        if began > 0:
            assert r.end_shift_s is None
        else:
            assert r.end_shift_s == pytest.approx(r.steps[-1].arrival_s - ended, abs=1e-6)
    assert any(was[r.uav][0] == 0 and r.steps[0].arrival_s > 0 for r in after.routes)


def test_every_airframe_lost_leaves_the_rest_unflown_and_says_so(sorties) -> None:
    """Both airframes' UAVs lost: what is left is on no airframe, each a schedule
    violation naming why; more routes in flight than airframes is refused."""
    body, plan, at = sorties
    state = fleet_state_at(plan, at)
    for s in state:
        s.update(status="lost", position=None, battery_left_wh=None)
    after = _replan(
        {**body, "previous_plan": json.loads(plan.model_dump_json()), "fleet_state": state}
    )
    assert after.routes and all(r.airframe is None for r in after.routes)
    kinds = {(v.kind, v.detail) for v in after.summary.violations}
    assert ("schedule", "no airframe of its type is left (every one was lost)") in kinds
    one = {
        **body,
        "uav": {**body["uav"], "airframes": 1},
        "previous_plan": json.loads(plan.model_dump_json()),
        "fleet_state": fleet_state_at(plan, at),
    }
    with pytest.raises(InvalidInput, match="airframes"):
        _replan(one)


def test_routes_in_flight_without_an_airframe_name_get_one_each(sorties) -> None:
    """A previous plan whose routes name no airframe (planned before sorties): the routes
    in flight go onto free airframes, one each, from now."""
    body, plan, at = sorties
    previous = json.loads(plan.model_dump_json())
    for r in previous["routes"]:
        r["airframe"] = None
    req = {**body, "previous_plan": previous, "fleet_state": fleet_state_at(plan, at)}
    after = _replan(req)
    _check(req, plan, after)
    flying = [r for r in after.routes if r.status == "flying"]
    assert flying and all(r.steps[0].arrival_s == 0.0 and r.sortie == 1 for r in flying)
    assert len({r.airframe for r in flying}) == len(flying)


def _models_in(value: object) -> list[object]:
    """The pydantic models anywhere in a value (dataclasses, dicts, lists, tuples)."""
    import dataclasses

    from pydantic import BaseModel

    if isinstance(value, BaseModel):
        return [value]
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return [m for f in dataclasses.fields(value) for m in _models_in(getattr(value, f.name))]
    if isinstance(value, dict):
        return [m for k, v in value.items() for m in [*_models_in(k), *_models_in(v)]]
    if isinstance(value, list | tuple):
        return [m for v in value for m in _models_in(v)]
    return []


def test_the_plan_being_flown_is_read_once_into_core_values(planned) -> None:
    """prepare reads the previous plan and fleet state into frozen core values with no
    pydantic model in them, a flying UAV's position in the planning frame; the Layout it
    builds is frozen too."""
    import dataclasses

    import numpy as np

    from uavwpt.solvers.prepare import prepare

    body, before = planned["lonlat"]
    req = event_body(body, before, "battery", seed=1)
    layout = prepare(parse_layout(req))
    prev = layout.previous
    assert prev is not None and list(prev.routes) == [r.uav for r in before.routes]
    assert _models_in(prev) == [] and _models_in(layout.fleet) != []  # Params are models
    assert [h.id for h in prev.hover_points] == [h.id for h in before.hover_points]
    flying = [s for s in req["fleet_state"] if s["status"] == "flying"]
    assert flying and layout.frame is not None
    for s in flying:
        x, y = layout.frame.to_xy([s["position"]["lat"]], [s["position"]["lon"]])
        assert prev.state[s["route"]].xy.tolist() == [float(np.ravel(x)[0]), float(np.ravel(y)[0])]
    with pytest.raises(dataclasses.FrozenInstanceError):
        layout.xy = layout.xy  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        prev.disruption_j = 0.0  # type: ignore[misc]


def _explicit_replan(body: dict, before: Plan, with_iotds: bool = True) -> tuple[dict, dict]:
    """A mid-mission re-plan giving its hover points: the previous plan's, one pending
    point left out (its IoTDs and a new one served from a new point, 1000), another
    pending one moved 5 m. Returns the request and the ids by role."""
    state = fleet_state_at(before, mid_mission(before))
    done = {h for s in state for h in s["done"]}
    nexts = set()
    for s in state:
        rest = [h for h in next(r for r in before.routes if r.uav == s["route"]).hover_point_ids]
        rest = [h for h in rest if h not in done]
        if s["status"] == "flying" and rest:
            nexts.add(rest[0])
    free = [h for r in before.routes for h in r.hover_point_ids if h not in done | nexts]
    gone, moved = free[-1], free[0]
    hover = {h.id: h for h in before.hover_points}
    g = hover[gone]
    iotds = [*body["iotds"], {"id": "n1", "x": g.x + 8.0, "y": g.y, "data_mb": 0.5}]
    points = []
    for h in before.hover_points:
        if h.id != gone:
            dx = 5.0 if h.id == moved else 0.0
            points.append({"id": h.id, "x": h.x + dx, "y": h.y, "iotd_ids": list(h.iotd_ids)})
    points.append({"id": 1000, "x": g.x + 3.0, "y": g.y, "iotd_ids": [*g.iotd_ids, "n1"]})
    if not with_iotds:
        for p in points:
            del p["iotd_ids"]
    req = {
        **body,
        "iotds": iotds,
        "hover_points": {"points": points},
        "previous_plan": json.loads(before.model_dump_json()),
        "fleet_state": state,
    }
    ids = {"gone": gone, "moved": moved, "done": done, "next": nexts, "kept": set(hover) - {gone}}
    return req, ids


@pytest.mark.parametrize("with_iotds", [True, False])
def test_explicit_hover_points_in_a_re_plan(planned, with_iotds) -> None:
    body, before = planned["metres"]
    req, ids = _explicit_replan(body, before, with_iotds)
    after = _replan(req)
    _check(req, before, after)  # the recount finds it feasible
    ch = after.changes
    assert ch is not None
    assert [d.reason for d in ch.dropped if d.hover_point_id == ids["gone"]] == [
        "left out of hover_points.points"
    ]
    flown = {h for r in after.routes for h in r.hover_point_ids}
    served = {h.id for h in after.hover_points if h.served_before}  # landed routes' too
    assert {h for r in after.routes for h in r.served_hover_point_ids} <= served
    assert ids["gone"] not in flown | {h.id for h in after.hover_points}
    assert ids["done"] <= served
    assert {a.hover_point_id for a in ch.added} == {1000} and 1000 in flown
    hover = {h.id: h for h in after.hover_points}
    assert hover[1000].x == pytest.approx(req["hover_points"]["points"][-1]["x"])
    if ids["moved"] in hover:  # a pending point may move
        assert hover[ids["moved"]].x == pytest.approx(before_x(before, ids["moved"]) + 5.0)
    if with_iotds:
        where = {a.iotd_id: a.hover_point_id for a in after.allocations}
        assert where["n1"] == 1000
        assert ids["kept"] - {ids["moved"]} <= flown | served | {
            d.hover_point_id for d in ch.dropped
        }


def before_x(plan: Plan, hover_id) -> float:
    return next(h.x for h in plan.hover_points if h.id == hover_id)


@pytest.mark.parametrize("role", ["done", "next"])
def test_a_moved_served_or_in_flight_hover_point_is_refused(planned, role) -> None:
    body, before = planned["metres"]
    req, ids = _explicit_replan(body, before)
    points = req["hover_points"]["points"]
    k, p = next((k, p) for k, p in enumerate(points) if p["id"] in ids[role])
    p["y"] += 20.0
    with pytest.raises(InvalidInput) as err:
        plan_layout(parse_layout(req))
    assert [e.loc for e in err.value.errors] == [f"hover_points.points.{k}"]
    assert "previous plan" in err.value.errors[0].msg


def test_a_re_plan_refuses_a_count_and_an_iotd_left_without_a_point(planned) -> None:
    body, before = planned["metres"]
    req, _ = _explicit_replan(body, before)
    with pytest.raises(InvalidInput) as err:
        parse_layout({**req, "hover_points": {"count": 5}})
    assert [e.loc for e in err.value.errors] == ["hover_points.count"]
    req["hover_points"]["points"][-1]["iotd_ids"] = ["n1"]  # the gone point's IoTDs: none
    with pytest.raises(InvalidInput) as err:
        plan_layout(parse_layout(req))
    assert [e.loc for e in err.value.errors] == ["hover_points.points.iotd_ids"]


def test_an_explicit_hover_point_in_a_no_fly_zone_is_refused(planned) -> None:
    """A re-plan flies its explicit points where they are given: a new one inside a zone
    (with its margin) is a 422 naming it; the same request without the zone plans."""
    body, before = planned["metres"]
    req, _ = _explicit_replan(body, before)
    new = req["hover_points"]["points"][-1]
    x, y = new["x"], new["y"]
    square = [[x - 1.0, y - 1.0], [x + 1.0, y - 1.0], [x + 1.0, y + 1.0], [x - 1.0, y + 1.0]]
    zoned = {
        **req,
        "no_fly_zones": [
            {"id": "crane", "polygon": {"type": "Polygon", "coordinates": [[*square, square[0]]]}}
        ],
        "airspace": {"margin_m": 1.0},
    }
    with pytest.raises(InvalidInput) as err:
        plan_layout(parse_layout(zoned))
    k = len(req["hover_points"]["points"]) - 1
    assert f"hover_points.points.{k}" in [e.loc for e in err.value.errors]
    assert "no-fly zone" in err.value.errors[0].msg
    assert plan_layout(parse_layout(req)).changes is not None
