"""`uavwpt train`: imitation warm start, then POMO-style REINFORCE with a shared baseline,
per-instance reward normalisation and random D4 images, over a curriculum of sizes.
Checkpoints every few minutes; `--resume` continues from the last one."""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch

from ..routing.heuristic import solve_heuristic
from ..routing.problem import RoutingProblem
from .augment import d4_transforms
from .features import FeatureSpec, node_features, normalised_dist, scale_of
from .instances import Batch, sample_batch
from .policy import Rollout, SlmConfig, SlmPolicy, rollout

ALTITUDE_M = 20.0  # the training layouts' flight altitude (the paper's H)


@dataclass
class TrainConfig:
    out: str = "runs/slm"
    minutes: float = 60.0
    sizes: tuple[int, ...] = (20, 50, 100)
    size_share: tuple[float, ...] = (0.25, 0.4, 0.35)  # of the RL time, in order
    starts: int = 20  # POMO starts per instance
    warm_instances: int = 1500  # imitation instances (0: none)
    warm_epochs: int = 6
    warm_share: float = 0.2  # at most this share of the time for imitation
    lr: float = 3e-4
    penalty: float = 2.0  # per unvisited hover point, in layout scales
    seed: int = 0
    threads: int = 2
    val_instances: int = 24
    val_time_s: float = 0.5  # heuristic time per validation instance (the yardstick)
    model: SlmConfig = field(default_factory=SlmConfig)


