"""The model registry: `models/manifest.json` and the files it names, checked at load."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel, Field

if TYPE_CHECKING:  # onnxruntime loads when a runtime is made
    from .solvers.slm.runtime import SlmRuntime


class RegistryError(RuntimeError):
    """A manifest entry whose file is missing or does not match its sha256."""


class ModelEntry(BaseModel):
    name: str
    version: str
    default: bool = False
    kind: str = "onnx"
    files: list[str]
    sha256: dict[str, str]
    size_bytes: int | None = None
    signature: dict[str, Any] = {}
    model: dict[str, Any] = {}
    training: dict[str, Any] = {}
    quality: dict[str, Any] = {}


class Manifest(BaseModel):
    models: list[ModelEntry] = Field(default_factory=list)


class Registry(BaseModel):
    directory: str
    models: list[ModelEntry]

    @property
    def default(self) -> ModelEntry | None:
        return next((m for m in self.models if m.default), None)


class ModelsView(Registry):
    """GET /models: the registry and the planner fast mode uses when a request names none."""

    fast_planner: str


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def load_registry(directory: Path) -> Registry:
    """Read the manifest and check every file's sha256; raise RegistryError on any fault."""
    manifest_path = directory / "manifest.json"
    if not manifest_path.exists():
        raise RegistryError(f"no model manifest at {manifest_path}")
    try:
        manifest = Manifest.model_validate(json.loads(manifest_path.read_text()))
    except (ValueError, json.JSONDecodeError) as exc:
        raise RegistryError(f"bad manifest {manifest_path}: {exc}") from exc
    defaults = [m.name for m in manifest.models if m.default]
    if len(defaults) > 1:
        raise RegistryError(f"more than one default model: {defaults}")
    for m in manifest.models:
        total = 0
        for name in m.files:
            path = directory / name
            if not path.exists():
                raise RegistryError(f"model {m.name} {m.version}: file {path} is missing")
            digest = _sha256(path)
            if digest != m.sha256.get(name):
                raise RegistryError(
                    f"model {m.name} {m.version}: {name} has sha256 {digest}, "
                    f"the manifest says {m.sha256.get(name)}"
                )
            total += path.stat().st_size
        m.size_bytes = total
    return Registry(directory=str(directory), models=manifest.models)


DEFAULT_MODELS_DIR = Path(__file__).resolve().parents[1] / "models"


def load_runtime(entry: ModelEntry, directory: Path, threads: int = 1) -> SlmRuntime:
    """An SLM entry as a ready onnxruntime decoder."""
    from .solvers.slm.runtime import SlmRuntime

    enc = next(f for f in entry.files if f.endswith("-encoder.onnx"))
    step = next(f for f in entry.files if f.endswith("-step.onnx"))
    return SlmRuntime(
        directory / enc, directory / step, entry.name, entry.version, entry.model, threads=threads
    )


def runtime_for_request(directory: Path) -> SlmRuntime:
    """`default_runtime` for a request that asked for method slm: a registry fault is the
    request's error (NoPlanner: its `method`), not the server's."""
    from .solvers.planners import NoPlanner

    try:
        return default_runtime(directory)
    except RegistryError as exc:
        raise NoPlanner(f"slm: {exc}") from exc


def default_runtime(directory: Path) -> SlmRuntime:
    """The registry's default SLM in `directory`, ready to decode; RegistryError when the
    registry does not load or names no default."""
    registry = load_registry(directory)
    if registry.default is None:
        raise RegistryError(f"no default SLM model in {directory}/manifest.json")
    return load_runtime(registry.default, directory)
