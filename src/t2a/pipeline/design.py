"""`Design`: one object from a sentence (or a mesh) to a checked robot plan.

``Design.from_prompt`` runs generate → normalize → voxelize → label → render →
assign → plan → stability → check; each stage's result is an attribute and its
wall time is in ``timings``; each backend (generator, renderer, assigner) is the
one the options name. ``execute`` runs the checked plan with any executor.
``feedback`` makes the next revision of the assignment (the cubes stay, the
panels change), ``undo`` steps back, ``save`` writes a run folder and ``load``
reads it back to continue the conversation.
"""

from __future__ import annotations

import shutil
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any

from t2a.errors import FeasibilityError, RenderError, StageError, T2AError
from t2a.models import AssemblyPlan, Assignment, LabeledFaces, Mesh, VoxelGrid
from t2a.models.images import Images
from t2a.pipeline.logdir import new_log_dir
from t2a.pipeline.options import PARTS_FILE, DesignOptions, assigner_call, generator_call
from t2a.providers.log import LOG_NAME

if TYPE_CHECKING:
    from t2a.pipeline.scale import ScaleChoice

__all__ = ["STAGES", "Design", "StageError"]

#: The stages of a run, in order.
STAGES = (
    "generate",
    "normalize",
    "voxelize",
    "label",
    "render",
    "assign",
    "plan",
    "stability",
    "check",
)

Progress = Callable[[str, str], None]


def _quiet(stage: str, event: str) -> None:
    """The default progress callback: says nothing."""


