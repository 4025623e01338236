"""A re-plan's inputs: the plan being flown (`previous_plan`), where each started route's UAV
is (`fleet_state`), and what a change must be worth (`replan`). docs/replan.md."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from .ids import Id
from .plan import Plan
from .points import Located

INVALID_PREVIOUS_PLAN = "invalid_previous_plan"


class Position(Located):
    """Where a UAV is: x, y in the previous plan's metres, or lat, lon (WGS84) when the
    layout is in lat/lon or gives an origin."""


class RouteState(BaseModel):
    """A started route of the previous plan, as it is now."""

    model_config = ConfigDict(extra="forbid")
    route: int = Field(ge=0, description="the previous plan's routes[].uav")
    status: Literal["flying", "landed", "lost"] = Field(
        description="flying: in the air at `position`; landed: back at its depot, done "
        "(what it did not serve is planned again); lost: gone (what it had not "
        "served is released, what it had collected is lost and planned again)"
    )
    position: Position | None = Field(None, description="flying: where the UAV is now")
    battery_left_wh: float | None = Field(
        None, ge=0, le=1e6, allow_inf_nan=False, description="flying: the charge left in its pack"
    )
    data_mb: float = Field(
        0.0, ge=0, le=1e9, allow_inf_nan=False, description="flying: the data on board"
    )
    done: list[Id] = Field(
        default_factory=list,
        description="the hover points it has served (their IoTDs charged and their data on board)",
    )

    @model_validator(mode="after")
    def _flying_has_state(self) -> RouteState:
        if self.status == "flying" and (self.position is None or self.battery_left_wh is None):
            raise ValueError("a flying route needs its position and battery_left_wh")
        return self


class ReplanOptions(BaseModel):
    model_config = ConfigDict(extra="forbid")
    disruption_j: float | None = Field(
        None,
        ge=0,
        le=1e9,
        allow_inf_nan=False,
        description="the energy a change must save to be made: moving a hover point to "
        "another UAV, or changing the order (or the next stop) of a started "
        "route; default: 1% of the previous plan's mean route energy "
        "(docs/replan.md)",
    )


def check_plan_version(plan: Plan) -> Plan:
    """A previous plan must be a plan of this service's major version (schema_version
    1.x); newer minor versions' fields are ignored."""
    if not plan.schema_version.startswith("1."):
        raise ValueError(
            f"schema_version {plan.schema_version!r}: a plan of this service (schema_version 1.x)"
        )
    return plan
