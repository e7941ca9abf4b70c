"""Where a repair moves things: the structure on the plate, panels to the other side.

A placement is a rigid move of the whole structure on the plate: ``(x, y, yaw)``,
a turn by ``yaw`` (rad) about the build z axis through the plate centre, then a
translation by ``(x, y)`` (m), as `t2a.robot.placement.apply_placement` does.
Labels are `t2a.LabeledFaces` regions; the part a label serves is read from the
`t2a.Assignment` (never from the mesh's part names unless nothing else says).
"""

from __future__ import annotations

import math
import re

import numpy as np

from t2a.models import AssemblyPlan, Assignment, LabeledFaces, VoxelGrid
from t2a.models.directions import DIRECTIONS

__all__ = [
    "NO_PLACEMENT",
    "compose_placements",
    "inverse_placement",
    "label_parts",
    "other_side",
    "place_plan",
    "replan_placed",
]

#: The placement that leaves the structure where the planner put it: (x m, y m, yaw rad).
NO_PLACEMENT = (0.0, 0.0, 0.0)


# --- placement on the plate -------------------------------------------------------------
def compose_placements(
    first: tuple[float, float, float], then: tuple[float, float, float]
) -> tuple[float, float, float]:
    """The placement ``then`` after ``first``: both turn about z, then translate (m, rad)."""
    x1, y1, a1 = first
    x2, y2, a2 = then
    c, s = math.cos(a2), math.sin(a2)
    yaw = math.atan2(math.sin(a1 + a2), math.cos(a1 + a2))
    return (c * x1 - s * y1 + x2, s * x1 + c * y1 + y2, yaw)


def inverse_placement(placement: tuple[float, float, float]) -> tuple[float, float, float]:
    """The placement that undoes ``placement`` (m, m, rad)."""
    x, y, yaw = placement
    c, s = math.cos(-yaw), math.sin(-yaw)
    return (-(c * x - s * y), -(s * x + c * y), -yaw)


def place_plan(plan: AssemblyPlan, placement: tuple[float, float, float]) -> AssemblyPlan:
    """``plan`` turned by ``placement[2]`` (rad) about the build z axis, then moved by
    ``placement[:2]`` (m); the plan itself when the placement is none."""
    from t2a.robot.placement import apply_placement

    if placement == NO_PLACEMENT:
        return plan
    return apply_placement(plan, *placement)


def replan_placed(
    plan: AssemblyPlan,
    grid: VoxelGrid,
    faces: LabeledFaces,
    assignment: Assignment,
    placement: tuple[float, float, float],
) -> AssemblyPlan:
    """`t2a.replan_panels` for a plan that stands moved by ``placement`` on the plate.

    The panels are planned where the planner puts the structure, then the whole
    plan is moved again, so cubes and panels keep one frame.
    """
    import t2a

    home = place_plan(plan, inverse_placement(placement))
    return place_plan(t2a.replan_panels(home, grid, faces, assignment), placement)


# --- labels, parts and their other side ---------------------------------------------------
_NOTE = re.compile(r"^(?P<part>[^():]+?) \([^)]*\): labels? (?P<labels>\d+(?:, \d+)*):")


def label_parts(assignment: Assignment, faces: LabeledFaces) -> dict[int, str]:
    """The part (function) each assigned label serves, by name ('' when unknown).

    Read from the assigner's notes where they say which labels a part got (the
    heuristic writes "seat (...): label 3: ..."); else the only part of the
    assignment; else the mesh's part names on the region.
    """
    out: dict[int, str] = {}
    for note in assignment.notes:
        m = _NOTE.match(note)
        if m and m["part"] in assignment.parts:
            for text in m["labels"].split(", "):
                out.setdefault(int(text), m["part"])
    for label in assignment.labels:
        if label in out:
            continue
        region_parts = faces.region(label).parts if label in faces.labels else ()
        if len(assignment.parts) == 1:
            out[label] = assignment.parts[0]
        elif region_parts:
            out[label] = region_parts[0]
        else:
            out[label] = ""
    return out


def other_side(faces: LabeledFaces, label: int, taken: set[int]) -> int | None:
    """The labeled region on the other side of the same cubes as region ``label``.

    Candidates face the opposite way and are not in ``taken``; the one whose
    cubes lie within one cube of the most of ``label``'s cubes wins (the inside
    of a one-cube wall shares its cubes, of a thicker one lies a cube behind),
    then the one whose centroid is nearest. None when no region overlaps.
    """
    region = faces.region(label)
    d = DIRECTIONS.index(region.direction)
    opposite = DIRECTIONS[d ^ 1]
    axis = d // 2
    mine = np.asarray(region.faces, np.int64)
    best: tuple[int, float, int] | None = None
    for other in faces.regions:
        if other.label is None or other.label in taken or other.direction != opposite:
            continue
        theirs = np.asarray(other.faces, np.int64)
        near = 0
        for step in (-1, 0, 1):
            shifted = mine.copy()
            shifted[:, axis] += step
            near += len(_common_rows(shifted, theirs))
        if near == 0:
            continue
        dist = float(np.linalg.norm(other.centroid - region.centroid))
        key = (-near, dist, other.label)
        if best is None or key < best:
            best = key
    return None if best is None else best[2]


def _common_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The (n, 3) integer rows present in both ``a`` and ``b``."""
    sa = {tuple(r) for r in a.tolist()}
    return np.array([r for r in b.tolist() if tuple(r) in sa], np.int64).reshape(-1, 3)
