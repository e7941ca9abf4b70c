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
    simulation.json  the last simulation's measurements (after `t2a simulate`)
    vlm_log.jsonl    every model exchange (never an API key)
    parts.json       the part program the mesh was built from (generators parts, file-parts)
    built_plan.json  the plan standing on the plate (after `t2a built`)
    edit.json, edit_check.json, edit.script   the edit from it to the current plan, its
                     robot check and URScript (as program.script: only when it passed)
    disassembly.json, disassembly_check.json, disassembly.script   the same for taking
                     the built object apart (after `t2a disassemble`)
    report.html      what a person reads

Every file is serialized from one value, the design's
`t2a.pipeline.runstate.RunState`, and the report is rendered from that value
too. A save replaces the folder whole (`t2a.pipeline.runswap`): a failure or a
killed process never leaves a half-written folder that looks whole, files a
user added to the folder are kept, and one writer at a time holds the folder's
lock (`t2a.pipeline.runlock`). A folder that is not empty and not a run folder
is refused unless ``force``. Everything read back is checked: paths must stay
inside the folder and every field must have its type.
"""

from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path
from typing import TYPE_CHECKING, Any

from t2a.errors import RunFolderError, T2AError
from t2a.models import LabeledFaces, VoxelGrid
from t2a.models.images import Images
from t2a.pipeline.meshfile import mesh_from_glb
from t2a.pipeline.options import PARTS_FILE, DesignOptions
from t2a.pipeline.runlock import lock_run
from t2a.pipeline.runstate import FORMAT, FORMAT_VERSION, run_state
from t2a.pipeline.runswap import (
    discard_staging,
    is_t2a_file,
    new_staging,
    recover,
    swap_into_place,
)

if TYPE_CHECKING:
    from t2a.pipeline.design import Design

__all__ = [
    "FORMAT",
    "FORMAT_VERSION",
    "check_target",
    "is_run_folder",
    "load_design",
    "save_design",
]


def save_design(
    design: Design, folder: Path, *, force_program: bool = False, force: bool = False
) -> Path:
    """Write ``design`` into ``folder`` (created, or replaced as a whole).

    Args:
        design: a design that ran at least through planning.
        folder: the run folder.
        force_program: write ``program.script`` even when the robot check failed.
        force: also write into a folder that is not empty and not a run folder
            (its files are kept).

    Returns:
        The folder.

    Raises:
        RunFolderError: ``folder`` is a file, a folder of other things (without
            ``force``), busy, or was changed by someone else since ``design``
            was loaded from it.
    """
    from t2a.pipeline.html_report import write_report

    state = run_state(design, force_program=force_program)
    folder = Path(folder).resolve()
    with lock_run(folder):
        recover(folder)
        check_target(folder, force=force)
        _check_unchanged(design, folder)
        staging = new_staging(folder)
        try:
            files = state.files()
            for name, data in files.items():
                (staging / name).write_bytes(data)
            write_report(state, staging)
            swap_into_place(staging, folder)
        except BaseException:
            discard_staging(folder)
            raise
    design.saved_as = (folder, _digest(files["design.json"]))
    return folder


def is_run_folder(folder: Path) -> bool:
    """True when ``folder`` holds a ``design.json`` of a t2a run (of any version)."""
    try:
        data = json.loads((folder / "design.json").read_bytes())
    except (OSError, ValueError):
        return False
    return isinstance(data, dict) and data.get("format") == FORMAT


def check_target(folder: Path, *, force: bool = False) -> None:
    """Refuse a save target that would lose something: a file, or a folder of other
    things (unless ``force``, and even then when it holds files named as t2a's)."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise RunFolderError(
            f"{folder} is a file, not a folder; give a folder for the run (--out DIR)"
        )
    if not folder.is_dir() or not any(folder.iterdir()) or is_run_folder(folder):
        return
    if not force:
        raise RunFolderError(
            f"{folder} is not empty and is not a t2a run folder; t2a will not write into it. "
            f"Give a new or empty folder, or add the run to this one with --force "
            f"(force=True): its files are kept"
        )
    clash = sorted(p.name for p in folder.iterdir() if is_t2a_file(p.name))
    if clash:
        raise RunFolderError(
            f"{folder} already has files named as t2a's ({', '.join(clash[:5])}) that t2a "
            f"did not write; move them away or give another folder"
        )


def _digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _check_unchanged(design: Design, folder: Path) -> None:
    """Refuse to overwrite a run someone else saved since ``design`` was read from it."""
    if design.saved_as is None or design.saved_as[0] != folder:
        return
    try:
        now = _digest((folder / "design.json").read_bytes())
    except OSError:
        return
    if now != design.saved_as[1]:
        raise RunFolderError(
            f"{folder} was changed by another t2a process since this design was loaded from "
            f"it; load it again (Design.load) and repeat the change, so that neither is lost"
        )


