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

from fastapi import Request
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from .errors import problem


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
                    acquire.cancel()
                    with contextlib.suppress(asyncio.CancelledError):
                        await acquire
                    if not acquire.cancelled():  # it got the slot as we cancelled
                        self.slots.release()
                    raise ClientGone
        finally:
            self.waiting -= 1
        try:
            yield
        finally:
            self.slots.release()


QUALITY = re.compile(rb'"mode"\s*:\s*"quality"')
PLAN_PATHS = ("/v1/plan", "/plan")


class ShedEarly:
    """While fast mode is full, a POST /plan not marked `"mode": "quality"` is answered 429
    from its raw bytes, before any JSON parsing or validation: under overload the refusals
    must cost next to nothing, or they starve the plans being made (measured: parsing
    170 refused 500-IoTD bodies a second took the planners' CPU on 2 cores). "Full" counts
    the requests already let in and still being parsed, so that a burst (96 clients at
    once) is not parsed whole before the first of it reaches a thread. Quality requests go
    through (their queue has its own bound)."""

    def __init__(self, app: ASGIApp, admission_of: Callable[[], FastAdmission | None],
                 retry_after_s: int) -> None:
        self.app, self.admission_of, self.retry_after_s = app, admission_of, retry_after_s

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        admission = self.admission_of()
        if (scope["type"] != "http" or scope["method"] != "POST"
                or scope["path"] not in PLAN_PATHS or admission is None):
            return await self.app(scope, receive, send)
        chunks, more = [], True
        while more:
            message = await receive()
            if message["type"] != "http.request":
                return
            chunks.append(message.get("body", b""))
            more = message.get("more_body", False)
        body = b"".join(chunks)
        fast = not QUALITY.search(body)
        if fast and (admission.full() or admission.inside >= admission.capacity):
            response = problem(429, "overloaded", "Too busy to plan now",
                               f"{admission.inside} fast plans are already being made or "
                               "wait for a planning thread",
                               headers={"Retry-After": str(self.retry_after_s)})
            return await response(scope, receive, send)

        async def replay() -> Message:
            nonlocal body
            out, body = body, b""
            return {"type": "http.request", "body": out, "more_body": False}

        admission.inside += fast
        try:
            await self.app(scope, replay, send)
        finally:
            admission.inside -= fast
