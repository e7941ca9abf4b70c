"""Built-in plugin: the ``parametric``, ``file``, ``file-parts``, ``parts``, ``meshy``,
``tripo`` and ``http`` generators."""

from __future__ import annotations

from t2a.plugins.hookspecs import Register, hookimpl

__all__ = ["register_generators"]


@hookimpl
def register_generators(register: Register) -> None:
    """Register the offline default, the file loaders, the model-written part programs and
    the hosted and self-hosted text-to-3D APIs."""
    from t2a.generators.files import FileGenerator
    from t2a.generators.http import HttpGenerator
    from t2a.generators.meshy import MeshyGenerator
    from t2a.generators.parametric.backend import ParametricGenerator
    from t2a.generators.part_program import PartsFileGenerator
    from t2a.generators.parts_model import PartsGenerator
    from t2a.generators.tripo import TripoGenerator

    for backend in (
        ParametricGenerator(),
        FileGenerator(),
        PartsFileGenerator(),
        PartsGenerator(),
        MeshyGenerator(),
        TripoGenerator(),
        HttpGenerator(),
    ):
        register(backend)
