"""`openai`: OpenAI and every OpenAI-compatible server, through the openai SDK.

One chat-completions call: the system prompt as a ``system`` message, the
conversation as ``user``/``assistant`` messages, the PNG images as base64
``data:`` URLs in the first user message. ``base_url`` points the same code at
Ollama (``http://localhost:11434/v1``), vLLM, LM Studio (``http://localhost:1234/v1``)
or any other compatible server; such local servers need no key.
"""

from __future__ import annotations

import base64
from typing import Any, ClassVar

from t2a.errors import ProviderError
from t2a.providers.base import (
    Failure,
    HostedOptions,
    HostedVLM,
    api_key,
    status_failure,
    transport_failure,
)

__all__ = ["OpenAIVLM"]

#: Key sent to a custom ``base_url`` when no key is set (local servers ignore it).
NO_KEY = "no-key-needed"


class OpenAIVLM(HostedVLM):
    """OpenAI chat completions; ``base_url`` serves Ollama, vLLM, LM Studio and others."""

    name = "openai"
    description = "OpenAI or any OpenAI-compatible server (base_url: Ollama, vLLM, LM Studio)"
    key_env: ClassVar[tuple[str, ...]] = ("OPENAI_API_KEY",)
    default_model: ClassVar[str] = "gpt-4o"
    extra: ClassVar[str] = "openai"
    requires: ClassVar[tuple[str, ...]] = ("openai",)

    def key(self, opts: HostedOptions) -> str | None:
        """The key; with a custom ``base_url`` and no key set, a placeholder."""
        variables = (opts.api_key_env,) if opts.api_key_env else self.key_env
        try:
            return api_key(variables, self.name)
        except ProviderError:
            if opts.base_url is not None:
                return NO_KEY
            raise

    def client(self, key: str | None, opts: HostedOptions) -> Any:
        openai = self.import_sdk("openai")
        return openai.OpenAI(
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
        messages: list[dict[str, Any]] = [{"role": "system", "content": system}]
        for index, (role, text) in enumerate(turns):
            if index == image_turn and images:
                content: Any = [{"type": "text", "text": text}]
                for mime, data in images:
                    url = f"data:{mime};base64,{base64.b64encode(data).decode('ascii')}"
                    content.append({"type": "image_url", "image_url": {"url": url}})
            else:
                content = text
            messages.append({"role": role, "content": content})
        extra: dict[str, Any] = {}
        if opts.temperature is not None:
            extra["temperature"] = opts.temperature
        if opts.max_output_tokens is not None:
            # api.openai.com wants max_completion_tokens; compatible servers know max_tokens.
            field = "max_completion_tokens" if opts.base_url is None else "max_tokens"
            extra[field] = opts.max_output_tokens
        response = client.chat.completions.create(model=model, messages=messages, **extra)
        choices = getattr(response, "choices", None) or []
        if not choices:
            raise ProviderError(
                f"the openai-compatible server at {opts.base_url or 'api.openai.com'} "
                f"returned no choices for model {model!r}"
            )
        content = choices[0].message.content
        return content if isinstance(content, str) else ""

    def classify(self, exc: Exception) -> Failure | None:
        try:
            import openai
        except ImportError:  # pragma: no cover - the SDK made the client
            return transport_failure(exc)
        if isinstance(exc, openai.APITimeoutError):
            return Failure("timed out", True)
        if isinstance(exc, openai.APIConnectionError):
            return Failure(f"connection failed: {exc}", True)
        if isinstance(exc, openai.APIStatusError):
            return status_failure(
                exc.status_code,
                str(exc.message),
                exc.response.headers,
                provider=self.name,
                key_hint="OPENAI_API_KEY (or the variable named by api_key_env)",
            )
        if isinstance(exc, openai.OpenAIError):
            return Failure(f"{type(exc).__name__}: {exc}", False)
        return transport_failure(exc)
