"""What the 3D viewer draws, as one JSON-ready dict with its large arrays in base64.

`viewer_data` reads a planned `t2a.Design` or a `t2a.pipeline.runstate.RunState`
and returns the mesh, the plan's components, the labeled faces (coloured with
the palette of the labeled pictures, `t2a.render.shading.label_color`), the
robot check and stability results per component, and the cell. Everything is
in the build frame: metres, z up, x width, y depth, the front faces -y, the
object standing on z = 0 (the plan's frame; faces and grid are moved to it).

Arrays travel as ``{"dtype": "f4" | "i4" | "i2" | "u1", "shape": [...], "b64": ...}``
(little-endian, C order), so 20,000 components cost bytes, not JSON lists;
``viewer.js`` turns them into typed arrays.
"""

from __future__ import annotations

import base64
import math
from typing import Any

import numpy as np

from t2a.models import AssemblyPlan, LabeledFaces, Mesh, VoxelGrid

__all__ = ["ROBOT_FAILS", "ROBOT_OK", "ROBOT_UNCHECKED", "encode_array", "viewer_data"]

#: Robot status codes of ``components.robot``: not checked, buildable, not buildable.
ROBOT_UNCHECKED, ROBOT_OK, ROBOT_FAILS = 0, 1, 2

_DTYPES = {"f4": "<f4", "i4": "<i4", "i2": "<i2", "u1": "u1"}


def encode_array(values: Any, dtype: str) -> dict[str, Any]:
    """``values`` as the viewer reads an array: dtype code, shape and base64 bytes.

    Args:
        values: anything `numpy.asarray` takes.
        dtype: one of ``"f4"`` (float32), ``"i4"`` (int32), ``"i2"`` (int16), ``"u1"`` (uint8).
    """
    if dtype not in _DTYPES:
        raise ValueError(f"dtype must be one of {', '.join(_DTYPES)}, got {dtype!r}")
    arr = np.ascontiguousarray(np.asarray(values), dtype=_DTYPES[dtype])
    return {
        "dtype": dtype,
        "shape": list(arr.shape),
        "b64": base64.b64encode(arr.tobytes()).decode("ascii"),
    }


def _parts(source: Any) -> dict[str, Any]:
    """The values the viewer needs from a Design or a RunState, by name."""
    plan = getattr(source, "plan", None)
    if not isinstance(plan, AssemblyPlan):
        kind = type(source).__name__
        raise _plan_error(
            f"the viewer shows a planned design, and this {kind} has no plan; "
            "pass a t2a.Design made by Design.from_prompt / from_mesh / load, or a RunState"
        )
    if not plan.components:
        raise _plan_error("the plan has no component to show; plan a non-empty grid first")
    return {
        "plan": plan,
        "mesh": getattr(source, "mesh", None),
        "grid": getattr(source, "grid", None),
        "faces": getattr(source, "faces", None),
        "stability": getattr(source, "stability", None),
        "feasibility": getattr(source, "feasibility", None),
        "prompt": getattr(source, "prompt", None) or plan.prompt or "",
        "labels": tuple(plan.labels),
    }


def _plan_error(message: str) -> Exception:
    from t2a.errors import PlanError

    return PlanError(message)


def _grid_shift(plan: AssemblyPlan, grid: VoxelGrid | None) -> np.ndarray:
    """Metres to add to grid (and face) coordinates to reach the plan's frame.

    `t2a.plan_assembly` stands the grid's lowest layer on z = 0; a cube's pose
    is its voxel centre plus this shift.
    """
    if grid is None:
        return np.zeros(3)
    for c in plan.components:
        if c.kind == "structural":
            centre = grid.origin + grid.pitch * np.asarray(c.voxel, dtype=float)
            return np.asarray(c.pose[:3], dtype=float) - centre
    return np.zeros(3)


def _component_data(plan: AssemblyPlan, grid: VoxelGrid | None) -> dict[str, Any]:
    from t2a.assembly.components import component_boxes
    from t2a.models.directions import DIRECTIONS

    mins, maxs, is_panel = component_boxes(plan)
    comps = plan.components
    voxels = np.array([c.voxel for c in comps], dtype=np.int64)
    label = np.array([-1 if c.label is None else c.label for c in comps])
    face = np.array([255 if c.face is None else DIRECTIONS.index(c.face) for c in comps])
    part = np.full(len(comps), -1, dtype=np.int64)
    names: tuple[str, ...] = ()
    if grid is not None and grid.voxel_part is not None:
        names = grid.part_names
        inside = np.all((voxels >= 0) & (voxels < np.asarray(grid.shape)), axis=1)
        v = voxels[inside]
        part[inside] = grid.voxel_part[v[:, 0], v[:, 1], v[:, 2]]
    return {
        "count": len(comps),
        "center": encode_array((mins + maxs) / 2.0, "f4"),
        "size": encode_array(maxs - mins, "f4"),
        "panel": encode_array(is_panel, "u1"),
        "label": encode_array(label, "i4"),
        "face": encode_array(face, "u1"),
        "voxel": encode_array(voxels, "i4"),
        "part": encode_array(part, "i2"),
        "part_names": list(names),
    }


