"""Replacing a run folder whole, keeping the files a user added, and recovering.

A save writes the new run into ``.NAME.t2a-new`` beside the folder and marks it
complete (``.t2a-complete``, written last). Then, holding the folder's lock
(`t2a.pipeline.runlock`):

1. the folder, if any, is renamed to ``.NAME.t2a-old``;
2. the new run is renamed to the folder's name;
3. every entry of the old folder that t2a did not write (`is_t2a_file`) is
   moved into the new folder, and the old folder is removed.

A process killed at any point leaves a state `recover` finishes the next
time the folder is saved or loaded: before step 1 the folder is the earlier run
(a stale ``.t2a-new`` is removed); between 1 and 2 the complete new run is
renamed into place; after 2 the user's files still in ``.t2a-old`` are moved
over. So a folder is always the earlier run or the new one, never neither, and
t2a only ever replaces what it wrote.
"""

from __future__ import annotations

import fnmatch
import os
import shutil
from pathlib import Path

__all__ = [
    "T2A_FILES",
    "discard_staging",
    "is_t2a_file",
    "new_staging",
    "recover",
    "swap_into_place",
]

#: Names (glob patterns) of the entries t2a writes in a run folder; anything else
#: in it is the user's and is kept when the run is saved again.
T2A_FILES = (
    "design.json",
    "mesh.glb",
    "view.png",
    "labels_*.png",
    "assembly.glb",
    "assembly.png",
    "plan.json",
    "components.csv",
    "bom.json",
    "feasibility.json",
    "program.script",
    "simulation.json",
    "vlm_log.jsonl",
    "parts.json",
    "built_plan.json",
    "edit.json",
    "edit_check.json",
    "edit.script",
    "disassembly.json",
    "disassembly_check.json",
    "disassembly.script",
    "report.html",
    ".*.tmp",  # a write_atomic temporary left by a killed write
)
_COMPLETE = ".t2a-complete"


def is_t2a_file(name: str) -> bool:
    """True when a run folder entry called ``name`` is one t2a writes (and may replace)."""
    return name == _COMPLETE or any(fnmatch.fnmatchcase(name, p) for p in T2A_FILES)


def _staging(folder: Path) -> Path:
    return folder.parent / f".{folder.name}.t2a-new"


def _old(folder: Path) -> Path:
    return folder.parent / f".{folder.name}.t2a-old"


def new_staging(folder: Path) -> Path:
    """An empty staging folder for the next run of ``folder`` (call with the lock held)."""
    staging = _staging(folder)
    shutil.rmtree(staging, ignore_errors=True)
    staging.mkdir(parents=True)
    return staging


def discard_staging(folder: Path) -> None:
    """Remove the staging folder of ``folder`` after a failed save."""
    shutil.rmtree(_staging(folder), ignore_errors=True)


def swap_into_place(staging: Path, folder: Path) -> None:
    """Mark ``staging`` complete and make it ``folder`` (steps 1-3 above)."""
    (staging / _COMPLETE).touch()
    if folder.exists():
        os.replace(folder, _old(folder))
    os.replace(staging, folder)
    _finish(folder)


def recover(folder: Path) -> str | None:
    """Finish or undo a save that was killed part way (call with the lock held).

    Returns:
        What was done, for a message, or None when there was nothing to do.
    """
    staging, old = _staging(folder), _old(folder)
    done = None
    if not folder.exists():
        if (staging / _COMPLETE).exists():
            os.replace(staging, folder)
            done = f"restored {folder} from the complete save that was interrupted"
        elif old.is_dir():
            os.replace(old, folder)
            done = f"restored the earlier run of {folder}"
    if old.is_dir():
        _finish(folder)
        done = done or f"moved your files in {folder} back after an interrupted save"
    if staging.exists():
        shutil.rmtree(staging, ignore_errors=True)
    return done


def _finish(folder: Path) -> None:
    """Step 3: bring the user's entries over from the old folder, then remove it."""
    old = _old(folder)
    (folder / _COMPLETE).unlink(missing_ok=True)
    if not old.is_dir():
        return
    for entry in old.iterdir():
        if not is_t2a_file(entry.name) and not (folder / entry.name).exists():
            os.replace(entry, folder / entry.name)
    shutil.rmtree(old, ignore_errors=True)
