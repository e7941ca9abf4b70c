"""The files of a plan: ``plan.json``, a CSV of components, ``assembly.glb``, a picture.

Every file is written atomically: to a temporary name in the same folder,
then renamed, so a reader never sees half a file and a failed write leaves
the previous file intact.

- ``plan.json``: ``format`` (``"t2a-plan"``) and ``format_version``, then the
  `AssemblyPlan` as its model JSON, with the paper's lists beside the
  components: ``C`` (n × 6 poses), ``T`` (types) and ``S`` (sources).
  `load_plan` (or ``AssemblyPlan.model_validate_json``) reads it back and
  checks that the lists agree with the components; `plan_schema` is its JSON
  schema (published as ``docs/schemas/plan.schema.json``).
- ``components.csv``: one row per component in build order.
- ``assembly.glb``: glTF, y-up; one node per component named by its build step
  (``step_0000_cube``), all sharing two meshes, ``cube`` and ``panel``.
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
from pydantic import BaseModel

from t2a._files import write_atomic
from t2a.assembly.bom import bill_of_materials
from t2a.assembly.components import component_boxes
from t2a.errors import PlanError
from t2a.models import AssemblyPlan
from t2a.models.plan import PLAN_FORMAT, PLAN_FORMAT_VERSION

__all__ = [
    "BUILD_TO_GLTF",
    "CSV_COLUMNS",
    "CUBE_COLOR",
    "PANEL_COLOR",
    "PLAN_FORMAT",
    "PLAN_FORMAT_VERSION",
    "assembly_scene",
    "components_csv",
    "export_plan",
    "load_plan",
    "plan_json",
    "plan_schema",
    "render_assembly",
    "save_assembly_glb",
    "save_components_csv",
    "save_plan",
    "save_plan_schema",
]

#: Rotation of the z-up build frame into glTF's y-up frame: (x, y, z) -> (x, z, -y).
#: ``assembly.glb`` and the run folder's ``mesh.glb`` both use it.
BUILD_TO_GLTF = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
BUILD_TO_GLTF.setflags(write=False)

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

# 8 corners of a unit box centred on the origin and its 12 outward-wound triangles
_CORNERS = np.array(
    [[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)],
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
    """The text of ``plan.json``: ``format`` and ``format_version``, the model JSON, and the
    lists ``C``, ``T`` and ``S``."""
    data: dict[str, Any] = {"format": PLAN_FORMAT, "format_version": PLAN_FORMAT_VERSION}
    data.update(json.loads(plan.model_dump_json()))
    data["C"] = plan.coordinates.tolist()
    data["T"] = plan.types.tolist()
    data["S"] = plan.sources.tolist()
    return json.dumps(data, indent=indent)


def save_plan(plan: AssemblyPlan, path: str | os.PathLike[str]) -> Path:
    """Write ``plan.json`` atomically; returns its path."""
    return write_atomic(path, plan_json(plan, indent=1).encode("utf-8"))


def load_plan(path: str | os.PathLike[str]) -> AssemblyPlan:
    """Read a ``plan.json`` back into an `AssemblyPlan`.

    Files written before ``plan.json`` had ``format`` and ``format_version`` are
    read as version 1.

    Raises:
        PlanError: the file is missing, is not JSON, is of another format or of a
            ``format_version`` newer than `PLAN_FORMAT_VERSION`, or does not
            describe a plan (the message names the first field that is wrong).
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
        if err["type"] == "plan_format":
            raise PlanError(f"cannot read {path}: {err['msg']}") from None
        where = ".".join(str(p) for p in err["loc"]) or "the top level"
        raise PlanError(
            f"{path} is not a valid plan: {where}: {err['msg']}; write it with t2a's save_plan"
        ) from exc


