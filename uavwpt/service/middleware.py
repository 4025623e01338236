"""The app's outer layers, as plain ASGI: the body limit (counted as bytes arrive, chunked
or not), and per request: its id, timing, metrics (server errors included) and access log."""

from __future__ import annotations

import re
import time
import uuid
from typing import Any

from starlette.exceptions import HTTPException
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from . import logs
from .problems import problem

REQUEST_ID = re.compile(r"^[A-Za-z0-9._:-]{1,64}$")


class BodyTooLarge(HTTPException):
    """Raised from `receive` when the body passes the limit (FastAPI passes HTTPExceptions
    through its body parsing; the app's handler answers 413)."""

    def __init__(self, limit: int) -> None:
        super().__init__(413, f"the body is over the limit of {limit} bytes")


class BodyLimit:
    """413 for a body over max_bytes without holding it: the count runs as chunks arrive.
    After the answer, the rest of the body is read and dropped (up to drain_bytes) so the
    client, still sending, gets to read the 413."""

    def __init__(self, app: ASGIApp, max_bytes: int, drain_bytes: int) -> None:
        self.app, self.max_bytes, self.drain_bytes = app, max_bytes, drain_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        state = {"seen": 0, "over": False, "done": False}
        length = dict(scope["headers"]).get(b"content-length", b"")
        if length.isdigit() and int(length) > self.max_bytes:
            response = problem(
                413,
                "body_too_large",
                "Request body too large",
                f"{int(length)} bytes is over the limit of {self.max_bytes}",
                headers={"Connection": "close"},
            )
            await response(scope, receive, send)
            return await self._drain(receive, state)

        async def counted() -> Message:
            message = await receive()
            if message["type"] == "http.request":
                state["seen"] += len(message.get("body", b""))
                state["done"] = not message.get("more_body", False)
                if state["seen"] > self.max_bytes:
                    state["over"] = True
                    raise BodyTooLarge(self.max_bytes)
            return message

        started = False

        async def tracked(message: Message) -> None:
            nonlocal started
            started = started or message["type"] == "http.response.start"
            await send(message)

        try:
            await self.app(scope, counted, tracked)
        except BodyTooLarge as exc:  # read outside FastAPI (e.g. by ShedEarly): answer here
            if started:
                raise
            response = problem(
                413,
                "body_too_large",
                "Request body too large",
                exc.detail,
                headers={"Connection": "close"},
            )
            await response(scope, receive, send)
        if state["over"]:
            await self._drain(receive, state)

    async def _drain(self, receive: Receive, state: dict[str, Any]) -> None:
        drained = 0
        while not state["done"] and drained < self.drain_bytes:
            message = await receive()
            if message["type"] != "http.request":
                return
            drained += len(message.get("body", b""))
            state["done"] = not message.get("more_body", False)


class RequestContext:
    """X-Request-ID (taken when well formed, else made) on the response and in every log
    line; Server-Timing; the request metrics, with a 500 counted like any answer; an
    access log line."""

    def __init__(self, app: ASGIApp, metrics_of: Any) -> None:
        self.app = app
        self.metrics_of = metrics_of  # () -> Metrics | None (created in the lifespan)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        given = dict(scope["headers"]).get(b"x-request-id", b"").decode("latin-1")
        rid = given if REQUEST_ID.match(given) else uuid.uuid4().hex
        token = logs.request_id.set(rid)
        start = time.perf_counter()
        status: dict[str, Any] = {"code": 500, "mode": ""}

        async def send_with_context(message: Message) -> None:
            if message["type"] == "http.response.start":
                status["code"] = message["status"]
                headers = list(message.get("headers", []))
                status["mode"] = dict(headers).get(b"x-uavwpt-mode", b"").decode()
                elapsed = (time.perf_counter() - start) * 1e3
                headers += [
                    (b"x-request-id", rid.encode()),
                    (b"server-timing", f"app;dur={elapsed:.2f}".encode()),
                ]
                message = {**message, "headers": headers}
            await send(message)

        try:
            await self.app(scope, receive, send_with_context)
        except Exception:
            logs.access.exception("unhandled error")
            response = problem(
                500,
                "internal_error",
                "Internal error",
                f"logged on the server with request id {rid}",
            )
            await response(scope, receive, send_with_context)
        finally:
            elapsed = time.perf_counter() - start
            route = scope.get("route")
            template = getattr(route, "path", "unmatched")
            metrics = self.metrics_of()
            if metrics is not None:
                metrics.request_seconds.labels(
                    template, scope["method"], status["mode"], str(status["code"])
                ).observe(elapsed)
            logs.log_request(
                scope["method"],
                scope["path"],
                status["code"],
                elapsed * 1e3,
                route=template,
                **({"mode": status["mode"]} if status["mode"] else {}),
            )
            logs.request_id.reset(token)
