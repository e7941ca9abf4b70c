"""Generators: a prompt (or a file) to a `t2a.Mesh`.

- `generate` runs any registered generator by name.
- `build_mesh` / ``parametric``: the offline default, everyday objects from parts.
- `read_request`: the request reader behind it (categories, synonyms, sizes).
- `load_mesh` / ``file``: OBJ, STL, PLY, OFF, GLB and GLTF files as found.
"""

from __future__ import annotations

from t2a.generators.api import generate
from t2a.generators.files import SUPPORTED_FORMATS, load_mesh
from t2a.generators.parametric import build_mesh
from t2a.generators.prompt import CATEGORIES, Request, read_request

__all__ = [
    "CATEGORIES",
    "SUPPORTED_FORMATS",
    "Request",
    "build_mesh",
    "generate",
    "load_mesh",
    "read_request",
]
