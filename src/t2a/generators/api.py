"""`generate`: a prompt to a `t2a.Mesh` with any registered generator."""

from __future__ import annotations

from typing import Any

from t2a._text import clean_prompt
from t2a.models import Mesh
from t2a.plugins.registry import get_generator

__all__ = ["generate"]


def generate(prompt: str, generator: str = "parametric", seed: int = 0, **options: Any) -> Mesh:
    """Make a mesh for ``prompt`` with the generator called ``generator``.

    Args:
        prompt: what to make, e.g. ``"Make me a chair"``; the generator gets it
            cleaned (`t2a._text.clean_prompt`).
        generator: a registered generator name: ``parametric`` (offline default),
            ``file`` (option ``path``), ``meshy`` (hosted API), ``http``
            (self-hosted model, option ``url``) or a plugin's.
        seed: the same prompt and seed give the same mesh (where the backend
            allows it).
        **options: the generator's own options (see its ``Options``).

    Returns:
        The `t2a.Mesh` as the generator made it (``normalize`` turns it z-up
        metres on the ground), checked by `t2a.plugins.Generator`: at least one
        triangle, valid and finite arrays.

    Raises:
        PromptError: the prompt is not a str, is not valid text, is empty or
            cannot be read.
        UnknownBackendError: no generator has that name.
        GeneratorError: the generator failed or returned something that is not a
            usable mesh.
        StageError: the generator's own code raised something that is not a
            `t2a.T2AError`; the message names the generator, the cause is chained.
    """
    prompt = clean_prompt(prompt)
    mesh: Mesh = get_generator(generator).generate(prompt, seed=seed, **options)
    return mesh