def _robot_data(feasibility: Any, n: int) -> dict[str, Any]:
    """Per component: robot status code and the index of its reason in ``reasons``."""
    status = np.full(n, ROBOT_UNCHECKED, dtype=np.uint8)
    reason = np.full(n, -1, dtype=np.int64)
    reasons: list[str] = []
    if feasibility is not None:
        index: dict[str, int] = {}
        for check in feasibility.components:
            if not 0 <= check.index < n:
                continue
            status[check.index] = ROBOT_OK if check.ok else ROBOT_FAILS
            failed = check.failure()
            text = failed.reason if failed is not None and failed.reason else ""
            if not check.ok and not text:
                text = "a motion step is missing from the check"
            if text:
                reason[check.index] = index.setdefault(text, len(index))
        reasons = list(index)
    return {
        "checked": feasibility is not None,
        "ok": None if feasibility is None else bool(feasibility.ok),
        "status": encode_array(status, "u1"),
        "reason": encode_array(reason, "i4"),
        "reasons": reasons,
    }


def _utilization(stability: Any, n: int) -> dict[str, Any]:
    """Per component: the largest share of a magnet connection's capacity it uses, and where.

    Taken over the connections the `StabilityReport` names: the weakest of the
    finished structure under gravity and, per load case, its weakest and most
    used ones. ``case`` is -1 for gravity alone, else the index into ``cases``
    (the load case names); utilization is NaN where the report names none of the
    component's connections. Above 1 the connection does not hold.
    """
    out = np.full(n, np.nan)
    case = np.full(n, -1, dtype=np.int64)
    names: list[str] = []
    if stability is not None:
        loads = [(-1, stability.weakest)]
        for i, check in enumerate(stability.load_cases):
            names.append(check.name)
            loads.append((i, check.weakest))
            loads.extend((i, conn) for conn in check.utilization)
        for where, conn in loads:
            if conn is None or not math.isfinite(conn.utilization):
                continue
            for step in (conn.first, conn.second):
                if 0 <= step < n and not out[step] >= conn.utilization:
                    out[step] = conn.utilization
                    case[step] = where
    return {
        "checked": stability is not None,
        "stable": None if stability is None else bool(stability.stable),
        "message": "" if stability is None else str(stability.message),
        "utilization": encode_array(out, "f4"),
        "case": encode_array(case, "i2"),
        "cases": names,
    }


def _face_data(
    faces: LabeledFaces, plan: AssemblyPlan, shift: np.ndarray, assigned: tuple[int, ...]
) -> dict[str, Any]:
    """Every exterior voxel face (centre, direction, region, build step) and each region's facts.

    A face's ``step`` is the build step of the cube it lies on (the plan's length
    when no cube is there); the faces go in that order, so the viewer shows the
    faces of the first k components by drawing a prefix.
    """
    from t2a.models.directions import NORMALS
    from t2a.render.scene import face_scene
    from t2a.render.shading import label_color

    scene = face_scene(faces)
    centres = scene.corners.mean(axis=1) + shift if len(scene.corners) else np.zeros((0, 3))
    colours = np.clip(np.rint(label_color(scene.labels)), 0, 255)
    n = len(plan.components)
    cube_step = np.full(faces.grid_shape, n, dtype=np.int64)
    for k, c in enumerate(plan.components):
        if c.kind == "structural" and all(0 <= v < m for v, m in zip(c.voxel, faces.grid_shape)):
            cube_step[c.voxel] = k
    counts = [len(r.faces) for r in faces.regions]
    ends = np.cumsum(counts)
    regions = []
    for r, region in enumerate(faces.regions):
        # face_scene keeps each region's faces together, in region order
        own = centres[ends[r] - counts[r] : ends[r]]
        anchor = None
        if region.label is not None and len(own):
            centroid = np.asarray(region.centroid, dtype=float) + shift
            nearest = own[np.argmin(np.sum((own - centroid) ** 2, axis=1))]
            normal = NORMALS[scene.direction[ends[r] - 1]]
            anchor = [round(float(x), 5) for x in nearest + normal * faces.pitch * 0.35]
        regions.append(
            {
                "label": region.label,
                "direction": region.direction,
                "parts": list(region.parts),
                "faces": len(region.faces),
                "area": round(float(region.area), 6),
                "reachable": bool(region.reachable),
                "reason": region.reason or "",
                "assigned": region.label is not None and region.label in assigned,
                "anchor": anchor,
            }
        )
    index = (
        np.concatenate([r.faces for r in faces.regions]).astype(np.int64)
        if len(scene.region)
        else np.zeros((0, 3), dtype=np.int64)
    )
    step = cube_step[index[:, 0], index[:, 1], index[:, 2]]
    order = np.argsort(step, kind="stable")
    return {
        "pitch": float(faces.pitch),
        # how far the viewer floats each square off its cube (metres): under the panels
        "lift": min(0.01 * faces.pitch, plan.library.panel_thickness / 4),
        "center": encode_array(centres[order], "f4"),
        "direction": encode_array(scene.direction[order], "u1"),
        "region": encode_array(scene.region[order], "i4"),
        "step": encode_array(step[order], "i4"),
        "colors": encode_array(colours, "u1"),
        "regions": regions,
    }


