"""Errors as application/problem+json with a stable `code`, and their handlers."""

from __future__ import annotations

import logging
from typing import Any, Literal, get_args

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import BaseModel

from ..solvers.layout import InvalidLayout
from .jobs import QueueUnavailable

PROBLEM = "application/problem+json"
log = logging.getLogger("uavwpt.service")

ErrorCode = Literal["invalid_layout", "too_many_iotds", "body_too_large", "job_not_found",
                    "idempotency_conflict", "invalid_cursor", "callback_not_allowed",
                    "queue_unavailable", "registry_unavailable", "internal_error"]
ERRORS: dict[str, tuple[int, str]] = {  # code: (HTTP status, when)
    "invalid_layout": (422, "a field is missing, out of range or inconsistent (`errors` "
                            "names each)"),
    "too_many_iotds": (422, "more IoTDs than UAVWPT_MAX_IOTDS"),
    "body_too_large": (413, "a body over UAVWPT_MAX_BODY_BYTES"),
    "job_not_found": (404, "no such job (or it expired after UAVWPT_RESULT_TTL_S)"),
    "idempotency_conflict": (422, "an Idempotency-Key reused with another body"),
    "invalid_cursor": (422, "a GET /v1/jobs cursor that this service did not give"),
    "callback_not_allowed": (422, "a callback_url whose host is not allowed "
                                  "(UAVWPT_CALLBACK_ALLOWED_HOSTS), or callbacks without "
                                  "UAVWPT_CALLBACK_SECRET"),
    "queue_unavailable": (503, "the job queue (Redis) cannot be reached; retry after "
                               "Retry-After"),
    "registry_unavailable": (503, "GET /v1/models: the model registry did not load"),
    "internal_error": (500, "a bug: logged on the server with the request"),
}
assert set(ERRORS) == set(get_args(ErrorCode))


class Problem(BaseModel):
    """An error, as RFC 9457 problem details with a stable `code`."""

    type: str = "about:blank"
    title: str
    status: int
    code: ErrorCode
    detail: str | None = None
    errors: list[dict[str, Any]] = []


def problem(status: int, code: ErrorCode, title: str, detail: str | None = None,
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
