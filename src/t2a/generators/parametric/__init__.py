"""The offline text-to-mesh default: everyday objects built from named parts.

`build_mesh` turns a prompt (or a `Request` read from one) into a real-size
`t2a.Mesh` in metres, z up, standing on z = 0, with a part name on every face
(seat, backrest, leg, tabletop, shade, shelf, wall, ...). The seed varies
proportions within plausible ranges; the same prompt and seed give the same
mesh.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from t2a.errors import PromptError
from t2a.generators.parametric import lighting, seating, storage, tables, vessels
from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.prompt import CATEGORIES, Request, read_request
from t2a.models import Mesh

__all__ = ["BUILDERS", "PartsBuilder", "build_mesh"]

Builder = Callable[[Request, np.random.Generator, PartsBuilder], None]

#: Category -> function that adds the object's parts to a builder.
BUILDERS: dict[str, Builder] = {
    "chair": seating.chair,
    "stool": seating.stool,
    "bench": seating.bench,
    "table": tables.table,
    "coffee table": tables.coffee_table,
    "desk": tables.desk,
    "lamp": lighting.lamp,
    "shelf": storage.shelf,
    "trash can": storage.trash_can,
    "box": storage.box,
    "bowl": vessels.bowl,
    "vase": vessels.vase,
}

assert set(BUILDERS) == set(CATEGORIES)


def build_mesh(prompt: str | Request, *, seed: int = 0, sections: int = 32) -> Mesh:
    """Build the mesh of an everyday object.

    Args:
        prompt: the user's text, or a `Request` already read from it.
        seed: varies proportions within plausible ranges (non-negative integer).
        sections: segments around round parts (legs, discs, shades).

    Returns:
        A `t2a.Mesh` in metres, z up, standing on z = 0, centred on the z axis,
        with ``part_names``/``face_part`` set and ``source`` "parametric".

    Raises:
        PromptError: the prompt is empty or names no object this generator knows.
    """
    request = prompt if isinstance(prompt, Request) else read_request(prompt)
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
        raise PromptError(f"seed must be a non-negative integer, got {seed!r}")
    if sections < 6:
        raise PromptError(f"sections must be at least 6, got {sections}")
    rng = np.random.default_rng(int(seed))
    builder = PartsBuilder(sections=sections)
    BUILDERS[request.category](request, rng, builder)
    return builder.build(source="parametric")
