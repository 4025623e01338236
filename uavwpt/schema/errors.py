"""Bad input, as every entry reports it: each offending field with its reason, and a
stable code."""

from __future__ import annotations

from pydantic import BaseModel

ERROR_SEPARATOR = "\n"  # between the request-level errors of one ValueError


class FieldError(BaseModel):
    loc: str
    msg: str


class InvalidInput(ValueError):
    """Bad input: every offending field with its reason, and the error's stable code
    (`invalid_layout`, `too_many_iotds`, ...)."""

    def __init__(self, errors: list[FieldError], code: str = "invalid_layout"):
        self.errors = errors
        self.code = code
        super().__init__("; ".join(f"{e.loc}: {e.msg}" for e in errors))

    @classmethod
    def one(cls, loc: str, msg: str, code: str = "invalid_layout") -> InvalidInput:
        return cls([FieldError(loc=loc, msg=msg)], code)


def field_errors(loc: str, msg: str) -> list[FieldError]:
    """One validation error as field errors: the request-level checks ("body") say
    "field: what is wrong", one per line, and become one error per named field."""
    msg = msg.removeprefix("Value error, ")
    if loc != "body":
        return [FieldError(loc=loc, msg=msg)]
    out = []
    for part in msg.split(ERROR_SEPARATOR):
        field_loc, sep, rest = part.partition(": ")
        named = bool(sep) and " " not in field_loc
        out.append(FieldError(loc=field_loc if named else "body", msg=rest if named else part))
    return out
