"""Finding an object's parts on labeled faces from geometry alone.

Each *finder* is a rule over `t2a.reason.heuristic.descriptors.Descriptors` (never over
part names) that returns the labeled regions of one kind of part, with a
sentence saying why. `Locator` runs them on one object, finding the parts
others depend on (the seat before the backrest) once.

Thresholds are in cubes (``pitch``) or fractions of the object's height, so
the rules hold at any resolution of about five cubes across or more.

The finders of seating (seat, backrest, armrest) are in
`t2a.reason.heuristic.seating`, those of built things (treads, rungs, roofs,
fronts...) in `t2a.reason.heuristic.locate_more`; what a finder returns (`Located`, `tiers`) is
in `t2a.reason.heuristic.found`. `Locator` dispatches to the `FINDERS` table
and the finders call back into it for the parts they depend on.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from t2a.reason.heuristic import locate_more, seating
from t2a.reason.heuristic.descriptors import Descriptors
from t2a.reason.heuristic.found import Located, tiers
from t2a.reason.heuristic.found import found as _found

__all__ = ["FINDERS", "Located", "Locator", "tiers"]


class Locator:
    """Runs finders on one object's descriptors, remembering what it found."""

    def __init__(self, d: Descriptors) -> None:
        self.d = d
        self._cache: dict[str, Located] = {}

    def find(self, finder: str) -> Located:
        """The regions the finder named ``finder`` returns (see `FINDERS`)."""
        if finder not in self._cache:
            self._cache[finder] = FINDERS[finder](self)
        return self._cache[finder]

    # --- shared building blocks ------------------------------------------------
    def broad_up(self) -> np.ndarray:
        """Labeled upward regions at least two cubes wide (strips and rings excluded)."""
        d = self.d
        up = d.up & d.labeled
        broad = up & (d.width >= 2)
        return broad if broad.any() else up

    def support_height(self) -> float:
        """Height of the surface the legs hold up: the seat or top, else half the height."""
        for name in ("seat", "top"):
            got = self._cache.get(name)
            if got:
                return float(max(self.d.z_mid[i] for i in got.regions))
        return 0.5 * self.d.height

    def coplanar(self, best: int, pool: np.ndarray, share: float = 0.25) -> np.ndarray:
        """Regions of ``pool`` on ``best``'s plane and at least ``share`` of its area."""
        d = self.d
        same = (
            pool
            & (d.direction == d.direction[best])
            & (np.abs(d.z_mid - d.z_mid[best]) < 0.5 * d.pitch)
            & (d.area >= share * d.area[best])
        )
        if d.vertical[best]:
            ax = int(d.direction[best]) // 2
            same &= np.abs(d.centroid[:, ax] - d.centroid[best, ax]) < 0.5 * d.pitch
        same[best] = True
        return np.flatnonzero(same)

    def shade_layers(self) -> tuple[int, int, float] | None:
        """Layers (lowest, highest) of a wide part on top of a thin one, and its radius."""
        d = self.d
        r = d.layer_radius
        filled = r > 0
        upper = filled & (d.layer_z >= 0.4 * d.height)
        if not upper.any():
            return None
        r_top = float(r[upper].max())
        middle = filled & (d.layer_z >= 0.15 * d.height) & (d.layer_z <= 0.6 * d.height)
        r_thin = float(r[middle].min()) if middle.any() else 0.0
        if r_top < r_thin + d.pitch:
            return None
        k = int(np.flatnonzero(upper & (r == r_top))[0])
        wide = r >= max(0.5 * r_top, r_thin + 0.5 * d.pitch)
        lo = hi = k
        while lo > 0 and wide[lo - 1]:
            lo -= 1
        while hi < len(r) - 1 and wide[hi + 1]:
            hi += 1
        return lo, hi, r_top


# --- finders ---------------------------------------------------------------------


