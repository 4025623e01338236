"""A UAV type's crew at the depot: its airframes, turnaround, packs and recharge, and the
timetable of sorties flown in a given order on each airframe: the one schedule every
airframe's day, landing and makespan is read from (`day_s` its shortcut where no sortie
waits for a pack)."""

from __future__ import annotations

import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass

from ...schema.params import UavParams

NEVER = math.inf  # the start of a sortie no pack is left for


@dataclass(frozen=True)
class Crew:
    """airframes None: one airframe a sortie; packs None: unlimited; recharge_s None: a
    landed pack is not charged again during the mission."""

    airframes: int | None
    turnaround_s: float
    packs: int | None
    recharge_s: float | None

    @classmethod
    def of(cls, uav: UavParams) -> Crew:
        return cls(uav.airframes, uav.turnaround_s, uav.packs, uav.recharge_s)

    def frames_for(self, n_sorties: int) -> int:
        """How many airframes fly n sorties."""
        return max(1, n_sorties) if self.airframes is None else self.airframes

    @property
    def packs_bind(self) -> bool:
        """Whether packs can make an airframe wait: limited and recharged (limited and
        not recharged, they cap the sorties instead)."""
        return self.packs is not None and self.recharge_s is not None


@dataclass
class Timetable:
    """Per sortie (by index): its airframe (-1: in none of the sequences flown, e.g. of
    another type), place on it, pack, start and end."""

    airframe: list[int]
    place: list[int]
    pack: list[int]
    start_s: list[float]
    end_s: list[float]

    @property
    def makespan_s(self) -> float:
        return max(self.end_s, default=0.0)

    def ends_by_airframe(self, n_frames: int) -> list[float]:
        """Each airframe's last landing (inf when one of its sorties finds no pack)."""
        out = [0.0] * n_frames
        for a, e in zip(self.airframe, self.end_s, strict=True):
            if a >= 0:
                out[a] = max(out[a], e)
        return out

    @property
    def packs_used(self) -> int:
        return len({p for p, s in zip(self.pack, self.start_s, strict=True) if s < NEVER})


def timetable(
    sequences: Sequence[Sequence[int]],
    duration_s: Sequence[float],
    crew: Crew,
    aloft: Sequence[int] = (),
) -> Timetable:
    """Fly each airframe's sorties in order: an airframe takes off when it is ready (at 0,
    or its last landing plus the turnaround) and a charged pack is (the earliest ready
    one); a landed pack is ready again recharge_s later. Airframes are served in the order
    they are ready (ties: those in `aloft`, a re-plan's airframes whose first sortie is in
    the air now, then the lower airframe); a sortie no pack is left for never starts
    (start and end inf)."""
    n = len(duration_s)
    out = Timetable([-1] * n, [0] * n, [-1] * n, [NEVER] * n, [NEVER] * n)
    packs = [(0.0, p) for p in range(crew.packs if crew.packs is not None else n)]
    first = set(aloft)
    ready = [(0.0, a not in first, a) for a, seq in enumerate(sequences) if seq]
    heapq.heapify(ready)
    place = [0] * len(sequences)
    while ready:
        t, _, a = heapq.heappop(ready)
        s = sequences[a][place[a]]
        out.airframe[s], out.place[s] = a, place[a]
        place[a] += 1
        if not packs:
            continue  # no pack: this sortie and the airframe's later ones never start
        pack_t, p = heapq.heappop(packs)
        start = max(t, pack_t)
        end = start + duration_s[s]
        out.pack[s], out.start_s[s], out.end_s[s] = p, start, end
        if crew.recharge_s is not None:
            heapq.heappush(packs, (end + crew.recharge_s, p))
        if place[a] < len(sequences[a]):
            heapq.heappush(ready, (end + crew.turnaround_s, True, a))
    _mark_unflown(sequences, out, place)
    return out


def day_s(seq: Sequence[int], duration_s: Sequence[float], crew: Crew) -> float:
    """An airframe's last landing flying seq where no sortie waits for a pack: exactly
    `timetable`'s (the same sums in the same order: each take-off the last landing plus
    the turnaround, each landing the take-off plus the sortie), 0 for none. Where packs
    bind (`Crew.packs_bind`) only the timetable knows the waits; where packs are limited
    and not recharged, the caller keeps the sorties within them."""
    end = 0.0
    for k, s in enumerate(seq):
        end = (end + crew.turnaround_s if k else end) + duration_s[s]
    return end


def airframe_ends(
    sequences: Sequence[Sequence[int]], duration_s: Sequence[float], crew: Crew
) -> list[float]:
    """Each airframe's last landing: by the timetable where packs bind, else its day."""
    if crew.packs_bind:
        return timetable(sequences, duration_s, crew).ends_by_airframe(len(sequences))
    return [day_s(seq, duration_s, crew) for seq in sequences]


def _mark_unflown(sequences: Sequence[Sequence[int]], out: Timetable, place: list[int]) -> None:
    """The airframe and place of the sorties after one that found no pack."""
    for a, seq in enumerate(sequences):
        for j in range(place[a], len(seq)):
            out.airframe[seq[j]], out.place[seq[j]] = a, j


def lower_bound_s(duration_s: Sequence[float], crew: Crew) -> float:
    """max(longest sortie, (sum of sorties + turnarounds) / airframes), the turnarounds
    being one per sortie after each airframe's first."""
    if not duration_s:
        return 0.0
    m = crew.frames_for(len(duration_s))
    turns = max(0, len(duration_s) - m) * crew.turnaround_s
    return max(max(duration_s), (sum(duration_s) + turns) / m)
