"""Chairs, stools and benches.

Parts: seat, leg, backrest, armrest, stretcher. Sizes follow common furniture
(seat height about 0.45 m, chair about 0.9 m tall, bar stool about 0.75 m).
"""

from __future__ import annotations

import numpy as np

from t2a.generators.parametric.layout import circle_points, rectangle_points
from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["bench", "chair", "stool"]


def _backrest(
    b: PartsBuilder,
    rng: np.random.Generator,
    width: float,
    back_y: float,
    seat_top: float,
    top: float,
    post: float,
) -> None:
    """Two back posts and a panel between them, at the back edge (``back_y``)."""
    thick = uniform(rng, 0.02, 0.03)
    for x in (-width / 2 + post / 2, width / 2 - post / 2):
        b.centered_box(
            "backrest", (x, back_y - post / 2, (seat_top + top) / 2), (post, post, top - seat_top)
        )
    gap = uniform(rng, 0.05, 0.12)
    b.box("backrest", (-width / 2, back_y - thick, seat_top + gap), (width / 2, back_y, top))


def _arm_rise(rng: np.random.Generator, height: float, back: bool) -> float:
    """How far armrests rise above the seat; without a back they end at the top (``height``)."""
    rise = uniform(rng, 0.20, 0.25)
    return rise if back else min(rise, 0.4 * height)


def _armrests(
    b: PartsBuilder,
    rng: np.random.Generator,
    width: float,
    depth: float,
    seat_top: float,
    post: float,
    rear_posts: bool,
    height: float,
) -> None:
    """An armrest board on each side (its top at ``height``), on a front post (and a rear one
    without a back)."""
    board_w = uniform(rng, 0.05, 0.07)
    thick = 0.03
    for sign in (-1.0, 1.0):
        x = sign * (width / 2 - board_w / 2)
        b.box(
            "armrest",
            (x - board_w / 2, -depth / 2, height - thick),
            (x + board_w / 2, depth / 2, height),
        )
        ys = [-depth / 2 + post / 2] + ([depth / 2 - post / 2] if rear_posts else [])
        for y in ys:
            b.centered_box(
                "armrest",
                (sign * (width / 2 - post / 2), y, (seat_top + height - thick) / 2),
                (post, post, height - thick - seat_top),
            )


def _square_legs(b: PartsBuilder, points: np.ndarray, size: float, top: float) -> None:
    for x, y in points:
        b.centered_box("leg", (x, y, top / 2), (size, size, top))


def _h_stretchers(b: PartsBuilder, half_w: float, half_d: float, size: float, z: float) -> None:
    """Side rails joining front and back legs, and a middle rail across (an H)."""
    rail = size * 0.6
    for x in (-half_w, half_w):
        b.box(
            "stretcher", (x - rail / 2, -half_d, z - rail / 2), (x + rail / 2, half_d, z + rail / 2)
        )
    b.box("stretcher", (-half_w, -rail / 2, z - rail / 2), (half_w, rail / 2, z + rail / 2))


