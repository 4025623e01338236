"""The crew's timetable and the assignment of sorties to airframes, alone."""

import itertools
import math

import pytest

from uavwpt.solvers.sorties.assign import assign, schedule_key
from uavwpt.solvers.sorties.crew import Crew, lower_bound_s, timetable


def test_an_airframe_waits_for_its_turnaround_and_flies_its_sorties_in_order():
    crew = Crew(airframes=1, turnaround_s=100.0, packs=None, recharge_s=None)
    tt = timetable([[2, 0, 1]], [10.0, 20.0, 30.0], crew)
    assert [tt.start_s[s] for s in (2, 0, 1)] == [0.0, 130.0, 240.0]
    assert [tt.place[s] for s in (2, 0, 1)] == [0, 1, 2]
    assert tt.makespan_s == 260.0 and tt.packs_used == 3


def test_a_pack_flies_again_only_after_its_recharge():
    """Two airframes, two packs recharged in 500 s: the third sortie waits for the first
    pack back (landed at 100 s), not for its airframe (ready at 150 s)."""
    crew = Crew(airframes=2, turnaround_s=50.0, packs=2, recharge_s=500.0)
    tt = timetable([[0, 2], [1]], [100.0, 300.0, 10.0], crew)
    assert tt.start_s == [0.0, 0.0, 600.0]
    assert tt.pack[2] == tt.pack[0] and tt.packs_used == 2


def test_without_recharge_a_sortie_past_the_packs_never_flies():
    crew = Crew(airframes=1, turnaround_s=0.0, packs=2, recharge_s=None)
    tt = timetable([[0, 1, 2]], [1.0, 1.0, 1.0], crew)
    assert tt.start_s[2] == math.inf and tt.packs_used == 2


def test_the_lower_bound_counts_a_turnaround_per_sortie_after_each_airframes_first():
    crew = Crew(airframes=2, turnaround_s=120.0, packs=None, recharge_s=None)
    assert lower_bound_s([700.0, 600.0, 500.0, 400.0], crew) == (2200 + 2 * 120) / 2
    assert lower_bound_s([2000.0, 10.0], crew) == 2000.0


def _best_by_brute_force(durations, crew):
    m = crew.airframes
    best = math.inf
    for owners in itertools.product(range(m), repeat=len(durations)):
        seqs = [[s for s, a in enumerate(owners) if a == b] for b in range(m)]
        best = min(best, schedule_key(seqs, durations, crew)[0])
    return best


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("airframes", [2, 3])
def test_the_assignment_is_within_a_few_percent_of_the_best_one(seed, airframes):
    """Against every assignment of 7 sorties: list scheduling and the local search land
    within 5% of the optimum (and never below it)."""
    import numpy as np

    rng = np.random.default_rng(seed)
    durations = rng.uniform(200, 900, 7).tolist()
    crew = Crew(airframes=airframes, turnaround_s=120.0, packs=None, recharge_s=None)
    seqs = assign(durations, crew)
    assert sorted(s for seq in seqs for s in seq) == list(range(7))
    got = timetable(seqs, durations, crew).makespan_s
    best = _best_by_brute_force(durations, crew)
    assert best - 1e-6 <= got <= best * 1.05


def test_the_assignment_keeps_packs_and_recharge():
    crew = Crew(airframes=3, turnaround_s=60.0, packs=3, recharge_s=900.0)
    durations = [600.0, 550.0, 500.0, 450.0, 400.0, 350.0]
    tt = timetable(assign(durations, crew), durations, crew)
    flights = sorted(zip(tt.pack, tt.start_s, tt.end_s, strict=True))
    for (p, _, end), (q, start, _) in itertools.pairwise(flights):
        if p == q:
            assert start >= end + 900.0 - 1e-9
    assert tt.packs_used == 3 and math.isfinite(tt.makespan_s)


@pytest.mark.parametrize("crew", [Crew(10, 120.0, None, None), Crew(10, 120.0, 12, 600.0)])
def test_two_hundred_sorties_on_ten_airframes(crew):
    """Every sortie flown once; without packs that bind, within 2% of the lower bound."""
    import numpy as np

    durations = np.random.default_rng(0).uniform(300, 900, 200).tolist()
    seqs = assign(durations, crew)
    assert sorted(s for seq in seqs for s in seq) == list(range(200)) and len(seqs) == 10
    tt = timetable(seqs, durations, crew)
    assert math.isfinite(tt.makespan_s)
    if crew.packs is None:
        assert tt.makespan_s <= lower_bound_s(durations, crew) * 1.02


