"""Toy vehicles, boats, rockets and snowmen.

Parts: body, cabin, wheel (cars); chassis, cab, cargo, side, wheel (trucks);
body, roof, window, wheel (buses, vans); chassis, boiler, cab, roof, funnel,
wheel (train engines); hull, deck, cabin, funnel, mast, sail, side, seat
(boats); nozzle, body, nose, fin, window (rockets); base, body, head, hat,
nose, arm (snowmen).

Vehicles and boats are toy size (a car about 0.6 m long) unless the prompt
states a size, which may be a real one (a bus 12 m long, `sizing.LIMITS`).
Metres in the object frame: z up, a vehicle's or boat's length along x with
its front (bonnet, bow) at +x, y across it (its side faces the front, -y),
centred on the z axis. Every part touches or overlaps its neighbours, so each
object is one body; wheels stand on z = 0.
"""

from __future__ import annotations

import numpy as np

from t2a.generators.parametric.parts import PartsBuilder
from t2a.generators.parametric.sizing import Dims, count, resolve, uniform
from t2a.generators.prompt import ObjectRequest

__all__ = ["boat", "rocket", "snowman", "vehicle"]

# variant -> (length, width, height) ranges in metres and the wheels it has
_VEHICLES = {
    "car": (((0.5, 0.7), (0.26, 0.32), (0.22, 0.28)), 4),
    "truck": (((0.7, 0.9), (0.3, 0.36), (0.32, 0.4)), 6),
    "bus": (((0.85, 1.05), (0.3, 0.36), (0.36, 0.44)), 4),
    "train": (((0.75, 0.95), (0.28, 0.34), (0.4, 0.48)), 6),
}


def _wheels(b: PartsBuilder, n: int, length: float, width: float, r: float, t: float) -> None:
    """``n`` wheels of radius r and tread t standing on z = 0: pairs on both sides
    (y = +-width/2) spread along the length, and for an odd n one more at the front middle."""
    pairs = n // 2
    margin = r * 1.25
    front = length / 2 - margin - (2.4 * r if n % 2 else 0.0)
    xs = np.linspace(-length / 2 + margin, front, pairs) if pairs > 1 else [-length / 4]
    for x in xs:
        for y0 in (-width / 2, width / 2 - t):
            b.rod("wheel", (x, y0, r), (x, y0 + t, r), r)
    if n % 2:
        x = length / 2 - margin
        b.rod("wheel", (x, -t / 2, r), (x, t / 2, r), r)


