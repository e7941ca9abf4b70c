"""The one exception tree of t2a.

Every error t2a raises on purpose is a :class:`T2AError`. Each subclass names a
stage, and each message says what was wrong and what to do about it. The
command line turns any of them into one line on stderr and exit code 2.
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = [
    "AssignmentError",
    "BackendClashError",
    "BackendError",
    "DiscretizationError",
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
    "T2AError",
    "T2AWarning",
    "UnknownBackendError",
]


class T2AError(Exception):
    """Root of every error that t2a raises on purpose."""


class PluginError(T2AError):
    """A plugin could not be loaded, or registered something malformed."""


class UnknownBackendError(PluginError, LookupError):
    """No backend of this kind has this name; the message lists the names that exist."""

    def __init__(self, kind: str, name: str, known: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.known = sorted(known)
        names = ", ".join(self.known) if self.known else "(none registered)"
        super().__init__(
            f"unknown {kind} {name!r}; known {kind}s: {names}. "
            f"Run `t2a plugins` to see every backend and where it comes from."
        )


class BackendClashError(PluginError):
    """Two backends of one kind were registered under one name."""

    def __init__(self, kind: str, name: str, first: str, second: str) -> None:
        self.kind = kind
        self.name = name
        self.origins = (first, second)
        super().__init__(
            f"two {kind}s are named {name!r}: one from {first}, one from {second}. "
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


class FeasibilityError(T2AError):
    """The robot cannot do what the plan asks (out of reach, collision)."""


class ExecutionError(BackendError):
    """An executor failed while running a plan."""


class RunFolderError(T2AError):
    """A run folder is missing, incomplete, or from an incompatible version."""


class T2AWarning(UserWarning):
    """Something worth a person's attention that did not stop the stage (islands dropped...)."""
