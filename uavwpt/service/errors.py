"""Errors as application/problem+json with a stable `code`, and their handlers."""

from __future__ import annotations

import logging
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel

from ..solvers.layout import InvalidLayout
from .jobs import QueueUnavailable

PROBLEM = "application/problem+json"
log = logging.getLogger("uavwpt.service")


class Problem(BaseModel):
    type: str = "about:blank"
    title: str
    status: int
    code: str
    detail: str | None = None
    errors: list[dict[str, Any]] = []


def problem(status: int, code: str, title: str, detail: str | None = None,
            errors: list[dict[str, Any]] | None = None,
            headers: dict[str, str] | None = None) -> JSONResponse:
    body = Problem(title=title, status=status, code=code, detail=detail, errors=errors or [])
    return JSONResponse(body.model_dump(exclude_none=True), status_code=status,
                        media_type=PROBLEM, headers=headers)


def install_handlers(app: FastAPI, retry_after_s: int) -> None:
    @app.exception_handler(RequestValidationError)
    async def on_validation(request: Request, exc: RequestValidationError) -> JSONResponse:
        errors = []
        for e in exc.errors():
            loc = [str(p) for p in e.get("loc", ())]
            if loc and loc[0] == "body":
                loc = loc[1:]
            errors.append({"loc": ".".join(loc) or "body",
                           "msg": str(e.get("msg", "")).removeprefix("Value error, "),
                           "type": e.get("type")})
        return problem(422, "invalid_layout", "The layout is not valid",
                       f"{len(errors)} invalid field(s)", errors)

    @app.exception_handler(InvalidLayout)
    async def on_invalid(request: Request, exc: InvalidLayout) -> JSONResponse:
        return problem(422, exc.code, "The layout is not valid", str(exc),
                       [e.model_dump() for e in exc.errors])

    @app.exception_handler(Exception)
    async def on_unexpected(request: Request, exc: Exception) -> JSONResponse:
        log.exception("unexpected error on %s %s", request.method, request.url.path)
        return problem(500, "internal_error", "Internal error",
                       f"{type(exc).__name__} (logged on the server)")

    @app.exception_handler(QueueUnavailable)
    async def on_queue_down(request: Request, exc: QueueUnavailable) -> JSONResponse:
        return problem(503, "queue_unavailable", "The job queue is unavailable", str(exc),
                       headers={"Retry-After": str(retry_after_s)})
