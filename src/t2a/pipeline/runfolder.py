"""Run folders: write a `Design` atomically, read it back, continue it.

A run folder holds (see ``docs/pipeline.md``)::

    design.json      prompt, options, versions, stage timings, assignment history,
                     the voxel grid and labeled faces (reloading never re-voxelizes)
    mesh.glb         the normalized mesh (glTF, y up)
    view.png         shaded axonometric view (VLM task 1 input)
    labels_*.png     labeled views (VLM tasks 2 and 3 input)
    assembly.glb     cubes and panels, coloured (and assembly.png, a picture of them)
    plan.json        the AssemblyPlan (C, T, sources, sequence)
    components.csv   one row per component
    bom.json         bill of materials
    feasibility.json the robot check and the checked motion that executors run
    program.script   URScript for the cell (only when the robot check passed, or forced;
                     none when the check was skipped)
    vlm_log.jsonl    every model exchange (never an API key)
    report.html      what a person reads

The folder is first written under a temporary name beside the target and then
renamed into place, so a failure never leaves a half-written folder that looks
whole; an earlier folder of the same name is replaced only once the new one is
complete.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

from t2a.errors import RunFolderError, T2AError
from t2a.models import LabeledFaces, VoxelGrid
from t2a.pipeline.meshfile import mesh_from_glb, mesh_to_glb
from t2a.pipeline.options import DesignOptions
from t2a.reason.context import Images

if TYPE_CHECKING:
    from t2a.pipeline.design import Design

__all__ = ["FORMAT", "FORMAT_VERSION", "load_design", "save_design"]

FORMAT = "t2a-run"
FORMAT_VERSION = 1


def _label_file(index: int, view: str) -> str:
    safe = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in view)
    return f"labels_{index + 1}_{safe}.png"


def _design_json(design: Design, label_files: list[str]) -> dict[str, Any]:
    import t2a

    assert design.grid is not None and design.faces is not None
    views = design.images.label_views if design.images is not None else None
    return {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "t2a_version": t2a.__version__,
        "prompt": design.prompt,
        "options": design.options.model_dump(mode="json"),
        "timings": design.timings,
        "history": design.history.to_dict(),
        "grid": design.grid.model_dump(mode="json"),
        "faces": design.faces.model_dump(mode="json"),
        "label_files": label_files,
        "label_views": (
            views.model_dump(mode="json", exclude={"images"}) if views is not None else None
        ),
        "stability": (
            design.stability.model_dump(mode="json") if design.stability is not None else None
        ),
        "feasible": design.feasible,
        "summary": design.summary(),
    }


def save_design(design: Design, folder: Path, *, force_program: bool = False) -> Path:
    """Write ``design`` into ``folder`` (created or replaced as a whole).

    Args:
        design: a design that ran at least through planning.
        folder: the run folder.
        force_program: write ``program.script`` even when the robot check failed.

    Returns:
        The folder.
    """
    from t2a.assembly.export import export_plan
    from t2a.pipeline.program import write_program
    from t2a.pipeline.report import write_report

    if design.grid is None or design.faces is None or design.plan is None:
        raise RunFolderError("this design has not been planned yet; nothing to save")
    folder = folder.resolve()
    folder.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", dir=folder.parent))
    try:
        assert design.mesh is not None
        (staging / "mesh.glb").write_bytes(mesh_to_glb(design.mesh))
        label_files: list[str] = []
        if design.images is not None:
            (staging / "view.png").write_bytes(design.images.view)
            names = (
                design.images.label_views.views
                if design.images.label_views is not None
                else tuple(str(i) for i in range(len(design.images.labels)))
            )
            for i, (png, view) in enumerate(zip(design.images.labels, names)):
                label_files.append(_label_file(i, view))
                (staging / label_files[-1]).write_bytes(png)
        export_plan(design.plan, staging, picture=True)
        if design.feasibility is not None:
            (staging / "feasibility.json").write_text(
                design.feasibility.model_dump_json(), encoding="utf-8"
            )
        if design.vlm_log.exists():
            shutil.copyfile(design.vlm_log, staging / "vlm_log.jsonl")
        if design.feasible or (design.feasible is False and force_program):
            write_program(design, staging / "program.script", force=force_program)
        (staging / "design.json").write_text(
            json.dumps(_design_json(design, label_files), indent=1), encoding="utf-8"
        )
        write_report(design, staging)
        _swap_into_place(staging, folder)
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    return folder


def _swap_into_place(staging: Path, folder: Path) -> None:
    os.chmod(staging, 0o755)
    if folder.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{folder.name}.old.", dir=folder.parent))
        os.rmdir(old)
        os.replace(folder, old)
        os.replace(staging, folder)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.replace(staging, folder)


def _read_json(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise RunFolderError(
            f"{path.parent} is not a run folder (no design.json); make one with `t2a run`"
        ) from None
    except json.JSONDecodeError as exc:
        raise RunFolderError(f"{path} is not valid JSON ({exc}); re-run the design") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise RunFolderError(f"{path} is not a t2a run (format {FORMAT!r} expected)")
    if data.get("format_version", 0) > FORMAT_VERSION:
        raise RunFolderError(
            f"{path} was written by a newer t2a (run format {data['format_version']}); upgrade t2a"
        )
    return data


def load_design(cls: type[Design], folder: Path) -> Design:
    """Read a run folder written by `save_design` (no stage is re-run)."""
    import t2a
    from t2a.assembly.export import load_plan
    from t2a.assembly.stability import StabilityReport
    from t2a.render.views import LabelViews
    from t2a.robot.report import FeasibilityReport

    data = _read_json(folder / "design.json")
    try:
        design = cls(data["prompt"], DesignOptions.model_validate(data["options"]))
        design.grid = VoxelGrid.model_validate(data["grid"])
        design.faces = LabeledFaces.model_validate(data["faces"])
        design.history = t2a.History.from_dict(data["history"])
        design.timings = {k: float(v) for k, v in data.get("timings", {}).items()}
        design.mesh = mesh_from_glb((folder / "mesh.glb").read_bytes(), source="mesh.glb")
        design.plan = load_plan(folder / "plan.json")
        labels = tuple((folder / name).read_bytes() for name in data.get("label_files", []))
        views = None
        if data.get("label_views") is not None:
            views = LabelViews.model_validate({**data["label_views"], "images": labels})
        if (folder / "view.png").exists():
            design.images = Images(
                view=(folder / "view.png").read_bytes(), labels=labels, label_views=views
            )
        if data.get("stability") is not None:
            design.stability = StabilityReport.model_validate(data["stability"])
        if (folder / "feasibility.json").exists():
            design.feasibility = FeasibilityReport.model_validate_json(
                (folder / "feasibility.json").read_text(encoding="utf-8")
            )
    except FileNotFoundError as exc:
        raise RunFolderError(
            f"{folder} is incomplete: {Path(exc.filename).name} is missing; re-run the design"
        ) from None
    except (KeyError, ValueError) as exc:
        if isinstance(exc, T2AError):
            raise
        raise RunFolderError(
            f"{folder}/design.json is damaged ({exc}); re-run the design"
        ) from None
    if (folder / "vlm_log.jsonl").exists():
        shutil.copyfile(folder / "vlm_log.jsonl", design.vlm_log)
    design.remember_checks()
    return design
