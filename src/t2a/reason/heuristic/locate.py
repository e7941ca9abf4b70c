"""Finding an object's parts on labeled faces from geometry alone.

Each *finder* is a rule over `t2a.reason.heuristic.descriptors.Descriptors` (never over
part names) that returns the labeled regions of one kind of part, with a
sentence saying why. `Locator` runs them on one object, finding the parts
others depend on (the seat before the backrest) once.

Thresholds are in cubes (``pitch``) or fractions of the object's height, so
the rules hold at any resolution of about five cubes across or more.

This stays one module: `Locator` dispatches to the `FINDERS` table and the
finders call back into the `Locator` for the parts they depend on, so the
rules, their shared helpers and the locator are one concept (split apart they
would import each other).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from t2a.models.directions import NORMALS
from t2a.reason.heuristic.descriptors import Descriptors

__all__ = ["FINDERS", "Located", "Locator", "tiers"]


@dataclass(frozen=True)
class Located:
    """Regions found for one part.

    Attributes:
        regions: indices into ``faces.regions`` (labeled regions only), ascending.
        reason: why these regions, in a sentence; or why none was found.
        unreachable: regions of the part that have no label (`t2a.label_faces` found
            them out of the robot's reach), so no panel can go there; ascending.
    """

    regions: tuple[int, ...]
    reason: str
    unreachable: tuple[int, ...] = ()

    def __bool__(self) -> bool:
        return bool(self.regions)


def _fmt(d: Descriptors, idx: np.ndarray) -> str:
    labels = ", ".join(str(int(d.label[i])) for i in sorted(idx, key=lambda i: d.label[i]))
    return f"label{'s' if len(idx) > 1 else ''} {labels}"


def _found(d: Descriptors, idx: np.ndarray | list[int], why: str) -> Located:
    idx = np.asarray(sorted(set(int(i) for i in idx)), dtype=int)
    if len(idx) == 0:
        return Located((), why)
    return Located(tuple(int(i) for i in idx), f"{_fmt(d, idx)}: {why}")


def tiers(d: Descriptors, regions: tuple[int, ...]) -> list[tuple[int, ...]]:
    """Group regions into height levels (one cube apart or more), lowest first."""
    order = sorted(regions, key=lambda i: d.z_mid[i])
    groups: list[list[int]] = []
    for i in order:
        if groups and d.z_mid[i] - d.z_mid[groups[-1][0]] < 0.75 * d.pitch:
            groups[-1].append(i)
        else:
            groups.append([i])
    return [tuple(g) for g in groups]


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
    level = pool & (d.z_mid >= z_top - 0.5 * d.pitch)
    best = int(np.flatnonzero(level)[np.argmax(d.area[level])])
    idx = loc.coplanar(best, level)
    return _found(
        d,
        idx,
        f"the highest broad upward surface, at {z_top:.2f} m, "
        f"{d.area[idx].sum():.2f} m² ({100 * d.area[idx].sum() / d.footprint:.0f}% "
        "of the footprint)",
    )


def _seat(loc: Locator) -> Located:
    d = loc.d
    pool = loc.broad_up() & (d.z_mid >= max(0.2 * d.height, 1.5 * d.pitch))
    if not pool.any():
        return Located((), "there is no broad upward surface above the floor")
    best = int(np.flatnonzero(pool)[np.argmax(d.area[pool])])
    idx = loc.coplanar(best, pool)
    return _found(
        d,
        idx,
        f"the largest raised upward surface, at {d.z_mid[best]:.2f} m "
        f"({100 * d.band[best]:.0f}% of the height), {d.area[idx].sum():.2f} m²",
    )


def _backrest(loc: Locator) -> Located:
    d = loc.d
    seat = loc.find("seat")
    if not seat:
        return Located((), "there is no seat to find a backrest above")
    s = np.array(seat.regions)
    seat_z = float(d.z_mid[s].max())
    seat_xy = np.average(d.centroid[s, :2], axis=0, weights=d.area[s])
    to_seat = seat_xy - d.centroid[:, :2]
    dist = np.linalg.norm(to_seat, axis=1)
    normals = NORMALS[d.direction][:, :2]
    facing = np.einsum("ij,ij->i", normals, to_seat) / np.maximum(dist, 1e-9)
    pool = (
        d.vertical
        & d.labeled
        & (d.z_min >= seat_z - 0.5 * d.pitch)
        & (d.z_max - d.z_min >= 2 * d.pitch)
        & (d.width >= 2)
        & (facing >= 0.5)
    )
    if not pool.any():
        return Located((), f"nothing rises above the seat at {seat_z:.2f} m facing it")
    best = int(np.flatnonzero(pool)[np.argmax(d.area[pool])])
    idx = loc.coplanar(best, pool)
    return _found(
        d,
        idx,
        f"the largest face rising above the seat (from {d.z_min[best]:.2f} to "
        f"{d.z_max[best]:.2f} m) and facing it",
    )


def _armrest(loc: Locator) -> Located:
    d = loc.d
    seat = loc.find("seat")
    if not seat:
        return Located((), "there is no seat to find armrests beside")
    seat_z = float(d.z_mid[np.array(seat.regions)].max())
    back = loc.find("backrest")
    pool = d.up & d.labeled & (d.z_mid >= seat_z + 1.5 * d.pitch)
    if back:
        b = np.array(back.regions)
        ax = int(d.direction[b[0]]) // 2
        plane = float(d.centroid[b[0], ax])
        # Not the top of the backrest itself: within a cube or so behind its face.
        sign = -1 if d.direction[b[0]] % 2 == 0 else 1
        behind = sign * (d.centroid[:, ax] - plane)
        pool &= ~((behind >= -0.25 * d.pitch) & (behind <= 1.5 * d.pitch))
    return _found(
        d,
        np.flatnonzero(pool),
        f"upward rails above the seat height ({seat_z:.2f} m), beside it",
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
    pool = loc.broad_up()
    if not pool.any():
        return Located((), "there is no upward surface")
    big = pool & (d.area >= 0.3 * d.area[pool].max())
    idx = np.flatnonzero(big)
    levels = tiers(d, tuple(int(i) for i in idx))
    heights = ", ".join(f"{d.z_mid[g[0]]:.2f}" for g in levels)
    return _found(
        d, idx, f"broad upward boards at {len(levels)} height{'s' * (len(levels) > 1)}: {heights} m"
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
    pool = d.vertical & d.labeled & (d.outward >= 0.3) & (d.exposed >= 0.5)
    body = pool & ~_lip(d)
    return _found(
        d,
        np.flatnonzero(body if body.any() else pool),
        "the vertical faces that face away from the middle, below the top edge",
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
    "seat": _seat,
    "backrest": _backrest,
    "armrest": _armrest,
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
}
