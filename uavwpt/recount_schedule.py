"""The recount of a plan's schedule (issue 27), from its JSON and the request alone, in
plain Python: every route flown once as a sortie of an airframe of its type, no airframe
flying two sorties at once nor taking off before its turnaround is over, each sortie as
long as its route, no pack flying two sorties without its recharge between them (nor
twice when packs are not recharged), no more airframes or packs than the request has, the
summary's makespan and packs, and a makespan over makespan_limit_s said."""

from __future__ import annotations

import itertools
from collections import defaultdict
from typing import Any

TURNAROUND_S = 120.0  # uav.turnaround_s when the request gives none


def crews(request: dict[str, Any]) -> dict[str, dict]:
    """Each UAV type's airframes, turnaround_s, packs and recharge_s, with the defaults."""
    if request.get("fleet"):
        given = {f["id"]: f.get("uav") or {} for f in request["fleet"]}
    else:
        given = {"default": request.get("uav") or {}}
    return {name: {"airframes": u.get("airframes"),
                   "turnaround_s": u.get("turnaround_s", TURNAROUND_S),
                   "packs": u.get("packs"), "recharge_s": u.get("recharge_s")}
            for name, u in given.items()}


def schedule_problems(request: dict[str, Any], plan: dict[str, Any],
                      rel: float = 1e-6) -> list[str]:
    """What is wrong with the plan's schedule; nothing for a plan without one."""
    schedule = plan.get("schedule")
    if schedule is None:
        return []
    kinds = crews(request)
    routes = {r["uav"]: r for r in plan["routes"]}
    problems = _coverage(schedule, routes)
    frames: dict[str, int] = defaultdict(int)
    for a in schedule:
        crew = kinds.get(a["uav_type"])
        if crew is None:
            problems.append(f"airframe {a['airframe']}: unknown type {a['uav_type']}")
            continue
        frames[a["uav_type"]] += 1
        problems += _airframe_day(a, routes, crew, rel)
    for name, n in frames.items():
        cap = kinds[name]["airframes"]
        if cap is not None and n > cap:
            problems.append(f"{n} airframes of type {name}, the request has {cap}")
    problems += _pack_problems(schedule, kinds, plan["summary"].get("packs_used"), rel)
    return problems + _makespan_problems(request, plan, schedule, rel)


def _coverage(schedule: list[dict], routes: dict[int, dict]) -> list[str]:
    """Each route in one sortie, its airframe and sortie as the schedule says."""
    problems = []
    seen: dict[int, int] = defaultdict(int)
    for a in schedule:
        for s in a["sorties"]:
            seen[s["uav"]] += 1
            r = routes.get(s["uav"])
            if r is None:
                problems.append(f"airframe {a['airframe']} flies uav {s['uav']}: no route")
            elif (r.get("airframe"), r.get("sortie")) != (a["airframe"], s["sortie"]):
                problems.append(f"uav {s['uav']}: airframe {r.get('airframe')} sortie "
                                f"{r.get('sortie')}, the schedule says {a['airframe']} "
                                f"sortie {s['sortie']}")
            elif r.get("uav_type", "default") != a["uav_type"] or r["depot"] != a["depot"]:
                problems.append(f"uav {s['uav']}: type or depot unlike airframe "
                                f"{a['airframe']}'s")
    for uav in routes:
        if seen[uav] != 1:
            problems.append(f"uav {uav} flown in {seen[uav]} sorties")
    return problems


def _near(a: float, b: float, rel: float) -> bool:
    return abs(a - b) <= rel * max(1.0, abs(a), abs(b))


def _airframe_day(a: dict, routes: dict[int, dict], crew: dict, rel: float) -> list[str]:
    """Sorties 1, 2, ... in time order, each after the last landing plus the turnaround,
    as long as its route, its steps on the same clock."""
    problems = []
    last_end = None
    for n, s in enumerate(a["sorties"], 1):
        where = f"airframe {a['airframe']} sortie {s['sortie']}"
        if s["sortie"] != n:
            problems.append(f"{where}: numbered {s['sortie']}, its place is {n}")
        if s["start_s"] < -rel:
            problems.append(f"{where}: takes off at {s['start_s']} s, before the start")
        if last_end is not None and s["start_s"] < last_end + crew["turnaround_s"] - rel * max(
                1.0, last_end):
            problems.append(f"{where}: takes off at {s['start_s']:.3f} s, the last landing "
                            f"{last_end:.3f} s + turnaround {crew['turnaround_s']} s")
        last_end = s["end_s"]
        r = routes.get(s["uav"])
        if r is None:
            continue
        steps = r.get("steps") or []
        if not _near(s["end_s"] - s["start_s"], r["duration_s"], rel):
            problems.append(f"{where}: {s['end_s'] - s['start_s']} s long, uav {s['uav']}'s "
                            f"route {r['duration_s']} s")
        if steps and not (_near(steps[0]["arrival_s"], s["start_s"], rel)
                          and _near(steps[-1]["arrival_s"], s["end_s"], rel)):
            problems.append(f"{where}: uav {s['uav']}'s steps run {steps[0]['arrival_s']} "
                            f"to {steps[-1]['arrival_s']} s")
    if not _near(a["end_s"], last_end or 0.0, rel):
        problems.append(f"airframe {a['airframe']}: end_s {a['end_s']}, last landing "
                        f"{last_end}")
    return problems


def _pack_problems(schedule: list[dict], kinds: dict[str, dict], packs_used: int | None,
                   rel: float) -> list[str]:
    """Per type: pack numbers within its packs, each pack's sorties apart by its recharge
    (once only without recharge)."""
    uses: dict[tuple[str, int], list[tuple[float, float]]] = defaultdict(list)
    for a in schedule:
        for s in a["sorties"]:
            uses[(a["uav_type"], s["pack"])].append((s["start_s"], s["end_s"]))
    problems = []
    for (name, pack), flights in sorted(uses.items()):
        crew = kinds.get(name)
        if crew is None:
            continue
        if pack < 1 or (crew["packs"] is not None and pack > crew["packs"]):
            problems.append(f"type {name}: pack {pack} of {crew['packs']}")
        flights.sort()
        if crew["recharge_s"] is None and len(flights) > 1:
            problems.append(f"type {name}: pack {pack} flies {len(flights)} sorties and is "
                            "not recharged")
            continue
        for (_, end), (start, _) in itertools.pairwise(flights):
            if start < end + (crew["recharge_s"] or 0.0) - rel * max(1.0, end):
                problems.append(f"type {name}: pack {pack} takes off at {start:.3f} s, "
                                f"landed at {end:.3f} s, recharge {crew['recharge_s']} s")
    if packs_used is not None and packs_used != len(uses):
        problems.append(f"summary.packs_used {packs_used}, the schedule flies {len(uses)}")
    return problems


def _makespan_problems(request: dict[str, Any], plan: dict[str, Any], schedule: list[dict],
                       rel: float) -> list[str]:
    summary = plan["summary"]
    makespan = max((s["end_s"] for a in schedule for s in a["sorties"]), default=0.0)
    problems = []
    if summary.get("makespan_s") is not None and not _near(summary["makespan_s"], makespan,
                                                           rel):
        problems.append(f"summary.makespan_s {summary['makespan_s']}, the schedule's last "
                        f"landing {makespan}")
    limit = request.get("makespan_limit_s")
    said = any(v["kind"] == "makespan_limit" for v in summary.get("violations", []))
    if limit is not None and makespan > limit * (1 + rel) and not said:
        problems.append(f"the last landing {makespan:.1f} s is over makespan_limit_s {limit} "
                        "and the plan does not say so")
    return problems