def _read_json(path: Path) -> dict[str, Any]:
    try:
        raw = path.read_bytes()
        data = json.loads(raw.decode("utf-8"))
    except FileNotFoundError:
        raise RunFolderError(
            f"{path.parent} is not a run folder (no design.json); make one with `t2a run`"
        ) from None
    except UnicodeDecodeError as exc:
        raise RunFolderError(
            f"{path} is not UTF-8 text (byte {exc.start}); re-run the design"
        ) from None
    except json.JSONDecodeError as exc:
        raise RunFolderError(f"{path} is not valid JSON ({exc}); re-run the design") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise RunFolderError(f"{path} is not a t2a run (format {FORMAT!r} expected)")
    version = data.get("format_version", 0)
    if not isinstance(version, int) or isinstance(version, bool):
        raise RunFolderError(
            f"{path} is damaged (format_version must be an integer, got {version!r}); "
            f"re-run the design"
        )
    if version > FORMAT_VERSION:
        raise RunFolderError(
            f"{path} was written by a newer t2a (run format {version}); upgrade t2a"
        )
    return data


def _inside(folder: Path, name: Any) -> Path:
    """``folder / name`` for a plain file name read from design.json; nothing outside."""
    if not isinstance(name, str) or Path(name).name != name or name in ("", ".", ".."):
        raise RunFolderError(
            f"{folder}/design.json names a file {name!r} outside the run folder; "
            f"a run folder only refers to its own files: re-run the design"
        )
    return folder / name


def _timings(folder: Path, value: Any) -> dict[str, float]:
    ok = isinstance(value, dict) and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in value.values()
    )
    if not ok:
        raise RunFolderError(
            f"{folder}/design.json is damaged (timings must map stage names to seconds, "
            f"got {str(value)[:60]!r}); re-run the design"
        )
    return {str(k): float(v) for k, v in value.items()}


def _simulation(folder: Path) -> dict[str, Any]:
    """The measurements of ``simulation.json``: a JSON object."""
    try:
        data = json.loads((folder / "simulation.json").read_bytes().decode("utf-8"))
    except ValueError:  # not UTF-8, not JSON
        data = None
    if not isinstance(data, dict):
        raise RunFolderError(
            f"{folder}/simulation.json is damaged (a JSON object expected); "
            f"simulate the design again (`t2a simulate`)"
        )
    return data


def load_design(cls: type[Design], folder: Path) -> Design:
    """Read a run folder written by `save_design` (no stage is re-run).

    A save that was killed part way is finished or undone first (`recover`).
    """
    folder = Path(folder).resolve()
    if folder.exists() and not folder.is_dir():
        raise RunFolderError(f"{folder} is a file, not a run folder; give the run's folder")
    with lock_run(folder):
        recover(folder)
        return _read_design(cls, folder)


def _read_design(cls: type[Design], folder: Path) -> Design:
    import t2a
    from t2a.assembly.export import load_plan
    from t2a.models.feasibility import FeasibilityReport
    from t2a.models.stability import StabilityReport
    from t2a.pipeline.edits import read_built
    from t2a.pipeline.repair import restore_repairs
    from t2a.pipeline.scale import ScaleChoice
    from t2a.render.views import LabelViews

    data = _read_json(folder / "design.json")
    try:
        design = cls(data["prompt"], DesignOptions.model_validate(data["options"]))
        design.grid = VoxelGrid.model_validate(data["grid"])
        if data.get("scale") is not None:  # absent from folders saved before it was kept
            design.scale = ScaleChoice.model_validate(data["scale"])
        design.faces = LabeledFaces.model_validate(data["faces"])
        design.history = t2a.History.from_dict(data["history"])
        design.timings = _timings(folder, data.get("timings", {}))
        restore_repairs(design, data.get("summary", {}))
        design.mesh = mesh_from_glb((folder / "mesh.glb").read_bytes(), source="mesh.glb")
        design.plan = load_plan(folder / "plan.json")
        label_files = data.get("label_files", [])
        if not isinstance(label_files, list):
            raise RunFolderError(f"{folder}/design.json is damaged (label_files is not a list)")
        labels = tuple(_inside(folder, name).read_bytes() for name in label_files)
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
                (folder / "feasibility.json").read_bytes()
            )
        if (folder / "simulation.json").exists():
            design.simulation = _simulation(folder)
        read_built(design, folder, data.get("built"))  # None in folders saved before it
    except FileNotFoundError as exc:
        raise RunFolderError(
            f"{folder} is incomplete: {Path(exc.filename).name} is missing; re-run the design"
        ) from None
    except RunFolderError:
        raise
    except T2AError as exc:  # a part that does not parse: say which run it is
        raise RunFolderError(f"{folder} is damaged ({exc}); re-run the design") from None
    except (KeyError, ValueError, TypeError, AttributeError) as exc:
        what = f"no {exc} field" if isinstance(exc, KeyError) else str(exc)
        raise RunFolderError(
            f"{folder}/design.json is damaged ({what[:200]}); re-run the design"
        ) from None
    if (folder / "vlm_log.jsonl").exists():
        shutil.copyfile(folder / "vlm_log.jsonl", design.vlm_log)
    if (folder / PARTS_FILE).exists():
        shutil.copyfile(folder / PARTS_FILE, design.part_program)
    design.saved_as = (folder, _digest((folder / "design.json").read_bytes()))
    design.remember_checks()
    return design
