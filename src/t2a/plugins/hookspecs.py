"""The hooks a t2a plugin implements: one per backend kind.

Each hook receives ``register``, a callback that takes one backend instance.
Call it once per backend. Built-in backends register through these very hooks.

Example::

    import t2a

    @t2a.hookimpl
    def register_generators(register):
        register(MyGenerator())
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import pluggy

__all__ = ["PROJECT", "hookimpl", "hookspec"]

#: The pluggy project name and the entry-point group third-party plugins use.
PROJECT = "t2a"

hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)

Register = Callable[[Any], None]


@hookspec
def register_generators(register: Register) -> None:
    """Register text-to-mesh generators (`t2a.plugins.Generator` instances)."""


@hookspec
def register_vlms(register: Register) -> None:
    """Register vision-language model providers (`t2a.plugins.VLM` instances)."""


@hookspec
def register_renderers(register: Register) -> None:
    """Register renderers of shaded and labeled views (`t2a.plugins.Renderer` instances)."""


@hookspec
def register_assigners(register: Register) -> None:
    """Register panel assigners (`t2a.plugins.Assigner` instances)."""


@hookspec
def register_executors(register: Register) -> None:
    """Register plan executors: simulators, program writers, robots (`t2a.plugins.Executor`)."""
