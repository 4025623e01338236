"""Export a trained policy to ONNX: the encoder, and one decoder step. Written into the
model registry with sha256, signature, training set-up and measured quality."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

import torch
from torch import nn

from .features import N_FEATURES
from .policy import SlmConfig, SlmPolicy

OPSET = 17


class _Encoder(nn.Module):
    def __init__(self, policy: SlmPolicy) -> None:
        super().__init__()
        self.policy = policy

    def forward(self, features: torch.Tensor) -> Any:
        return self.policy.encode(features)


class _Step(nn.Module):
    def __init__(self, policy: SlmPolicy) -> None:
        super().__init__()
        self.policy = policy

    def forward(
        self,
        context: torch.Tensor,
        state: Any,
        keys: torch.Tensor,
        dist_row: torch.Tensor,
        mask: torch.Tensor,
    ) -> Any:
        return self.policy.step(context, state, keys, dist_row, mask)


def load_policy(checkpoint: Path) -> tuple[SlmPolicy, dict]:
    ck = torch.load(checkpoint, weights_only=False, map_location="cpu")
    cfg = SlmConfig(**ck["config"]["model"])
    policy = SlmPolicy(cfg)
    policy.load_state_dict(ck["model"])
    policy.eval()
    return policy, ck


def export_onnx(policy: SlmPolicy, out_dir: Path, stem: str) -> dict[str, Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    d, heads = policy.cfg.d_model, policy.cfg.heads
    b, n, p = 2, 11, 3
    enc_path, step_path = out_dir / f"{stem}-encoder.onnx", out_dir / f"{stem}-step.onnx"
    with torch.no_grad():
        torch.onnx.export(
            _Encoder(policy),
            (torch.randn(b, n, N_FEATURES),),
            str(enc_path),
            input_names=["features"],
            output_names=["embeddings", "keys"],
            dynamic_axes={
                "features": {0: "batch", 1: "nodes"},
                "embeddings": {0: "batch", 1: "nodes"},
                "keys": {0: "batch", 2: "nodes"},
            },
            opset_version=OPSET,
            dynamo=False,
        )
        args = (
            torch.randn(b, p, d),
            torch.rand(b, p, 2),
            torch.randn(b, heads, n, d // heads),
            torch.rand(b, p, n),
            torch.ones(b, p, n, dtype=torch.bool),
        )
        torch.onnx.export(
            _Step(policy),
            args,
            str(step_path),
            input_names=["context", "state", "keys", "dist_row", "mask"],
            output_names=["log_prob"],
            dynamic_axes={
                "context": {0: "batch", 1: "decoders"},
                "state": {0: "batch", 1: "decoders"},
                "keys": {0: "batch", 2: "nodes"},
                "dist_row": {0: "batch", 1: "decoders", 2: "nodes"},
                "mask": {0: "batch", 1: "decoders", 2: "nodes"},
                "log_prob": {0: "batch", 1: "decoders", 2: "nodes"},
            },
            opset_version=OPSET,
            dynamo=False,
        )
    return {"encoder": enc_path, "step": step_path}


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def export(
    checkpoint: Path,
    models_dir: Path,
    name: str,
    version: str,
    make_default: bool = True,
    quality: dict | None = None,
) -> dict:
    policy, ck = load_policy(checkpoint)
    stem = f"{name}-v{version}"
    files = export_onnx(policy, models_dir, stem)
    cfg = ck["config"]
    entry = {
        "name": name,
        "version": version,
        "default": make_default,
        "kind": "slm-onnx",
        "files": [p.name for p in files.values()],
        "sha256": {p.name: sha256(p) for p in files.values()},
        "signature": {
            "encoder": {
                "inputs": {"features": ["batch", "nodes", N_FEATURES]},
                "outputs": {
                    "embeddings": ["batch", "nodes", policy.cfg.d_model],
                    "keys": [
                        "batch",
                        policy.cfg.heads,
                        "nodes",
                        policy.cfg.d_model // policy.cfg.heads,
                    ],
                },
            },
            "step": {
                "inputs": {
                    "context": ["batch", "decoders", policy.cfg.d_model],
                    "state": ["batch", "decoders", 2],
                    "keys": [
                        "batch",
                        policy.cfg.heads,
                        "nodes",
                        policy.cfg.d_model // policy.cfg.heads,
                    ],
                    "dist_row": ["batch", "decoders", "nodes"],
                    "mask": ["batch", "decoders", "nodes"],
                },
                "outputs": {"log_prob": ["batch", "decoders", "nodes"]},
            },
            "features": [
                "x",
                "y",
                "azimuth/pi",
                "elevation/(pi/2)",
                "data/C_max",
                "hover/E_max",
                "is_depot",
            ],
        },
        "model": policy.cfg.to_dict(),
        "training": {
            "sizes": cfg["sizes"],
            "steps": ck["state"]["step"],
            "minutes": round(ck["state"]["elapsed_s"] / 60, 1),
            "warm_instances": cfg["warm_instances"],
            "starts": cfg["starts"],
            "lr": cfg["lr"],
            "machine": _machine(),
            "checkpoint": checkpoint.name,
            "validation": "greedy, all starts, 24 instances K=50, gap to the heuristic at 0.5 s",
            "validation_gap_of_this_checkpoint": _last_val(checkpoint),
            "best_validation_gap_of_the_run": ck["state"].get("best_gap"),
        },
        "quality": quality or {},
    }
    manifest_path = models_dir / "manifest.json"
    manifest = json.loads(manifest_path.read_text()) if manifest_path.exists() else {"models": []}
    models = [m for m in manifest["models"] if not (m["name"] == name and m["version"] == version)]
    if make_default:
        for m in models:
            m["default"] = False
    models.append(entry)
    manifest["models"] = models
    manifest_path.write_text(json.dumps(manifest, indent=1) + "\n")
    return entry


def _last_val(checkpoint: Path) -> float | None:
    """The last validation gap logged beside the checkpoint (its own, for checkpoint.pt)."""
    log = checkpoint.parent / "log.jsonl"
    if not log.exists() or checkpoint.name != "checkpoint.pt":
        return None
    vals = [json.loads(line) for line in log.read_text().splitlines() if '"val_gap"' in line]
    return vals[-1]["val_gap"] if vals else None


def _machine() -> str:
    import os
    import platform

    return f"{platform.machine()}, {os.cpu_count()} cores, torch {torch.__version__}"
