"""Admission control for fast plans: a bounded wait for a planning thread, then 429.

At most `threads` plans run at once and at most `queue` wait for a thread; one more is
refused at once (Overloaded) instead of queueing without bound. A client that disconnects
while waiting is noticed within a poll interval and its plan is never started.
"""

from __future__ import annotations

import asyncio
import contextlib
import re
from collections.abc import AsyncIterator, Callable

from fastapi import Request, Response
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .auth import KeyRing, Unauthorized
from .problems import problem


class Overloaded(Exception):
    """Every planning thread is busy and the waiting room is full."""


class ClientGone(Exception):
    """The client disconnected while waiting."""


class FastAdmission:
    def __init__(self, threads: int, queue: int, poll_s: float = 0.1) -> None:
        self.slots = asyncio.Semaphore(threads)
        self.capacity = threads + queue
        self.queue = queue
        self.waiting = 0
        self.inside = 0  # fast-looking POST /plan requests between ShedEarly and the answer
        self.poll_s = poll_s

    async def _withdraw(self, acquire: asyncio.Future) -> None:
        if not acquire.done():
            acquire.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await acquire
        if not acquire.cancelled():  # it got the slot as we left
            self.slots.release()

    def full(self) -> bool:
        """Every thread busy and the waiting room full: a fast plan now would be shed."""
        return self.slots.locked() and self.waiting >= self.queue

    @contextlib.asynccontextmanager
    async def slot(self, request: Request) -> AsyncIterator[None]:
        """Hold a planning thread for the block; Overloaded or ClientGone instead."""
        if self.full():
            raise Overloaded(f"{self.waiting} fast plans already wait for a planning thread")
        self.waiting += 1
        acquire = asyncio.ensure_future(self.slots.acquire())  # keeps its place in line
        try:
            while not acquire.done():
                await asyncio.wait({acquire}, timeout=self.poll_s)
                if not acquire.done() and await request.is_disconnected():
                    raise ClientGone
        except BaseException:  # gone, or this task cancelled: give the place back
            await self._withdraw(acquire)
            raise
        finally:
            self.waiting -= 1
        try:
            yield
        finally:
            self.slots.release()


CALLER_KEY = "uavwpt.caller"  # the key's name, once ShedEarly has checked it
QUALITY = re.compile(rb'"mode"\s*:\s*"quality"')
PLAN_PATHS = ("/v1/plan", "/plan")


class ShedEarly:
    """While fast mode is full, a POST /plan not marked `"mode": "quality"` is answered 429
    from its raw bytes, before any JSON parsing or validation: under overload the refusals
    must cost next to nothing, or parsing the refused bodies takes the CPU the plans being
    made need (docs/measured.md). "Full" counts
    the requests already let in and still being parsed, so that a burst (96 clients at
    once) is not parsed whole before the first of it reaches a thread. Quality requests go
    through (their queue has its own bound)."""

    def __init__(
        self,
        app: ASGIApp,
        admission_of: Callable[[], FastAdmission | None],
        retry_after_s: int,
        keys_of: Callable[[], KeyRing | None] = lambda: None,
    ) -> None:
        self.app, self.admission_of, self.retry_after_s = app, admission_of, retry_after_s
        self.keys_of = keys_of

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        admission = self.admission_of()
        if (
            scope["type"] != "http"
            or scope["method"] != "POST"
            or scope["path"] not in PLAN_PATHS
            or admission is None
        ):
            return await self.app(scope, receive, send)
        chunks, more = [], True
        while more:
            message = await receive()
            if message["type"] != "http.request":  # the client left during the upload
                return await Response(status_code=499)(scope, receive, send)
            chunks.append(message.get("body", b""))
            more = message.get("more_body", False)
        body = b"".join(chunks)
        keys = self.keys_of()
        if keys is not None:
            try:  # no capacity for requests without a valid key
                scope[CALLER_KEY] = keys.identify(
                    dict(scope["headers"]).get(b"authorization", b"").decode("latin-1")
                )
            except Unauthorized as exc:
                response = problem(
                    401,
                    "unauthorized",
                    "An API key is needed",
                    str(exc),
                    headers={"WWW-Authenticate": "Bearer"},
                )
                return await response(scope, receive, send)
        fast = not QUALITY.search(body)
        if fast and (admission.full() or admission.inside >= admission.capacity):
            response = problem(
                429,
                "overloaded",
                "Too busy to plan now",
                f"{admission.inside} fast plans are already being made or "
                "wait for a planning thread",
                headers={"Retry-After": str(self.retry_after_s)},
            )
            return await response(scope, receive, send)

        replayed = False

        async def replay() -> Message:
            nonlocal replayed
            if replayed:  # after the body: the real channel (a disconnect shows there)
                return await receive()
            replayed = True
            return {"type": "http.request", "body": body, "more_body": False}

        admission.inside += fast
        try:
            await self.app(scope, replay, send)
        finally:
            admission.inside -= fast
