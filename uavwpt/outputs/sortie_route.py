"""A route of a plan named by its airframe and sortie, for the missions."""

from __future__ import annotations

from ..schema.errors import FieldError
from ..schema.plan import Plan
from .unfit import UnfitPlan


class UnknownSortie(UnfitPlan):
    """No route of the plan is that sortie of that airframe."""

    title = "No such route"

    def __init__(self, airframe: str, sortie: int, known: list[str]) -> None:
        flown = ", ".join(known[:20]) or "none"
        super().__init__(
            [
                FieldError(
                    loc="airframe",
                    msg=f"airframe {airframe!r} flies no "
                    f"sortie {sortie}; the plan's sorties: {flown}",
                )
            ],
            code="unknown_route",
        )


def uav_of_sortie(plan: Plan, airframe: str, sortie: int = 1) -> int:
    """The `uav` of the route that is `airframe`'s sortie `sortie` (UnknownSortie if
    none is)."""
    for route in plan.routes:
        if route.airframe == airframe and route.sortie == sortie:
            return route.uav
    raise UnknownSortie(
        airframe,
        sortie,
        [f"{r.airframe} sortie {r.sortie}" for r in plan.routes if r.airframe is not None],
    )
