"""Why something is left out of a plan, or wrong with it: stable codes a client can
match on, each with a sentence for people. The codes are part of the API (the OpenAPI
enums and the tables of docs/codes.md come from here)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

ReasonCode = Literal[
    "storage_exceeded_alone",
    "battery_exceeded_alone",
    "unreachable",
    "uav_limit",
    "in_no_fly_zone",
    "data_lost",
    "makespan_limit",
    "wind_limit",
]
REASONS: dict[str, str] = {
    "storage_exceeded_alone": "its data alone is more than one UAV's storage",
    "battery_exceeded_alone": "flying out and back and hovering there alone needs more than "
    "one battery",
    "unreachable": "the flight out and back alone, without hovering, needs more than one "
    "battery, or no path around the no-fly zones reaches it",
    "uav_limit": "max_uavs UAVs cannot carry every hover point; with priorities, the "
    "lowest-priority ones are left out first",
    "in_no_fly_zone": "the IoTD lies so deep in a no-fly zone (with the margin) that no "
    "allowed hover position can charge it and collect its data on one "
    "battery",
    "data_lost": "a re-plan: the UAV that had collected its data was lost, and no UAV left "
    "can serve it again",
    "makespan_limit": "the airframes cannot also fly it before makespan_limit_s; the "
    "lowest-priority ones are left out first",
    "wind_limit": "the wind is stronger than every type's max_wind_mps, or no allowed "
    "airspeed flies the legs that reach it",
}

ViolationKind = Literal[
    "battery",
    "storage",
    "too_many_uavs",
    "iotd_unserved",
    "charge_too_short",
    "hover_visited_twice",
    "hover_not_visited",
    "unknown_hover",
    "makespan_limit",
    "schedule",
]
VIOLATIONS: dict[str, str] = {
    "battery": "a route needs more energy than the battery holds",
    "storage": "a route collects more data than the UAV stores",
    "too_many_uavs": "more routes than max_uavs",
    "iotd_unserved": "an IoTD has no hover point and is not listed in unassigned",
    "charge_too_short": "the charge time leaves too little energy to upload the data",
    "hover_visited_twice": "a route set visits a hover point more than once",
    "hover_not_visited": "a hover point serves IoTDs but no route visits it",
    "unknown_hover": "a route names a hover point that does not exist",
    "makespan_limit": "the last airframe lands after makespan_limit_s",
    "schedule": "the airframes cannot fly every sortie: more sorties than packs",
}
assert set(REASONS) == set(get_args(ReasonCode))
assert set(VIOLATIONS) == set(get_args(ViolationKind))


@dataclass(frozen=True)
class Reason:
    code: ReasonCode
    text: str

    def about(self, subject: str) -> Reason:
        """The same reason with its subject named first."""
        return Reason(self.code, f"{subject}: {self.text}")


def battery_reason(text: str, flight_alone_over: bool) -> Reason:
    """unreachable when the flight alone is over the battery, else battery_exceeded_alone."""
    return Reason("unreachable" if flight_alone_over else "battery_exceeded_alone", text)
