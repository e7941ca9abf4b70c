"""The runs folder of `t2a serve`: which runs it holds, their files, and the writes.

Every conversation is a run folder directly inside the runs folder (``RUNS_DIR``
of ``t2a serve``), written and read with the library's own functions
(`t2a.Design.save`, `t2a.Design.load`, `t2a.pipeline.runlock.lock_run`), so a
folder made in the browser continues with ``t2a feedback`` and the other way
round. Names that come from a browser (a run's name, a file's name) are
checked against what is on disk and never joined into a path unchecked: a run
is a plain folder name inside the runs folder, a download is a file t2a writes
(`t2a.pipeline.runswap.is_t2a_file`).

The writes (`create_run`, `revise_run`) run in a job's worker thread
(`t2a.serve.jobs`) and hold the run's lock from reading to saving; a run that
another process holds is refused at once (`RunBusy`), and a change sent from a
page that shows an older state of the run is refused too (`RunChanged`), so a
revision is never applied to something the person did not see.
"""

from __future__ import annotations

import hashlib
import json
import tempfile
import threading
from collections import OrderedDict
from collections.abc import Callable, Iterator
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from t2a.errors import RunFolderError, T2AError
from t2a.serve.jobs import RunBusy

if TYPE_CHECKING:
    from t2a.pipeline.design import Design
    from t2a.serve.jobs import Job

__all__ = [
    "DesignCache",
    "RunChanged",
    "RunInfo",
    "UnknownRun",
    "create_run",
    "download_path",
    "list_runs",
    "new_run_folder",
    "revise_run",
    "run_files",
    "run_folder",
]

#: Seconds a write waits for the run's lock before telling the person it is busy.
LOCK_WAIT = 1.0


class UnknownRun(T2AError):
    """A run or file name from the browser that names nothing this server shows."""


class RunChanged(T2AError):
    """A change sent from a page that showed an older state of the run."""


@dataclass(frozen=True)
class RunInfo:
    """One run folder as the home page lists it.

    Attributes:
        name: the folder's name in the runs folder.
        prompt: what was asked for.
        modified: when it was last saved (seconds since the epoch).
        revision: the assignment revision in force.
        stable: the finished structure stands (None if unknown).
        feasible: the robot check passed (None if not run).
    """

    name: str
    prompt: str
    modified: float
    revision: int
    stable: bool | None
    feasible: bool | None


_infos: dict[Path, tuple[tuple[int, int], RunInfo]] = {}
_infos_lock = threading.Lock()


def list_runs(runs_dir: Path) -> list[RunInfo]:
    """The run folders directly inside ``runs_dir``, the last saved first.

    Folders that are not runs (no readable ``design.json`` of a t2a run) and
    hidden ones (a save's staging folder) are left out. Each ``design.json``
    is read again only when it changed.
    """
    out = []
    for folder in sorted(runs_dir.iterdir()) if runs_dir.is_dir() else ():
        if folder.name.startswith(".") or not folder.is_dir():
            continue
        info = _run_info(folder)
        if info is not None:
            out.append(info)
    return sorted(out, key=lambda r: r.modified, reverse=True)


def _run_info(folder: Path) -> RunInfo | None:
    path = folder / "design.json"
    try:
        stat = path.stat()
    except OSError:
        return None
    key = (stat.st_mtime_ns, stat.st_size)
    with _infos_lock:
        known = _infos.get(folder)
    if known is not None and known[0] == key:
        return known[1]
    from t2a.pipeline.runstate import FORMAT

    try:
        data = json.loads(path.read_bytes())
        summary = data.get("summary", {})
        info = RunInfo(
            name=folder.name,
            prompt=str(data["prompt"]),
            modified=stat.st_mtime,
            revision=int(summary.get("revision", 0)),
            stable=summary.get("stable"),
            feasible=summary.get("feasible"),
        )
    except (OSError, ValueError, KeyError, TypeError, AttributeError):
        return None
    if data.get("format") != FORMAT:
        return None
    with _infos_lock:
        _infos[folder] = (key, info)
    return info


def run_folder(runs_dir: Path, name: str) -> Path:
    """The run folder called ``name`` inside ``runs_dir`` (one that holds a ``design.json``).

    Raises:
        UnknownRun: ``name`` is not a plain folder name, or no run folder has it.
    """
    plain = name not in ("", ".", "..") and "/" not in name and "\\" not in name
    folder = runs_dir / name
    # design.json is read (and checked) when the run is loaded; here it only has to be there
    if not plain or name.startswith(".") or not (folder / "design.json").is_file():
        raise UnknownRun(
            f"there is no run called {name!r} in {runs_dir}; the home page lists the runs"
        )
    return folder


def new_run_folder(runs_dir: Path, prompt: str) -> Path:
    """A new, empty folder for a run of ``prompt``: its words, numbered when taken
    (``make-me-a-chair``, ``make-me-a-chair-2``, ...)."""
    from t2a._text import slug

    base = slug(prompt)
    runs_dir.mkdir(parents=True, exist_ok=True)
    for n in range(1, 10_000):
        folder = runs_dir / (base if n == 1 else f"{base}-{n}")
        try:
            folder.mkdir()
        except FileExistsError:
            continue
        return folder
    raise RunFolderError(f"{runs_dir} has 10,000 runs called {base}; move some away")


