"""Admission control for fast plans: a bounded wait for a planning thread, then 429.

At most `threads` plans run at once and at most `queue` wait for a thread; one more is
refused at once (Overloaded) instead of queueing without bound. A client that disconnects
while waiting is noticed within a poll interval and its plan is never started.
"""

from __future__ import annotations

import asyncio
import contextlib
from collections.abc import AsyncIterator

from fastapi import Request


class Overloaded(Exception):
    """Every planning thread is busy and the waiting room is full."""


class ClientGone(Exception):
    """The client disconnected while waiting."""


class FastAdmission:
    def __init__(self, threads: int, queue: int, poll_s: float = 0.1) -> None:
        self.slots = asyncio.Semaphore(threads)
        self.queue = queue
        self.waiting = 0
        self.poll_s = poll_s

    @contextlib.asynccontextmanager
    async def slot(self, request: Request) -> AsyncIterator[None]:
        """Hold a planning thread for the block; Overloaded or ClientGone instead."""
        if self.slots.locked() and self.waiting >= self.queue:
            raise Overloaded(f"{self.waiting} fast plans already wait for a planning thread")
        self.waiting += 1
        try:
            while True:
                try:
                    await asyncio.wait_for(self.slots.acquire(), self.poll_s)
                    break
                except TimeoutError:
                    if await request.is_disconnected():
                        raise ClientGone from None
        finally:
            self.waiting -= 1
        try:
            yield
        finally:
            self.slots.release()
