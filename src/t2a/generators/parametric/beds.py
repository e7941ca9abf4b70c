"""Beds: a frame on legs with a mattress, a headboard and a footboard; bunk beds.

Parts: leg, frame, mattress, headboard, footboard (and post for a bunk bed's
corner posts). Metres in the object frame: z up, x across the bed's width, y
along its length with the head at the back (+y), centred on the z axis.
"""

from __future__ import annotations

import re

import numpy as np

from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["bed"]

#: Words for a bed's width ("a queen bed") -> range of its width in metres.
_WIDTHS: dict[str, tuple[float, float]] = {
    "king": (1.8, 1.95),
    "queen": (1.5, 1.6),
    "double": (1.35, 1.45),
    "full": (1.35, 1.45),
}


def _width_range(request: ObjectRequest) -> tuple[float, float]:
    text = request.text.lower()
    for word, span in _WIDTHS.items():
        if re.search(rf"\b{word}\b", text):
            return span
    if request.variant in ("bunk", "crib"):
        return (0.9, 1.0) if request.variant == "bunk" else (0.65, 0.75)
    return (0.9, 1.0)


def _level(
    b: PartsBuilder, w: float, d: float, z: float, frame_t: float, mattress_t: float, inset: float
) -> float:
    """A frame board with a mattress on it from height ``z``; returns the mattress top."""
    b.box("frame", (-w / 2, -d / 2, z), (w / 2, d / 2, z + frame_t))
    top = z + frame_t + mattress_t
    b.box(
        "mattress",
        (-w / 2 + inset, -d / 2 + inset, z + frame_t),
        (w / 2 - inset, d / 2 - inset, top),
    )
    return top


def bed(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A bed: four legs, a frame, a mattress, a headboard at +y and a low footboard.

    A bunk bed has two levels on four corner posts; a crib (cot) is small with
    high ends. "without a headboard" (or footboard) leaves it off.
    """
    bunk = request.variant == "bunk"
    crib = request.variant == "crib"
    length = (1.2, 1.3) if crib else (1.95, 2.1)
    height = (1.5, 1.7) if bunk else (0.9, 1.0) if crib else (0.85, 1.05)
    dims = resolve(request, rng, _width_range(request), length, height, long_along="depth")
    w, d, h = dims.width, dims.depth, dims.height
    leg = uniform(rng, 0.05, 0.08)
    board_t = uniform(rng, 0.04, 0.06)
    frame_t, mattress_t = uniform(rng, 0.08, 0.12), uniform(rng, 0.15, 0.22)
    under = uniform(rng, 0.2, 0.3) if not crib else h * 0.3
    squash = min(1.0, 0.75 * h / (under + frame_t + mattress_t))  # a low bed: thinner layers
    under, frame_t, mattress_t = under * squash, frame_t * squash, mattress_t * squash
    inner_d = d - 2 * board_t
    if bunk:
        for x in (-w / 2, w / 2 - leg):
            for y in (-d / 2, d / 2 - leg):
                b.box("post", (x, y, 0.0), (x + leg, y + leg, h))
        for z in (uniform(rng, 0.15, 0.25), h * uniform(rng, 0.55, 0.6)):
            _level(b, w, d, z, frame_t, mattress_t, 0.02)
        b.box("headboard", (-w / 2, d / 2 - board_t, h * 0.7), (w / 2, d / 2, h))
        return dims
    for x in (-w / 2, w / 2 - leg):
        for y in (-inner_d / 2, inner_d / 2 - leg):
            b.box("leg", (x, y, 0.0), (x + leg, y + leg, under))
    top = _level(b, w, inner_d, under, frame_t, mattress_t, 0.02)
    if request.feature("headboard", True):
        b.box("headboard", (-w / 2, d / 2 - board_t, 0.0), (w / 2, d / 2, h))
    if request.feature("footboard", True):
        foot = h if crib else min(h, top + uniform(rng, 0.1, 0.2))
        b.box("footboard", (-w / 2, -d / 2, 0.0), (w / 2, -d / 2 + board_t, foot))
    return dims
