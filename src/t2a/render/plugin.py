"""Built-in plugin: the ``default`` renderer (`t2a.render.backend`)."""

from __future__ import annotations

from t2a.plugins.hookspecs import Register, hookimpl

__all__ = ["register_renderers"]


@hookimpl
def register_renderers(register: Register) -> None:
    """Register the default renderer."""
    from t2a.render.backend import DefaultRenderer

    register(DefaultRenderer())