def test_sorties_of_another_type_do_not_count_in_a_types_timetable():
    """The durations of every sortie, three of them flown by this type's airframes: the
    other two (another type's) neither start nor count in any airframe's landing, also
    with recharged packs (a mixed fleet's makespan was inf before)."""
    crew = Crew(airframes=2, turnaround_s=100.0, packs=3, recharge_s=900.0)
    tt = timetable([[0, 2], [4]], [300.0, 50.0, 200.0, 70.0, 400.0], crew)
    assert tt.ends_by_airframe(2) == [600.0, 400.0]
    assert tt.airframe[1] == tt.airframe[3] == -1
    assert schedule_key([[0, 2], [4]], [300.0, 50.0, 200.0, 70.0, 400.0], crew)[0] == 600.0
    assert tt.packs_used == 3


def _random_days(seed: int):
    """Random airframes' sequences over random durations (some airframes idle), and a
    crew whose packs never make a sortie wait (unlimited, recharged or not)."""
    import numpy as np

    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(1, 40)), int(rng.integers(1, 8))
    durations = rng.uniform(30.0, 2500.0, n).tolist()
    owners = rng.integers(0, m, n)
    order = rng.permutation(n)
    seqs = [[int(s) for s in order if owners[s] == a] for a in range(m)]
    recharge = None if seed % 2 else float(rng.uniform(0.0, 3000.0))
    crew = Crew(
        airframes=m, turnaround_s=float(rng.uniform(0.0, 400.0)), packs=None, recharge_s=recharge
    )
    return seqs, durations, crew


@pytest.mark.parametrize("seed", range(40))
def test_day_s_is_the_timetables_landing_when_no_sortie_waits(seed):
    """Packs unlimited: each airframe's last landing by the timetable is day_s of its
    sequence, to the bit, and so are airframe_ends (with packs that bind, the timetable's
    own ends)."""
    from uavwpt.solvers.sorties.crew import airframe_ends, day_s

    seqs, durations, crew = _random_days(seed)
    tt = timetable(seqs, durations, crew)
    assert tt.ends_by_airframe(len(seqs)) == [day_s(seq, durations, crew) for seq in seqs]
    assert airframe_ends(seqs, durations, crew) == [day_s(seq, durations, crew) for seq in seqs]
    bind = Crew(crew.airframes, crew.turnaround_s, 2, 900.0)
    assert bind.packs_bind and not crew.packs_bind
    assert airframe_ends(seqs, durations, bind) == timetable(
        seqs, durations, bind
    ).ends_by_airframe(len(seqs))


@pytest.mark.parametrize("seed", range(40))
def test_the_held_kernels_days_are_day_s(seed):
    """The held search's kernel (`_held._days`) over the same sequences, each row a sortie
    whose duration is its length at speed 1 plus no hover: every airframe's day is day_s
    of its sequence, to the bit, and its count of sorties."""
    import numpy as np

    from uavwpt.solvers.sorties import _held
    from uavwpt.solvers.sorties.crew import day_s

    seqs, durations, crew = _random_days(seed)
    rows = [(a, s) for a, seq in enumerate(seqs) for s in seq] + [(-1, 0)]  # a spare row
    size = np.array([1] * (len(rows) - 1) + [0], dtype=np.int64)
    rtype = np.zeros(len(rows), dtype=np.int64)
    rframe = np.array([a for a, _ in rows], dtype=np.int64)
    st = np.zeros((len(rows), 4))
    st[:, 0] = [durations[s] for _, s in rows]
    day = np.zeros(len(seqs))
    n_on = np.zeros(len(seqs), dtype=np.int64)
    turn = np.full(len(seqs), crew.turnaround_s)
    _held._days(size, rtype, rframe, st, np.array([1.0]), turn, day, n_on)
    assert day.tolist() == [day_s(seq, durations, crew) for seq in seqs]
    assert n_on.tolist() == [len(seq) for seq in seqs]
