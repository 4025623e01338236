"""API keys: who may call the data endpoints, and under which name their jobs are kept.

Keys come from UAVWPT_API_KEYS (`key` or `name=key`, comma-separated) and/or
UAVWPT_API_KEYS_FILE (a line per key: `name:sha256-hex` or `sha256-hex`, as
`uavwpt hash-key` prints; `#` starts a comment). Only SHA-256 digests are kept in memory;
a presented key is hashed and compared with every digest in constant time. No keys
configured: the API is open (a warning at startup). Key values are never logged.
"""

from __future__ import annotations

import hashlib
import hmac
from dataclasses import dataclass
from pathlib import Path

from .settings import Settings

ANONYMOUS = "anonymous"  # the caller's name when no keys are configured


class Unauthorized(Exception):
    """No key, or one that is not configured."""


def hash_key(key: str) -> str:
    return hashlib.sha256(key.encode()).hexdigest()


@dataclass(frozen=True)
class KeyRing:
    digests: tuple[tuple[str, bytes], ...]  # (name, sha256 digest)

    def identify(self, authorization: str | None) -> str:
        """The name of the key in an `Authorization: Bearer <key>` header, or raise."""
        scheme, _, key = (authorization or "").partition(" ")
        if scheme.lower() != "bearer" or not key.strip():
            raise Unauthorized("send Authorization: Bearer <API key>")
        presented = hashlib.sha256(key.strip().encode()).digest()
        found = None
        for name, digest in self.digests:  # no early exit: the time does not tell which
            if hmac.compare_digest(presented, digest):
                found = name
        if found is None:
            raise Unauthorized("this API key is not valid")
        return found


def load_keys(settings: Settings) -> KeyRing | None:
    """The configured keys, or None when the API is open."""
    entries: list[tuple[str, bytes]] = []
    raw = settings.api_keys.get_secret_value() if settings.api_keys else ""
    for i, item in enumerate(filter(None, (s.strip() for s in raw.split(",")))):
        name, sep, key = item.partition("=")
        if not sep or not name.strip() or not key.strip("= "):  # a bare key, padding too
            name, key = f"key{i + 1}", item
        entries.append((name.strip(), hashlib.sha256(key.strip().encode()).digest()))
    if settings.api_keys_file is not None:
        entries += _read_file(settings.api_keys_file)
    return KeyRing(tuple(entries)) if entries else None


def _read_file(path: Path) -> list[tuple[str, bytes]]:
    out = []
    for n, line in enumerate(path.read_text().splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        name, _, digest = line.rpartition(":")
        digest = digest.strip().lower()
        if len(digest) != 64 or any(c not in "0123456789abcdef" for c in digest):
            raise ValueError(
                f"{path}:{n}: not a SHA-256 hex digest (make one with `uavwpt hash-key`)"
            )
        out.append((name.strip() or f"file{n}", bytes.fromhex(digest)))
    return out
