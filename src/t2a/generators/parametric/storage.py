"""Shelves, trash cans and boxes.

Parts: side, shelf, back (shelves); wall, bottom, rim, lid (trash cans and boxes).
"""

from __future__ import annotations

import numpy as np

from t2a.errors import PromptError
from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["box", "shelf", "trash_can"]

ROUND_LID = 0.03  # m, thickness of a round lid (above the rim)
SQUARE_LID = 0.025  # m, of a square lid board


def shelf(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A shelf unit: two sides and N shelf boards (tiers), with a back panel if wanted.

    The lowest board sits on a plinth, the highest is the top; a height stated
    without a number of tiers gets as many tiers as fit about 0.33 m apart.
    """
    bookcase = request.variant == "bookcase"
    tiers = request.counts.get("tiers")
    if tiers is not None and tiers <= 2:
        spacing = uniform(rng, 0.40, 0.50)  # a low unit: taller openings
    else:
        spacing = uniform(rng, 0.30, 0.36) if bookcase else uniform(rng, 0.30, 0.40)
    plinth = uniform(rng, 0.04, 0.1)
    t = uniform(rng, 0.018, 0.025)
    stated_h = request.sizes.get("height", request.sizes.get("size"))
    if tiers is None:
        if stated_h is not None:
            tiers = max(2, round((stated_h - plinth - t) / spacing) + 1)
        else:
            tiers = int(rng.integers(4, 6)) if bookcase else int(rng.integers(3, 5))
            tiers += 2 * request.has("tall") - request.has("low")
            tiers = max(2, tiers)
    default_h = plinth + t + max(tiers - 1, 1) * spacing
    words = tuple(w for w in request.adjectives if w not in ("tall", "low"))
    dims = resolve(
        request.model_copy(update={"adjectives": words}),
        rng,
        (0.8, 0.9) if bookcase else (0.8, 1.0),
        (0.28, 0.35),
        (default_h, default_h),
    )
    w, d, h = dims.width, dims.depth, dims.height
    if tiers > 1 and (h - plinth - t) / (tiers - 1) < 0.1:
        raise PromptError(
            f"{request.text!r}: {tiers} tiers do not fit in {h:.2f} m with at least 0.1 m "
            f"between them; ask for fewer tiers or a taller shelf"
        )
    side_t = t * uniform(rng, 1.0, 1.3)
    for x in (-w / 2, w / 2 - side_t):
        b.box("side", (x, -d / 2, 0.0), (x + side_t, d / 2, h))
    back = request.feature("back")
    has_back = back if back is not None else (bookcase or rng.random() < 0.5)
    back_t = 0.01 if has_back else 0.0
    levels = [plinth] if tiers == 1 else list(np.linspace(plinth, h - t, tiers))
    for z in levels:
        b.box("shelf", (-w / 2 + side_t, -d / 2, z), (w / 2 - side_t, d / 2 - back_t, z + t))
    if has_back:
        b.box("back", (-w / 2 + side_t, d / 2 - back_t, plinth), (w / 2 - side_t, d / 2, h))
    return dims


def _round_vessel(
    b: PartsBuilder,
    r0: float,
    r1: float,
    h: float,
    wall: float,
    bottom_t: float,
    rim_h: float,
    lid: bool,
) -> None:
    """An open tapered cylinder: bottom disc, wall, a thicker rim at the top, optional lid."""
    b.cylinder("bottom", r0, 0.0, bottom_t)
    top_wall = h - rim_h
    r_wall_top = r0 + (r1 - r0) * top_wall / h
    b.tube("wall", r0, r_wall_top, bottom_t, top_wall, wall)
    b.tube("rim", r1 + 0.006, r1 + 0.006, top_wall, h, wall + 0.012)
    if lid:
        b.frustum("lid", r1 + 0.012, r1 * 0.85, h, h + ROUND_LID)


def square_vessel(
    b: PartsBuilder,
    w: float,
    d: float,
    h: float,
    wall: float,
    bottom_t: float,
    rim_h: float,
    lid: bool,
    slats: int = 0,
) -> None:
    """Four wall boards on a bottom board, with a rim frame and an optional lid board."""
    b.box("bottom", (-w / 2, -d / 2, 0.0), (w / 2, d / 2, bottom_t))
    top_wall = h - rim_h
    if slats:
        gap = 0.025
        slat_h = (top_wall - bottom_t - gap * (slats - 1)) / slats
        bands = [(bottom_t + k * (slat_h + gap), bottom_t + k * (slat_h + gap) + slat_h)
                 for k in range(slats)]  # fmt: skip
        post = 0.04
        for sx in (-1, 1):
            for sy in (-1, 1):
                b.centered_box(
                    "wall",
                    (sx * (w / 2 - post / 2), sy * (d / 2 - post / 2), top_wall / 2),
                    (post, post, top_wall),
                )
    else:
        bands = [(bottom_t, top_wall)]
    for z0, z1 in bands:
        b.box("wall", (-w / 2, -d / 2, z0), (w / 2, -d / 2 + wall, z1))
        b.box("wall", (-w / 2, d / 2 - wall, z0), (w / 2, d / 2, z1))
        b.box("wall", (-w / 2, -d / 2 + wall, z0), (-w / 2 + wall, d / 2 - wall, z1))
        b.box("wall", (w / 2 - wall, -d / 2 + wall, z0), (w / 2, d / 2 - wall, z1))
    if rim_h > 0:
        rim = wall + 0.01
        b.box("rim", (-w / 2, -d / 2, top_wall), (w / 2, -d / 2 + rim, h))
        b.box("rim", (-w / 2, d / 2 - rim, top_wall), (w / 2, d / 2, h))
        b.box("rim", (-w / 2, -d / 2 + rim, top_wall), (-w / 2 + rim, d / 2 - rim, h))
        b.box("rim", (w / 2 - rim, -d / 2 + rim, top_wall), (w / 2, d / 2 - rim, h))
    if lid:
        b.box(
            "lid", (-w / 2 - 0.01, -d / 2 - 0.01, h), (w / 2 + 0.01, d / 2 + 0.01, h + SQUARE_LID)
        )


def trash_can(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A trash can: round (usually) or square, slightly tapered, open unless a lid is asked."""
    square = request.shape in ("square", "rectangular") or (
        request.shape is None and rng.random() < 0.2
    )
    dims = resolve(
        request, rng, (0.30, 0.38), (0.30, 0.38), (0.50, 0.65), round_=not square,
        depth_is_height=True,
    )  # fmt: skip
    lid = bool(request.feature("lid", False))
    wall = uniform(rng, 0.008, 0.012)
    rim_h = uniform(rng, 0.02, 0.03)
    if square:
        h = dims.height - (SQUARE_LID if lid else 0.0)  # the lid sits on top, inside the height
        square_vessel(b, dims.width, dims.depth, h, wall, 0.015, rim_h, lid)
        return dims
    r1 = dims.width / 2
    r0 = r1 / uniform(rng, 1.0, 1.15)
    h = dims.height - (ROUND_LID if lid else 0.0)
    _round_vessel(b, r0, r1, h, wall, 0.015, rim_h, lid)
    return dims


def box(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """An open box or crate (slatted walls), square if asked, lidded if asked."""
    crate = request.variant == "crate"
    round_ = request.shape == "round"
    dims = resolve(
        request, rng, (0.5, 0.6), (0.38, 0.45), (0.3, 0.38), primary="width",
        round_=round_ or request.shape == "square",
    )  # fmt: skip
    lid = bool(request.feature("lid", False))
    wall = uniform(rng, 0.015, 0.02)
    if round_:
        h = dims.height - (ROUND_LID if lid else 0.0)
        _round_vessel(b, dims.width / 2, dims.width / 2, h, wall, wall, 0.02, lid)
        return dims
    slats = int(rng.integers(2, 4)) if crate else 0
    rim_h = 0.0 if crate else uniform(rng, 0.0, 0.02)
    h = dims.height - (SQUARE_LID if lid else 0.0)
    square_vessel(b, dims.width, dims.depth, h, wall, wall, rim_h, lid, slats)
    return dims