def _top(loc: Locator) -> Located:
    d = loc.d
    pool = loc.broad_up()
    if not pool.any():
        return Located((), "there is no upward surface")
    z_top = float(d.z_mid[pool].max())
    # Every piece on the top's plane however small (a top the labelling split), and
    # the broad pieces a step of one cube lower with nothing above them.
    plane = d.up & d.labeled & (np.abs(d.z_mid - z_top) < 0.5 * d.pitch)
    steps = pool & (d.exposed >= 0.5) & (d.z_mid >= z_top - 1.25 * d.pitch)
    idx = np.flatnonzero(plane | steps)
    pieces = len(idx)
    return _found(
        d,
        idx,
        f"the highest broad upward surface, at {z_top:.2f} m, "
        f"{d.area[idx].sum():.2f} m² ({100 * d.area[idx].sum() / d.footprint:.0f}% "
        "of the footprint)"
        + (f", in {pieces} pieces on its plane or a cube's step below it" if pieces > 1 else ""),
    )


def _legs(loc: Locator) -> Located:
    d = loc.d
    for name in ("seat", "top"):
        loc.find(name)
    s = loc.support_height()
    below = d.labeled & (d.z_max <= s + 0.25 * d.pitch)
    thin = below & d.vertical & (d.width <= 2) & (d.z_max - d.z_min >= 2 * d.pitch)
    feet = below & d.up & (d.z_mid <= s - 1.5 * d.pitch)
    return _found(
        d,
        np.flatnonzero(thin | feet),
        f"the thin supports and everything else under the surface at {s:.2f} m",
    )


def _apron(loc: Locator) -> Located:
    d = loc.d
    top = loc.find("top")
    if not top:
        return Located((), "there is no top to find an apron under")
    s = float(d.z_mid[np.array(top.regions)].min())
    tall = d.z_max - d.z_min
    length = d.area / np.maximum(tall, d.pitch)
    pool = (
        d.vertical
        & d.labeled
        & (d.z_max <= s - 0.5 * d.pitch)  # under the top, not the top's own edge
        & (d.z_min >= s - max(4 * d.pitch, 0.3 * d.height))
        & (length >= 3 * d.pitch)
    )
    if not pool.any():
        return Located(
            (),
            f"no face runs along under the top at {s:.2f} m on its own: at this pitch the "
            "apron's faces are merged with the legs' (or it has none)",
        )
    return _found(
        d,
        np.flatnonzero(pool),
        f"the long vertical faces in a band just under the top at {s:.2f} m",
    )


def _boards(loc: Locator) -> Located:
    d = loc.d
    # Broad boards however small, and narrow floors with a board above them (a
    # compartment one cube wide); not the narrow open ledges (tops of sides, a plinth).
    pool = loc.broad_up() | (d.up & d.labeled & (d.exposed < 0.5))
    if not pool.any():
        return Located((), "there is no upward surface")
    idx = np.flatnonzero(pool)
    levels = tiers(d, tuple(int(i) for i in idx))
    heights = ", ".join(f"{d.z_mid[g[0]]:.2f}" for g in levels)
    split = max(len(g) for g in levels)
    return _found(
        d,
        idx,
        f"upward boards at {len(levels)} height{'s' * (len(levels) > 1)}: {heights} m"
        + (f", up to {split} side by side between dividers" if split > 1 else ""),
    )


