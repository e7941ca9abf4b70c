"""Overall sizes of a parametric object: seeded plausible ranges, size words, stated sizes.

Each builder names a range (metres) for its width (x), depth (y) and height
(z). `resolve` draws each from its range with the seeded generator, scales
it by the prompt's size words (tall, low, wide, small, large...) and finally
puts in every size the prompt states, which always wins.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from t2a.generators.prompt import Request

__all__ = ["Dims", "resolve", "uniform"]

Range = tuple[float, float]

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


def resolve(
    request: Request,
    rng: np.random.Generator,
    width: Range,
    depth: Range,
    height: Range,
    *,
    round_: bool = False,
    primary: str = "height",
    depth_is_height: bool = False,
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
    for word in request.adjectives:
        scales = dict(_WORD_SCALES.get(word, {}))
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
        sizes.setdefault("width", sizes.pop("length"))
    for name in ("width", "depth", "height"):
        if name in sizes:
            dims[name] = sizes[name]
            stated.add(name)
            if round_ and name in ("width", "depth"):
                dims["width"] = dims["depth"] = sizes[name]
    return Dims(dims["width"], dims["depth"], dims["height"], frozenset(stated))
