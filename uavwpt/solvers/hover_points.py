"""Hover points: LS-FCM (K given or searched), splits, or the request's explicit points."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..schema.params import Params
from ..schema.reasons import Reason, battery_reason
from ..schema.request import Id
from ..units import j_to_wh
from .allocation import Allocation, allocate
from .channel import expected_gain, flight_energy_j, mb_to_bits
from .clustering import lowest_loss_labels, ls_fcm, polish_centres
from .costs import over_alone, straight_trip_j
from .layout import Layout


@dataclass
class HoverPoints:
    ids: list[Id]
    xy: np.ndarray  # (K, 2)
    labels: np.ndarray  # (n,) hover index per IoTD, -1 when unassigned
    unassigned: dict[int, Reason] = field(default_factory=dict)  # IoTD index -> reason
    source: str = "ls-fcm"
    notes: list[str] = field(default_factory=list)
    left_with: dict[int, int] = field(default_factory=dict)  # IoTD -> its unserved hover
    solved: SolvedP1 | None = None  # P1 as choosing these hover points last solved it


@dataclass(frozen=True)
class SolvedP1:
    """P1 for hover points xy with association labels under one UAV's radio and powers."""

    key: tuple
    xy: np.ndarray
    labels: np.ndarray
    allocation: Allocation

    def for_(self, key: tuple, xy: np.ndarray, labels: np.ndarray) -> Allocation | None:
        """The allocation when it was solved for these inputs, else None."""
        same = (
            key == self.key
            and xy.shape == self.xy.shape
            and np.array_equal(xy, self.xy)
            and np.array_equal(labels, self.labels)
        )
        return self.allocation if same else None

    def after_moves(
        self,
        layout: Layout,
        xy: np.ndarray,
        labels: np.ndarray,
        changed: np.ndarray,
        params: Params,
    ) -> SolvedP1:
        """P1 for hover points xy and labels that differ from these only at the hover points
        `changed` (moved, or with IoTDs taken away): those solved again, the rest kept.
        Each hover point's P1 is its own, so this is what solving all of them gives."""
        old = self.allocation
        changed = np.unique(changed)
        where = np.full(xy.shape[0], -1, dtype=np.int64)
        where[changed] = np.arange(changed.size)
        sub = np.where(labels >= 0, where[np.maximum(labels, 0)], -1)
        part = allocate_for(layout, xy[changed], sub, params)
        collect = np.zeros(labels.shape[0])
        collect[self.labels >= 0] = old.collect_s
        collect[sub >= 0] = part.collect_s
        charge, max_collect, energy = (
            old.charge_s.copy(),
            old.max_collect_s.copy(),
            old.hover_energy_j.copy(),
        )
        charge[changed], max_collect[changed] = part.charge_s, part.max_collect_s
        energy[changed] = part.hover_energy_j
        alloc = Allocation(charge, collect[labels >= 0], max_collect, energy)
        return SolvedP1(self.key, xy.copy(), labels.copy(), alloc)


def p1_key(params: Params) -> tuple:
    u = params.uav
    return (
        u.altitude_m,
        u.transmit_power_w,
        u.hover_power_w,
        tuple(sorted(params.channel.model_dump().items())),
    )


def allocate_for(layout: Layout, xy: np.ndarray, labels: np.ndarray, params: Params) -> Allocation:
    """P1 for hover points xy with the given association (IoTDs with label -1 skipped)."""
    served = labels >= 0
    horizontal = np.hypot(*(layout.xy[served] - xy[labels[served]]).T)
    return allocate(
        expected_gain(horizontal, params),
        mb_to_bits(layout.data_mb[served]),
        labels[served],
        xy.shape[0],
        params,
    )


