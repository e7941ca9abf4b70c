"""The one exception tree of t2a.

Every error t2a raises on purpose is a :class:`T2AError`. Each subclass names a
stage, and each message says what was wrong and what to do about it. The
command line turns any of them into one line on stderr and exit code 2.
"""

from __future__ import annotations

import reprlib
from collections.abc import Callable, Iterable
from typing import Any, NamedTuple

from pydantic import ValidationError

__all__ = [
    "AssignmentError",
    "BackendClashError",
    "BackendError",
    "Blocker",
    "DiscretizationError",
    "EditError",
    "ExecutionError",
    "FeasibilityError",
    "GeneratorError",
    "MeshError",
    "PlanError",
    "PluginError",
    "PromptError",
    "ProviderError",
    "RenderError",
    "RunFolderError",
    "StageError",
    "T2AError",
    "T2AWarning",
    "UnknownBackendError",
    "one_line",
    "short_repr",
    "validation_summary",
]

#: How long a foreign exception's message may be in a `StageError` (characters).
FOREIGN_LIMIT = 300


class T2AError(Exception):
    """Root of every error that t2a raises on purpose."""


class PluginError(T2AError):
    """A plugin could not be loaded, or registered something malformed."""


class UnknownBackendError(PluginError, LookupError):
    """No backend of this kind has this name; the message lists the names that exist."""

    def __init__(
        self, kind: str, name: str, known: Iterable[str], broken: Iterable[str] = ()
    ) -> None:
        self.kind = kind
        self.name = name
        self.known = sorted(known)
        names = ", ".join(self.known) if self.known else "(none registered)"
        suspects = "; ".join(broken)
        maybe = f"It may belong to a plugin that is broken: {suspects}. " if suspects else ""
        super().__init__(
            f"unknown {kind} {name!r}; known {kind}s: {names}. {maybe}"
            f"Run `t2a plugins` to see every backend and where it comes from."
        )


class BackendClashError(PluginError):
    """Two (or more) backends of one kind were registered under one name."""

    def __init__(self, kind: str, name: str, *origins: str) -> None:
        self.kind = kind
        self.name = name
        self.origins = origins
        count = "two" if len(origins) == 2 else str(len(origins))
        super().__init__(
            f"{count} {kind}s are named {name!r}: one from {', one from '.join(origins)}. "
            f"Uninstall one of them, or restrict entry-point plugins with T2A_PLUGINS."
        )


class BackendError(T2AError):
    """A backend failed at run time (a service refused, a task failed)."""


class PromptError(T2AError):
    """The prompt is empty or describes nothing the chosen generator can build."""


class MeshError(T2AError):
    """A mesh is empty, unreadable, or has non-finite or degenerate geometry."""


class GeneratorError(BackendError):
    """A generator could not produce a mesh."""


class DiscretizationError(T2AError):
    """Voxelization or face labelling cannot produce a buildable result."""


class RenderError(T2AError):
    """An image could not be rendered."""


class ProviderError(BackendError):
    """A vision-language model provider failed (missing key, refused call, bad reply)."""


class AssignmentError(T2AError):
    """An assignment is invalid (unknown labels) or a request cannot be understood."""


class PlanError(T2AError):
    """An assembly plan cannot be made or is unsound."""


class Blocker(NamedTuple):
    """A component in the way of an edit: the plan it is in, its step there, kind and voxel."""

    plan: str  # "built" or "wanted"
    step: int  # its index in that plan's components
    kind: str  # "structural" or "panel"
    voxel: tuple[int, int, int]


class EditError(PlanError):
    """The wanted plan cannot be reached from the built one; ``blockers`` are in the way."""

    def __init__(self, message: str, blockers: Iterable[Blocker] = ()) -> None:
        self.blockers = tuple(blockers)
        super().__init__(message)


class FeasibilityError(T2AError):
    """The robot cannot do what the plan asks (out of reach, collision)."""


class ExecutionError(BackendError):
    """An executor failed while running a plan."""


class RunFolderError(T2AError):
    """A run folder is missing, incomplete, or from an incompatible version."""


class StageError(T2AError):
    """A stage failed; ``stage`` names it and the cause is chained.

    ``backend`` is set when a backend's own code raised something that is not a
    `T2AError` (a plugin's ``ValueError``, a pydantic ``ValidationError``): it
    names the backend and where it came from, e.g. ``"generator 'cone' (from
    t2a-cone 1.0)"``. The message is one line (`one_line`).
    """

    def __init__(self, stage: str, cause: BaseException, backend: str | None = None) -> None:
        self.stage = stage
        self.backend = backend
        raised = "" if backend is None else f"{backend} raised "
        super().__init__(f"stage {stage!r} failed: {raised}{one_line(cause)}")


class T2AWarning(UserWarning):
    """Something worth a person's attention that did not stop the stage (islands dropped...)."""


_REPR = reprlib.Repr()
_REPR.maxstring = _REPR.maxother = 50


def short_repr(value: Any, limit: int = 60) -> str:
    """``repr(value)`` on one line of at most ``limit`` characters; an array says its shape."""
    shape, dtype = getattr(value, "shape", None), getattr(value, "dtype", None)
    if isinstance(shape, tuple) and dtype is not None:
        return f"{type(value).__name__} of shape {shape}, {dtype}"
    return _cut(" ".join(_REPR.repr(value).split()), limit)


def validation_summary(
    exc: ValidationError,
    *,
    what: str | None = None,
    field: Callable[[tuple[int | str, ...]], str] | None = None,
) -> str:
    """One line for an invalid model: ``invalid <what>: <field>: <problem> (got <value>); ...``.

    ``what`` defaults to the model's name, ``field`` (how a location is shown) to
    the dotted path; values are shown short (`short_repr`), never as whole arrays.
    """
    problems = []
    for error in exc.errors():
        loc = field(error["loc"]) if field else ".".join(map(str, error["loc"]))
        given = error.get("input")
        shown = "" if isinstance(given, (dict, list)) else f" (got {short_repr(given)})"
        msg = error["msg"].removeprefix("Value error, ")
        problems.append(f"{loc or 'value'}: {msg[:1].lower()}{msg[1:]}{shown}")
    return f"invalid {what or exc.title}: " + "; ".join(problems)


def one_line(exc: BaseException, limit: int = FOREIGN_LIMIT) -> str:
    """What ``exc`` says, on one line.

    A `T2AError` keeps its whole message (it was written for people). Anything
    else starts with its type and is cut to ``limit`` characters
    (``ValueError: ...``); a ``ValidationError`` is summarized by
    `validation_summary`.
    """
    text = validation_summary(exc) if isinstance(exc, ValidationError) else str(exc)
    text = " ".join(text.split()) or "(no message)"
    if isinstance(exc, T2AError):
        return text
    return _cut(f"{type(exc).__name__}: {text}", limit)


def _cut(text: str, limit: int) -> str:
    return text if len(text) <= limit else text[: limit - 3].rstrip() + "..."