#: Units and meanings the model's own field descriptions leave out, for `plan_schema`.
_SCHEMA_NOTES: dict[str, dict[str, str]] = {
    "Component": {
        "kind": "structural cube or panel",
        "t": "the paper's type: 0 structural cube, 1 panel",
        "s": "source: 0 the S0 cube feeder, 1 the S1 panel stack",
        "pose": "the component's frame in the build frame: x, y, z (m), rotation vector (rad)",
        "approach": "unit vector of the final approach, build frame",
        "voxel": "(i, j, k) index of the cube (a panel: of the cube it covers)",
        "face": "the voxel face a panel covers (panels only)",
        "label": "the labeled region the panel covers",
    },
    "ComponentLibrary": {
        "cube_edge": "m",
        "panel_size": "width and height, m",
        "panel_thickness": "m",
        "cube_mass": "kg",
        "panel_mass": "kg",
    },
}
_FILE_PROPERTIES: dict[str, Any] = {
    "format": {"const": PLAN_FORMAT, "description": "what this file is"},
    "format_version": {
        "const": PLAN_FORMAT_VERSION,
        "description": "version of the format; readers refuse newer versions",
    },
    "C": {
        "type": "array",
        "items": {"type": "array", "items": {"type": "number"}, "minItems": 6, "maxItems": 6},
        "description": "the paper's C: every component's pose in build order (a view of "
        "components[*].pose; must agree with it)",
    },
    "T": {
        "type": "array",
        "items": {"enum": [0, 1]},
        "description": "the paper's T: every component's type (components[*].t)",
    },
    "S": {
        "type": "array",
        "items": {"enum": [0, 1]},
        "description": "every component's source (components[*].s)",
    },
}


def _array_schemas(models: list[type[BaseModel]], notes: dict[str, Any]) -> dict[str, Any]:
    """``{model name: {field: JSON schema}}`` of the numpy array fields, as nested lists."""
    from t2a.models.base import Array

    out: dict[str, dict[str, Any]] = {}
    for model in models:
        for name, info in model.model_fields.items():
            spec = next((m for m in info.metadata if isinstance(m, Array)), None)
            if spec is None:
                continue
            item: dict[str, Any] = {"type": "integer" if spec.dtype.kind in "iu" else "number"}
            for n in reversed(spec.shape):
                item = {"type": "array", "items": item}
                if n is not None:
                    item.update(minItems=n, maxItems=n)
            text = info.description or notes.get(model.__name__, {}).get(name)
            if text:
                item["description"] = text
            out.setdefault(model.__name__, {})[name] = item
    return out


def plan_schema() -> dict[str, Any]:
    """The JSON schema (draft 2020-12) of ``plan.json`` as `save_plan` writes it."""
    from pydantic.json_schema import GenerateJsonSchema

    from t2a.models import Cell, Component, ComponentLibrary, Gripper, Turntable

    class _Generate(GenerateJsonSchema):
        def encode_default(self, dft: Any) -> Any:
            return super().encode_default(dft.tolist() if isinstance(dft, np.ndarray) else dft)

    schema = AssemblyPlan.model_json_schema(schema_generator=_Generate)
    defs = schema["$defs"]
    arrays = _array_schemas([Component, ComponentLibrary, Cell, Gripper, Turntable], _SCHEMA_NOTES)
    for model, fields in arrays.items():
        for name, array in fields.items():
            prop = defs[model]["properties"][name]
            defaults = {k: prop[k] for k in ("title", "default") if k in prop}
            defs[model]["properties"][name] = {**defaults, **array}
    for model, fields in _SCHEMA_NOTES.items():
        for name, text in fields.items():
            prop = defs[model]["properties"][name]
            if "description" not in prop:
                prop["description"] = text
    schema["properties"] = {**_FILE_PROPERTIES, **schema["properties"]}
    schema["required"] = ["format", "format_version", *schema.get("required", ())]
    schema["title"] = f"t2a plan.json ({PLAN_FORMAT} version {PLAN_FORMAT_VERSION})"
    schema["description"] = (
        "An assembly plan: components in build order, the component library and the robot "
        "cell. Build frame: origin at the build plate centre, z up. Units: lengths in "
        "metres, angles in radians (rotations as rotation vectors), masses in kilograms, "
        "forces in newtons. Written by t2a.save_plan, read by t2a.load_plan, which also "
        "reads files without format and format_version (written by t2a before they existed)."
    )
    return {"$schema": "https://json-schema.org/draft/2020-12/schema", **schema}


