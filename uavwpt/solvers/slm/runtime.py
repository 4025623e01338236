"""SLM inference with numpy and onnxruntime only: the encoder once per augmented image,
then greedy multi-start decoding step by step; the best feasible tour set wins."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..routing.problem import RoutingProblem
from .augment import d4_transforms
from .env import DecodeState, action_mask, advance, finished
from .features import FeatureSpec, node_features, normalised_dist, scale_of


@dataclass(frozen=True)
class DecodeResult:
    routes: list[list[int]]
    length: float
    candidates: int
    feasible_candidates: int
    inference_ms: float


class SlmRuntime:
    """A registry model ready to decode; `name` and `version` go into every plan."""

    def __init__(
        self,
        encoder_path: Path,
        step_path: Path,
        name: str,
        version: str,
        model_cfg: dict,
        threads: int = 1,
    ) -> None:
        import onnxruntime as ort

        opts = ort.SessionOptions()
        opts.intra_op_num_threads = threads
        opts.inter_op_num_threads = 1
        providers = ["CPUExecutionProvider"]
        self.encoder = ort.InferenceSession(str(encoder_path), opts, providers=providers)
        self.step = ort.InferenceSession(str(step_path), opts, providers=providers)
        self.name, self.version = name, version
        self.cfg = model_cfg
        self.spec = FeatureSpec(angles=bool(model_cfg.get("angles", True)))

    def decode(
        self, problem: RoutingProblem, starts: int = 16, augment: int = 8, *, altitude_m: float
    ) -> DecodeResult:
        t0 = time.perf_counter()
        k = problem.n_hovers
        rel = problem.xy - problem.xy[0]
        images = d4_transforms(rel)[: max(1, min(augment, 8))] + problem.xy[0]  # (A, K+1, 2)
        a = images.shape[0]
        demand = np.broadcast_to(problem.demand, (a, k + 1))
        sc = scale_of(images)
        cap_data = np.full(a, problem.cap_data)
        cap_len_m = np.full(a, problem.cap_len)
        f = node_features(
            images,
            demand,
            np.broadcast_to(problem.hover_m, (a, k + 1)),
            cap_data,
            cap_len_m,
            altitude_m,
            self.spec,
        )
        h, keys = self.encoder.run(None, {"features": f})
        dist = normalised_dist(images)[0]  # the same for every image
        hover = (problem.hover_m / sc[0]).astype(np.float32)
        cap_len = problem.cap_len / sc[0]
        p = max(1, min(starts, k))
        # spread the starts: every k/p-th hover point by angle from the depot
        order = np.argsort(np.arctan2(rel[1:, 1], rel[1:, 0]))
        start_nodes = order[np.linspace(0, k - 1, p).round().astype(int)] + 1
        actions = _greedy(
            self.step,
            h,
            keys,
            dist,
            problem.demand.astype(np.float32),
            hover,
            float(problem.cap_data),
            float(cap_len),
            start_nodes,
            bool(self.cfg.get("context", True)),
        )
        best, best_len, feasible = None, np.inf, 0
        for seq in actions.reshape(-1, actions.shape[-1]):
            routes = _routes_of(seq)
            if sorted(x for r in routes for x in r) != list(range(1, k + 1)):
                continue
            if not all(problem.route_fits(r) for r in routes):
                continue
            feasible += 1
            length = sum(problem.route_length(r) for r in routes)
            if length < best_len:
                best, best_len = routes, length
        return DecodeResult(
            best or [],
            float(best_len),
            actions.shape[0] * actions.shape[1],
            feasible,
            (time.perf_counter() - t0) * 1e3,
        )


def _routes_of(seq: np.ndarray) -> list[list[int]]:
    routes: list[list[int]] = []
    cur: list[int] = []
    for x in seq:
        if x == 0:
            if cur:
                routes.append(cur)
            cur = []
        else:
            cur.append(int(x))
    if cur:
        routes.append(cur)
    return routes


def _greedy(
    step,
    h: np.ndarray,
    keys: np.ndarray,
    dist: np.ndarray,
    demand: np.ndarray,
    hover: np.ndarray,
    cap_data: float,
    cap_len: float,
    start_nodes: np.ndarray,
    context: bool,
) -> np.ndarray:
    """(A, P, T) greedy decoding, the numpy twin of policy.rollout(greedy=True)."""
    a, n1, d = h.shape
    p = start_nodes.size
    ia = np.arange(a)[:, None]
    cur = np.zeros((a, p), dtype=np.int64)
    visited = np.zeros((a, p, n1), dtype=bool)
    load_left = np.full((a, p), cap_data, dtype=np.float32)
    len_left = np.full((a, p), cap_len, dtype=np.float32)
    sum_emb = np.zeros((a, p, d), dtype=np.float32)
    count = np.zeros((a, p), dtype=np.float32)
    h_global = h.mean(axis=1, keepdims=True)
    h_depot = h[:, :1]
    home = dist[None, None, 0]
    finite_data, finite_len = np.isfinite(cap_data), np.isfinite(cap_len)
    out = []
    for t in range(2 * n1 + 2):
        d_row = dist[cur]  # (A,P,N+1)
        state_now = DecodeState(cur, visited, load_left, len_left)
        allowed = action_mask(state_now, d_row, demand[None, None, :], hover[None, None, :], home)
        done = finished(state_now)
        if t == 0:
            action = np.broadcast_to(start_nodes, (a, p)).copy()
        else:
            h_cur = h[ia, cur]
            if context:
                ctx = sum_emb / np.maximum(count, 1.0)[..., None] + h_global + h_cur + h_depot
            else:
                ctx = h_global + h_cur
            state = np.stack(
                [
                    load_left / cap_data if finite_data else np.ones_like(load_left),
                    len_left / cap_len if finite_len else np.ones_like(len_left),
                ],
                axis=-1,
            ).astype(np.float32)
            (logp,) = step.run(
                None,
                {
                    "context": ctx.astype(np.float32),
                    "state": state,
                    "keys": keys,
                    "dist_row": d_row,
                    "mask": allowed,
                },
            )
            action = logp.argmax(axis=-1)
        action = np.where(done, 0, action)
        out.append(action)
        step_len = np.take_along_axis(d_row, action[..., None], -1)[..., 0]
        to_depot = action == 0
        visited[ia, np.arange(p)[None, :], action] |= ~to_depot
        moved = advance(
            state_now,
            action,
            visited,
            step_len,
            demand[action],
            hover[action],
            cap_data,
            cap_len,
            np.where,
        )
        cur = action
        load_left = moved.load_left.astype(np.float32)
        len_left = moved.len_left.astype(np.float32)
        sum_emb = sum_emb + np.where(to_depot[..., None], 0.0, h[ia, action])
        count = count + (~to_depot)
        if finished(DecodeState(cur, visited, load_left, len_left)).all():
            break
    return np.stack(out, axis=-1)
