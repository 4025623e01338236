"""Job callbacks: when a quality job with a `callback_url` ends, its view is POSTed there,
signed with HMAC-SHA256 from UAVWPT_CALLBACK_SECRET, retried with doubling waits, from a
background thread (never from a planning worker).

The signature header is `X-Uavwpt-Signature: t=<unix seconds>,v1=<hex>` where hex is
HMAC-SHA256(secret, "<t>." + body). A receiver recomputes it, compares in constant time and
refuses old timestamps. Outbound addresses are public ones only, unless a host or network
is in UAVWPT_CALLBACK_ALLOWED_HOSTS; the check runs again before every attempt and the
connection goes to the very address it approved (the Host header and TLS name stay the
URL's), so a name cannot resolve elsewhere in between; redirects are not followed.
"""

from __future__ import annotations

import hashlib
import hmac
import ipaddress
import socket
import threading
import time
import uuid
from collections.abc import Callable
from datetime import UTC, datetime
from typing import Literal
from urllib.parse import urlsplit, urlunsplit

import httpx
from pydantic import AwareDatetime, BaseModel

from .settings import Settings

SIGNATURE_HEADER = "X-Uavwpt-Signature"


class CallbackNotAllowed(ValueError):
    """The service will not call this URL."""


class CallbackState(BaseModel):
    url: str
    status: Literal["pending", "delivered", "failed"] = "pending"
    attempts: int = 0
    last_error: str | None = None
    delivered_at: AwareDatetime | None = None


def signature(secret: str, timestamp: int, body: bytes) -> str:
    return hmac.new(secret.encode(), f"{timestamp}.".encode() + body, hashlib.sha256).hexdigest()


def verify(secret: str, header: str, body: bytes, max_age_s: float = 300) -> bool:
    """What a receiver does with the header (also used by the tests)."""
    try:
        parts = dict(p.split("=", 1) for p in header.split(","))
        t = int(parts["t"])
    except (KeyError, ValueError):
        return False
    fresh = abs(time.time() - t) <= max_age_s
    return fresh and hmac.compare_digest(parts.get("v1", ""), signature(secret, t, body))


def _allowed(
    settings: Settings,
) -> tuple[set[str], list[ipaddress.IPv4Network | ipaddress.IPv6Network]]:
    names, nets = set(), []
    for item in filter(None, (s.strip() for s in settings.callback_allowed_hosts.split(","))):
        try:
            nets.append(ipaddress.ip_network(item, strict=False))
        except ValueError:
            names.add(item.lower())
    return names, nets


def check_url(url: str, settings: Settings) -> str:
    """The address the service may POST url to now (the one to connect to, so that a name
    cannot resolve elsewhere between the check and the connection); CallbackNotAllowed
    otherwise. The reasons do not echo resolved addresses."""
    if settings.callback_secret is None:
        raise CallbackNotAllowed("callbacks need UAVWPT_CALLBACK_SECRET set on the service")
    try:
        parts = urlsplit(url)
        host = (parts.hostname or "").lower()
        port = parts.port or (443 if parts.scheme == "https" else 80)
        if parts.scheme not in ("http", "https") or not host:
            raise ValueError
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except (ValueError, UnicodeError, OSError):
        raise CallbackNotAllowed(
            "callback_url must be an http(s) URL whose host resolves"
        ) from None
    names, nets = _allowed(settings)
    chosen = None
    for info in infos:
        addr = ipaddress.ip_address(info[4][0])
        if not (host in names or any(addr in net for net in nets) or addr.is_global):
            raise CallbackNotAllowed(
                f"{host} is not a public address; allow it with UAVWPT_CALLBACK_ALLOWED_HOSTS"
            )
        chosen = chosen or str(addr)
    if chosen is None:
        raise CallbackNotAllowed(f"{host} has no address")
    return chosen


def _pinned(url: str, address: str) -> tuple[str, dict[str, str], dict[str, str]]:
    """url with its host replaced by the checked address, the Host header and TLS name."""
    parts = urlsplit(url)
    host = parts.hostname or ""
    literal = f"[{address}]" if ":" in address else address
    netloc = literal + (f":{parts.port}" if parts.port else "")
    port = f":{parts.port}" if parts.port else ""
    return (
        urlunsplit(parts._replace(netloc=netloc)),
        {"Host": host + port},
        {"sni_hostname": host},
    )


def deliver(
    url: str,
    body: bytes,
    event: str,
    settings: Settings,
    on_update: Callable[[CallbackState], None] = lambda s: None,
    sleep: Callable[[float], None] = time.sleep,
) -> CallbackState:
    """POST body to url until a 2xx answer or settings.callback_attempts tries, waiting
    callback_backoff_s, then twice as long each time. on_update sees every attempt."""
    state = CallbackState(url=url)
    secret = settings.callback_secret.get_secret_value() if settings.callback_secret else ""
    wait = settings.callback_backoff_s
    delivery = uuid.uuid4().hex
    for attempt in range(1, settings.callback_attempts + 1):
        state.attempts = attempt
        try:
            target, host, tls = _pinned(url, check_url(url, settings))
            t = int(time.time())
            with httpx.Client(
                timeout=settings.callback_timeout_s, follow_redirects=False
            ) as client:
                r = client.request(
                    "POST",
                    target,
                    content=body,
                    extensions=tls,
                    headers={
                        "Content-Type": "application/json",
                        SIGNATURE_HEADER: f"t={t},v1={signature(secret, t, body)}",
                        "X-Uavwpt-Event": event,
                        "X-Uavwpt-Delivery": delivery,
                        **host,
                    },
                )
            if 200 <= r.status_code < 300:
                state.status = "delivered"
                state.delivered_at = datetime.now(UTC)
                state.last_error = None
                on_update(state.model_copy())
                return state
            state.last_error = f"HTTP {r.status_code}"
        except CallbackNotAllowed as exc:
            state.last_error = str(exc)
            state.status = "failed"  # not a passing fault: no retry
            on_update(state.model_copy())
            return state
        except httpx.HTTPError as exc:
            state.last_error = f"{type(exc).__name__}: {exc}"
        on_update(state.model_copy())
        if attempt < settings.callback_attempts:
            sleep(wait)
            wait *= 2
    state.status = "failed"
    on_update(state.model_copy())
    return state


def deliver_in_background(
    url: str,
    body: bytes,
    event: str,
    settings: Settings,
    on_update: Callable[[CallbackState], None],
) -> threading.Thread:
    thread = threading.Thread(
        target=deliver, args=(url, body, event, settings, on_update), name="callback", daemon=True
    )
    thread.start()
    return thread
