"""What "the same plan" means across machines: the same structure, ids, routes and
assignments exactly, and every figure to a relative 1e-9.

Two CPUs may round the last bit of a float differently (another libm, another SIMD path
of a numpy reduction: 709.9963042948261 against ...262, 1.4e-16 relative, was seen
between an EPYC and a Xeon), and LS-FCM's iterations can carry such a bit a few places
further; 1e-9 is far above that and far below anything a planner's choice changes (a
metre in 1000 km). A different route, hover point or assignment is never within it: those
are compared exactly."""

from __future__ import annotations

import math
from typing import Any

REL = 1e-9
ABS = 1e-9  # figures that are zero on one machine and 1e-17 on another


def plan_differences(a: Any, b: Any, where: str = "plan", rel: float = REL) -> list[str]:
    """Every place where a and b differ beyond the tolerance (empty: the same plan)."""
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
        return [] if a == b else [f"{where}: {a!r} != {b!r}"]
    if isinstance(a, float | int) and isinstance(b, float | int):
        if isinstance(a, int) and isinstance(b, int):
            return [] if a == b else [f"{where}: {a} != {b}"]
        ok = math.isclose(a, b, rel_tol=rel, abs_tol=ABS)
        return [] if ok else [f"{where}: {a!r} != {b!r} (beyond {rel} relative)"]
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return [f"{where}: keys {sorted(a.keys() ^ b.keys())} in one only"]
        return [d for k in a for d in plan_differences(a[k], b[k], f"{where}.{k}", rel)]
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return [f"{where}: {len(a)} items != {len(b)}"]
        return [
            d
            for i, (x, y) in enumerate(zip(a, b, strict=True))
            for d in plan_differences(x, y, f"{where}[{i}]", rel)
        ]
    return [] if a == b else [f"{where}: {a!r} != {b!r}"]


def assert_same_plan(a: dict, b: dict, rel: float = REL, hint: str = "") -> None:
    diffs = plan_differences(a, b, rel=rel)
    assert not diffs, "\n".join([*diffs[:20], hint])
