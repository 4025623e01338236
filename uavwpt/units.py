"""Energy units: the API speaks Wh (and a pack's mAh at its voltage), the model computes in
J. Every conversion between them goes through here: `wh * J_PER_WH` one way, `j / J_PER_WH`
the other, the same floats wherever they are done."""

from __future__ import annotations

J_PER_WH = 3600.0  # 1 Wh = 3600 J
MAH_PER_AH = 1000.0


def wh_to_j(wh: float) -> float:
    """Energy in J of `wh` watt-hours."""
    return wh * J_PER_WH


def j_to_wh(j: float) -> float:
    """Energy in Wh of `j` joules."""
    return j / J_PER_WH


def mah_to_wh(mah: float, volts: float) -> float:
    """A pack's energy in Wh: its charge in mAh at its (nominal) voltage."""
    return mah / MAH_PER_AH * volts


def mah_to_j(mah: float, volts: float) -> float:
    """A pack's energy in J: its charge in mAh at its (nominal) voltage."""
    return wh_to_j(mah_to_wh(mah, volts))