class Design:
    """One run of the pipeline and everything it produced.

    Attributes:
        prompt: the user's description of the object.
        options: the `DesignOptions` of the run.
        mesh: the normalized mesh at build size (build frame, metres).
        scale: the build size and why (`t2a.pipeline.scale.ScaleChoice`); None for a
            run folder saved before t2a recorded it.
        grid: the structural cubes.
        faces: the labeled exterior faces.
        images: shaded view and labeled views (`t2a.reason.context.Images`).
        history: the assignment revisions (`t2a.History`).
        plan: the `AssemblyPlan` of the current assignment.
        stability: the static check of the plan: its weight, and the load cases
            ``options.loads`` names (by default the loads of its use,
            `t2a.pipeline.use_loads`).
        feasibility: the robot check of the plan (None when not run).
        simulation: the measurements of the last simulation of this plan
            (`t2a.pipeline.simulate.simulate_design`), or None.
        built: the plan standing on the plate (`mark_built`), or None; built_revision
            the revision it was planned at.
        edit, edit_feasibility: the `t2a.EditPlan` from ``built`` to ``plan`` and its
            robot check (`t2a.pipeline.edits`), or None.
        disassembled: (`t2a.EditPlan`, `t2a.FeasibilityReport`) of `disassembly`, or None.
        timings: seconds per stage.
    """

    def __init__(self, prompt: str, options: DesignOptions) -> None:
        self.prompt = prompt
        self.options = options
        self.mesh: Mesh | None = None
        self.scale: ScaleChoice | None = None
        self.grid: VoxelGrid | None = None
        self.faces: LabeledFaces | None = None
        self.images: Images | None = None
        self.history: Any = None
        self.plan: AssemblyPlan | None = None
        self.stability: Any = None
        self.feasibility: Any = None
        self.simulation: dict[str, Any] | None = None
        self.built: AssemblyPlan | None = None
        self.built_revision: int | None = None
        self.edit: Any = None
        self.edit_feasibility: Any = None
        self.disassembled: tuple[Any, Any] | None = None
        self.timings: dict[str, float] = {}
        #: the mesh as generated or loaded, before normalizing (None after `load`); the
        #: ``scale`` repair re-runs from it
        self.source_mesh: Mesh | None = None
        #: the structure's move on the plate made by a ``place`` repair: (x m, y m, yaw rad)
        self.placement: tuple[float, float, float] = (0.0, 0.0, 0.0)
        #: the repairs applied and proposed (`t2a.pipeline.repair.Repair`), oldest first
        self.repair_log: list[Any] = []
        self._repair_outcomes: list[Any] = []
        self._repaired_for: tuple[Any, tuple[str, ...] | None] | None = None
        # labels -> (plan, stability, feasibility): undo and repeated requests reuse them
        self._checked: dict[tuple[int, ...], tuple[Any, Any, Any]] = {}
        #: (run folder, sha256 of its design.json) of the last save or load, so that a
        #: save never overwrites a revision another process added meanwhile.
        self.saved_as: tuple[Path, str] | None = None
        self._log_dir = new_log_dir()

    # --- construction -----------------------------------------------------------------
    @classmethod
    def from_prompt(
        cls, prompt: str, *, progress: Progress | None = None, **options: Any
    ) -> Design:
        """Run the whole pipeline from a sentence.

        Args:
            prompt: what to build ("make me a chair").
            progress: called with ``(stage, "start" | "done")`` around each stage,
                and ``(stage, "k/n")`` as a long stage gets on (see docs/pipeline.md).
            **options: `DesignOptions` fields (generator, seed, assigner, vlm,
                model, pitch, cubes, height, cell, library, ...).

        Raises:
            PromptError: an empty prompt.
            StageError: a stage failed; ``.stage`` names it, the cause is chained.
        """
        design = cls(_check_prompt(prompt), _checked_options(options))
        design._run(None, progress or _quiet)
        return design

    @classmethod
    def from_mesh(
        cls,
        path: str | Path,
        prompt: str,
        *,
        progress: Progress | None = None,
        **options: Any,
    ) -> Design:
        """Run the pipeline on a mesh file; ``prompt`` says what the object is."""
        path = Path(path)
        opts = _checked_options({**options, "generator": "file", "mesh_file": path.name})
        design = cls(_check_prompt(prompt), opts)
        design._run(path, progress or _quiet)
        return design

    # --- stages -------------------------------------------------------------------------
    @contextmanager
    def _stage(self, name: str, progress: Progress) -> Iterator[None]:
        """Time stage ``name`` and report it to ``progress``; a failure becomes a `StageError`.

        A `T2AError` is wrapped with the stage's name, the cause chained. A
        `StageError` passes as it is: it already names its stage and, when a
        backend's own code raised (the backend base classes wrap that), the
        backend. Anything else is a bug in t2a and keeps its traceback.
        """
        progress(name, "start")
        start = time.perf_counter()
        try:
            yield
        except StageError:
            raise
        except T2AError as exc:
            raise StageError(name, exc) from exc
        self.timings[name] = time.perf_counter() - start
        progress(name, "done")

    def _run(self, mesh_path: Path | Mesh | None, progress: Progress) -> None:
        import t2a

        opts = self.options
        with self._stage("generate", progress):
            if isinstance(mesh_path, Mesh):
                raw = mesh_path
            elif mesh_path is not None:
                raw = t2a.load_mesh(mesh_path)
            else:
                raw = t2a.generate(
                    self.prompt,
                    generator=opts.generator,
                    seed=opts.seed,
                    **generator_call(opts, self._log_dir),
                )
            self.source_mesh = raw
        with self._stage("normalize", progress):
            self.mesh = t2a.normalize(raw, up=opts.up, units=opts.units)
        with self._stage("voxelize", progress):
            from t2a.pipeline.scale import fit_cell

            self.mesh, self.grid, self.scale = fit_cell(self.mesh, opts)
        with self._stage("label", progress):
            self.faces = t2a.label_faces(self.grid, approach_distance=opts.cell.safe_height)
        with self._stage("render", progress):
            self.images = self._render()
        with self._stage("assign", progress):
            first = t2a.assign(
                self.prompt,
                self.faces,
                method=opts.assigner,
                component=opts.component,
                images=self.images,
                grid=self.grid,
                mesh=self.mesh,
                renderer=opts.renderer,
                **assigner_call(opts, opts.assigner, self._log_dir),
            )
            self.history = t2a.History(first)
        self._plan_and_check(progress, replan=False)

    def _render(self) -> Images:
        """The shaded view and the labeled views, drawn by the renderer the options name."""
        from t2a.plugins import get_renderer
        from t2a.render.views import LabelViews

        assert self.mesh is not None and self.faces is not None
        renderer = get_renderer(self.options.renderer)
        size = self.options.image_size
        views = renderer.render_labels(self.faces, size=size)
        if not isinstance(views, LabelViews):
            raise RenderError(
                f"renderer {renderer.name!r} returned {type(views).__name__} from "
                f"render_labels, not a t2a.LabelViews"
            )
        return Images(
            view=renderer.render_mesh(self.mesh, size=size), labels=views.images, label_views=views
        )

    def _plan_and_check(self, progress: Progress, *, replan: bool) -> None:
        import t2a

        assert self.grid is not None and self.faces is not None
        opts = self.options
        labels = self.assignment.labels
        cached = self._checked.get(labels)
        if cached is None or cached[0] is not self.plan:
            self.simulation = None  # it measured another plan
        if cached is not None:
            self.plan, self.stability, self.feasibility = cached
            return
        with self._stage("plan", progress):
            if replan and self.plan is not None:
                from t2a.pipeline.repair_moves import replan_placed

                self.plan = replan_placed(
                    self.plan, self.grid, self.faces, self.assignment, self.placement
                )
            else:
                self.plan = t2a.plan_assembly(
                    self.grid, self.faces, self.assignment, cell=opts.cell, library=opts.library
                )
        with self._stage("stability", progress):
            from t2a.pipeline.use_loads import check_design

            self.stability = check_design(self, progress=partial(progress, "stability"))
        self.feasibility = None
        if opts.check_robot:
            self._check(progress)
        self.remember_checks()

    def _check(self, progress: Progress) -> None:
        """The robot check of the current plan, as the ``check`` stage."""
        import t2a

        with self._stage("check", progress):
            self.feasibility = t2a.check_plan(self.plan, self.options.cell)

    def remember_checks(self) -> None:
        """Keep the current plan and its checks for the current labels (undo reuses them)."""
        self._checked[self.assignment.labels] = (self.plan, self.stability, self.feasibility)

    # --- the conversation ----------------------------------------------------------------
    @property
    def assignment(self) -> Assignment:
        """The assignment in force."""
        if self.history is None:
            raise T2AError("this design has no assignment yet")
        current: Assignment = self.history.current
        return current

    def feedback(self, text: str, *, progress: Progress | None = None) -> Assignment:
        """Revise the panels after a person's request; the cubes stay as they are.

        After `mark_built`, ``edit`` becomes the edit from the built object; an
        edit that cannot be made raises `t2a.EditError` and changes nothing.

        Returns:
            The new revision (also ``design.assignment``); plan and checks are redone.
        """
        import t2a
        from t2a.pipeline.edits import revising

        assert self.faces is not None
        method = self.assignment.method
        with revising(self):
            revised = t2a.feedback(
                self.assignment,
                text,
                self.faces,
                images=self.images,
                grid=self.grid,
                mesh=self.mesh,
                renderer=self.options.renderer,
                **assigner_call(self.options, method, self._log_dir),
            )
            self.history.push(revised)
            self._plan_and_check(progress or _quiet, replan=True)
        return revised

    def undo(self, *, progress: Progress | None = None) -> Assignment:
        """Step back to the previous revision and re-plan its panels (and edit, as `feedback`)."""
        from t2a.pipeline.edits import revising

        with revising(self):
            self.history.undo()
            self._plan_and_check(progress or _quiet, replan=True)
        return self.assignment

    # --- a built object (`t2a.pipeline.edits`) -------------------------------------------
    def mark_built(self) -> AssemblyPlan:
        """Record that the current plan stands on the plate: later revisions get an edit."""
        from t2a.pipeline.edits import mark_built

        return mark_built(self)

    def disassembly(self) -> tuple[Any, Any]:
        """The (`t2a.EditPlan`, `t2a.FeasibilityReport`) that takes the built object
        (or the current plan) back into stock; the next save writes ``disassembly.script``."""
        from t2a.pipeline.edits import disassemble

        return disassemble(self)

    # --- results -------------------------------------------------------------------------
    @property
    def feasible(self) -> bool | None:
        """True when the robot check passed, False when it failed, None when not run."""
        if self.feasibility is None:
            return None
        return bool(self.feasibility.ok)

    def summary(self) -> dict[str, Any]:
        """The headline numbers of the run, JSON-ready (`t2a.pipeline.summary`)."""
        from t2a.pipeline.summary import design_summary

        return design_summary(self)

    def repairs(
        self,
        *,
        every: bool = False,
        kinds: Sequence[str] | None = None,
        budget: float | None = None,
    ) -> list[Any]:
        """Propose and check the repairs of an infeasible plan (`t2a.pipeline.repair`).

        Tried cheapest first: ``place`` (move or turn the structure on the
        plate: the object stays as it is), ``move`` (an infeasible label's panels
        to the other side of the same part: the function stays), ``drop`` (leave
        those panels out: a function is lost and named), ``scale`` (whole cubes
        fewer across: the whole pipeline runs again). Each tried repair costs one
        robot check of the whole plan, ``scale`` a whole run, so by default the
        search stops at the first that works. Nothing is applied; `repair` does.

        Args:
            every: check every repair instead of stopping at the first that works.
            kinds: only these kinds (`t2a.pipeline.repair.KINDS`), e.g. ``("move",
                "drop")`` to keep the structure where it stands.
            budget: seconds after which no further repair is started (the first
                is always checked; None: no limit); `t2a run` without ``--repair``
                gives the robot check's own time, so naming a repair at most about
                doubles a failing run.

        Returns:
            The checked `t2a.pipeline.repair.Repair` list, in the order tried (also
            in ``repair_log`` and `summary`); empty when the plan is feasible or
            was not checked. Its time is ``timings["repair"]`` (s).
        """
        from t2a.pipeline.repair import propose_repairs

        start = time.perf_counter()
        self._repair_outcomes = propose_repairs(self, every=every, kinds=kinds, budget=budget)
        self._repaired_for = (self.plan, None if kinds is None else tuple(kinds))
        self.timings["repair"] = time.perf_counter() - start
        tried = [o.repair for o in self._repair_outcomes]
        self.repair_log = [r for r in self.repair_log if r.applied] + tried
        return tried

    def repair(self, *, kinds: Sequence[str] | None = None) -> Any:
        """Apply the first repair that makes the plan feasible (see `repairs`).

        The repairs `repairs` checked for the current plan are reused, else they
        are checked now (only ``kinds``, when given). ``place`` moves the plan
        (``placement`` keeps the move); ``move`` and ``drop`` push a revision of
        the assignment (its ``feedback`` says "repair: ..."), so `undo` steps
        back over them; ``scale`` replaces the grid, faces, views and history by
        those of the smaller object. After `mark_built` the edit is remade for the
        repaired plan (`t2a.EditError` when it cannot be; the repair stays). Feedback
        after a repair revises the repaired assignment and keeps the placement; a
        plan that feedback makes infeasible again is not repaired until `repair` is
        called again.

        Returns:
            The applied `t2a.pipeline.repair.Repair` (``applied`` True), or None when
            no repair makes the plan feasible (the design is unchanged).
        """
        from t2a.pipeline.repair import apply_first_repair

        wanted = None if kinds is None else tuple(kinds)
        done = self._repaired_for
        if done is None or done[0] is not self.plan or done[1] != wanted:
            self.repairs(kinds=wanted)
        chosen = apply_first_repair(self, self._repair_outcomes)
        if chosen is None:
            return None
        applied = chosen.repair.model_copy(update={"applied": True})
        self.repair_log = [applied if r is chosen.repair else r for r in self.repair_log]
        self._repair_outcomes, self._repaired_for = [], None
        from t2a.pipeline.edits import update_edit

        update_edit(self)  # a built design: the edit to the repaired plan
        return applied

    # --- execution -----------------------------------------------------------------------
    def execute(self, name: str, *, check: bool = False, **options: Any) -> Any:
        """Run the checked plan with the executor called ``name``.

        The executor runs the checked motion of ``feasibility``, never motion
        of its own. The rule when the robot check is missing (the design ran
        with ``check_robot=False``) is the same for every executor and for
        ``program.script``: refuse, unless ``check=True`` asks to run the check
        now (it becomes ``design.feasibility``; save the design to keep it).

        Args:
            name: an executor (``urscript``, ``ursocket``, ``pybullet``, ``rtde``,
                or a plugin's; `t2a plugins --kind executor` lists them).
            check: run the robot check first when it is missing.
            **options: the executor's options (``t2a plugins --options``).

        Returns:
            The executor's `t2a.ExecutionReport`.

        Raises:
            FeasibilityError: the robot check is missing and ``check`` is False.
            UnknownBackendError: no executor is called ``name``.
        """
        from t2a.plugins import get_executor

        executor = get_executor(name)
        if self.plan is None:
            raise T2AError("this design has no plan yet; nothing to execute")
        if self.feasibility is None:
            if not check:
                raise FeasibilityError(
                    f"this design skipped the robot check, so executor {name!r} has no checked "
                    f"motion to run; run the check first: design.execute({name!r}, "
                    f"check=True), or `t2a run` without --no-check"
                )
            self._check(_quiet)
            self.remember_checks()
        return executor.execute(self.plan, self.options.cell, self.feasibility, **options)

    # --- files ---------------------------------------------------------------------------
    def save(self, folder: str | Path, *, force_program: bool = False, force: bool = False) -> Path:
        """Write the run folder atomically (see `t2a.pipeline.runfolder`).

        Args:
            folder: the run folder; files in it that t2a did not write are kept.
            force_program: write ``program.script`` even when the robot check failed.
            force: write into a non-empty folder that is not a run folder.

        Raises:
            RunFolderError: the folder is a file, holds other things (without
                ``force``), or another process saved it since this design was loaded.
        """
        from t2a.pipeline.runfolder import save_design

        return save_design(self, Path(folder), force_program=force_program, force=force)

    @classmethod
    def load(cls, folder: str | Path) -> Design:
        """Read a run folder back; the conversation can go on from it."""
        from t2a.pipeline.runfolder import load_design

        return load_design(cls, Path(folder))

    @property
    def vlm_log(self) -> Path:
        """Where this design's model exchanges are logged until it is saved."""
        return self._log_dir / LOG_NAME

    @property
    def part_program(self) -> Path:
        """Where this design's part program is kept until it is saved (generators
        ``parts`` and ``file-parts``; the file exists only for them)."""
        return self._log_dir / PARTS_FILE

    def __del__(self) -> None:
        shutil.rmtree(getattr(self, "_log_dir", ""), ignore_errors=True)

    # --- notebooks -----------------------------------------------------------------------
    def __repr__(self) -> str:
        s = self.summary()
        parts = [f"prompt={self.prompt!r}"]
        for key in ("cubes", "labels", "panel_labels", "components", "stable", "feasible"):
            if key in s:
                parts.append(f"{key}={s[key]!r}")
        return f"Design({', '.join(parts)})"

    def show(self, *, browser: bool = True) -> Path:
        """Open the interactive 3D view of this planned design in a web browser.

        Writes a self-contained page (`t2a.view.viewer_page`) to the temporary
        folder and opens it; returns the page's path (``browser=False``: only write it).

        Raises:
            PlanError: the design has not been planned yet.
        """
        from t2a.view import open_viewer

        return open_viewer(self, browser=browser)

    def _repr_html_(self) -> str:
        from t2a.pipeline.summary import notebook_html

        return notebook_html(self)


def _checked_options(options: dict[str, Any]) -> DesignOptions:
    """Options whose backend names all exist, checked before any stage runs."""
    from t2a.plugins import get_assigner, get_generator, get_renderer, get_vlm

    opts = DesignOptions(**options)
    get_generator(opts.generator)
    get_renderer(opts.renderer)
    get_assigner(opts.assigner)
    if opts.vlm is not None and (opts.assigner == "vlm" or opts.generator == "parts"):
        get_vlm(opts.vlm)
    return opts


def _check_prompt(prompt: str) -> str:
    """The prompt as the run keeps it: `t2a._text.clean_prompt` (control characters and
    escape sequences out, text that is not valid Unicode refused), never empty."""
    from t2a._text import clean_prompt

    return clean_prompt(prompt)
