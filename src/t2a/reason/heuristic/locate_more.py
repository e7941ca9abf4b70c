"""Finders of built things: treads, rungs, roofs, fronts, mattresses, decks and faces.

Rules over `t2a.reason.heuristic.descriptors.Descriptors` only (never part
names), for the objects of `t2a.reason.heuristic.objects_built`; registered
into `t2a.reason.heuristic.locate.FINDERS` with the finders of furniture.
Heights are metres above the object's lowest face, build frame (z up, x
width, y depth); thresholds are in cubes (``pitch``) or fractions of the
object's height.

Orientation: a mesh from a file may face any way, so no rule here assumes
which side is the front except `front`, which reads it from the geometry when
it can and otherwise takes the build frame's front, -y (where the parametric
generator puts it), and says so.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from t2a.models.directions import DIRECTIONS
from t2a.reason.heuristic.found import Located, found, tiers
from t2a.reason.heuristic.seating import rising_toward

if TYPE_CHECKING:
    from collections.abc import Callable

    from t2a.reason.heuristic.descriptors import Descriptors
    from t2a.reason.heuristic.locate import Locator

__all__ = ["FINDERS"]


def _open_up(d: Descriptors) -> np.ndarray:
    """Labeled upward regions mostly open to the sky (nothing of the object above)."""
    return d.up & d.labeled & (d.exposed >= 0.5)


def _heights(d: Descriptors, idx: np.ndarray) -> str:
    return ", ".join(f"{d.z_mid[g[0]]:.2f}" for g in tiers(d, tuple(int(i) for i in idx)))


def _climb(d: Descriptors, idx: np.ndarray) -> tuple[int, float]:
    """The horizontal direction (index into `DIRECTIONS`) that upward regions ``idx``
    climb toward as they rise, and how strongly (the correlation of height with
    position along it, 0..1); (-1, 0) for fewer than two levels."""
    levels = tiers(d, tuple(int(i) for i in idx))
    if len(levels) < 2:
        return -1, 0.0
    z = np.array([d.z_mid[g[0]] for g in levels])
    xy = np.array(
        [np.average(d.centroid[list(g), :2], axis=0, weights=d.area[list(g)]) for g in levels]
    )
    best, strength = -1, 0.0
    for axis in (0, 1):
        spread = float(np.std(xy[:, axis]))
        if spread < 1e-9:
            continue
        r = float(np.corrcoef(xy[:, axis], z)[0, 1])
        if abs(r) > strength:
            best, strength = 2 * axis + (0 if r > 0 else 1), abs(r)
    return best, strength


def _treads(loc: Locator) -> Located:
    d = loc.d
    pool = _open_up(d)
    if not pool.any():
        return Located((), "there is no upward surface open above")
    climb, strength = _climb(d, np.flatnonzero(pool))
    if climb >= 0:
        # Not the tops of side walls or stringers: strips running up the flight.
        along, across = climb // 2, 1 - climb // 2
        strip = (d.width < 2) & (d.extent[:, along] > d.extent[:, across])
        pool &= ~strip
    idx = np.flatnonzero(pool)
    n = len(tiers(d, tuple(int(i) for i in idx)))
    how = (
        f"climbing toward {DIRECTIONS[climb]} (height follows position at r = {strength:.2f})"
        if climb >= 0 and strength >= 0.5
        else "not stepping in one direction"
    )
    return found(
        d,
        idx,
        f"the upward surfaces open above at {n} height{'s' * (n != 1)} "
        f"({_heights(d, idx)} m), {how}",
    )


def _risers(loc: Locator) -> Located:
    d = loc.d
    steps = loc.find("treads")
    climb, strength = _climb(d, np.array(steps.regions, dtype=int))
    if climb < 0 or strength < 0.5:
        return Located((), "the upward surfaces do not step up in one direction: no risers")
    # The riser faces look down the flight: away from the direction it climbs.
    pool = d.vertical & d.labeled & (d.exposed >= 0.5) & (d.direction == (climb ^ 1))
    return found(
        d,
        np.flatnonzero(pool),
        f"the vertical faces between the treads, facing down the flight ({DIRECTIONS[climb ^ 1]})",
    )


def _terraces(loc: Locator) -> Located:
    d = loc.d
    idx = np.flatnonzero(_open_up(d))
    if len(idx) == 0:
        return Located((), "there is no upward surface open above")
    n = len(tiers(d, tuple(int(i) for i in idx)))
    return found(
        d,
        idx,
        f"the upward surfaces open above: the tops of {n} tier{'s' * (n != 1)} "
        f"at {_heights(d, idx)} m",
    )


def _rungs(loc: Locator) -> Located:
    d = loc.d
    # Held between rails rising on both sides of it (a rail's own top has nothing
    # above it, a step of a slanted rail has it on one side only), or spanning two
    # cubes or more with the object rising beside it; below the top.
    held = d.held >= 0.5 * d.pitch
    spans = (np.max(d.extent[:, :2], axis=1) >= 2) & (d.rise >= 0.5 * d.pitch)
    pool = d.up & d.labeled & (held | spans) & (d.z_mid <= d.height - 0.5 * d.pitch)
    if not pool.any():
        return Located(
            (),
            "no upward face below the top has rails rising on both sides: at this pitch the "
            "rungs merge with the rails (more cubes across separate them)",
        )
    idx = np.flatnonzero(pool)
    levels = tiers(d, tuple(int(i) for i in idx))
    z = np.array([d.z_mid[g[0]] for g in levels])
    gaps = f", {np.mean(np.diff(z)):.2f} m apart on average" if len(z) > 1 else ""
    return found(
        d,
        idx,
        f"the upward faces between rails rising on both sides, at {len(levels)} "
        f"height{'s' * (len(levels) != 1)} ({_heights(d, idx)} m){gaps}",
    )


def _rails(loc: Locator) -> Located:
    d = loc.d
    tall = d.vertical & d.labeled & (d.z_max - d.z_min >= 0.5 * d.height)
    return found(d, np.flatnonzero(tall), "the vertical faces running half the height or more")


def _roof(loc: Locator) -> Located:
    d = loc.d
    tops = _open_up(d) & (d.band >= 0.5)
    if not tops.any():
        return Located((), "no upward surface open to the sky in the upper half")
    eave = float(d.z_mid[tops].min())
    # A slope made of cubes is a staircase: its short vertical steps above the eave too.
    steps = (
        d.vertical
        & d.labeled
        & (d.exposed >= 0.5)
        & (d.z_min >= eave - 0.25 * d.pitch)
        & (d.z_max - d.z_min <= 2.5 * d.pitch)
    )
    idx = np.flatnonzero(tops | steps)
    cover = float(d.area[tops].sum()) / d.footprint
    return found(
        d,
        idx,
        f"the upward surfaces open to the sky from the eaves at {eave:.2f} m up "
        f"({100 * min(cover, 1.0):.0f}% of the footprint) and the steps of the slope "
        "between them",
    )


def _below_roof(loc: Locator) -> Located:
    d = loc.d
    walls = loc.find("outer_walls")
    roof = set(loc.find("roof").regions)
    idx = np.array([i for i in walls.regions if i not in roof], dtype=int)
    return found(d, idx, "the vertical faces that face the outside, below the roof")


def _house_walls(loc: Locator) -> Located:
    d = loc.d
    walls = loc.find("below_roof")
    roof = loc.find("roof")
    if not roof:
        return found(d, np.array(walls.regions, dtype=int), "the outer walls (no roof found)")
    eave = float(min(d.z_mid[i] for i in roof.regions if d.up[i]))
    # Walls rise to the roof; a post or a base under the house stops lower.
    idx = np.array([i for i in walls.regions if d.z_max[i] >= eave - 1.5 * d.pitch], dtype=int)
    return found(d, idx, f"the outer walls below the roof, rising to the eaves at {eave:.2f} m")


def _front(loc: Locator) -> Located:
    d = loc.d
    back = loc.find("back_panel")
    if back:
        k = int(d.direction[back.regions[int(np.argmax(d.area[list(back.regions)]))]])
        return Located(
            (),
            f"the object is closed at the back ({DIRECTIONS[k]}) and open at the front "
            f"({DIRECTIONS[k ^ 1]}): it has no doors there, its boards inside are reachable",
        )
    side, how = _front_side(d)
    pool = d.vertical & d.labeled & (d.exposed >= 0.5) & (d.direction == side) & (d.width >= 2)
    return found(d, np.flatnonzero(pool), f"the broad faces of the front ({how})")


def _front_side(d: Descriptors) -> tuple[int, str]:
    """The side a closed case's front faces (index into `DIRECTIONS`), and how it was chosen.

    The front is across the case's depth (its shorter horizontal extent), on the
    build frame's front side: -y (or -x for a case deeper than wide). A closed
    case shows no front in its cubes (doors and handles are thinner than a cube),
    and a mesh from a file may face any way, so this is a convention, said so.
    """
    axis = 1 if d.size[1] <= d.size[0] + 0.5 * d.pitch else 0
    k = 2 * axis + 1
    return k, f"{DIRECTIONS[k]}, the build frame's front: a closed case shows no front of its own"


def _inner_boards(loc: Locator) -> Located:
    d = loc.d
    boards = loc.find("boards")
    idx = np.array([i for i in boards.regions if d.exposed[i] < 0.5], dtype=int)
    if len(idx) == 0:
        return Located(
            (),
            "no board with the case above it can be reached: the front is closed "
            "(the boards inside have no label) or the case has none",
        )
    return found(d, idx, f"the boards inside the case, at {_heights(d, idx)} m")


def _beds(loc: Locator) -> Located:
    d = loc.d
    pool = loc.broad_up()
    if not pool.any():
        return Located((), "there is no upward surface")
    # Lying surfaces are large: not the tops of a headboard, posts or a rail.
    large = pool & (d.area >= 0.3 * float(d.area[pool].max()))
    idx = np.flatnonzero(large)
    n = len(tiers(d, tuple(int(i) for i in idx)))
    return found(
        d,
        idx,
        f"the large broad upward surfaces at {n} height{'s' * (n != 1)} "
        f"({_heights(d, idx)} m), each at least 30% of the largest",
    )


def _headboard(loc: Locator) -> Located:
    d = loc.d
    beds = loc.find("beds")
    if not beds:
        return Located((), "there is no mattress to find a headboard above")
    top = tiers(d, beds.regions)[-1]
    return rising_toward(loc, top, "the mattress", "the headboard's top")


def _pillars(loc: Locator) -> Located:
    d = loc.d
    pool = d.vertical & d.labeled & (d.z_min <= 0.5 * d.pitch) & (d.band <= 0.75)
    return found(d, np.flatnonzero(pool), "the vertical faces standing on the ground below the top")


def _deck(loc: Locator) -> Located:
    d = loc.d
    pool = loc.broad_up() & (d.exposed >= 0.5)
    if not pool.any():
        return Located((), "there is no broad upward surface open above")
    best = int(np.flatnonzero(pool)[np.argmax(d.area[pool])])
    idx = loc.coplanar(best, pool)
    return found(
        d,
        idx,
        f"the largest broad upward surface open above, at {d.z_mid[best]:.2f} m, "
        f"{d.area[idx].sum():.2f} m²",
    )


def _floor_or_deck(loc: Locator) -> Located:
    floor = loc.find("inner_bottom")
    if floor:
        return floor
    deck = loc.find("deck")
    if not deck:
        return deck
    return Located(
        deck.regions,
        f"{deck.reason}; no floor is walled in on all sides (its walls are lower than a cube "
        "or open), so the deck is what carries the load",
    )


def _broad_faces(loc: Locator) -> Located:
    d = loc.d
    # The object is thin across one horizontal axis: its faces look along that axis.
    thin = int(np.argmin(d.size[:2]))
    pool = d.vertical & d.labeled & (d.direction // 2 == thin) & (d.exposed >= 0.5)
    big = pool & (d.width >= 2)
    idx = np.flatnonzero(big if big.any() else pool)
    sides = sorted({DIRECTIONS[int(d.direction[i])] for i in idx})
    return found(
        d,
        idx,
        f"the broad faces across its thinnest extent ({d.size[thin]:.2f} m), "
        f"looking {' and '.join(sides)}",
    )


def _handle(loc: Locator) -> Located:
    d = loc.d
    bottom = loc.find("inner_bottom")
    if not bottom:
        return Located((), "there is no floor walled in to tell the vessel from a handle")
    b = list(bottom.regions)
    centre = np.average(d.centroid[b, :2], axis=0, weights=d.area[b])
    lo, hi = d.axis - 0.5 * d.size[:2], d.axis + 0.5 * d.size[:2]
    # The body stands evenly around its hollow; what reaches out on one side only
    # further than the other side does is a handle.
    reach = np.stack([hi - centre, centre - lo])  # (side +/-, axis)
    excess = np.abs(reach[0] - reach[1])
    axis = int(np.argmax(excess))
    if excess[axis] < 1.5 * d.pitch:
        return Located((), "the body stands evenly around its hollow: nothing sticks out")
    sign = 1.0 if reach[0, axis] > reach[1, axis] else -1.0
    cut = centre[axis] + sign * (float(reach[:, axis].min()) + 0.75 * d.pitch)
    out = sign * (d.centroid[:, axis] - cut) > 0
    side = DIRECTIONS[2 * axis + (0 if sign > 0 else 1)]
    return found(
        d,
        np.flatnonzero(out & d.labeled),
        f"the faces reaching out on the {side} side beyond the body around the hollow",
    )


def _vessel_walls(loc: Locator) -> Located:
    d = loc.d
    walls = loc.find("outer_walls")
    handle = set(loc.find("handle").regions)
    idx = np.array([i for i in walls.regions if i not in handle], dtype=int)
    return found(d, idx, "the vertical faces that face the outside, not those of the handle")


#: Finder name -> rule, merged into `t2a.reason.heuristic.locate.FINDERS`.
FINDERS: dict[str, Callable[[Locator], Located]] = {
    "treads": _treads,
    "risers": _risers,
    "terraces": _terraces,
    "rungs": _rungs,
    "rails": _rails,
    "roof": _roof,
    "below_roof": _below_roof,
    "house_walls": _house_walls,
    "floor_or_deck": _floor_or_deck,
    "front": _front,
    "inner_boards": _inner_boards,
    "beds": _beds,
    "headboard": _headboard,
    "pillars": _pillars,
    "deck": _deck,
    "broad_faces": _broad_faces,
    "handle": _handle,
    "vessel_walls": _vessel_walls,
}
