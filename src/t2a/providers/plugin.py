"""Built-in plugin: the `gemini`, `openai`, `anthropic` and `replay` providers, and the
`vlm` assigner that uses them (the paper's three tasks)."""

from __future__ import annotations

from typing import Any

from t2a.plugins.hookspecs import hookimpl


@hookimpl
def register_vlms(register: Any) -> None:
    """The built-in vision-language model providers."""
    from t2a.providers import AnthropicVLM, GeminiVLM, OpenAIVLM, ReplayVLM

    for backend in (GeminiVLM(), OpenAIVLM(), AnthropicVLM(), ReplayVLM()):
        register(backend)


@hookimpl
def register_assigners(register: Any) -> None:
    """The `vlm` assigner."""
    from t2a.reason.vlm import VLMAssigner

    register(VLMAssigner())