def run_files(folder: Path) -> list[tuple[str, int]]:
    """The files t2a wrote in run ``folder`` (name, size in bytes), by name."""
    return [
        (p.name, p.stat().st_size)
        for p in sorted(folder.iterdir())
        if _downloadable(p.name) and p.is_file() and not p.is_symlink()
    ]


def _downloadable(name: str) -> bool:
    from t2a.pipeline.runswap import is_t2a_file

    return not name.startswith(".") and is_t2a_file(name)


def download_path(folder: Path, name: str) -> Path:
    """The file ``name`` of run ``folder``, if it is one t2a wrote there.

    Raises:
        UnknownRun: ``name`` is a path, not a file t2a writes, or not in the folder.
    """
    path = folder / name
    if "/" in name or "\\" in name or not _downloadable(name) or not path.is_file():
        listed = ", ".join(n for n, _ in run_files(folder))
        raise UnknownRun(f"run {folder.name!r} has no file {name!r} to download; it has: {listed}")
    if path.is_symlink():
        raise UnknownRun(f"{name!r} in run {folder.name!r} is a link; only files are served")
    return path


@contextmanager
def _holding(folder: Path, timeout: float) -> Iterator[None]:
    """Hold ``folder``'s lock; one that stays busy for ``timeout`` s is `RunBusy`."""
    from t2a.pipeline.runlock import lock_run

    with ExitStack() as stack:
        try:
            stack.enter_context(lock_run(folder, timeout=timeout))
        except RunFolderError as exc:  # lock_run's only error: busy
            raise RunBusy(f"this run is busy: {exc}") from None
        yield


def create_run(
    folder: Path,
    prompt: str,
    options: dict[str, Any],
    job: Job,
    *,
    mesh: tuple[str, bytes] | None = None,
) -> Design:
    """Run the pipeline into the new, empty run ``folder`` (from `new_run_folder`).

    Args:
        folder: where the run is saved; removed again when the run fails.
        prompt: what to build, or what ``mesh`` is.
        options: `t2a.DesignOptions` fields.
        job: the job whose progress the stages report.
        mesh: ``(file type, bytes)`` of an uploaded mesh (checked already), which is
            used instead of a generator; the file is called ``upload.<type>`` in the run.
    """
    from t2a.pipeline.design import Design

    try:
        with _holding(folder, LOCK_WAIT):
            if mesh is None:
                design = Design.from_prompt(prompt, progress=job.progress, **options)
            else:
                with tempfile.TemporaryDirectory(prefix="t2a-upload-") as tmp:
                    path = Path(tmp) / f"upload.{mesh[0]}"
                    path.write_bytes(mesh[1])
                    design = Design.from_mesh(path, prompt, progress=job.progress, **options)
            design.save(folder)
    except BaseException:
        if folder.is_dir() and not any(folder.iterdir()):
            folder.rmdir()
        raise
    return design


def revise_run(folder: Path, seen: str | None, job: Job, change: Callable[[Design], Any]) -> Design:
    """Load run ``folder``, apply ``change`` (feedback or undo) and save it, under its lock.

    Args:
        folder: the run folder.
        seen: the `design_digest` of the state the person's page showed; None to
            skip the check.
        job: the job whose progress ``change`` may report.
        change: what to do to the loaded design, e.g. ``lambda d: d.undo()``.

    Raises:
        RunBusy: another process is writing the run.
        RunChanged: the run was changed since the page showed it.
    """
    from t2a.pipeline.design import Design

    with _holding(folder, LOCK_WAIT):
        design = Design.load(folder)
        if seen is not None and design_digest(design) != seen:
            rev = design.assignment
            said = f" ({rev.feedback!r})" if rev.feedback else ""
            raise RunChanged(
                f"this run changed since your page showed it: it is now at revision "
                f"{rev.revision}{said}; reload the page, look at it, and send your change again"
            )
        change(design)
        design.save(folder)
    return design


def design_digest(design: Design) -> str | None:
    """The sha256 of the ``design.json`` ``design`` was loaded from or saved as."""
    return None if design.saved_as is None else design.saved_as[1]


class DesignCache:
    """The designs pages show, loaded once per state of their run folder.

    A run whose lock another writer holds is shown as last loaded (`get` says
    it is busy); pages never wait for a writer.
    """

    def __init__(self, size: int = 16) -> None:
        self._size = size
        self._designs: OrderedDict[Path, Design] = OrderedDict()
        self._lock = threading.Lock()

    def put(self, folder: Path, design: Design) -> None:
        """Remember ``design`` as the state of ``folder`` (after a save)."""
        with self._lock:
            self._designs[folder.resolve()] = design
            self._designs.move_to_end(folder.resolve())
            while len(self._designs) > self._size:
                self._designs.popitem(last=False)

    def get(self, folder: Path) -> tuple[Design, bool]:
        """The design in ``folder`` and whether its lock is busy (then it may be older).

        Raises:
            RunBusy: the run is being written and was never loaded before.
            RunFolderError: the folder is not a readable run.
        """
        from t2a.pipeline.design import Design

        key = folder.resolve()
        with self._lock:
            known = self._designs.get(key)
        try:
            with _holding(key, 0.0):
                now = hashlib.sha256((key / "design.json").read_bytes()).hexdigest()
                if known is not None and design_digest(known) == now:
                    return known, False
                design = Design.load(key)
        except RunBusy:
            if known is None:
                raise
            return known, True
        except OSError as exc:
            raise RunFolderError(f"{key} cannot be read ({exc}); is it a run folder?") from None
        self.put(key, design)
        return design, False