def batch_size_for(k: int) -> int:
    return {20: 64, 50: 32, 100: 16}.get(k, max(8, 1280 // k))


def tensors(batch: Batch, spec: FeatureSpec, rng: np.random.Generator | None) -> dict:
    xy = batch.xy
    if rng is not None:  # a random D4 image per instance: same tours, new coordinates
        rel = xy - xy[:, :1]
        images = d4_transforms(rel)
        pick = rng.integers(0, 8, size=len(batch))
        xy = images[pick, np.arange(len(batch))] + xy[:, :1]
    sc = scale_of(xy)
    f = node_features(
        xy, batch.demand, batch.hover_m, batch.cap_data, batch.cap_len, ALTITUDE_M, spec
    )
    return {
        "features": torch.tensor(f),
        "dist": torch.tensor(normalised_dist(xy)),
        "demand": torch.tensor(batch.demand, dtype=torch.float32),
        "hover": torch.tensor(batch.hover_m / sc[:, None], dtype=torch.float32),
        "cap_data": torch.tensor(batch.cap_data, dtype=torch.float32),
        "cap_len": torch.tensor(batch.cap_len / sc, dtype=torch.float32),
        "scale": sc,
    }


def spec_of(cfg: SlmConfig) -> FeatureSpec:
    return FeatureSpec(angles=cfg.angles)


def teacher_sequences(
    batch: Batch, time_limit_s: float, seed: int
) -> tuple[np.ndarray, np.ndarray]:
    """The heuristic's routes as forced actions: r1..., 0, r2..., 0, padded with 0."""
    seqs = []
    for i in range(len(batch)):
        problem = RoutingProblem(
            batch.xy[i],
            batch.demand[i],
            batch.hover_m[i],
            float(batch.cap_data[i]),
            float(batch.cap_len[i]),
        )
        res = solve_heuristic(problem, time_limit_s=time_limit_s, seed=seed + i)
        seq = []
        for r in res.routes:
            seq += [*r, 0]
        seqs.append(seq)
    width = max(len(s) for s in seqs)
    out = np.zeros((len(batch), width), dtype=np.int64)
    for i, s in enumerate(seqs):
        out[i, : len(s)] = s
    return out[:, :1], out


def validation_set(
    k: int = 50, n: int = 24, seed: int = 12345, time_s: float = 0.5
) -> tuple[Batch, np.ndarray]:
    batch = sample_batch(n, k, np.random.default_rng(seed))
    ref = []
    for i in range(n):
        problem = RoutingProblem(
            batch.xy[i],
            batch.demand[i],
            batch.hover_m[i],
            float(batch.cap_data[i]),
            float(batch.cap_len[i]),
        )
        res = solve_heuristic(problem, time_limit_s=time_s, seed=0)
        ref.append(sum(problem.route_length(r) for r in res.routes))
    return batch, np.asarray(ref)


@torch.no_grad()
def validate(policy: SlmPolicy, batch: Batch, ref: np.ndarray) -> tuple[float, float]:
    """Mean gap of greedy multi-start decoding to the heuristic, and the feasible share."""
    policy.eval()
    t = tensors(batch, spec_of(policy.cfg), None)
    k = batch.xy.shape[1] - 1
    starts = torch.arange(1, k + 1)[None].expand(len(batch), k)
    r = rollout(
        policy,
        t["features"],
        t["dist"],
        t["demand"],
        t["hover"],
        t["cap_data"],
        t["cap_len"],
        starts,
        greedy=True,
    )
    length = r.length * torch.tensor(t["scale"], dtype=torch.float32)[:, None]
    length = torch.where(r.unvisited > 0, torch.full_like(length, math.inf), length)
    best = length.min(dim=1).values.numpy()
    policy.train()
    feasible = np.isfinite(best)
    gap = float(np.mean(best[feasible] / ref[feasible] - 1)) if feasible.any() else math.inf
    return gap, float(feasible.mean())


class Log:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.start = time.monotonic()

    def __call__(self, **row) -> None:
        row = {"t_s": round(time.monotonic() - self.start, 1), **row}
        with self.path.open("a") as f:
            f.write(json.dumps(row) + "\n")
        print(
            " ".join(
                f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items()
            ),
            file=sys.stderr,
            flush=True,
        )


@dataclass
class Run:
    """One training run: the policy, its optimiser, the resumable state and checkpoints."""

    cfg: TrainConfig
    out: Path
    policy: SlmPolicy
    opt: torch.optim.Optimizer
    state: dict
    log: Log
    val_batch: Batch
    val_ref: np.ndarray
    t0: float
    last_ckpt: float = 0.0

    def elapsed(self) -> float:
        return time.monotonic() - self.t0

    def save(self, tag: str = "checkpoint") -> None:
        self.state["elapsed_s"] = self.elapsed()
        torch.save(
            {
                "model": self.policy.state_dict(),
                "optim": self.opt.state_dict(),
                "state": self.state,
                "config": asdict(self.cfg),
            },
            self.out / f"{tag}.pt",
        )

    def validate_and_save(self, event: str = "val", every_s: float = 120.0) -> None:
        """Validate, keep the best model, checkpoint; at most every `every_s`."""
        if time.monotonic() - self.last_ckpt < every_s:
            return
        gap, feas = validate(self.policy, self.val_batch, self.val_ref)
        self.log(
            event=event,
            phase=self.state["phase"],
            step=self.state["step"],
            val_gap=gap,
            val_feasible=feas,
            elapsed_min=self.elapsed() / 60,
        )
        if gap < self.state["best_gap"]:
            self.state["best_gap"] = gap
            self.save("best")
        self.save()
        self.last_ckpt = time.monotonic()

    def update(self, loss: torch.Tensor) -> None:
        self.opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.policy.parameters(), 1.0)
        self.opt.step()
        self.state["step"] += 1


def start_run(cfg: TrainConfig, resume: bool) -> Run:
    """A fresh run, or the checkpointed one in cfg.out when resuming."""
    out = Path(cfg.out)
    out.mkdir(parents=True, exist_ok=True)
    ckpt_path = out / "checkpoint.pt"
    log = Log(out / "log.jsonl")
    policy = SlmPolicy(cfg.model)
    opt = torch.optim.Adam(policy.parameters(), lr=cfg.lr)
    state: dict[str, Any] = {"phase": "warm", "step": 0, "elapsed_s": 0.0, "best_gap": math.inf}
    if resume and ckpt_path.exists():
        ck = torch.load(ckpt_path, weights_only=False)
        policy.load_state_dict(ck["model"])
        opt.load_state_dict(ck["optim"])
        state = ck["state"]
        log(event="resume", **{k: v for k, v in state.items() if k != "best_gap"})
    val_batch, val_ref = validation_set(n=cfg.val_instances, time_s=cfg.val_time_s)
    t0 = time.monotonic() - state["elapsed_s"]
    return Run(cfg, out, policy, opt, state, log, val_batch, val_ref, t0, time.monotonic())


def imitation_phase(run: Run, rng: np.random.Generator) -> None:
    """Warm start: teacher forcing on the heuristic's plans, epochs until warm_share of
    the budget."""
    cfg, spec = run.cfg, spec_of(run.cfg.model)
    data = []
    per = cfg.warm_instances // len(cfg.sizes)
    for k in cfg.sizes:
        for i in range(0, per, 32):
            b = sample_batch(min(32, per - i), k, rng)
            data.append((b, *teacher_sequences(b, 0.1, seed=i)))
        run.log(event="teacher", k=k, instances=per)
    for epoch in range(cfg.warm_epochs):
        loss = torch.zeros(())
        for b, starts, forced in data:
            t = tensors(b, spec, None)
            r = rollout(
                run.policy,
                t["features"],
                t["dist"],
                t["demand"],
                t["hover"],
                t["cap_data"],
                t["cap_len"],
                torch.tensor(starts),
                forced=torch.tensor(forced)[:, None, :],
            )
            loss = -r.log_prob.mean() / forced.shape[1]
            run.update(loss)
        gap, feas = validate(run.policy, run.val_batch, run.val_ref)
        run.log(
            event="warm", epoch=epoch, loss=float(loss.detach()), val_gap=gap, val_feasible=feas
        )
        if run.elapsed() > cfg.warm_share * cfg.minutes * 60.0:
            break


def reinforce_step(run: Run, k: int, rng: np.random.Generator) -> tuple[float, dict, Rollout]:
    """One POMO REINFORCE step at K=k: shared multi-start baseline, per-instance normalised
    advantage, a random D4 image per instance (in `tensors`)."""
    cfg = run.cfg
    bsz = batch_size_for(k)
    t = tensors(sample_batch(bsz, k, rng), spec_of(cfg.model), rng)
    p = min(cfg.starts, k)
    starts = torch.stack([torch.randperm(k)[:p] + 1 for _ in range(bsz)])
    r = rollout(
        run.policy,
        t["features"],
        t["dist"],
        t["demand"],
        t["hover"],
        t["cap_data"],
        t["cap_len"],
        starts,
    )
    reward = -(r.length + cfg.penalty * r.unvisited)
    adv = (reward - reward.mean(dim=1, keepdim=True)) / (reward.std(dim=1, keepdim=True) + 1e-6)
    loss = -(adv.detach() * r.log_prob).mean()
    run.update(loss)
    return float(loss.detach()), t, r


def reinforce_phase(run: Run, rng: np.random.Generator) -> None:
    """REINFORCE over the size curriculum (cfg.sizes in turn, by cfg.size_share of the time
    left) until the budget is spent, validating and checkpointing on the way."""
    cfg = run.cfg
    budget = cfg.minutes * 60.0
    rl_start = run.elapsed()
    rl_budget = max(1.0, budget - rl_start)
    share = cfg.size_share if len(cfg.size_share) == len(cfg.sizes) else (1.0,) * len(cfg.sizes)
    shares = np.cumsum(share) / np.sum(share)
    last_print = 0.0
    while run.elapsed() < budget:
        frac = (run.elapsed() - rl_start) / rl_budget
        k = cfg.sizes[int(np.searchsorted(shares, frac, side="right").clip(0, len(shares) - 1))]
        loss, t, r = reinforce_step(run, k, rng)
        if time.monotonic() - last_print > 30:
            last_print = time.monotonic()
            run.log(
                event="rl",
                step=run.state["step"],
                k=k,
                loss=loss,
                length=float((r.length * torch.tensor(t["scale"])[:, None]).mean()),
                unvisited=float(r.unvisited.mean()),
                elapsed_min=run.elapsed() / 60,
            )
        run.validate_and_save()


def train(cfg: TrainConfig, resume: bool = False) -> Path:
    """Imitation warm start, then REINFORCE, in cfg.minutes; checkpoints and the best model
    (by validation gap to the heuristic) in cfg.out; `resume` goes on from a checkpoint."""
    torch.set_num_threads(cfg.threads)
    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    run = start_run(cfg, resume)
    if run.state["phase"] == "warm" and cfg.warm_instances > 0:
        imitation_phase(run, rng)
    if run.state["phase"] == "warm":
        run.state["phase"] = "rl"
        run.save()
    reinforce_phase(run, rng)
    run.validate_and_save("final", every_s=0.0)
    return run.out
