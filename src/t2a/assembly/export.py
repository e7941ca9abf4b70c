"""The files of a plan: ``plan.json``, a CSV of components, ``assembly.glb``, a picture.

Every file is written atomically: to a temporary name in the same folder,
then renamed, so a reader never sees half a file and a failed write leaves
the previous file intact.

- ``plan.json``: the `AssemblyPlan` as its model JSON, with the paper's lists
  beside the components: ``C`` (n × 6 poses), ``T`` (types) and ``S``
  (sources). `load_plan` (or ``AssemblyPlan.model_validate_json``) reads it
  back and checks that the lists agree with the components.
- ``components.csv``: one row per component in build order.
- ``assembly.glb``: two meshes, ``cubes`` and ``panels``, every box coloured.
- ``bom.json``: the `BillOfMaterials`.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from t2a._files import write_atomic
from t2a.assembly.bom import bill_of_materials
from t2a.assembly.components import component_boxes
from t2a.errors import PlanError
from t2a.models import AssemblyPlan

__all__ = [
    "CSV_COLUMNS",
    "CUBE_COLOR",
    "PANEL_COLOR",
    "assembly_scene",
    "components_csv",
    "export_plan",
    "load_plan",
    "plan_json",
    "render_assembly",
    "save_assembly_glb",
    "save_components_csv",
    "save_plan",
]

#: RGBA of cubes and panels in the GLB and the picture.
CUBE_COLOR = (176, 184, 196, 255)
PANEL_COLOR = (232, 140, 48, 255)

#: Columns of ``components.csv``.
CSV_COLUMNS = (
    "step",
    "kind",
    "t",
    "s",
    "x",
    "y",
    "z",
    "rx",
    "ry",
    "rz",
    "approach_x",
    "approach_y",
    "approach_z",
    "i",
    "j",
    "k",
    "face",
    "label",
)

# 8 corners of the unit box and its 12 outward-wound triangles
_CORNERS = np.array(
    [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)],
    dtype=float,
)
_TRIANGLES = np.array(
    [
        [0, 1, 3], [0, 3, 2],  # -x
        [4, 6, 7], [4, 7, 5],  # +x
        [0, 4, 5], [0, 5, 1],  # -y
        [2, 3, 7], [2, 7, 6],  # +y
        [0, 2, 6], [0, 6, 4],  # -z
        [1, 5, 7], [1, 7, 3],  # +z
    ]
)  # fmt: skip


def plan_json(plan: AssemblyPlan, *, indent: int | None = None) -> str:
    """The text of ``plan.json``: the model JSON plus the lists ``C``, ``T`` and ``S``."""
    data: dict[str, Any] = json.loads(plan.model_dump_json())
    data["C"] = plan.coordinates.tolist()
    data["T"] = plan.types.tolist()
    data["S"] = plan.sources.tolist()
    return json.dumps(data, indent=indent)


def save_plan(plan: AssemblyPlan, path: str | os.PathLike[str]) -> Path:
    """Write ``plan.json`` atomically; returns its path."""
    return write_atomic(path, plan_json(plan, indent=1).encode("utf-8"))


def load_plan(path: str | os.PathLike[str]) -> AssemblyPlan:
    """Read a ``plan.json`` back into an `AssemblyPlan`.

    Raises:
        PlanError: the file is missing, is not JSON, or does not describe a plan
            (the message names the first field that is wrong).
    """
    from pydantic import ValidationError

    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise PlanError(f"cannot read the plan {path}: {exc.strerror}") from exc
    try:
        return AssemblyPlan.model_validate_json(text)
    except ValidationError as exc:
        err = exc.errors()[0]
        where = ".".join(str(p) for p in err["loc"]) or "the top level"
        raise PlanError(
            f"{path} is not a valid plan: {where}: {err['msg']}; write it with t2a's save_plan"
        ) from exc


def components_csv(plan: AssemblyPlan) -> str:
    """The components as CSV text (`CSV_COLUMNS`), one row per build step."""
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for step, c in enumerate(plan.components):
        writer.writerow(
            [
                step,
                c.kind,
                c.t,
                c.s,
                *(f"{v:.9g}" for v in c.pose),
                *(f"{v:.9g}" for v in c.approach),
                *c.voxel,
                c.face or "",
                "" if c.label is None else c.label,
            ]
        )
    return out.getvalue()


def save_components_csv(plan: AssemblyPlan, path: str | os.PathLike[str]) -> Path:
    """Write the components CSV atomically; returns its path."""
    return write_atomic(path, components_csv(plan).encode("utf-8"))


def _boxes_mesh(mins: np.ndarray, maxs: np.ndarray, color: tuple[int, ...]) -> Any:
    import trimesh

    n = len(mins)
    verts = mins[:, None, :] + _CORNERS[None, :, :] * (maxs - mins)[:, None, :]
    faces = _TRIANGLES[None, :, :] + 8 * np.arange(n)[:, None, None]
    mesh = trimesh.Trimesh(vertices=verts.reshape(-1, 3), faces=faces.reshape(-1, 3), process=False)
    rgba = np.tile(np.array(color, dtype=np.uint8), (len(mesh.faces), 1))
    mesh.visual = trimesh.visual.ColorVisuals(mesh, face_colors=rgba)
    return mesh


def assembly_scene(plan: AssemblyPlan) -> Any:
    """A `trimesh.Scene` with two meshes, ``cubes`` and ``panels`` (build frame, metres)."""
    import trimesh

    if not plan.components:
        raise PlanError("the plan has no component to show")
    mins, maxs, is_panel = component_boxes(plan)
    scene = trimesh.Scene()
    for name, sel, color in (
        ("cubes", ~is_panel, CUBE_COLOR),
        ("panels", is_panel, PANEL_COLOR),
    ):
        if sel.any():
            scene.add_geometry(_boxes_mesh(mins[sel], maxs[sel], color), node_name=name,
                               geom_name=name)  # fmt: skip
    return scene


def save_assembly_glb(plan: AssemblyPlan, path: str | os.PathLike[str]) -> Path:
    """Write ``assembly.glb`` atomically (cubes and panels coloured); returns its path."""
    data = assembly_scene(plan).export(file_type="glb")
    return write_atomic(path, bytes(data))


def render_assembly(
    plan: AssemblyPlan, *, size: int = 1024, view: Any = "isometric", **options: Any
) -> bytes:
    """A shaded axonometric PNG of the plan's components, cubes grey and panels orange.

    Args:
        plan: the plan to draw.
        size: width and height in pixels.
        view: a view name or a direction towards the viewer (see `t2a.render_boxes`).
        **options: passed on to `t2a.render_boxes` (``supersample``, ``outline``...).
    """
    from t2a.render.api import render_boxes

    if not plan.components:
        raise PlanError("the plan has no component to draw")
    mins, maxs, is_panel = component_boxes(plan)
    colors = np.where(is_panel[:, None], PANEL_COLOR, CUBE_COLOR).astype(np.uint8)
    return render_boxes(mins, maxs, colors, size=size, view=view, **options)


def export_plan(
    plan: AssemblyPlan, folder: str | os.PathLike[str], *, picture: bool = False
) -> dict[str, Path]:
    """Write ``plan.json``, ``components.csv``, ``assembly.glb`` and ``bom.json`` into a folder.

    Args:
        plan: the plan.
        folder: where to write (created if missing).
        picture: also write ``assembly.png`` through the renderer.

    Returns:
        File name -> path of every file written.
    """
    root = Path(folder)
    written = {
        "plan.json": save_plan(plan, root / "plan.json"),
        "components.csv": save_components_csv(plan, root / "components.csv"),
        "assembly.glb": save_assembly_glb(plan, root / "assembly.glb"),
        "bom.json": write_atomic(
            root / "bom.json", bill_of_materials(plan).model_dump_json(indent=1).encode()
        ),
    }
    if picture:
        written["assembly.png"] = write_atomic(root / "assembly.png", render_assembly(plan))
    return written
