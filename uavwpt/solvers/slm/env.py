"""The SLM's decoding environment, shared by the torch rollout (training) and the numpy /
onnxruntime decoder (serving), so the rules of a step exist once.

A decoding state holds P sequences per instance (B instances: a batch in training, the D4
images when serving). Every function here works on numpy arrays and torch tensors alike.
Units: distances, hover and the battery over the layout's scale; data in MB; an unlimited
capacity is inf (its comparisons then always pass).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

Array = Any  # numpy.ndarray or torch.Tensor

SLACK = 1e-9  # float32 rounding in the capacity tests


@dataclass
class DecodeState:
    cur: Array  # (B, P) int: the node each sequence is at (0: the depot)
    visited: Array  # (B, P, N+1) bool: hover points served so far (the depot never)
    load_left: Array  # (B, P) float: storage left on the current UAV, MB
    len_left: Array  # (B, P) float: battery left on the current UAV, in scaled metres


def action_mask(
    state: DecodeState, d_row: Array, demand: Array, hover: Array, home: Array
) -> Array:
    """(B, P, N+1) bool, True = allowed: an unvisited hover point whose data fits the
    storage left and whose flight there, hover and flight home fit the battery left; the
    depot from a hover point, or from the depot when nothing fits a fresh UAV (done).

    d_row (B, P, N+1): distance from each sequence's node; demand, hover, home (B|1, 1,
    N+1): data, hover energy and distance to the depot of every node."""
    allowed = (
        ~state.visited
        & (demand <= state.load_left[..., None] + SLACK)
        & (d_row + hover + home <= state.len_left[..., None] + SLACK)
    )
    allowed[..., 0] = False
    none_left = ~allowed[..., 1:].any(-1)
    allowed[..., 0] = (state.cur != 0) | none_left
    return allowed


def finished(state: DecodeState) -> Array:
    """(B, P) bool: every hover point served and the UAV home."""
    return state.visited[..., 1:].all(-1) & (state.cur == 0)


def advance(
    state: DecodeState,
    action: Array,
    visited: Array,
    step_len: Array,
    demand_at: Array,
    hover_at: Array,
    full_data: Array,
    full_len: Array,
    where: Callable[..., Array],
) -> DecodeState:
    """The state once each sequence has taken `action` (B, P): back at the depot (action 0)
    a fresh UAV, its storage and battery full again (full_data, full_len); at a hover point
    the storage less its data (demand_at) and the battery less the flight there (step_len)
    and its hover (hover_at). visited: the caller's, with the action marked (numpy marks it
    in place, torch makes a new tensor); where: np.where or torch.where."""
    to_depot = action == 0
    return DecodeState(
        action,
        visited,
        where(to_depot, full_data, state.load_left - demand_at),
        where(to_depot, full_len, state.len_left - step_len - hover_at),
    )
