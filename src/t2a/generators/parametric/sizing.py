"""Overall sizes of a parametric object: seeded plausible ranges, size words, stated sizes.

Each builder names a range (metres) for its width (x), depth (y) and height
(z). `resolve` draws each from its range with the seeded generator, scales
it by the prompt's size words (tall, low, wide, small, large...) and finally
puts in every size the prompt states, which always wins: the object is built
to it exactly. A stated size outside the category's `LIMITS` (a chair 5 cm
tall, a table 10 m tall) is refused with a `t2a.PromptError`; sizes the
prompt does not state are kept inside them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from t2a.errors import PromptError
from t2a.generators.prompt import ObjectRequest

__all__ = ["LIMITS", "Dims", "count", "resolve", "uniform"]

Range = tuple[float, float]

#: Category -> (width, depth, height) ranges in metres the builders make. Below them the
#: parts (legs 2-6 cm thick, boards 2-4 cm, a seat about 0.45 m up) no longer fit or
#: stand; above them nothing of the kind is made (and the plan needs ever more cubes).
LIMITS: dict[str, tuple[Range, Range, Range]] = {
    "chair": ((0.3, 1.2), (0.3, 1.0), (0.4, 1.6)),
    "stool": ((0.2, 0.8), (0.2, 0.8), (0.2, 1.1)),
    "bench": ((0.5, 4.0), (0.25, 1.0), (0.25, 1.3)),
    "table": ((0.3, 4.0), (0.3, 2.0), (0.3, 1.2)),
    "coffee table": ((0.3, 2.5), (0.3, 1.5), (0.2, 0.8)),
    "desk": ((0.6, 3.0), (0.4, 1.2), (0.5, 1.3)),
    "lamp": ((0.15, 1.0), (0.15, 1.0), (0.25, 2.5)),
    "shelf": ((0.3, 3.0), (0.15, 0.8), (0.3, 4.0)),
    "trash can": ((0.15, 1.0), (0.15, 1.0), (0.15, 1.3)),
    "bowl": ((0.1, 1.5), (0.1, 1.5), (0.05, 0.8)),
    "vase": ((0.1, 1.2), (0.1, 1.2), (0.1, 2.0)),
    "box": ((0.1, 2.0), (0.1, 2.0), (0.05, 1.5)),
    "stairs": ((0.3, 3.0), (0.2, 6.0), (0.1, 4.0)),
    "pyramid": ((0.2, 4.0), (0.2, 4.0), (0.1, 3.0)),
    "arch": ((0.4, 4.0), (0.1, 1.5), (0.4, 4.0)),
    "tower": ((0.2, 2.0), (0.2, 2.0), (0.4, 5.0)),
    "house": ((0.15, 6.0), (0.15, 6.0), (0.3, 6.0)),
    "letter": ((0.07, 3.0), (0.03, 1.0), (0.1, 3.0)),
    "bed": ((0.5, 2.2), (0.6, 2.4), (0.3, 2.2)),
    "cabinet": ((0.3, 3.0), (0.25, 1.2), (0.3, 2.5)),
    "ladder": ((0.25, 1.0), (0.06, 1.5), (0.5, 5.0)),
    "mug": ((0.06, 0.6), (0.06, 0.6), (0.06, 0.6)),
    # the families of outdoor.py, monuments.py, toys.py and trays.py
    "fence": ((0.3, 10.0), (0.04, 0.6), (0.2, 2.5)),
    "bridge": ((0.5, 10.0), (0.2, 4.0), (0.15, 5.0)),
    "sign": ((0.15, 6.0), (0.05, 2.0), (0.2, 6.0)),
    "wishing well": ((0.3, 4.0), (0.3, 4.0), (0.3, 5.0)),
    "castle": ((0.3, 8.0), (0.3, 8.0), (0.2, 5.0)),
    "column": ((0.1, 2.0), (0.1, 2.0), (0.2, 6.0)),
    "windmill": ((0.3, 8.0), (0.2, 6.0), (0.4, 10.0)),
    # toy size unless stated; a stated size may be a real one (a car 4.5 m long)
    "vehicle": ((0.1, 10.0), (0.05, 3.0), (0.05, 4.5)),
    "boat": ((0.15, 10.0), (0.06, 4.0), (0.05, 10.0)),
    "rocket": ((0.05, 3.0), (0.05, 3.0), (0.2, 6.0)),
    "snowman": ((0.1, 3.0), (0.1, 3.0), (0.2, 4.0)),
    "tray": ((0.1, 1.5), (0.1, 1.2), (0.015, 0.3)),
}

_WORDS = {"width": "wide", "depth": "deep", "height": "tall"}

# size word -> {dimension: factor}
_WORD_SCALES: dict[str, dict[str, float]] = {
    "tall": {"height": 1.3},
    "low": {"height": 0.7},
    "wide": {"width": 1.35},
    "narrow": {"width": 0.75},
    "long": {"width": 1.4},
    "deep": {"depth": 1.3},
    "shallow": {"height": 0.65},
    "small": {"width": 0.7, "depth": 0.7, "height": 0.7},
    "large": {"width": 1.35, "depth": 1.35, "height": 1.35},
}


@dataclass(frozen=True)
class Dims:
    """Overall extents in metres and which of them the prompt stated.

    Attributes:
        width: extent along x.
        depth: extent along y (equal to width for round objects).
        height: extent along z.
        stated: names of the dimensions the prompt gave explicitly.
    """

    width: float
    depth: float
    height: float
    stated: frozenset[str] = frozenset()


def uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    """One draw from [lo, hi)."""
    return float(rng.uniform(lo, hi))


def count(request: ObjectRequest, name: str, default: int, lo: int, hi: int) -> int:
    """The prompt's count of ``name`` ("6 posts" -> 6), else ``default``.

    Raises:
        PromptError: the prompt asks for fewer than ``lo`` or more than ``hi`` of
            them for its category; the message names the range to ask for.
    """
    value = request.counts.get(name, default)
    if not lo <= value <= hi:
        raise PromptError(
            f"{request.text!r} asks for {value} {name}; the parametric generator builds a "
            f"{request.category} with {lo} to {hi} {name}. Ask for a number in that range"
        )
    return int(value)


def resolve(
    request: ObjectRequest,
    rng: np.random.Generator,
    width: Range,
    depth: Range,
    height: Range,
    *,
    round_: bool = False,
    primary: str = "height",
    depth_is_height: bool = False,
    long_along: str = "width",
    across: bool = False,
) -> Dims:
    """Draw the overall size of an object and apply the prompt's words and sizes.

    Args:
        request: the read prompt.
        rng: the seeded generator (same seed, same sizes).
        width: (low, high) range of the width in metres.
        depth: range of the depth; ignored for round objects (depth = width).
        height: range of the height.
        round_: the object is round in plan (its diameter is width and depth).
        primary: the dimension a bare size ("a 30 inch stool") gives; the
            other dimensions scale with it.
        depth_is_height: "deep" and a stated depth mean height (bowls, bins).
        long_along: the dimension a stated length gives: ``"width"`` (x, the
            default: a table, a fence, a tray; next to a stated length, a stated
            width is the depth, "1.8 m long and 90 cm wide") or ``"depth"`` (y:
            a bed, whose length runs from head to foot).
        across: the object's width is always across its length (a bridge, a car,
            a boat): "wide", "narrow" and a stated width give its depth (y) even
            without a stated length; "long" and a stated length its extent along x.

    Returns:
        The `Dims`.
    """
    dims = {
        "width": uniform(rng, *width),
        "depth": uniform(rng, *depth),
        "height": uniform(rng, *height),
    }
    if round_:
        dims["depth"] = dims["width"]
    sizes = dict(request.sizes)
    if depth_is_height and "depth" in sizes and "height" not in sizes:
        sizes["height"] = sizes.pop("depth")
    if across and "width" in sizes and "depth" not in sizes:
        sizes["depth"] = sizes.pop("width")
    for word in request.adjectives:
        scales = dict(_WORD_SCALES.get(word, {}))
        if across and word in ("wide", "narrow"):
            scales = {"depth": scales["width"]}
        if depth_is_height and word == "deep":
            scales = {"height": 1.5}
        if round_ and "width" in scales and "depth" not in scales:
            scales["depth"] = scales["width"]
        if round_ and "depth" in scales and "width" not in scales:
            scales["width"] = scales["depth"]
        for name, factor in scales.items():
            dims[name] *= factor
    stated: set[str] = set()
    if "size" in sizes:
        k = sizes.pop("size") / dims[primary]
        dims = {name: value * k for name, value in dims.items()}
        stated.add(primary)
    if "diameter" in sizes:
        dims["width"] = dims["depth"] = sizes.pop("diameter")
        stated |= {"width", "depth"}
    if "length" in sizes:
        if long_along == "width" and "width" in sizes and "depth" not in sizes:
            sizes["depth"] = sizes.pop("width")
        sizes.setdefault(long_along, sizes.pop("length"))
    for name in ("width", "depth", "height"):
        if name in sizes:
            dims[name] = sizes[name]
            stated.add(name)
            if round_ and name in ("width", "depth"):
                dims["width"] = dims["depth"] = sizes[name]
                stated |= {"width", "depth"}
    _check_limits(request, dims, stated, round_, across)
    return Dims(dims["width"], dims["depth"], dims["height"], frozenset(stated))


def _check_limits(
    request: ObjectRequest, dims: dict[str, float], stated: set[str], round_: bool, across: bool
) -> None:
    """Refuse stated sizes outside the category's `LIMITS`; bring unstated ones inside."""
    words = {"width": "long", "depth": "wide", "height": "tall"} if across else _WORDS
    limits = LIMITS.get(request.category)
    if limits is None:
        return
    if round_:  # one diameter: the width's range holds for both
        limits = (limits[0], limits[0], limits[2])
    for name, (lo, hi) in zip(("width", "depth", "height"), limits):
        value = dims[name]
        if name not in stated:
            dims[name] = min(max(value, lo), hi)
            continue
        if not lo - 1e-9 <= value <= hi + 1e-9:
            what = request.category
            raise PromptError(
                f"{request.text!r} asks for a {what} {value:.3g} m {words[name]}; the "
                f"parametric generator builds a {what} {lo:g} to {hi:g} m {words[name]}: "
                f"{'smaller, its parts no longer fit' if value < lo else 'no real one is larger'}"
                f". Ask for a size in that range; for a model at another scale, build it at "
                f"full size and scale it with t2a.normalize(mesh, height=...)"
            )