def vehicle(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A toy car (a body and a sloped cabin), truck (a cab and an open cargo bed),
    bus or van (a long body with window bands) or train engine (a boiler, a cab and a
    funnel) on wheels; wheels are the prompt's ("a truck with 8 wheels", 3 to 12)."""
    kind = request.variant or "car"
    ranges, default_wheels = _VEHICLES[kind]
    n = count(request, "wheels", default_wheels, 3, 12)
    dims = resolve(request, rng, *ranges, primary="width", across=True)
    L, D, H = dims.width, dims.depth, dims.height
    per_side = max(1, n // 2) + n % 2
    r = min(H * 0.22, L / per_side / 2.8)
    t = min(D * 0.18, r * 0.8)
    _wheels(b, n, L, D, r, t)
    low = r * 0.9  # the underside, below the wheels' tops
    half = D / 2 - t * 0.6  # the body's half width: the wheels stand out of its sides
    if kind == "car":
        belt = low + (H - low) * 0.45
        b.box("body", (-L / 2, -half, low), (L / 2, half, belt))
        inner = half - t * 0.3
        cabin = [(-L * 0.32, belt - 0.005), (L * 0.2, belt - 0.005), (L * 0.06, H), (-L * 0.24, H)]
        b.prism("cabin", cabin, -inner, inner, axis="y")
    elif kind == "truck":
        deck = low + (H - low) * 0.22
        b.box("chassis", (-L / 2, -half, low), (L / 2, half, deck))
        cab_x = L / 2 - L * 0.28
        b.box("cab", (cab_x, -half, deck - 0.005), (L / 2, half, H))
        bed_t, side_t, side_h = min(0.02, H * 0.05), min(0.02, D * 0.06), (H - deck) * 0.35
        b.box("cargo", (-L / 2, -half, deck - 0.005), (cab_x - 0.01, half, deck + bed_t))
        for y0 in (-half, half - side_t):
            b.box("side", (-L / 2, y0, deck + bed_t), (cab_x - 0.01, y0 + side_t, deck + side_h))
        b.box("side", (-L / 2, -half, deck + bed_t), (-L / 2 + side_t, half, deck + side_h))
    elif kind == "bus":
        eave = H - min(0.03, H * 0.08)
        b.box("body", (-L / 2, -half, low), (L / 2, half, eave))
        b.box("roof", (-L / 2 + 0.01, -half + 0.01, eave - 0.005), (L / 2 - 0.01, half - 0.01, H))
        z0, z1 = low + (eave - low) * 0.5, low + (eave - low) * 0.88
        for y0 in (-half - 0.004, half - 0.004):
            b.box("window", (-L / 2 + L * 0.06, y0, z0), (L / 2 - L * 0.04, y0 + 0.008, z1))
    else:  # a train engine
        deck = low + (H - low) * 0.15
        b.box("chassis", (-L / 2, -half, low), (L / 2, half, deck))
        boiler_r = min(half * 0.85, (H - deck) * 0.3)
        z = deck + boiler_r * 0.95
        b.rod("boiler", (-L * 0.2, 0.0, z), (L / 2 * 0.96, 0.0, z), boiler_r)
        eave = H - min(0.03, H * 0.07)
        b.box("cab", (-L / 2, -half, deck - 0.005), (-L * 0.15, half, eave))
        b.box("roof", (-L / 2, -half, eave - 0.005), (-L * 0.12, half, H))
        b.cylinder("funnel", boiler_r * 0.35, z, H * 0.92, xy=(L * 0.32, 0.0))
    return dims


def _outline(length: float, beam: float, bow: float, x_shift: float = 0.0) -> np.ndarray:
    """A boat's plan: a square stern at -x, straight sides, a pointed bow at +x (x, y)."""
    x0, x1 = -length / 2 + x_shift, length / 2 + x_shift
    return np.array(
        [(x0, -beam / 2), (x1 - bow, -beam / 2), (x1, 0.0), (x1 - bow, beam / 2), (x0, beam / 2)]
    )


def boat(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A boat: a hull narrowing to its keel with a pointed bow, and what it carries.

    A boat or ship has a deck with a cabin and a funnel; a sailboat masts with
    triangular sails ("2 sails" sets the masts, and asks for a sailboat); a
    rowboat, canoe or dinghy is open, its sides round a floor, with seats.
    """
    sails = request.counts.get("sails")
    kind = "sail" if sails else (request.variant or "ship")
    heights = {"sail": (0.8, 1.0), "row": (0.14, 0.18), "ship": (0.36, 0.44)}[kind]
    dims = resolve(request, rng, (0.7, 0.9), (0.26, 0.34), heights, primary="width", across=True)
    L, B, H = dims.width, dims.depth, dims.height
    hull_h = H if kind == "row" else min(H * 0.45, L * uniform(rng, 0.16, 0.2))
    bow = L * uniform(rng, 0.25, 0.32)
    top = _outline(L, B, bow)
    keel = _outline(L * 0.8, B * 0.5, bow * 0.9, x_shift=-L * 0.04)
    if kind == "row":  # an open boat: a hull half way up, sides along its outline above
        mid = hull_h * 0.45
        b.loft("hull", keel, 0.0, top, mid)
        side = min(0.02, B * 0.08)
        for k in range(len(top)):
            p, q = top[k], top[(k + 1) % len(top)]
            edge = (q - p) / np.linalg.norm(q - p)
            inward = np.array([-edge[1], edge[0]])  # the outline runs anticlockwise
            b.loft("side", [p, q, q + inward * side, p + inward * side], mid - 0.005,
                   [p, q, q + inward * side, p + inward * side], hull_h)  # fmt: skip
        for x in (-L * 0.25, L * 0.05):
            b.box("seat", (x, -B / 2 + side / 2, hull_h * 0.7), (x + L * 0.08, B / 2 - side / 2,
                  hull_h * 0.8))  # fmt: skip
        return dims
    deck_t = min(0.02, hull_h * 0.15)
    b.loft("hull", keel, 0.0, top, hull_h - deck_t)
    b.prism("deck", top, hull_h - deck_t - 0.002, hull_h, axis="z")
    if kind == "ship":
        cab_h = (H - hull_h) * 0.55
        b.box("cabin", (-L * 0.3, -B * 0.3, hull_h - 0.005), (L * 0.05, B * 0.3, hull_h + cab_h))
        b.cylinder("funnel", B * 0.12, hull_h + cab_h - 0.01, H, xy=(-L * 0.12, 0.0))
        return dims
    masts = count(request, "sails", 1, 1, 3)
    mast_r = min(0.012, L * 0.015)
    xs = np.linspace(-L * 0.2, L * 0.2, masts) if masts > 1 else [L * 0.05]
    reach = L * (0.4 if masts == 1 else 0.3 / (masts - 1) * 1.6)
    for x in xs:
        b.cylinder("mast", mast_r, hull_h - 0.005, H, xy=(x, 0.0))
        foot = hull_h + (H - hull_h) * 0.08
        sail = [(x, foot), (x, H * 0.97), (x - min(reach, x + L / 2 - 0.02), foot)]
        b.prism("sail", sail, -0.004, 0.004, axis="y")
    return dims


def rocket(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A rocket standing on its fins: a round body with a nose cone, a nozzle under it,
    a round window at the front (-y); fins are the prompt's ("3 fins", 2 to 8), else 4.

    The width is the fins' span; the body is a little under half of it.
    """
    fins = count(request, "fins", 4, 2, 8)
    dims = resolve(request, rng, (0.3, 0.4), (0.3, 0.4), (1.0, 1.3), round_=True)
    span, h = dims.width / 2, dims.height
    r = span * uniform(rng, 0.4, 0.46)
    nose_h, nozzle_h = h * uniform(rng, 0.2, 0.25), min(h * 0.05, r)
    b.frustum("nozzle", r * 0.55, r * 0.75, 0.0, nozzle_h)
    b.cylinder("body", r, nozzle_h * 0.9, h - nose_h)
    b.frustum("nose", r, 0.0, h - nose_h - 0.001, h)
    fin_h, fin_t = h * uniform(rng, 0.25, 0.3), min(0.02, r * 0.15)
    # a fin in plan, pointing along +x: its root inside the body, its outer edge at u
    plate = [(r * 0.6, -fin_t / 2), (1.0, -fin_t / 2), (1.0, fin_t / 2), (r * 0.6, fin_t / 2)]
    for k in range(fins):
        a = -np.pi / 2 + k * 2 * np.pi / fins  # the first points to the front
        turn = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        foot, tip = np.array(plate), np.array(plate)
        foot[1:3, 0], tip[1:3, 0] = span, r * 1.05  # the fin tapers to the top
        b.loft("fin", foot @ turn.T, 0.0, tip @ turn.T, fin_h)
    z = h - nose_h - (h - nose_h - fin_h) * 0.35
    b.rod("window", (0.0, -r * 0.8, z), (0.0, -r - min(0.01, r * 0.1), z), r * 0.32)
    return dims


def _ball(b: PartsBuilder, part: str, radius: float, z: float, flat: float = 0.0) -> None:
    """A sphere of ``radius`` centred at height z; ``flat`` cuts it flat that far up from
    its bottom (a snowman's base sits on the ground)."""
    start = np.arccos(1.0 - flat / radius) if flat > 0 else 0.0
    theta = np.linspace(start, np.pi, 13)
    arc = np.column_stack([radius * np.sin(theta), z - radius * np.cos(theta)])
    arc[-1, 0] = 0.0
    b.revolve(part, np.vstack([[(0.0, arc[0, 1])], arc]) if flat > 0 else arc)


def snowman(request: ObjectRequest, rng: np.random.Generator, b: PartsBuilder) -> Dims:
    """A snowman: snowballs stacked, each sunk into the one below, a hat, a carrot nose
    (to the front, -y) and stick arms; balls are the prompt's tiers ("a 2-tier
    snowman", 2 to 4), else 3. The width is the bottom ball's."""
    balls = count(request, "tiers", 3, 2, 4)
    dims = resolve(request, rng, (0.6, 0.75), (0.6, 0.75), (1.3, 1.6), round_=True)
    ratios = [1.0, 0.72, 0.52, 0.4][:balls]
    flat, sink = 0.15, 0.22  # in units of the ball's radius
    centres, z = [], 1.0 - flat
    for i, k in enumerate(ratios):
        if i:
            z += ratios[i - 1] + k * (1.0 - 2 * sink)
        centres.append(z)
    head = ratios[-1]
    top = centres[-1] + head * (0.75 + 0.9)  # the hat's crown, above the head's centre
    big = dims.height / top  # the bottom ball's radius
    names = ["base", *["body"] * (balls - 2), "head"]
    for i, (k, c) in enumerate(zip(ratios, centres)):
        _ball(b, names[i], k * big, c * big, flat * big if i == 0 else 0.0)
    rh, zh = head * big, centres[-1] * big
    b.cylinder("hat", rh * 1.1, zh + rh * 0.75, zh + rh * 0.85)
    b.cylinder("hat", rh * 0.72, zh + rh * 0.8, zh + rh * 1.65)
    b.rod("nose", (0.0, -rh * 0.6, zh), (0.0, -rh * 1.45, zh), rh * 0.12)
    mid, zm = ratios[-2] * big, centres[-2] * big
    for sign in (-1, 1):
        b.rod("arm", (sign * mid * 0.6, 0.0, zm), (sign * big * 0.98, 0.0, zm + mid * 0.55),
              big * 0.035)  # fmt: skip
    return dims
