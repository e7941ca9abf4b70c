"""Finders of seating: the seat, the backrest that faces it, and the armrests beside it.

A seat with a back is told from the top of its back by what rises along its
edge: the object rises straight up (`Descriptors.rise`) behind a seat by at
least `MIN_BACK_CUBES`, while nothing rises behind the top of the back. A seat
without a back (a stool) is the largest raised upward surface. Rules over
`t2a.reason.heuristic.descriptors.Descriptors` only; part names are never read.
Heights are metres above the object's lowest face, build frame (z up).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from t2a.models.directions import DIRECTIONS, NORMALS
from t2a.reason.heuristic.found import Located, found

if TYPE_CHECKING:
    from t2a.reason.heuristic.locate import Locator

__all__ = ["MIN_BACK_CUBES", "armrest", "backrest", "rising_toward", "seat"]

#: How many cubes the object must stand above a raised surface's edge
#: (`Descriptors.rise`) for that surface to count as a seat with a back.
MIN_BACK_CUBES = 2


def seat(loc: Locator) -> Located:
    """The seat: the largest raised broad upward surface, mostly open above, with a
    back rising behind it; with none backed, the largest raised broad upward surface."""
    d = loc.d
    pool = loc.broad_up() & (d.z_mid >= max(0.2 * d.height, 1.5 * d.pitch))
    if not pool.any():
        return Located((), "there is no broad upward surface above the floor")
    # A quarter of it open above at least (armrests may overhang a seat; a stretcher
    # under the seat is covered), with a back along one edge.
    backed = pool & (d.exposed >= 0.25) & (d.rise >= (MIN_BACK_CUBES - 0.5) * d.pitch)
    choice = backed if backed.any() else pool
    best = int(np.flatnonzero(choice)[np.argmax(d.area[choice])])
    idx = loc.coplanar(best, pool)
    where = (
        f"at {d.z_mid[best]:.2f} m ({100 * d.band[best]:.0f}% of the height), "
        f"{d.area[idx].sum():.2f} m²"
    )
    if not backed.any():
        why = f"the largest raised upward surface, {where} (nothing rises behind it)"
        return found(d, idx, why)
    side = DIRECTIONS[int(d.rise_side[best])]
    why = (
        f"the largest raised upward surface with a back rising {d.rise[best]:.2f} m along its "
        f"{side} edge, {where}"
    )
    if (pool & ~backed & (d.z_mid > d.z_mid[best] + 0.5 * d.pitch)).any():
        why += "; not the higher surfaces with nothing rising behind them (the top of the back)"
    return found(d, idx, why)


def _back_side(loc: Locator, regions: tuple[int, ...]) -> int:
    """Direction index of the side a surface's back rises on, or -1 when it has none."""
    d = loc.d
    s = np.array(regions)
    top = s[np.argmax(d.rise[s])]
    return int(d.rise_side[top]) if d.rise[top] >= (MIN_BACK_CUBES - 0.5) * d.pitch else -1


def backrest(loc: Locator) -> Located:
    """The backrest: the faces rising from the seat and facing it up to the back's top
    (`rising_toward`)."""
    got = loc.find("seat")
    if not got:
        return Located((), "there is no seat to find a backrest above")
    return rising_toward(loc, got.regions, "the seat", "the back's top")


def rising_toward(loc: Locator, regions: tuple[int, ...], surface: str, top: str) -> Located:
    """The faces rising from an upward surface and facing it, up to their top.

    The broad face among them (on the side the surface's back rises on, when it
    has one) with the faces on its plane; when that covers less than half of them
    (a back at a slant to the cubes is a staircase of narrow faces), all of them.
    Faces that stop lower than the highest (the inside of armrests, a footboard
    lower than the headboard) are not it.

    Args:
        loc: the finders of one object.
        regions: the upward surface (a seat, a mattress), indices into the regions.
        surface: what the surface is, for the reason ("the seat").
        top: what the highest of the rising faces reaches, for the reason ("the back's top").
    """
    d = loc.d
    s = np.array(regions)
    seat_z = float(d.z_mid[s].max())
    seat_xy = np.average(d.centroid[s, :2], axis=0, weights=d.area[s])
    to_seat = seat_xy - d.centroid[:, :2]
    dist = np.linalg.norm(to_seat, axis=1)
    normals = NORMALS[d.direction][:, :2]
    facing = np.einsum("ij,ij->i", normals, to_seat) / np.maximum(dist, 1e-9)
    rising = (
        d.vertical
        & d.labeled
        & (d.z_min >= seat_z - 0.5 * d.pitch)
        & (d.z_max - d.z_min >= (MIN_BACK_CUBES - 0.5) * d.pitch)
        & (facing >= 0.5)
    )
    if not rising.any():
        return Located((), f"nothing rises above {surface} at {seat_z:.2f} m facing it")
    back_top = float(d.z_max[rising].max())
    rising &= d.z_max >= back_top - 0.5 * d.pitch
    broad = rising & (d.width >= 2)
    side = _back_side(loc, regions)
    # The back's front face points away from the side the back rises on (DIRECTIONS
    # pairs opposite directions as 2k, 2k + 1).
    toward = broad & (d.direction == (side ^ 1))
    if side >= 0 and toward.any():
        broad = toward
    idx = np.flatnonzero(rising)
    how = "the faces"
    if broad.any():
        best = int(np.flatnonzero(broad)[np.argmax(d.area[broad])])
        plane = loc.coplanar(best, broad)
        if d.area[plane].sum() >= 0.5 * d.area[idx].sum():
            idx, how = plane, "the largest face"
    return found(
        d,
        idx,
        f"{how} rising from {surface} at {seat_z:.2f} m to {top} at {back_top:.2f} m "
        f"and facing {surface}",
    )


def armrest(loc: Locator) -> Located:
    """The armrests: upward rails above the seat, beside it, not the top of the backrest."""
    d = loc.d
    got = loc.find("seat")
    if not got:
        return Located((), "there is no seat to find armrests beside")
    seat_z = float(d.z_mid[np.array(got.regions)].max())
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
    return found(
        d,
        np.flatnonzero(pool),
        f"upward rails above the seat height ({seat_z:.2f} m), beside it",
    )
