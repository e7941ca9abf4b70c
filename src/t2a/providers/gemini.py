"""`gemini`: Google's Gemini models through the google-genai SDK (the paper's Gemini 2.5 Pro).

The key comes from ``GEMINI_API_KEY`` (or ``GOOGLE_API_KEY``). The request is
one ``generateContent`` call: the system prompt as ``systemInstruction``, the
conversation as ``contents`` with the PNG images as inline data in the first
user turn.
"""

from __future__ import annotations

from typing import Any, ClassVar

from t2a.errors import ProviderError
from t2a.providers.base import (
    Failure,
    HostedOptions,
    HostedVLM,
    status_failure,
    transport_failure,
)

__all__ = ["GeminiVLM"]


class GeminiVLM(HostedVLM):
    """Gemini through ``google-genai``; default model ``gemini-2.5-pro``."""

    name = "gemini"
    description = "Google Gemini via google-genai (default gemini-2.5-pro, key GEMINI_API_KEY)"
    key_env: ClassVar[tuple[str, ...]] = ("GEMINI_API_KEY", "GOOGLE_API_KEY")
    default_model: ClassVar[str] = "gemini-2.5-pro"
    extra: ClassVar[str] = "gemini"
    requires: ClassVar[tuple[str, ...]] = ("google.genai",)

    def client(self, key: str | None, opts: HostedOptions) -> Any:
        genai = self.import_sdk("google.genai")
        types = self.import_sdk("google.genai.types")
        http_options = types.HttpOptions(
            base_url=opts.base_url,
            timeout=max(1, round(opts.timeout * 1000)),  # milliseconds
            retry_options=None,  # retries are ours, so Retry-After is honoured
        )
        return genai.Client(api_key=key, vertexai=False, http_options=http_options)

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
        types = self.import_sdk("google.genai.types")
        contents = []
        for index, (role, text) in enumerate(turns):
            parts: list[Any] = []
            if index == image_turn:
                parts.extend(
                    types.Part.from_bytes(data=data, mime_type=mime) for mime, data in images
                )
            parts.append(types.Part.from_text(text=text))
            contents.append(
                types.Content(role="model" if role == "assistant" else "user", parts=parts)
            )
        config = types.GenerateContentConfig(
            system_instruction=system,
            temperature=opts.temperature,
            max_output_tokens=opts.max_output_tokens,
        )
        response = client.models.generate_content(model=model, contents=contents, config=config)
        feedback = getattr(response, "prompt_feedback", None)
        blocked = getattr(feedback, "block_reason", None)
        if blocked:
            raise ProviderError(
                f"Gemini refused the prompt (block reason {blocked}); rephrase the description "
                f"or use another provider"
            )
        text = response.text
        return text if isinstance(text, str) else ""

    def classify(self, exc: Exception) -> Failure | None:
        try:
            from google.genai import errors
        except ImportError:  # pragma: no cover - the SDK made the client
            return transport_failure(exc)
        if isinstance(exc, errors.APIError):
            response = getattr(exc, "response", None)
            headers = getattr(response, "headers", None)
            return status_failure(
                int(exc.code or 0),
                str(exc.message or exc.status or exc),
                headers,
                provider=self.name,
                key_hint="GEMINI_API_KEY (or the variable named by api_key_env)",
            )
        return transport_failure(exc)
