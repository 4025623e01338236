"""The plan JSON of DESIGN.md ("The API"), as pydantic models."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, Field

from .layout import Id


class HoverPointOut(BaseModel):
    id: Id
    x: float
    y: float
    iotd_ids: list[Id]
    data_mb: float
    charge_s: float = Field(description="T^E: the common charging time")
    collect_s: float = Field(description="max T^C_i: the collect phase")
    energy_j: float = Field(description="e_k = (P^H + P^T) T^E + P^H max T^C")


class EnergyParts(BaseModel):
    flight: float
    hover: float
    transfer: float
    total: float


class RouteOut(BaseModel):
    uav: int
    hover_point_ids: list[Id] = Field(description="visiting order; the depot is implicit "
                                                  "at both ends")
    length_m: float
    flight_s: float
    data_mb: float
    energy_j: EnergyParts
    battery_used: float = Field(description="total energy / battery, 0..1 when feasible")


class AllocationOut(BaseModel):
    iotd_id: Id
    hover_point_id: Id
    charge_s: float
    collect_s: float
    harvested_j: float


class Unassigned(BaseModel):
    id: Id
    reason: str


class Violation(BaseModel):
    kind: str
    subject: str
    detail: str


class Solver(BaseModel):
    method: str
    version: str
    model: str | None = None
    iterations: int | None = None
    stopped_by: Literal["converged", "iterations", "time_limit"] | None = Field(
        None, description="why the route search stopped: converged (no better plan in the "
                          "last iterations, counted in work: the same request and seed give "
                          "the same plan), iterations, or time_limit (the cap on the clock: "
                          "only then may two runs differ)")
    start: str | None = Field(None, description="the start the returned routes grew from: "
                              "savings, slm (the SLM's decoded plan), sweep i, ...")
    mode: str | None = None
    mode_reason: str | None = None
    agentic: dict | None = Field(None, description="quality mode: configuration, back end, "
                                                   "degraded, LLM calls and tokens, tool calls")


class Summary(BaseModel):
    uav_count: int
    hover_point_count: int
    total_length_m: float
    total_energy_wh: float
    energy_wh: EnergyParts
    feasible: bool
    violations: list[Violation]
    solver: Solver
    timings_ms: dict[str, float]
    notes: list[str] = []


class Plan(BaseModel):
    hover_points: list[HoverPointOut]
    routes: list[RouteOut]
    allocations: list[AllocationOut]
    unassigned: list[Unassigned]
    summary: Summary
