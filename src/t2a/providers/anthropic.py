"""`anthropic`: Anthropic's Claude models through the anthropic SDK.

One Messages API call: the system prompt as ``system``, the conversation as
``user``/``assistant`` messages, the PNG images as base64 image blocks in the
first user message. The key comes from ``ANTHROPIC_API_KEY``.
"""

from __future__ import annotations

import base64
from typing import Any, ClassVar

from pydantic import Field

from t2a.errors import ProviderError
from t2a.providers.base import (
    Failure,
    HostedOptions,
    HostedVLM,
    status_failure,
    transport_failure,
)

__all__ = ["AnthropicVLM"]


class AnthropicOptions(HostedOptions):
    """`HostedOptions`; ``max_output_tokens`` defaults to 1024 (the API requires one)."""

    max_output_tokens: int | None = Field(default=1024, gt=0)


class AnthropicVLM(HostedVLM):
    """Claude through the Messages API."""

    name = "anthropic"
    description = "Anthropic Claude via the anthropic SDK (key ANTHROPIC_API_KEY)"

    class Options(AnthropicOptions):
        """`AnthropicOptions`."""

    key_env: ClassVar[tuple[str, ...]] = ("ANTHROPIC_API_KEY",)
    default_model: ClassVar[str] = "claude-sonnet-4-5"
    extra: ClassVar[str] = "anthropic"
    requires: ClassVar[tuple[str, ...]] = ("anthropic",)

    def client(self, key: str | None, opts: HostedOptions) -> Any:
        anthropic = self.import_sdk("anthropic")
        return anthropic.Anthropic(
            api_key=key,
            base_url=opts.base_url,
            timeout=opts.timeout,
            max_retries=0,  # retries are ours, so Retry-After is honoured
        )

    def send(
        self,
        client: Any,
        model: str,
        system: str,
        turns: list[tuple[str, str]],
        image_turn: int,
        images: list[tuple[str, bytes]],
        opts: HostedOptions,
    ) -> str:
        messages: list[dict[str, Any]] = []
        for index, (role, text) in enumerate(turns):
            content: list[dict[str, Any]] = []
            if index == image_turn:
                for mime, data in images:
                    source = {
                        "type": "base64",
                        "media_type": mime,
                        "data": base64.b64encode(data).decode("ascii"),
                    }
                    content.append({"type": "image", "source": source})
            content.append({"type": "text", "text": text})
            messages.append({"role": role, "content": content})
        extra: dict[str, Any] = {}
        if opts.temperature is not None:
            extra["temperature"] = opts.temperature
        response = client.messages.create(
            model=model,
            max_tokens=opts.max_output_tokens or 1024,
            system=system,
            messages=messages,
            **extra,
        )
        blocks = getattr(response, "content", None) or []
        texts = [b.text for b in blocks if getattr(b, "type", None) == "text"]
        if not texts and getattr(response, "stop_reason", None) == "refusal":
            raise ProviderError(f"the anthropic model {model!r} refused the request")
        return "".join(texts)

    def classify(self, exc: Exception) -> Failure | None:
        try:
            import anthropic
        except ImportError:  # pragma: no cover - the SDK made the client
            return transport_failure(exc)
        if isinstance(exc, anthropic.APITimeoutError):
            return Failure("timed out", True)
        if isinstance(exc, anthropic.APIConnectionError):
            return Failure(f"connection failed: {exc}", True)
        if isinstance(exc, anthropic.APIStatusError):
            return status_failure(
                exc.status_code,
                str(exc.message),
                exc.response.headers,
                provider=self.name,
                key_hint="ANTHROPIC_API_KEY (or the variable named by api_key_env)",
            )
        if isinstance(exc, anthropic.AnthropicError):
            return Failure(f"{type(exc).__name__}: {exc}", False)
        return transport_failure(exc)
