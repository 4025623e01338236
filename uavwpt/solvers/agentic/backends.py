"""LLM back ends behind one interface. `offline` decides by algorithms; `openai` asks any
OpenAI-compatible chat endpoint for JSON that must validate against the agent's model,
retries once quoting the validation error, and falls back to the offline decision."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol, TypeVar

import httpx
from pydantic import BaseModel, ValidationError

T = TypeVar("T", bound=BaseModel)
OutputMethod = Literal["json_schema", "tool_call", "json_object", "prompted"]


@dataclass
class Usage:
    calls: int = 0
    failures: int = 0
    fallbacks: int = 0
    prompt_tokens: int = 0
    completion_tokens: int = 0
    seconds: float = 0.0
    transcript: list[dict[str, Any]] = field(default_factory=list)

    @property
    def degraded(self) -> bool:
        return self.fallbacks > 0


class Backend(Protocol):
    name: str
    usage: Usage

    def decide(
        self,
        agent: str,
        prompt: dict[str, Any],
        schema: type[T],
        offline: T,
        image_png: bytes | None = None,
    ) -> T:
        """The agent's decision: schema-valid, or the offline decision."""


class OfflineBackend:
    name = "offline"

    def __init__(self) -> None:
        self.usage = Usage()

    def decide(
        self,
        agent: str,
        prompt: dict[str, Any],
        schema: type[T],
        offline: T,
        image_png: bytes | None = None,
    ) -> T:
        return offline


@dataclass
class OpenAISettings:
    base_url: str
    model: str
    api_key: str = "none"
    output_method: OutputMethod = "json_object"
    timeout_s: float = 30.0
    max_calls: int = 40
    max_tokens_total: int = 200_000
    max_seconds: float = 300.0
    max_tokens_per_call: int = 512
    temperature: float = 0.7


SYSTEM = (
    "You plan routes for UAVs that charge IoT devices by radio and collect their data. "
    "Each UAV starts and ends at the depot (node 0) and must stay within its battery "
    "(flight energy = P^F * length / v plus each hover point's energy) and its storage. "
    "Answer with one JSON object that follows the given JSON schema, nothing else."
)


class OpenAIBackend:
    name = "openai"

    def __init__(self, settings: OpenAISettings, transport: httpx.BaseTransport | None = None):
        self.s = settings
        self.usage = Usage()
        self.http = httpx.Client(
            base_url=settings.base_url.rstrip("/"),
            timeout=settings.timeout_s,
            transport=transport,
            headers={"Authorization": f"Bearer {settings.api_key}"},
        )
        self.started = time.monotonic()

    def _over_budget(self) -> str | None:
        u = self.usage
        if u.calls >= self.s.max_calls:
            return "call budget spent"
        if u.prompt_tokens + u.completion_tokens >= self.s.max_tokens_total:
            return "token budget spent"
        if time.monotonic() - self.started >= self.s.max_seconds:
            return "time budget spent"
        return None

    def decide(
        self,
        agent: str,
        prompt: dict[str, Any],
        schema: type[T],
        offline: T,
        image_png: bytes | None = None,
    ) -> T:
        messages = self._messages(agent, prompt, schema, image_png)
        for attempt in range(2):
            why = self._over_budget()
            if why:
                self._fallback(agent, why)
                return offline
            try:
                text = self._call(messages, schema)
                value = schema.model_validate_json(_json_part(text))
                self.usage.transcript.append(
                    {"agent": agent, "attempt": attempt, "ok": True, "reply": text[:2000]}
                )
                return value
            except ValidationError as exc:
                self.usage.failures += 1
                self.usage.transcript.append(
                    {"agent": agent, "attempt": attempt, "ok": False, "error": str(exc)[:1000]}
                )
                messages = [
                    *messages,
                    {
                        "role": "user",
                        "content": "Your answer did not validate: "
                        + str(exc)[:800]
                        + "\nAnswer again with JSON that follows the schema.",
                    },
                ]
            except (httpx.HTTPError, KeyError, IndexError, ValueError) as exc:
                self.usage.failures += 1
                self.usage.transcript.append(
                    {
                        "agent": agent,
                        "attempt": attempt,
                        "ok": False,
                        "error": f"{type(exc).__name__}: {exc}"[:1000],
                    }
                )
        self._fallback(agent, "no valid answer after a retry")
        return offline

    def _fallback(self, agent: str, why: str) -> None:
        self.usage.fallbacks += 1
        self.usage.transcript.append({"agent": agent, "fallback": why})

    def _messages(
        self, agent: str, prompt: dict[str, Any], schema: type[BaseModel], image_png: bytes | None
    ) -> list[dict[str, Any]]:
        body = (
            f"You are the {agent}.\nTask and state:\n{json.dumps(prompt)[:12000]}\n"
            f"JSON schema of your answer:\n{json.dumps(schema.model_json_schema())}"
        )
        content: Any = body
        if image_png is not None:
            import base64

            content = [
                {"type": "text", "text": body},
                {
                    "type": "image_url",
                    "image_url": {
                        "url": "data:image/png;base64," + base64.b64encode(image_png).decode()
                    },
                },
            ]
        return [{"role": "system", "content": SYSTEM}, {"role": "user", "content": content}]

    def _call(self, messages: list[dict[str, Any]], schema: type[BaseModel]) -> str:
        req: dict[str, Any] = {
            "model": self.s.model,
            "messages": messages,
            "max_tokens": self.s.max_tokens_per_call,
            "temperature": self.s.temperature,
        }
        js = schema.model_json_schema()
        if self.s.output_method == "json_schema":
            req["response_format"] = {
                "type": "json_schema",
                "json_schema": {"name": schema.__name__, "schema": js, "strict": False},
            }
        elif self.s.output_method == "json_object":
            req["response_format"] = {"type": "json_object", "schema": js}
        elif self.s.output_method == "tool_call":
            req["tools"] = [
                {
                    "type": "function",
                    "function": {"name": "answer", "description": "the decision", "parameters": js},
                }
            ]
            req["tool_choice"] = {"type": "function", "function": {"name": "answer"}}
        t = time.monotonic()
        self.usage.calls += 1
        r = self.http.post("/chat/completions", json=req)
        self.usage.seconds += time.monotonic() - t
        r.raise_for_status()
        data = r.json()
        usage = data.get("usage") or {}
        self.usage.prompt_tokens += int(usage.get("prompt_tokens", 0))
        self.usage.completion_tokens += int(usage.get("completion_tokens", 0))
        msg = data["choices"][0]["message"]
        if self.s.output_method == "tool_call" and msg.get("tool_calls"):
            return msg["tool_calls"][0]["function"]["arguments"]
        return msg.get("content") or ""


def _json_part(text: str) -> str:
    """The outermost JSON object of a reply (models wrap it in prose or code fences)."""
    start, end = text.find("{"), text.rfind("}")
    if start < 0 or end <= start:
        raise ValueError("no JSON object in the reply")
    return text[start : end + 1]
