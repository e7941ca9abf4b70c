"""Vision-language model providers (the `vlm` plugin kind) and the VLM exchange log.

Built-ins: `gemini` (google-genai, the paper's Gemini 2.5 Pro), `openai` (any
OpenAI-compatible server), `anthropic`, and `replay` (answers from a recorded
``vlm_log.jsonl``). The SDKs are imported only when a call is made.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.providers.anthropic import AnthropicVLM
    from t2a.providers.base import (
        Failure,
        HostedOptions,
        HostedVLM,
        api_key,
        call_with_retries,
        image_sha256,
        parse_retry_after,
        redact,
    )
    from t2a.providers.gemini import GeminiVLM
    from t2a.providers.log import LOG_NAME, LogEntry, VLMLog, read_log
    from t2a.providers.openai import OpenAIVLM
    from t2a.providers.replay import ReplayVLM

__all__ = [
    "LOG_NAME",
    "AnthropicVLM",
    "Failure",
    "GeminiVLM",
    "HostedOptions",
    "HostedVLM",
    "LogEntry",
    "OpenAIVLM",
    "ReplayVLM",
    "VLMLog",
    "api_key",
    "call_with_retries",
    "image_sha256",
    "parse_retry_after",
    "read_log",
    "redact",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "LOG_NAME": "t2a.providers.log",
        "AnthropicVLM": "t2a.providers.anthropic",
        "Failure": "t2a.providers.base",
        "GeminiVLM": "t2a.providers.gemini",
        "HostedOptions": "t2a.providers.base",
        "HostedVLM": "t2a.providers.base",
        "LogEntry": "t2a.providers.log",
        "OpenAIVLM": "t2a.providers.openai",
        "ReplayVLM": "t2a.providers.replay",
        "VLMLog": "t2a.providers.log",
        "api_key": "t2a.providers.base",
        "call_with_retries": "t2a.providers.base",
        "image_sha256": "t2a.providers.base",
        "parse_retry_after": "t2a.providers.base",
        "read_log": "t2a.providers.log",
        "redact": "t2a.providers.base",
    },
)