def _sides(loc: Locator) -> Located:
    d = loc.d
    wide_axis = int(np.argmax(d.size[:2]))
    pool = (
        d.vertical
        & d.labeled
        & (d.direction // 2 == wide_axis)
        & (d.outward >= 0.5)
        & (d.exposed >= 0.5)
        & (d.width >= 2)
    )
    return _found(d, np.flatnonzero(pool), "the outer faces at both ends of the widest axis")


def _back_panel(loc: Locator) -> Located:
    d = loc.d
    sheet = (
        d.vertical
        & d.labeled
        & (d.outward >= 0.5)
        & (d.exposed >= 0.5)
        & (d.width >= 2)
        & (d.fill >= 0.8)
        & (d.z_max - d.z_min >= 0.5 * d.height)
    )
    # A back is a closed sheet on one side of the object whose opposite side is open
    # (the front); sides closed on both ends of an axis are the sides.
    closed = np.array([d.area[sheet & (d.direction == k)].sum() for k in range(4)])
    backs = [k for k in range(4) if closed[k] > 0 and closed[k ^ 1] < 0.5 * closed[k]]
    if not backs:
        why = (
            "it is closed on every side, so no open front tells the back from the front"
            if (closed > 0).all()
            else "no closed face covering half the height stands opposite an open side: "
            "the object is open at the back"
        )
        return Located((), why)
    back = max(backs, key=lambda k: closed[k])
    axis = back // 2
    outer = np.flatnonzero(sheet & (d.direction == back))
    plane = float(np.average(d.centroid[outer, axis], weights=d.area[outer]))
    # Its inner faces: facing the other way, a board's thickness in front of it.
    reach = min(2.5 * d.pitch, 0.5 * float(d.size[axis]))
    inner = (
        d.vertical
        & d.labeled
        & (d.direction == (back ^ 1))
        & (np.abs(d.centroid[:, axis] - plane) <= reach)
    )
    return _found(
        d,
        np.concatenate([outer, np.flatnonzero(inner)]),
        "the closed sheet covering the side opposite the open front, "
        f"{d.area[outer].sum():.2f} m², and its faces inside the tiers",
    )


def _inner_walls(loc: Locator) -> Located:
    d = loc.d
    pool = (
        d.vertical
        & (d.outward <= -0.3)
        & (d.exposed < 0.5)
        & (d.radial >= 0.25 * float(d.layer_radius.max()))
    )
    reach = np.flatnonzero(pool & d.labeled)
    away = np.flatnonzero(pool & ~d.labeled)
    if len(reach) == 0 and len(away) == 0:
        return Located((), "no vertical face looks into the object from inside its walls")
    if len(reach) == 0:
        return Located(
            (),
            f"the inner walls ({len(away)} region{'s' * (len(away) > 1)}, "
            f"{d.area[away].sum():.2f} m²) face into the object where the robot cannot "
            "reach them: label_faces left them without a label, so no panel can go there",
            tuple(int(i) for i in away),
        )
    got = _found(d, reach, "the vertical faces that face the middle from inside the walls")
    return Located(got.regions, got.reason, tuple(int(i) for i in away))


def _lip(d: Descriptors) -> np.ndarray:
    """Outward vertical regions confined to the top layer of cubes (a rim's outer edge)."""
    top = int(np.flatnonzero(d.layer_radius > 0).max())
    bottom = int(np.flatnonzero(d.layer_radius > 0).min())
    if top - bottom < 2:
        return np.zeros(d.count, dtype=bool)
    return d.vertical & d.labeled & (d.layers[:, 0] == top) & (d.outward >= 0.3)


def _outer_walls(loc: Locator) -> Located:
    d = loc.d
    # Facing away from the middle; or, on a concave outline (an L), facing the open
    # notch: nothing of the object ahead and as tall as a wall (not a leg).
    notch = (d.exposed >= 0.9) & (d.z_max - d.z_min >= 0.5 * d.height)
    pool = d.vertical & d.labeled & (d.exposed >= 0.5) & ((d.outward >= 0.3) | notch)
    body = pool & ~_lip(d)
    return _found(
        d,
        np.flatnonzero(body if body.any() else pool),
        "the vertical faces that face the outside (away from the middle, or into an open "
        "notch of the outline), below the top edge",
    )


def _inner_bottom(loc: Locator) -> Located:
    d = loc.d
    pool = d.up & d.labeled & (d.enclosed >= 0.5) & (d.band <= 0.5)
    if not pool.any():
        return Located((), "there is no upward floor walled in on all sides")
    low = float(d.z_mid[pool].min())
    level = pool & (d.z_mid <= low + 0.5 * d.pitch)
    return _found(d, np.flatnonzero(level), f"the lowest floor walled in on all sides, {low:.2f} m")


def _rim(loc: Locator) -> Located:
    d = loc.d
    narrow = (d.width <= 2) | (d.fill <= 0.5)
    pool = d.up & d.labeled & narrow & (d.z_mid >= d.height - 1.5 * d.pitch)
    return _found(
        d,
        np.flatnonzero(pool | _lip(d)),
        "the narrow upward edges and rings at the top, and their outer lip",
    )


def _lid(loc: Locator) -> Located:
    d = loc.d
    pool = (
        d.up
        & d.labeled
        & (d.width >= 2)
        & (d.fill > 0.5)
        & (d.enclosed < 0.5)
        & (d.z_mid >= d.height - 0.5 * d.pitch)
    )
    if not pool.any():
        return Located((), "the top is open: no broad closed surface at the top")
    return _found(d, np.flatnonzero(pool), "the broad closed surface at the very top")


def _shade(loc: Locator) -> Located:
    d = loc.d
    layers = loc.shade_layers()
    if layers is None:
        return Located((), "nothing wide sits on top of a thin stem")
    lo, hi, r_top = layers
    inside = (d.layers[:, 0] >= lo) & (d.layers[:, 0] <= hi)
    # Vertical faces that face out, and the upward steps of a stepped (conical) shade.
    facing = (d.vertical & (d.outward >= 0.3)) | d.up
    pool = d.labeled & inside & facing & (d.radial >= 0.5 * r_top)
    z0, z1 = d.layer_z[lo] - 0.5 * d.pitch, d.layer_z[hi] + 0.5 * d.pitch
    return _found(
        d,
        np.flatnonzero(pool),
        f"the outer and upward faces of the wide part on top (from {z0:.2f} to {z1:.2f} m, "
        f"{r_top:.2f} m from the axis) that the thin stem holds up",
    )


def _pole(loc: Locator) -> Located:
    d = loc.d
    layers = loc.shade_layers()
    top = layers[0] if layers else len(d.layer_z)
    base = _base_layers(loc)
    bottom = base + 1 if base is not None else 0
    r_top = layers[2] if layers else float(d.layer_radius.max())
    pool = (
        d.vertical
        & d.labeled
        & (d.layers[:, 0] >= bottom)
        & (d.layers[:, 0] < top)
        & (d.radial < 0.5 * r_top)
    )
    return _found(d, np.flatnonzero(pool), "the thin vertical faces between the base and the top")


def _base_layers(loc: Locator) -> int | None:
    """Highest layer of a wide foot under a thin stem, or None."""
    d = loc.d
    r = d.layer_radius
    filled = np.flatnonzero(r > 0)
    if len(filled) < 3:
        return None
    middle = (r > 0) & (d.layer_z >= 0.15 * d.height) & (d.layer_z <= 0.6 * d.height)
    if not middle.any():
        return None
    r_thin = float(r[middle].min())
    k = int(filled[0])
    if r[k] < r_thin + d.pitch:
        return None
    while k + 1 < len(r) and r[k + 1] >= r_thin + d.pitch:
        k += 1
    return k if d.layer_z[k] < 0.4 * d.height else None


def _lamp_base(loc: Locator) -> Located:
    d = loc.d
    k = _base_layers(loc)
    if k is None:
        return Located((), "there is no wide foot under a thin stem")
    low = d.labeled & (d.layers[:, 1] <= k)
    pool = low & ((d.vertical & (d.outward >= 0.3)) | d.up)
    return _found(
        d, np.flatnonzero(pool), f"the wide foot up to {d.layer_z[k] + d.pitch / 2:.2f} m"
    )


#: Finder name -> rule. Part tables (`t2a.reason.heuristic.objects`) refer to these names.
FINDERS: dict[str, Callable[[Locator], Located]] = {
    "top": _top,
    "seat": seating.seat,
    "backrest": seating.backrest,
    "armrest": seating.armrest,
    "legs": _legs,
    "apron": _apron,
    "boards": _boards,
    "sides": _sides,
    "outer_walls": _outer_walls,
    "inner_walls": _inner_walls,
    "back_panel": _back_panel,
    "inner_bottom": _inner_bottom,
    "rim": _rim,
    "lid": _lid,
    "shade": _shade,
    "pole": _pole,
    "lamp_base": _lamp_base,
    **locate_more.FINDERS,
}