def _breaks_alone(
    layout: Layout,
    xy: np.ndarray,
    labels: np.ndarray,
    data_mb: np.ndarray,
    energy_j: np.ndarray,
    params: Params,
) -> tuple[np.ndarray, np.ndarray]:
    """Which hover points no UAV can serve alone: over the storage, or over the battery
    with the flight out and back. For a fleet: over every type's storage, or over every
    type's battery from its own depot with its own P1 energy (energy_j is the design
    type's)."""
    if len(layout.fleet) == 1:
        return over_alone(_out_back_j(layout, xy, params), energy_j, data_mb, params.uav)
    storage = max(m.params.uav.storage_mb for m in layout.fleet)
    over_energy = np.ones(xy.shape[0], dtype=bool)
    for i, member in enumerate(layout.fleet):
        e = (
            energy_j
            if i == layout.design
            else allocate_for(layout, xy, labels, member.params).hover_energy_j
        )
        out_back = straight_trip_j(layout.depots_xy[member.depot], xy, member.params)
        over_energy &= over_alone(out_back, e, data_mb, member.params.uav)[1]
    return data_mb > storage, over_energy


def _out_back_j(layout: Layout, xy: np.ndarray, params: Params) -> np.ndarray:
    """The flight from the depot to each point and back."""
    return straight_trip_j(layout.depot, xy, params)


def _alone_reason(
    layout: Layout,
    xy: np.ndarray,
    k: int | np.integer,
    over_data: bool,
    data_mb: float,
    energy_j: float,
    params: Params,
) -> Reason:
    """Why hover point k cannot be served by one UAV alone."""
    if len(layout.fleet) > 1:
        if over_data:
            return Reason(
                "storage_exceeded_alone", f"data {data_mb:.3f} MB exceeds every UAV type's storage"
            )
        flights = [
            bool(
                over_alone(
                    straight_trip_j(layout.depots_xy[m.depot], xy[k], m.params),
                    0.0,
                    0.0,
                    m.params.uav,
                )[1]
            )
            for m in layout.fleet
        ]
        return battery_reason(
            "no UAV type can fly out from its depot, hover there and come back on one battery",
            all(flights),
        )
    if over_data:
        return Reason(
            "storage_exceeded_alone",
            f"data {data_mb:.3f} MB exceeds the UAV storage {params.uav.storage_mb:.3f} MB",
        )
    flight = float(_out_back_j(layout, xy[k : k + 1], params)[0])
    return battery_reason(
        f"hover energy {j_to_wh(energy_j):.2f} Wh plus the flight there "
        f"and back ({j_to_wh(flight):.2f} Wh) exceeds one battery",
        flight > params.uav.usable_j,
    )


def _two_means(pts: np.ndarray) -> np.ndarray:
    """Split >= 2 points in two along their main axis (Lloyd iterations from the ends)."""
    centred = pts - pts.mean(axis=0)
    axis = np.linalg.svd(centred, full_matrices=False)[2][0]
    proj = centred @ axis
    if np.ptp(proj) == 0:
        return (np.arange(pts.shape[0]) % 2).astype(np.int64)
    c = np.stack([pts[np.argmin(proj)], pts[np.argmax(proj)]])
    lab = np.zeros(pts.shape[0], dtype=np.int64)
    for _ in range(10):
        lab = np.argmin(((pts[:, None, :] - c[None]) ** 2).sum(axis=2), axis=1)
        if lab.min() == lab.max():
            lab = (proj > np.median(proj)).astype(np.int64)
        c = np.stack([pts[lab == j].mean(axis=0) for j in (0, 1)])
    return lab


def _split_in_two(
    layout: Layout, xy: np.ndarray, labels: np.ndarray, cand: np.ndarray, params: Params
) -> tuple[np.ndarray, np.ndarray, list[Any]]:
    """Each hover point of cand cut in two (2-means of its IoTDs), the new halves after
    the old points, every centre polished: (the trial centres, labels, and the hover point
    each new one split from)."""
    new_xy, new_labels = [], labels.copy()
    owner: list[Any] = []  # numpy ints, as cand gives them
    next_id = xy.shape[0]
    for k in cand:
        members = np.flatnonzero(labels == k)
        half = _two_means(layout.xy[members])
        new_labels[members[half == 1]] = next_id + len(owner)
        owner.append(k)
        new_xy.append(layout.xy[members[half == 1]].mean(axis=0))
    trial_xy = np.vstack([xy, np.asarray(new_xy)]) if new_xy else xy.copy()
    for k in cand:  # re-centre the remaining halves on their members
        trial_xy[k] = layout.xy[new_labels == k].mean(axis=0)
    trial_xy = polish_centres(
        layout.xy[new_labels >= 0], new_labels[new_labels >= 0], trial_xy, params
    )
    return trial_xy, new_labels, owner


