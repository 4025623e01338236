"""Which airframe flies which sortie, in which order: a list-scheduling start (the longest
sortie first, onto the airframe that is free first), then a local search that moves a
sortie of a latest-landing airframe to another airframe, or swaps two, while the schedule
gets better (the makespan, then how many airframes land last, then the sum of the
landings). Packs that are recharged make the order on an airframe matter: the moves then
try every place and the timetable is flown for each; otherwise an airframe's day is its
sorties plus its turnarounds (`crew.day_s`)."""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from .crew import Crew, airframe_ends, day_s
from .sortie_params import DEFAULT_SORTIE, SortieParams

Sequences = list[list[int]]
Key = tuple[float, int, float]


def schedule_key(
    sequences: Sequence[Sequence[int]],
    duration_s: Sequence[float],
    crew: Crew,
    params: SortieParams = DEFAULT_SORTIE,
) -> Key:
    """The schedule's worth, smaller better: the makespan, the airframes landing then, the
    sum of their last landings."""
    return _key(airframe_ends(sequences, duration_s, crew), params.eps_s)


def _key(ends: Sequence[float], eps_s: float) -> Key:
    top = max(ends, default=0.0)
    return (round(top, 6), sum(1 for e in ends if e >= top - eps_s), round(sum(ends), 6))


def list_schedule(duration_s: Sequence[float], crew: Crew) -> Sequences:
    """The longest sortie first, each onto the airframe whose day ends first."""
    order = sorted(range(len(duration_s)), key=lambda s: (-duration_s[s], s))
    m = crew.frames_for(len(duration_s))
    out: Sequences = [[] for _ in range(m)]
    day = [0.0] * m
    for s in order:
        a = min(range(m), key=lambda a: (day[a], a))
        out[a].append(s)
        day[a] = day_s(out[a], duration_s, crew)
    return out


def after_flying(
    duration_s: Sequence[float], crew: Crew, flying: Sequence[Sequence[int] | None]
) -> Sequences:
    """A re-plan's schedule: per airframe its sortie in flight (or none; None: the
    airframe is lost) kept first, the airframe ready again at its landing plus the
    turnaround; the other sorties, the longest first, each onto the airframe whose day
    ends first (never a lost one; with every airframe lost, they are on none)."""
    out: Sequences = [list(seq or []) for seq in flying]
    open_ = [a for a, seq in enumerate(flying) if seq is not None]
    day = [day_s(seq, duration_s, crew) for seq in out]
    taken = {s for seq in out for s in seq}
    rest = sorted(
        (s for s in range(len(duration_s)) if s not in taken), key=lambda s: (-duration_s[s], s)
    )
    for s in rest if open_ else []:
        a = min(open_, key=lambda a: (day[a], a))
        out[a].append(s)
        day[a] = day_s(out[a], duration_s, crew)
    return out


def assign(
    duration_s: Sequence[float],
    crew: Crew,
    start: Sequences | None = None,
    params: SortieParams = DEFAULT_SORTIE,
) -> Sequences:
    """The sequences of sorties per airframe: from `start` (its airframes' count must be
    the crew's) and from list scheduling, each improved (params.assign_rounds at most);
    the better. Airframes unlimited: sortie i on airframe i (improved when packs make them
    wait)."""
    rounds = params.assign_rounds
    if crew.airframes is None:
        alone = [[s] for s in range(len(duration_s))]
        return improve(alone, duration_s, crew, rounds, params) if crew.packs_bind else alone
    found = [improve(list_schedule(duration_s, crew), duration_s, crew, rounds, params)]
    if start is not None:
        found.append(improve([list(s) for s in start], duration_s, crew, rounds, params))
    return min(found, key=lambda seqs: schedule_key(seqs, duration_s, crew, params))


