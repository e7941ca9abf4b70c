"""Generators: a prompt (or a file) to a `t2a.Mesh`.

- `generate` runs any registered generator by name.
- `build_mesh` / ``parametric``: the offline default, everyday objects from parts.
- `read_request`: the request reader behind it (categories, synonyms, sizes), giving
  an `ObjectRequest`.
- `load_mesh` / ``file``: OBJ, STL, PLY, OFF, GLB and GLTF files as found.
- `t2a.generators.part_program` / ``file-parts``: objects written as part programs
  (named primitives), checked and built; ``parts`` (`t2a.generators.parts_model`):
  a language model writes the part program.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from t2a._lazy import lazy_exports

if TYPE_CHECKING:
    from t2a.generators.api import generate
    from t2a.generators.files import SUPPORTED_FORMATS, load_mesh
    from t2a.generators.parametric import build_mesh
    from t2a.generators.prompt import CATEGORIES, ObjectRequest, read_request

__all__ = [
    "CATEGORIES",
    "SUPPORTED_FORMATS",
    "ObjectRequest",
    "build_mesh",
    "generate",
    "load_mesh",
    "read_request",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "CATEGORIES": "t2a.generators.prompt",
        "SUPPORTED_FORMATS": "t2a.generators.files",
        "ObjectRequest": "t2a.generators.prompt",
        "Request": "t2a.generators.prompt",  # deprecated name of ObjectRequest
        "build_mesh": "t2a.generators.parametric",
        "generate": "t2a.generators.api",
        "load_mesh": "t2a.generators.files",
        "read_request": "t2a.generators.prompt",
    },
)