def refine(
    layout: Layout,
    xy: np.ndarray,
    labels: np.ndarray,
    params: Params,
    beneficial: bool,
    max_rounds: int = 12,
) -> tuple[np.ndarray, np.ndarray, dict[int, Reason], int, SolvedP1 | None]:
    """Split hover points that break storage or battery alone, and (beneficial=True) those
    whose hover energy exceeds that of two halves plus the flight between them (there and
    back, an upper bound of the detour). Single IoTDs that still break are unassigned.
    Also returns the last P1 solved (for the pipeline to reuse when it is for the result)."""
    labels = labels.copy()
    unassigned: dict[int, Reason] = {}
    splits = 0
    solved = None
    for _ in range(max_rounds):
        alloc = allocate_for(layout, xy, labels, params)
        solved = SolvedP1(p1_key(params), xy.copy(), labels.copy(), alloc)
        served = labels >= 0
        data = np.bincount(labels[served], weights=layout.data_mb[served], minlength=xy.shape[0])
        count = np.bincount(labels[served], minlength=xy.shape[0])
        over_data, over_energy = _breaks_alone(
            layout, xy, labels, data, alloc.hover_energy_j, params
        )
        must = over_data | over_energy
        for k in np.flatnonzero(must & (count == 1)):
            i = int(np.flatnonzero(labels == k)[0])
            unassigned[i] = _alone_reason(
                layout,
                xy,
                k,
                bool(over_data[k]),
                float(data[k]),
                float(alloc.hover_energy_j[k]),
                params,
            )
            labels[i] = -1
        cand = np.flatnonzero((must | beneficial) & (count >= 2))
        if cand.size == 0:
            break
        trial_xy, new_labels, owner = _split_in_two(layout, xy, labels, cand, params)
        trial = allocate_for(layout, trial_xy, new_labels, params)
        accept = np.zeros(trial_xy.shape[0], dtype=bool)
        for j, k in enumerate(owner):
            b = xy.shape[0] + j
            gap = straight_trip_j(trial_xy[b], trial_xy[k], params)
            better = (
                trial.hover_energy_j[k] + trial.hover_energy_j[b] + gap < alloc.hover_energy_j[k]
            )
            if must[k] or better:
                accept[k] = accept[b] = True
        if not accept.any():
            break
        keep_new = accept[xy.shape[0] :]
        for j, k in enumerate(owner):
            if not keep_new[j]:
                new_labels[new_labels == xy.shape[0] + j] = k
        remap = np.full(trial_xy.shape[0], -1)
        kept = np.r_[np.ones(xy.shape[0], dtype=bool), keep_new]
        remap[kept] = np.arange(kept.sum())
        labels = np.where(new_labels >= 0, remap[np.maximum(new_labels, 0)], -1)
        xy = np.vstack(
            [
                np.where(accept[: xy.shape[0], None], trial_xy[: xy.shape[0]], xy),
                trial_xy[xy.shape[0] :][keep_new],
            ]
        )
        xy = polish_centres(layout.xy[labels >= 0], labels[labels >= 0], xy, params)
        splits += int(keep_new.sum())
    return xy, labels, unassigned, splits, solved


def _flight_estimate_j(
    layout: Layout, xy: np.ndarray, data: np.ndarray, energy_j: np.ndarray, params: Params
) -> float:
    """Flight energy of a savings construction: the cheap yardstick of the K search."""
    from .routing.construction import savings
    from .routing.problem import RoutingProblem

    u = params.uav
    problem = RoutingProblem.from_energy(
        layout.depot, xy, data, energy_j, u.storage_mb, u.usable_j, u.flight_j_per_m
    )
    nodes = [i + 1 for i in range(xy.shape[0]) if problem.alone_fits()[i + 1]]
    routes = savings(problem, nodes)
    return float(flight_energy_j(sum(problem.route_length(r) for r in routes), params))