def improve(
    sequences: Sequences,
    duration_s: Sequence[float],
    crew: Crew,
    max_rounds: int,
    params: SortieParams = DEFAULT_SORTIE,
) -> Sequences:
    """The best move or swap from a latest-landing airframe, round by round, while one
    makes the schedule better. Packs that bind fly the timetable of every trial, at most
    params.max_work / sorties of them (hundreds of sorties stay quick, the result the same
    on any machine); otherwise airframes' days are counted."""
    if not crew.packs_bind:
        return _improve_days(sequences, duration_s, crew, max_rounds, params.eps_s)
    best = schedule_key(sequences, duration_s, crew, params)
    trials, budget = 0, max(200, params.max_work // max(1, len(duration_s)))
    for _ in range(max_rounds):
        found = None
        for cand in _neighbours(sequences, duration_s, crew, params.eps_s):
            trials += 1
            key = schedule_key(cand, duration_s, crew, params)
            if key < best:
                best, found = key, cand
            if trials >= budget:
                break
        if found is None or trials >= budget:
            return found or sequences
        sequences = found
    return sequences


def _improve_days(
    sequences: Sequences, duration_s: Sequence[float], crew: Crew, max_rounds: int, eps_s: float
) -> Sequences:
    """`improve` where an airframe's day is its sorties plus its turnarounds: each move
    counted on the days alone (the days after it by difference; the days again by
    `day_s` once it is made)."""
    seqs = [list(x) for x in sequences]
    days = [day_s(x, duration_s, crew) for x in seqs]
    for _ in range(max_rounds):
        best, move = _key(days, eps_s), None
        for cand_days, cand_move in _day_moves(seqs, days, duration_s, crew.turnaround_s, eps_s):
            key = _key(cand_days, eps_s)
            if key < best:
                best, move = key, cand_move
        if move is None:
            break
        a, i, b, j = move
        s = seqs[a].pop(i)
        if j is None:
            seqs[b].append(s)
        else:
            seqs[a].insert(i, seqs[b][j])
            seqs[b][j] = s
        days = [day_s(x, duration_s, crew) for x in seqs]
    return seqs


def _day_moves(
    seqs: Sequences, days: list[float], duration_s: Sequence[float], turn: float, eps_s: float
) -> Iterator[tuple[list[float], tuple[int, int, int, int | None]]]:
    """(the days after, (a, i, b, j)) of each move of sortie i of a latest airframe a to
    airframe b (j None) or swap with b's sortie j (a shorter one)."""
    top = max(days, default=0.0)
    for a in [a for a, e in enumerate(days) if e >= top - eps_s]:
        for i, s in enumerate(seqs[a]):
            left = days[a] - duration_s[s] - (turn if len(seqs[a]) > 1 else 0.0)
            for b in range(len(seqs)):
                if b == a:
                    continue
                nd = list(days)
                nd[a], nd[b] = left, days[b] + duration_s[s] + (turn if seqs[b] else 0.0)
                yield nd, (a, i, b, None)
                for j, t in enumerate(seqs[b]):
                    if duration_s[t] < duration_s[s]:
                        nd = list(days)
                        nd[a] = days[a] - duration_s[s] + duration_s[t]
                        nd[b] = days[b] - duration_s[t] + duration_s[s]
                        yield nd, (a, i, b, j)


def _latest(
    sequences: Sequences, duration_s: Sequence[float], crew: Crew, eps_s: float
) -> list[int]:
    ends = airframe_ends(sequences, duration_s, crew)
    top = max(ends, default=0.0)
    return [a for a, e in enumerate(ends) if e >= top - eps_s]


def _neighbours(
    sequences: Sequences, duration_s: Sequence[float], crew: Crew, eps_s: float
) -> Iterator[Sequences]:
    """Each sortie of a latest airframe moved to another airframe (every place when packs
    bind, the end otherwise), or swapped with one of another airframe's."""
    every_place = crew.packs_bind
    for a in _latest(sequences, duration_s, crew, eps_s):
        for i, s in enumerate(sequences[a]):
            for b in range(len(sequences)):
                if b == a:
                    continue
                places = range(len(sequences[b]) + 1) if every_place else [len(sequences[b])]
                for j in places:
                    cand = [list(x) for x in sequences]
                    del cand[a][i]
                    cand[b].insert(j, s)
                    yield cand
                for j, t in enumerate(sequences[b]):
                    if duration_s[t] < duration_s[s] or every_place:
                        cand = [list(x) for x in sequences]
                        cand[a][i], cand[b][j] = t, s
                        yield cand
