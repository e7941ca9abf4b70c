"""The offline text-to-mesh default: everyday objects built from named parts.

`build_mesh` turns a prompt (or an `ObjectRequest` read from one) into a real-size
`t2a.Mesh` in metres, z up, standing on z = 0, with a part name on every face
(seat, backrest, leg, tabletop, shade, shelf, wall, ...). The seed varies
proportions within plausible ranges; the same prompt and seed give the same
mesh. Sizes the prompt states are built exactly (or refused, see
`sizing.LIMITS`); parts it asks for (or refuses) that a category cannot
honour are named in a `t2a.T2AWarning` (see `OPTIONAL_PARTS`, `ignored_features`).
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import numpy as np

from t2a.errors import PromptError, T2AWarning
from t2a.generators.parametric import (
    beds,
    buildings,
    cabinets,
    drinkware,
    ladders,
    letters,
    lighting,
    monuments,
    outdoor,
    seating,
    storage,
    tables,
    toys,
    trays,
    vessels,
)
from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims
from t2a.generators.prompt import CATEGORIES, ObjectRequest, read_request
from t2a.models import Mesh

__all__ = [
    "BUILDERS",
    "BUILT_PARTS",
    "OPTIONAL_PARTS",
    "PartsBuilder",
    "build_mesh",
    "ignored_features",
]

Builder = Callable[[ObjectRequest, np.random.Generator, PartsBuilder], Dims]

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
    "stairs": buildings.stairs,
    "pyramid": buildings.pyramid,
    "arch": buildings.arch,
    "tower": buildings.tower,
    "house": buildings.house,
    "letter": letters.letter,
    "bed": beds.bed,
    "cabinet": cabinets.cabinet,
    "ladder": ladders.ladder,
    "mug": drinkware.mug,
    "fence": outdoor.fence,
    "bridge": outdoor.bridge,
    "sign": outdoor.sign,
    "wishing well": outdoor.well,
    "castle": monuments.castle,
    "column": monuments.column,
    "windmill": monuments.windmill,
    "vehicle": toys.vehicle,
    "boat": toys.boat,
    "rocket": toys.rocket,
    "snowman": toys.snowman,
    "tray": trays.tray,
}

assert set(BUILDERS) == set(CATEGORIES)

_LEGGED = ("chair", "stool", "bench", "table", "coffee table", "desk")

#: Category -> the `ObjectRequest.features` its builder follows either way (with or without).
OPTIONAL_PARTS: dict[str, frozenset[str]] = {
    "chair": frozenset({"armrests", "back", "stretchers", "bar height"}),
    "stool": frozenset({"back", "stretchers", "bar height"}),
    "bench": frozenset({"armrests", "back", "stretchers"}),
    "table": frozenset({"shelf", "pedestal", "stretchers", "bar height"}),
    "coffee table": frozenset({"shelf", "pedestal", "stretchers"}),
    "desk": frozenset({"stretchers"}),
    "lamp": frozenset(),
    "shelf": frozenset({"back"}),
    "trash can": frozenset({"lid"}),
    "bowl": frozenset(),
    "vase": frozenset(),
    "box": frozenset({"lid"}),
    "stairs": frozenset(),
    "pyramid": frozenset(),
    "arch": frozenset(),
    "tower": frozenset(),
    "house": frozenset({"doors", "chimney"}),
    "letter": frozenset(),
    "bed": frozenset({"headboard", "footboard"}),
    "cabinet": frozenset({"doors", "drawers"}),
    "ladder": frozenset(),
    "mug": frozenset({"handles"}),
    "fence": frozenset(),
    "bridge": frozenset(),
    "sign": frozenset(),
    "wishing well": frozenset(),
    "castle": frozenset({"doors"}),  # its gate
    "column": frozenset(),
    "windmill": frozenset({"doors"}),
    "vehicle": frozenset(),
    "boat": frozenset(),
    "rocket": frozenset(),
    "snowman": frozenset(),
    "tray": frozenset({"handles"}),
}

#: Category -> features it always has (asking for them is fine, refusing them is ignored).
BUILT_PARTS: dict[str, frozenset[str]] = {
    **{c: frozenset({"legs"} if c in _LEGGED else set()) for c in CATEGORIES},
    "bed": frozenset({"legs"}),
    "ladder": frozenset({"stretchers"}),  # its rungs
    "vehicle": frozenset({"wheels"}),
}

assert set(OPTIONAL_PARTS) == set(CATEGORIES)


def ignored_features(request: ObjectRequest) -> dict[str, str]:
    """The features of ``request`` its category's builder does not honour.

    A feature is honoured when the builder follows it either way
    (`OPTIONAL_PARTS`), or when the prompt asks for what is built anyway: a
    part the category always has (`BUILT_PARTS`, e.g. a chair's legs) or the
    absence of one it never has ("a bowl without a lid").

    Returns:
        Feature name -> the prompt's words that asked for it, e.g.
        ``{"legs": "without leg"}`` for "a chair without legs".
    """
    optional = OPTIONAL_PARTS[request.category]
    always = BUILT_PARTS[request.category]
    return {
        name: request.feature_words.get(name, name)
        for name, wanted in request.features.items()
        if name not in optional and wanted != (name in always)
    }


def _warn_ignored(request: ObjectRequest) -> None:
    ignored = ignored_features(request)
    if not ignored:
        return
    said = ", ".join(f"{name} ({words!r})" for name, words in ignored.items())
    warnings.warn(
        f"{request.text!r}: the parametric generator cannot honour {said} for a "
        f"{request.category} and builds it without that change. It can vary: "
        f"{', '.join(sorted(OPTIONAL_PARTS[request.category])) or 'no optional parts'}. "
        f"For other designs bring your own mesh (generator 'file') or use a text-to-3D "
        f"generator ('meshy', 'http')",
        T2AWarning,
        stacklevel=3,
    )


def build_mesh(prompt: str | ObjectRequest, *, seed: int = 0, sections: int = 32) -> Mesh:
    """Build the mesh of an everyday object.

    Args:
        prompt: the user's text, or an `ObjectRequest` already read from it.
        seed: varies proportions within plausible ranges (non-negative integer).
        sections: segments around round parts (legs, discs, shades).

    Returns:
        A `t2a.Mesh` in metres, z up, standing on z = 0, centred on the z axis,
        with ``part_names``/``face_part`` set and ``source`` "parametric".

    Raises:
        PromptError: the prompt is empty, not text, names no object this generator
            knows, or states a size outside the category's `sizing.LIMITS`.

    Warns:
        T2AWarning: the prompt asks for a part (or its absence) the category
            cannot honour ("a desk with drawers", "a chair without legs"); see
            `ignored_features`.
    """
    request = prompt if isinstance(prompt, ObjectRequest) else read_request(prompt)
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
        raise PromptError(f"seed must be a non-negative integer, got {seed!r}")
    if sections < 6:
        raise PromptError(f"sections must be at least 6, got {sections}")
    rng = np.random.default_rng(int(seed))
    builder = PartsBuilder(sections=sections)
    dims = BUILDERS[request.category](request, rng, builder)
    _warn_ignored(request)
    fit = {name: getattr(dims, name) for name in dims.stated}
    return builder.build(source="parametric", fit=fit)