def _lsfcm(
    layout: Layout, k: int, params: Params, seed: int, beneficial: bool
) -> tuple[np.ndarray, np.ndarray, dict[int, Reason], int, SolvedP1 | None]:
    c = ls_fcm(layout.xy, k, params, seed=seed)
    return refine(layout, c.centres, c.labels, params, beneficial)


def auto_k_candidates(n: int) -> list[int]:
    return sorted({max(1, min(n, round(n / f))) for f in (10.0, 5.0, 3.0)})


def choose_hover_points(layout: Layout) -> HoverPoints:
    """The hover points and their IoTDs: the explicit ones, LS-FCM with the request's K, or
    LS-FCM with K chosen by estimated energy (auto K)."""
    params = layout.params
    seed = layout.options.seed
    if layout.explicit_ids:
        return _explicit(layout)
    if layout.hover_count is not None:
        xy, labels, unassigned, splits, solved = _lsfcm(
            layout, layout.hover_count, params, seed, False
        )
        notes = [f"LS-FCM with K={layout.hover_count}"]
        if splits:
            notes.append(
                f"{splits} hover points split off clusters that broke storage or battery alone"
            )
        return HoverPoints(
            list(range(xy.shape[0])), xy, labels, unassigned, "ls-fcm", notes, solved=solved
        )
    best: tuple[float, int, tuple] | None = None
    tried = []
    for k in auto_k_candidates(layout.n):
        xy, labels, unassigned, _, solved = _lsfcm(layout, k, params, seed, True)
        alloc = solved.for_(p1_key(params), xy, labels) if solved else None
        if alloc is None:
            alloc = allocate_for(layout, xy, labels, params)
            solved = SolvedP1(p1_key(params), xy.copy(), labels.copy(), alloc)
        served = labels >= 0
        data = np.bincount(labels[served], weights=layout.data_mb[served], minlength=xy.shape[0])
        total = float(alloc.hover_energy_j.sum()) + _flight_estimate_j(
            layout, xy, data, alloc.hover_energy_j, params
        )
        total += 1e12 * len(unassigned)  # never prefer leaving IoTDs out
        tried.append(f"K0={k}->{xy.shape[0]}: {j_to_wh(total):.2f} Wh")
        if best is None or total < best[0]:
            best = (total, k, (xy, labels, unassigned, solved))
    assert best is not None
    xy, labels, unassigned, solved = best[2]
    notes = [
        f"auto K: LS-FCM from K0 in {auto_k_candidates(layout.n)} with energy-driven "
        f"splits, estimated totals {'; '.join(tried)}; chose K={xy.shape[0]}"
    ]
    return HoverPoints(
        list(range(xy.shape[0])), xy, labels, unassigned, "ls-fcm-auto", notes, solved=solved
    )


def _explicit(layout: Layout) -> HoverPoints:
    params = layout.params
    xy = layout.explicit_xy.copy()
    ids = list(layout.explicit_ids)
    if layout.explicit_labels is not None:
        labels = layout.explicit_labels.copy()
        source = "explicit-assigned"
    else:
        labels = lowest_loss_labels(layout.xy, xy, params)
        source = "explicit"
    alloc = allocate_for(layout, xy, labels, params)
    data = np.bincount(labels, weights=layout.data_mb, minlength=xy.shape[0])
    over_data, over_energy = _breaks_alone(layout, xy, labels, data, alloc.hover_energy_j, params)
    unassigned: dict[int, Reason] = {}
    left_with: dict[int, int] = {}
    for k in np.flatnonzero(over_data | over_energy):
        why = _alone_reason(
            layout,
            xy,
            k,
            bool(over_data[k]),
            float(data[k]),
            float(alloc.hover_energy_j[k]),
            params,
        ).about(f"hover point {ids[k]}")
        for i in np.flatnonzero(labels == k):
            unassigned[int(i)] = why
            left_with[int(i)] = int(k)
            labels[i] = -1
    return HoverPoints(
        ids,
        xy,
        labels,
        unassigned,
        source,
        [f"{len(ids)} explicit hover points ({source})"],
        left_with,
    )
