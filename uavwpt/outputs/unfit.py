"""A plan the formats cannot be made from (GeoJSON, missions): each offending field of the
plan with its reason, and a stable code (the service answers it with a 422)."""

from __future__ import annotations

from ..schema.errors import FieldError


class UnfitPlan(ValueError):
    """A plan these formats cannot be made from: every offending field with its reason,
    and the error's stable code (`not_geographic`, `unknown_route`, `invalid_layout`)."""

    def __init__(self, errors: list[FieldError], code: str = "invalid_layout") -> None:
        self.errors = errors
        self.code = code
        super().__init__("; ".join(f"{e.loc}: {e.msg}" for e in errors))

    @classmethod
    def one(cls, loc: str, msg: str) -> UnfitPlan:
        return cls([FieldError(loc=loc, msg=msg)])