def _mesh_data(mesh: Mesh, shift: np.ndarray) -> dict[str, Any]:
    """The mesh's triangles, moved with the grid into the plan's frame."""
    return {
        "vertices": encode_array(np.asarray(mesh.vertices, dtype=float) + shift, "f4"),
        "faces": encode_array(mesh.faces, "i4"),
    }


def _cell_data(plan: AssemblyPlan) -> dict[str, Any]:
    """The plate (round turntable top or square plate), the robot base and reach, S0, S1."""
    from t2a.robot.params import ur_params

    cell = plan.cell
    plate: dict[str, Any] = {"thickness": cell.plate_thickness}
    if cell.turntable is not None:
        plate.update(shape="round", radius=cell.turntable.radius)
    else:
        plate.update(shape="square", size=list(cell.plate_size))
    return {
        "robot": cell.robot,
        "plate": plate,
        "base": [float(x) for x in cell.base_pose[:3]],
        "reach": float(ur_params(cell.robot).reach),
        "s0": [float(x) for x in cell.s0_pose[:3]],
        "s1": [float(x) for x in cell.s1_pose[:3]],
    }


def viewer_data(source: Any) -> dict[str, Any]:
    """Everything the viewer draws for a planned design, JSON-ready (arrays in base64).

    Args:
        source: a `t2a.Design` that has a plan, or a `t2a.pipeline.runstate.RunState`.

    Returns:
        A dict with ``prompt``, ``components`` (boxes in build order: centre and
        size in metres, panel flag, label, face direction index, voxel, part),
        ``robot`` (status per component: 0 not checked, 1 buildable, 2 not, and
        the reason), ``stability`` (utilization per component, NaN if unknown),
        ``faces`` (or None), ``mesh`` (or None), ``cell`` and ``colors`` (the
        cube, panel, unlabelled-face and mesh RGB of the pictures).

    Raises:
        PlanError: ``source`` has no plan, or the plan has no component.
    """
    from t2a.assembly.export import CUBE_COLOR, PANEL_COLOR
    from t2a.models.directions import DIRECTIONS
    from t2a.render.api import MESH_RGB
    from t2a.render.shading import MUTED

    got = _parts(source)
    plan: AssemblyPlan = got["plan"]
    n = len(plan.components)
    shift = _grid_shift(plan, got["grid"])
    faces = got["faces"]
    return {
        "format": 1,
        "prompt": got["prompt"],
        "directions": list(DIRECTIONS),
        "colors": {
            "cube": list(CUBE_COLOR[:3]),
            "panel": list(PANEL_COLOR[:3]),
            "muted": [int(x) for x in MUTED],
            "mesh": [int(x) for x in MESH_RGB],
        },
        "components": _component_data(plan, got["grid"]),
        "robot": _robot_data(got["feasibility"], n),
        "stability": _utilization(got["stability"], n),
        "faces": None if faces is None else _face_data(faces, plan, shift, got["labels"]),
        "mesh": None if got["mesh"] is None else _mesh_data(got["mesh"], shift),
        "cell": _cell_data(plan),
    }
