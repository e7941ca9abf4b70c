"""Stairs, pyramids, arches, towers and houses: block-built objects that suit cubes.

Parts: tread, riser (stairs); tier (pyramids); pillar, arch, lintel (arches);
wall, band, battlement (towers); floor, wall, roof, door, chimney, post, perch
(houses, dog houses, birdhouses). Metres in the object frame: z up, x across
the width, y along the depth with the front at -y, centred on the z axis.
Every part touches or overlaps its neighbours, so each object is one body.
"""

from __future__ import annotations

import itertools
import re

import numpy as np

from t2a.errors import PromptError
from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["arch", "house", "pyramid", "stairs", "tower"]

RISE = 0.18  # m, a comfortable step height, for steps read from a stated height


def stairs(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A solid flight of stairs climbing from the front (-y) to the back (+y).

    Each step is a riser block from the ground with a tread board on top; the
    number of steps is the prompt's ("5 steps"), else one per 0.18 m of a
    stated height, else 3 to 5.
    """
    steps = request.counts.get("steps")
    stated_h = request.sizes.get("height", request.sizes.get("size"))
    if steps is None:
        steps = max(1, round(stated_h / RISE)) if stated_h else int(rng.integers(3, 6))
    rise, going = uniform(rng, 0.16, 0.19), uniform(rng, 0.25, 0.29)
    dims = resolve(
        request, rng, (0.8, 1.0), (steps * going, steps * going), (steps * rise, steps * rise)
    )
    w, d, h = dims.width, dims.depth, dims.height
    rise, going = h / steps, d / steps
    tread_t = min(0.03, rise / 3)
    for k in range(steps):
        y0, top = -d / 2 + k * going, (k + 1) * rise
        b.box("riser", (-w / 2, y0, 0.0), (w / 2, d / 2, top - tread_t))
        b.box(
            "tread",
            (-w / 2, y0, top - tread_t),
            (w / 2, d / 2 if k == steps - 1 else y0 + going, top),
        )
    return dims


def pyramid(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A stepped pyramid: square tiers stacked, each smaller than the one below.

    Tiers come from the prompt ("4 tiers", "5 steps"), else 3 to 5.
    """
    tiers = request.counts.get("tiers", request.counts.get("steps"))
    if tiers is None:
        tiers = int(rng.integers(3, 6))
    dims = resolve(request, rng, (0.7, 1.0), (0.7, 1.0), (0.5, 0.7), round_=True, primary="width")
    w, h = dims.width, dims.height
    tier_h = h / tiers
    for k in range(tiers):
        half = w / 2 * (1 - k / tiers)
        b.box("tier", (-half, -half, k * tier_h), (half, half, (k + 1) * tier_h))
    return dims


def arch(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """An arch: two pillars, a lintel across their tops and a round arch under it.

    The arch is a row of blocks whose lower edges follow a half circle over the
    opening (the blocks never cut into it), so a cube grid shows the curve.
    """
    dims = resolve(request, rng, (1.0, 1.4), (0.25, 0.35), (1.2, 1.6), primary="height")
    pillar_k, lintel_k = uniform(rng, 0.18, 0.24), uniform(rng, 0.1, 0.14)
    room = 0.85 - lintel_k  # the curve's radius may take this share of the height
    w, d, h = dims.width, dims.depth, dims.height
    if "width" not in dims.stated:  # a low arch is narrower, so that its curve fits
        w = min(w, 0.95 * room * h / (0.5 - pillar_k))
    if "height" not in dims.stated:  # a wide one taller
        h = max(h, w * (0.5 - pillar_k) / (0.95 * room))
    dims = Dims(w, d, h, dims.stated)
    pillar, lintel = w * pillar_k, h * lintel_k
    r = w / 2 - pillar
    spring = h - lintel - r  # where the curve starts, on top of the pillars
    if spring < 0.1 * h:
        raise PromptError(
            f"{request.text!r}: an arch {w:.2f} m wide and {h:.2f} m tall leaves no room for "
            f"its pillars under the curve; ask for a taller or a narrower arch"
        )
    for sign in (-1, 1):
        x_out, x_in = sign * w / 2, sign * r
        b.box("pillar", (min(x_out, x_in), -d / 2, 0.0), (max(x_out, x_in), d / 2, h - lintel))
    b.box("lintel", (-w / 2, -d / 2, h - lintel), (w / 2, d / 2, h))
    slices = 6
    edges = np.linspace(0.0, r, slices + 1)
    for x_a, x_b in itertools.pairwise(edges):
        bottom = spring + np.sqrt(max(r**2 - x_a**2, 0.0))  # highest point of the curve here
        if h - lintel - bottom < 1e-6:
            continue
        for sign in (-1, 1):
            xs = sorted((sign * x_a, sign * x_b))
            b.box("arch", (xs[0], -d / 2, bottom), (xs[1], d / 2, h - lintel))
    return dims


def tower(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A tower of storeys (square, or round when asked) with battlements on top.

    Storeys come from the prompt ("4 storeys", "3 levels"), else 2 to 4; each is
    a wall block with a slightly wider band on top of it.
    """
    storeys = request.counts.get("tiers")
    if storeys is None:
        storeys = int(rng.integers(2, 5))
    round_ = request.shape == "round"
    dims = resolve(request, rng, (0.5, 0.7), (0.5, 0.7), (1.4, 1.9), round_=round_)
    w, d, h = dims.width, dims.depth, dims.height
    merlon_h = min(0.12, h * 0.08)
    band_t = min(0.05, h * 0.03)
    inset = min(w, d) * 0.06  # the walls stand inside the bands and battlements
    storey_h = (h - merlon_h) / storeys
    for k in range(storeys):
        z0, z1 = k * storey_h, (k + 1) * storey_h
        if round_:
            b.cylinder("wall", w / 2 - inset, z0, z1 - band_t)
            b.cylinder("band", w / 2, z1 - band_t, z1)
        else:
            b.box(
                "wall",
                (-w / 2 + inset, -d / 2 + inset, z0),
                (w / 2 - inset, d / 2 - inset, z1 - band_t),
            )
            b.box("band", (-w / 2, -d / 2, z1 - band_t), (w / 2, d / 2, z1))
    top = h - merlon_h
    size = min(w, d) * 0.2
    if round_:
        count = 8
        angles = np.arange(count) * 2 * np.pi / count
        for a in angles:
            xy = (w / 2 - size / 2) * np.array([np.cos(a), np.sin(a)])
            b.centered_box("battlement", (*xy, top + merlon_h / 2), (size, size, merlon_h))
    else:
        for x in (-w / 2 + size / 2, 0.0, w / 2 - size / 2):
            for y in (-d / 2 + size / 2, 0.0, d / 2 - size / 2):
                if x == 0.0 and y == 0.0:
                    continue
                b.centered_box("battlement", (x, y, top + merlon_h / 2), (size, size, merlon_h))
    return dims


def _gable(b: PartsBuilder, w: float, d: float, y: float, z0: float, z1: float) -> None:
    """A gable roof: a closed triangular prism along x, ``w`` x ``d`` centred on y = ``y``,
    eaves at height z0 and the ridge at z1 (metres)."""
    x0, x1, y0, y1 = -w / 2, w / 2, y - d / 2, y + d / 2
    vertices = np.array(
        [[x0, y0, z0], [x0, y1, z0], [x0, y, z1], [x1, y0, z0], [x1, y1, z0], [x1, y, z1]]
    )
    faces = np.array(
        [
            [0, 2, 1], [3, 4, 5],  # gable ends (-x, +x)
            [0, 1, 4], [0, 4, 3],  # bottom
            [0, 3, 5], [0, 5, 2],  # front slope (-y)
            [1, 2, 5], [1, 5, 4],  # back slope (+y)
        ]
    )  # fmt: skip
    b.add("roof", vertices, faces)


def _variant(request: ObjectRequest) -> str | None:
    """ "dog" or "bird" from the name, or from the words ("a house for my dog")."""
    if request.variant is not None:
        return request.variant
    if re.search(r"\b(dogs?|pupp(?:y|ies))\b", request.text.lower()):
        return "dog"
    if re.search(r"\bbirds?\b", request.text.lower()):
        return "bird"
    return None


def house(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A house with a gable roof: hollow walls on a floor slab, a door panel at the front.

    A house (a playhouse or garden-shed size) may have a chimney; a dog house is
    about 0.8 m; a birdhouse stands on a post with a perch under its door.
    "without a door" leaves the door panel off.
    """
    kind = _variant(request)
    if kind == "dog":
        ranges = ((0.7, 0.9), (0.8, 1.0), (0.75, 0.9))
    elif kind == "bird":
        ranges = ((0.25, 0.3), (0.25, 0.3), (1.2, 1.5))
    else:
        ranges = ((1.6, 2.0), (1.4, 1.8), (1.8, 2.3))
    dims = resolve(request, rng, *ranges)
    w, d, h = dims.width, dims.depth, dims.height
    z0 = 0.0
    front = -d / 2  # the front wall's outer face; a birdhouse's perch stands out before it
    if kind == "bird":  # a post and a foot plate, the house on top
        body_h = min(0.4, h * 0.35)
        z0 = h - body_h
        post = w * 0.25
        b.box("base", (-w / 2, -d / 2, 0.0), (w / 2, d / 2, 0.03))
        b.box("post", (-post / 2, -post / 2, 0.03), (post / 2, post / 2, z0 + 0.02))
        h_body = body_h
        front = -d / 2 + min(0.05, d * 0.2)
    else:
        h_body = h
    eave = z0 + h_body * uniform(rng, 0.55, 0.65)
    wall_t = max(0.02, min(w, d) * 0.06)
    floor_t = wall_t
    b.box("floor", (-w / 2, front, z0), (w / 2, d / 2, z0 + floor_t))
    for x in (-w / 2, w / 2 - wall_t):
        b.box("wall", (x, front, z0 + floor_t), (x + wall_t, d / 2, eave))
    for y in (front, d / 2 - wall_t):
        b.box("wall", (-w / 2 + wall_t, y, z0 + floor_t), (w / 2 - wall_t, y + wall_t, eave))
    body_d, mid = d / 2 - front, (d / 2 + front) / 2
    _gable(b, w, body_d, mid, eave - 1e-3, z0 + h_body)
    if request.feature("doors", True):
        door_w = w * (0.3 if kind == "bird" else 0.4)
        door_top = z0 + floor_t + (eave - z0 - floor_t) * (0.6 if kind == "bird" else 0.8)
        door_bottom = z0 + floor_t + (door_top - z0) * (0.45 if kind == "bird" else 0.0)
        # a panel on the front wall's face, inside the footprint so it adds no depth
        b.box("door", (-door_w / 2, front, door_bottom), (door_w / 2, front + wall_t / 2, door_top))
        if kind == "bird":
            z = door_bottom - 0.03
            b.rod("perch", (0.0, front + wall_t / 2, z), (0.0, -d / 2, z), 0.008)
    if kind is None and request.feature("chimney", rng.random() < 0.5):
        cw = w * 0.12
        cx = w * 0.25
        y0 = mid + 0.05 * body_d
        b.box("chimney", (cx - cw / 2, y0, eave), (cx + cw / 2, y0 + cw, z0 + h_body * 0.97))
    return dims
