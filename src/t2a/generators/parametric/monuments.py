"""Castles, columns (pedestals, plinths, lecterns) and windmills: monuments built of blocks.

Parts: wall, tower, battlement, door (castles: the gate); base, shaft, capital, top,
body, ledge (columns, pedestals, lecterns); wall, roof, hub, sail, door
(windmills). Metres in the object frame: z up, x across the width, y the
depth with the front (a castle's gate, a lectern's reader side, a windmill's
sails) at -y, centred on the z axis. Every part touches or overlaps its
neighbours, so each object is one body.
"""

from __future__ import annotations

import numpy as np

from t2a.generators.parametric.layout import circle_points
from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, count, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["castle", "column", "windmill"]

# Where a castle's towers stand, as (x, y) signs of its half sizes, in the order they
# are added: a keep at the back alone, the two front corners flanking the gate, ...
_TOWER_SPOTS = {
    1: [(0, 1)],
    2: [(-1, -1), (1, -1)],
    3: [(-1, -1), (1, -1), (0, 1)],
}
_CORNERS = [(-1, -1), (1, -1), (1, 1), (-1, 1)]
_MIDDLES = [(0, 1), (-1, 0), (1, 0)]


def _battlements(
    b: PartsBuilder, x0: float, x1: float, y0: float, y1: float, z: float, size: float, h: float
) -> None:
    """Merlons ``size`` long and ``h`` tall along the top (at height z) of a wall x0..x1, y0..y1,
    running along its longer side, one at each end."""
    along_x = x1 - x0 >= y1 - y0
    length = (x1 - x0) if along_x else (y1 - y0)
    n = max(2, int((length / size + 1) // 2))
    for c in np.linspace(size / 2, length - size / 2, n):
        if along_x:
            b.box("battlement", (x0 + c - size / 2, y0, z), (x0 + c + size / 2, y1, z + h))
        else:
            b.box("battlement", (x0, y0 + c - size / 2, z), (x1, y0 + c + size / 2, z + h))


def castle(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A castle: four curtain walls round a courtyard, towers, battlements and a front gate.

    Towers are the prompt's ("a castle with 2 towers", 1 to 7), else four at
    the corners; square, or round when asked ("with round towers"). They rise
    above the walls; battlements top both. The front wall (-y) has a gateway
    closed by a gate ("door" panel), left open "without a door".
    """
    towers = count(request, "towers", 4, 1, 7)
    spots = _TOWER_SPOTS.get(towers) or _CORNERS + _MIDDLES[: towers - 4]
    dims = resolve(request, rng, (1.1, 1.4), (1.0, 1.3), (0.8, 1.0))
    w, d, h = dims.width, dims.depth, dims.height
    tower = min(w, d) * uniform(rng, 0.24, 0.3)
    merlon = min(0.1, h * 0.1)
    wall_top = h * uniform(rng, 0.55, 0.65) - merlon  # the walls' top, under their merlons
    wall_t = min(w, d) * 0.08
    cx, cy = w / 2 - tower / 2, d / 2 - tower / 2  # the wall lines run through the towers
    gate_w, gate_h = min(cx * 0.5, tower * 1.2), wall_top * 0.7
    fy0, fy1 = -cy - wall_t / 2, -cy + wall_t / 2
    for x0, x1 in ((-cx, -gate_w / 2), (gate_w / 2, cx)):
        b.box("wall", (x0, fy0, 0.0), (x1, fy1, wall_top))
    b.box("wall", (-gate_w / 2, fy0, gate_h), (gate_w / 2, fy1, wall_top))
    b.box("wall", (-cx, cy - wall_t / 2, 0.0), (cx, cy + wall_t / 2, wall_top))
    for x in (-cx, cx):
        b.box("wall", (x - wall_t / 2, -cy, 0.0), (x + wall_t / 2, cy, wall_top))
    for x0, x1, y0, y1 in (
        (-cx, cx, fy0, fy1), (-cx, cx, cy - wall_t / 2, cy + wall_t / 2),
        (-cx - wall_t / 2, -cx + wall_t / 2, -cy, cy), (cx - wall_t / 2, cx + wall_t / 2, -cy, cy),
    ):  # fmt: skip
        _battlements(b, x0, x1, y0, y1, wall_top, wall_t * 1.2, merlon)
    if request.feature("doors", True):
        inset = wall_t * 0.3
        b.box("door", (-gate_w / 2, fy0 + inset, 0.0), (gate_w / 2, fy1 - inset, gate_h))
    top = h - merlon
    round_ = request.shape == "round"
    m = tower * 0.28
    for sx, sy in spots:
        x, y = sx * cx, sy * cy
        if round_:
            b.cylinder("tower", tower / 2, 0.0, top, xy=(x, y))
            for px, py in circle_points(tower / 2 - m / 2, 6) + np.array([x, y]):
                b.centered_box("battlement", (px, py, top + merlon / 2), (m, m, merlon))
        else:
            b.centered_box("tower", (x, y, top / 2), (tower, tower, top))
            for px in (-1, 1):
                for py in (-1, 1):
                    at = (x + px * (tower - m) / 2, y + py * (tower - m) / 2, top + merlon / 2)
                    b.centered_box("battlement", at, (m, m, merlon))
    return dims


def column(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A column, a pedestal (plinth) or a lectern (podium).

    A column is a round shaft (square when asked) on a square base under a
    flared capital; a pedestal a square shaft (round when asked) between a
    base and a top slab, at display height; a lectern a box body on a base
    with a reading top sloping down to the front (-y) and a ledge along it.
    """
    kind = request.variant or "column"
    if kind == "lectern":
        dims = resolve(request, rng, (0.5, 0.6), (0.4, 0.5), (1.1, 1.25))
    elif kind == "pedestal":
        dims = resolve(request, rng, (0.4, 0.5), (0.4, 0.5), (0.9, 1.1), round_=True)
    else:
        dims = resolve(request, rng, (0.4, 0.5), (0.4, 0.5), (1.8, 2.2), round_=True)
    w, d, h = dims.width, dims.depth, dims.height
    base_h = min(h * 0.08, 0.12)
    b.box("base", (-w / 2, -d / 2, 0.0), (w / 2, d / 2, base_h))
    if kind == "lectern":
        front, back, t = h * 0.84, h, 0.02  # the reading top's two edges, its thickness
        inner_w, inner_d = w * 0.8, d * 0.7

        def under(y: float) -> float:  # the top's underside above y, a little into it
            return front - t + (back - front) * (y + d / 2) / d + t / 2

        y0, y1 = -inner_d / 2, inner_d / 2
        b.prism("body", [(y0, base_h * 0.5), (y1, base_h * 0.5), (y1, under(y1)), (y0, under(y0))],
                -inner_w / 2, inner_w / 2, axis="x")  # fmt: skip
        b.prism("top", [(-d / 2, front - t), (d / 2, back - t), (d / 2, back), (-d / 2, front)],
                -w / 2, w / 2, axis="x")  # fmt: skip
        b.box("ledge", (-w / 2, -d / 2, front - 0.02), (w / 2, -d / 2 + 0.025, front + 0.03))
        return dims
    round_shaft = (request.shape == "round") if kind == "pedestal" else request.shape != "square"
    top_h = min(h * 0.06, 0.08) if kind == "pedestal" else min(h * 0.1, 0.18)
    shaft_top = h - top_h
    r = min(w, d) / 2 * (0.75 if kind == "pedestal" else 0.68)
    if round_shaft:
        b.frustum("shaft", r, r * (1.0 if kind == "pedestal" else 0.9), base_h * 0.5, shaft_top)
    else:
        b.box("shaft", (-r, -r, base_h * 0.5), (r, r, shaft_top))
    if kind == "pedestal":
        b.box("top", (-w / 2, -d / 2, shaft_top), (w / 2, d / 2, h))
        return dims
    flare_top = h - top_h * 0.4
    b.frustum("capital", r * 0.9, min(w, d) / 2 * 0.95, shaft_top - 0.01, flare_top)
    b.box("capital", (-w / 2, -d / 2, flare_top), (w / 2, d / 2, h))
    return dims


def windmill(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A windmill: a tapering octagonal tower, a pointed cap and sails turning on a hub
    in front of it (-y); four sails in an X unless the prompt says ("6 sails", 2 to 8).

    The sail span is the width; the sails' tips stay off the ground and under
    the cap's top. A door panel stands at the foot of the front, left off
    "without a door".
    """
    sails = count(request, "sails", 4, 2, 8)
    dims = resolve(request, rng, (1.2, 1.5), (0.7, 0.9), (1.8, 2.2))
    w, d, h = dims.width, dims.depth, dims.height
    body_h = h * uniform(rng, 0.64, 0.7)
    a0 = min(d / 2 * 0.8, w * 0.35)  # the body's half width (apothem) at its foot
    a1 = a0 * 0.65
    octagon = np.cos(np.pi / 8)
    b.loft("wall", circle_points(a0 / octagon, 8, np.pi / 8), 0.0,
           circle_points(a1 / octagon, 8, np.pi / 8), body_h)  # fmt: skip
    b.loft("roof", circle_points(a1 * 1.12 / octagon, 8, np.pi / 8), body_h - 0.01,
           circle_points(a1 * 0.15 / octagon, 8, np.pi / 8), h)  # fmt: skip
    hub_z = body_h * 0.88
    blade = min(w / 2, hub_z * 0.92, h - hub_z)  # from the hub to a tip
    blade_w, sail_t = blade * 0.3, min(0.03, d * 0.05)
    front = -d / 2
    phase = np.pi / 2 + (np.pi / sails if sails % 2 == 0 else 0.0)  # an X, or one sail up
    for k in range(sails):
        a = phase + k * 2 * np.pi / sails
        turn = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        corners = np.array([(0.0, -1), (blade, -1), (blade, 1), (0.0, 1)]) * (1.0, blade_w / 2)
        b.prism("sail", corners @ turn.T + np.array([0.0, hub_z]), front, front + sail_t, axis="y")
    b.rod("hub", (0.0, 0.0, hub_z), (0.0, front, hub_z), min(0.05, blade_w * 0.4))
    if request.feature("doors", True):
        door_w, door_h = a0 * 0.5, body_h * 0.3
        slant = (a0 - a1) * door_h / body_h  # the front leans back this much at the door's top
        b.box("door", (-door_w / 2, -a0 - 0.01, 0.0), (door_w / 2, -a0 + slant + 0.02, door_h))
    return dims