def save_plan_schema(path: str | os.PathLike[str]) -> Path:
    """Write `plan_schema` as indented JSON (how ``docs/schemas/plan.schema.json`` is made)."""
    return write_atomic(path, (json.dumps(plan_schema(), indent=2) + "\n").encode("utf-8"))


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


def _box_mesh(size: tuple[float, float, float], color: tuple[int, ...]) -> Any:
    """One box of ``size`` centred on its frame's origin, every face ``color``."""
    import trimesh

    mesh = trimesh.Trimesh(vertices=_CORNERS * np.asarray(size), faces=_TRIANGLES, process=False)
    rgba = np.tile(np.array(color, dtype=np.uint8), (len(mesh.faces), 1))
    mesh.visual = trimesh.visual.ColorVisuals(mesh, face_colors=rgba)
    return mesh


def _node_matrices(plan: AssemblyPlan) -> np.ndarray:
    """(n, 4, 4) glTF node matrices: each component's pose, turned into glTF's y-up frame.

    Rounded to 1e-9 (a nanometre; a billionth of a radian) so the file says 0.35, not
    0.35000000000000003, and stays compact.
    """
    from scipy.spatial.transform import Rotation

    poses = plan.coordinates
    out = np.zeros((len(poses), 4, 4))
    out[:, :3, :3] = BUILD_TO_GLTF @ Rotation.from_rotvec(poses[:, 3:]).as_matrix()
    out[:, :3, 3] = poses[:, :3] @ BUILD_TO_GLTF.T
    out[:, 3, 3] = 1.0
    return np.round(out, 9) + 0.0  # + 0.0: no -0.0 in the file


def assembly_scene(plan: AssemblyPlan) -> Any:
    """A `trimesh.Scene` of the plan in glTF's y-up frame (metres), as ``assembly.glb`` holds it.

    The build frame (z up) is turned (x, y, z) -> (x, z, -y), as in the run
    folder's ``mesh.glb``. There is one node per component, in build order,
    named ``step_<step>_<cube|panel>`` (``step`` as in ``components.csv``, from
    0, zero-padded to 4 digits or more), with its pose as the node transform
    and ``extras`` holding its ``voxel`` and, for panels, ``face`` and
    ``label``. The nodes share two meshes, ``cube`` (grey) and ``panel``
    (orange), each one box in the component's own frame, so the file grows by
    one node, not one box, per component.
    """
    import trimesh

    if not plan.components:
        raise PlanError("the plan has no component to show")
    lib = plan.library
    w, h = lib.panel_size
    scene = trimesh.Scene()
    kinds = {"structural": "cube", "panel": "panel"}
    for geom, size, color in (
        ("cube", (lib.cube_edge,) * 3, CUBE_COLOR),
        ("panel", (w, h, lib.panel_thickness), PANEL_COLOR),
    ):
        if any(kinds[c.kind] == geom for c in plan.components):
            scene.geometry[geom] = _box_mesh(size, color)
    width = max(4, len(str(len(plan.components) - 1)))
    matrices = _node_matrices(plan)
    base = scene.graph.base_frame
    for step, (c, matrix) in enumerate(zip(plan.components, matrices)):
        geom = kinds[c.kind]
        extras: dict[str, Any] = {"voxel": list(c.voxel)}
        if c.face is not None:
            extras["face"] = c.face
        if c.label is not None:
            extras["label"] = c.label
        scene.graph.update(
            frame_from=base,
            frame_to=f"step_{step:0{width}d}_{geom}",
            matrix=matrix,
            geometry=geom,
            metadata=extras,
        )
    scene.metadata["t2a"] = {
        "up": "+y",
        "units": "m",
        "from_build_frame": "(x, y, z) -> (x, z, -y)",
        "components": len(plan.components),
    }
    return scene


def save_assembly_glb(plan: AssemblyPlan, path: str | os.PathLike[str]) -> Path:
    """Write ``assembly.glb`` atomically (see `assembly_scene`); returns its path."""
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