def chair(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A chair: seat on legs, with a backrest unless refused, armrests if asked."""
    arms = bool(request.feature("armrests", False))
    back = bool(request.feature("back", True))
    round_seat = request.shape == "round"
    dims = resolve(
        request,
        rng,
        width=(0.56, 0.64) if arms else (0.42, 0.50),
        depth=(0.44, 0.52),
        height=((1.0, 1.12) if back else (0.72, 0.8))
        if request.variant == "bar"
        else ((0.84, 0.95) if back else (0.44, 0.48)),
        round_=round_seat,
    )
    w, d, h = dims.width, dims.depth, dims.height
    bar = request.variant == "bar"
    rise = _arm_rise(rng, h, back) if arms else 0.0
    seat_top = h * uniform(rng, 0.48, 0.53) if back else h - rise
    if bar and back:
        seat_top = h * uniform(rng, 0.66, 0.7)
    if request.has("low") and back and "height" not in dims.stated:
        seat_top = min(seat_top, 0.38)
    if arms and back:
        rise = min(rise, h - seat_top)
    seat_t = uniform(rng, 0.03, 0.045)
    leg = uniform(rng, 0.035, 0.045)
    n_legs = request.counts.get("legs", 4)
    if round_seat:
        b.cylinder("seat", w / 2, seat_top - seat_t, seat_top)
        points = circle_points(w / 2 - leg, n_legs, np.pi / 4 if n_legs == 4 else -np.pi / 2)
    else:
        b.box("seat", (-w / 2, -d / 2, seat_top - seat_t), (w / 2, d / 2, seat_top))
        points = rectangle_points(w / 2 - leg / 2, d / 2 - leg / 2, n_legs)
    _square_legs(b, points, leg, seat_top - seat_t)
    if back:
        _backrest(b, rng, w * (0.8 if round_seat else 1.0), d / 2, seat_top, h, leg)
    if arms:
        _armrests(b, rng, w, d, seat_top, leg, not back, seat_top + rise)
    want = request.feature("stretchers")
    if want is None:
        want = bar or rng.random() < 0.5
    if want and n_legs >= 3:
        z = seat_top * (0.35 if bar else uniform(rng, 0.28, 0.42))
        if n_legs == 4 and not round_seat:
            _h_stretchers(b, w / 2 - leg / 2, d / 2 - leg / 2, leg, z)
        else:  # a rail between each leg and the next around the seat
            order = points[np.argsort(np.arctan2(points[:, 1], points[:, 0]))]
            for k in range(len(order)):
                p, q = order[k], order[(k + 1) % len(order)]
                b.rod("stretcher", (p[0], p[1], z), (q[0], q[1], z), leg * 0.3)
    return dims


def stool(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A stool: round (or square) seat on three or four splayed legs, rails between them."""
    variant = request.variant
    heights = {"bar": (0.70, 0.78), "step": (0.24, 0.32)}.get(variant or "", (0.44, 0.50))
    square = request.shape in ("square", "rectangular") or (
        request.shape is None and rng.random() < 0.25
    )
    dims = resolve(
        request,
        rng,
        width=(0.36, 0.44) if variant == "step" else (0.30, 0.38),
        depth=(0.30, 0.38),
        height=heights,
        round_=not square,
    )
    w, d, h = dims.width, dims.depth, dims.height
    back = bool(request.feature("back", False))
    seat_top = h * uniform(rng, 0.55, 0.6) if back else h
    seat_t = uniform(rng, 0.035, 0.05)
    under = seat_top - seat_t
    n_legs = request.counts.get("legs", 4 if square else int(rng.choice([3, 4])))
    radius = uniform(rng, 0.016, 0.022)
    if square:
        b.box("seat", (-w / 2, -d / 2, under), (w / 2, d / 2, seat_top))
        tops = rectangle_points(w / 2 - 2 * radius, d / 2 - 2 * radius, n_legs)
        splay = 1.0 + uniform(rng, 0.0, 0.12) * min(1.0, h / 0.45)
    else:
        b.cylinder("seat", w / 2, under, seat_top)
        tops = circle_points(w / 2 * 0.72, n_legs, np.pi / 4 if n_legs == 4 else -np.pi / 2)
        splay = uniform(rng, 1.15, 1.35) * (1.0 if h > 0.35 else 0.9)
    tops = tops[np.argsort(np.arctan2(tops[:, 1], tops[:, 0]))]  # around the seat, for the rails
    bottoms = tops * splay
    for (tx, ty), (bx, by) in zip(tops, bottoms):
        # lift the foot so the tilted end disc just touches the floor
        run = float(np.hypot(tx - bx, ty - by))
        lift = radius * run / float(np.hypot(run, under))
        b.rod("leg", (bx, by, lift), (tx, ty, under), radius)
    want = request.feature("stretchers")
    rails = want if want is not None else variant == "bar" or (h > 0.4 and rng.random() < 0.6)
    if rails and n_legs >= 3:
        z = under * (uniform(rng, 0.3, 0.38) if variant != "bar" else uniform(rng, 0.28, 0.34))
        at = bottoms + (tops - bottoms) * (z / under)
        for k in range(n_legs):
            p, q = at[k], at[(k + 1) % n_legs]
            b.rod("stretcher", (p[0], p[1], z), (q[0], q[1], z), radius * 0.7)
    if back:
        _backrest(b, rng, w * 0.8, d / 2 if square else w * 0.4, seat_top, h, 0.03)
    return dims


def bench(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A bench: long seat on legs or slab ends, with a backrest and armrests if asked."""
    back = bool(request.feature("back", False))
    arms = bool(request.feature("armrests", False))
    dims = resolve(
        request,
        rng,
        width=(1.1, 1.5),
        depth=(0.5, 0.6) if back else (0.35, 0.45),
        height=(0.80, 0.90) if back else (0.43, 0.47),
        primary="width" if not back else "height",
    )
    w, d, h = dims.width, dims.depth, dims.height
    rise = _arm_rise(rng, h, back) if arms else 0.0
    seat_top = h * uniform(rng, 0.5, 0.55) if back else h - rise
    rise = min(rise, h - seat_top)
    seat_t = uniform(rng, 0.035, 0.05)
    under = seat_top - seat_t
    b.box("seat", (-w / 2, -d / 2, under), (w / 2, d / 2, seat_top))
    n_legs = request.counts.get("legs")
    want = request.feature("stretchers")
    slabs = n_legs is None and rng.random() < 0.4
    post = uniform(rng, 0.045, 0.06)
    inset = uniform(rng, 0.04, 0.12)
    if slabs:
        t = uniform(rng, 0.035, 0.05)
        for x in (-w / 2 + inset, w / 2 - inset - t):
            b.box("leg", (x, -d / 2 + 0.03, 0.0), (x + t, d / 2 - 0.03, under))
        z = uniform(rng, 0.12, 0.2)
        if want is not False:  # the rail that holds the two slab ends together
            b.box("stretcher", (-w / 2 + inset, -0.03, z - 0.03), (w / 2 - inset, 0.03, z + 0.03))
    else:
        points = rectangle_points(w / 2 - inset, d / 2 - post / 2 - 0.01, n_legs or 4)
        _square_legs(b, points, post, under)
        if want or (want is None and rng.random() < 0.5):
            z = uniform(rng, 0.12, 0.2)
            for y in (-(d / 2 - post / 2 - 0.01), d / 2 - post / 2 - 0.01):
                b.box(
                    "stretcher",
                    (-w / 2 + inset, y - post * 0.3, z - post * 0.3),
                    (w / 2 - inset, y + post * 0.3, z + post * 0.3),
                )
    if back:
        _backrest(b, rng, w, d / 2, seat_top, h, post)
    if arms:
        _armrests(b, rng, w, d, seat_top, post, not back, seat_top + rise)
    return dims
