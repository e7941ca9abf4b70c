"""Built-in plugin: the ``gemini``, ``openai``, ``anthropic`` and ``replay`` providers, and
the ``vlm`` assigner that uses them (the paper's three tasks)."""

from __future__ import annotations

from t2a.plugins.hookspecs import Register, hookimpl

__all__ = ["register_assigners", "register_vlms"]


@hookimpl
def register_vlms(register: Register) -> None:
    """Register the built-in vision-language model providers."""
    from t2a.providers.anthropic import AnthropicVLM
    from t2a.providers.gemini import GeminiVLM
    from t2a.providers.openai import OpenAIVLM
    from t2a.providers.replay import ReplayVLM

    for backend in (GeminiVLM(), OpenAIVLM(), AnthropicVLM(), ReplayVLM()):
        register(backend)


@hookimpl
def register_assigners(register: Register) -> None:
    """Register the ``vlm`` assigner."""
    from t2a.reason.vlm import VLMAssigner

    register(VLMAssigner())
