"""The built-in generators, registered through the same hook as any plugin."""

from __future__ import annotations

from t2a.plugins.hookspecs import Register, hookimpl


@hookimpl
def register_generators(register: Register) -> None:
    """Register ``parametric``, ``file``, ``meshy``, ``tripo`` and ``http``."""
    from t2a.generators.files import FileGenerator
    from t2a.generators.http import HttpGenerator
    from t2a.generators.meshy import MeshyGenerator
    from t2a.generators.parametric.backend import ParametricGenerator
    from t2a.generators.tripo import TripoGenerator

    register(ParametricGenerator())
    register(FileGenerator())
    register(MeshyGenerator())
    register(TripoGenerator())
    register(HttpGenerator())
