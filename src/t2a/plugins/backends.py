"""Base classes of the five backend kinds.

A backend is a small object with a ``name`` (unique within its kind), a
one-line ``description`` and a typed nested ``Options`` model
(``extra="forbid"``) for its keyword options. Subclass the kind's base class
and implement its one method; later stages call only that method.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from typing import Any, ClassVar

from pydantic import BaseModel, ConfigDict, ValidationError

from t2a.errors import T2AError

__all__ = ["KINDS", "VLM", "Assigner", "Backend", "Executor", "Generator", "Renderer"]


class Backend(ABC):
    """Common ground of every backend."""

    #: The backend kind; set by each kind's base class.
    kind: ClassVar[str]
    #: The name users pick it by; unique within its kind.
    name: ClassVar[str]
    #: One line for `t2a plugins`.
    description: ClassVar[str] = ""

    class Options(BaseModel):
        """Keyword options of this backend (none by default)."""

        model_config = ConfigDict(extra="forbid")

    def parse_options(self, options: Mapping[str, Any]) -> Any:
        """Validate keyword options into ``self.Options``; a `T2AError` names bad ones."""
        try:
            return self.Options(**options)
        except ValidationError as exc:
            problems = "; ".join(
                f"{'.'.join(map(str, e['loc'])) or 'options'}: {e['msg']}" for e in exc.errors()
            )
            known = ", ".join(self.Options.model_fields) or "none"
            raise T2AError(
                f"bad option for {self.kind} {self.name!r}: {problems} (its options: {known})"
            ) from None


class Generator(Backend):
    """Text (or a file) to a `t2a.Mesh`."""

    kind = "generator"

    @abstractmethod
    def generate(self, prompt: str, *, seed: int = 0, **options: Any) -> Any:
        """Make a mesh for ``prompt``; the same prompt and seed give the same mesh."""


class VLM(Backend):
    """One multimodal call to a vision-language model."""

    kind = "vlm"

    @abstractmethod
    def complete(
        self,
        system: str,
        user: str,
        images: tuple[bytes, ...] = (),
        history: tuple[tuple[str, str], ...] = (),
        **options: Any,
    ) -> str:
        """Send a system text, a user text with PNG images, and earlier
        ``(role, text)`` turns; return the model's reply text."""


class Renderer(Backend):
    """Pictures for people and for the VLM."""

    kind = "renderer"

    @abstractmethod
    def render_mesh(self, mesh: Any, **options: Any) -> bytes:
        """A shaded axonometric PNG of a mesh."""

    @abstractmethod
    def render_labels(self, faces: Any, **options: Any) -> Any:
        """Labeled views of both sides of the labeled faces, with anchors and visibility."""


class Assigner(Backend):
    """Decides which labeled regions get a component."""

    kind = "assigner"

    @abstractmethod
    def assign(self, context: Any) -> Any:
        """Return a `t2a.Assignment` for the context (and, for feedback, its request)."""


class Executor(Backend):
    """Runs a checked plan: simulates it, writes a program, or drives a robot."""

    kind = "executor"

    @abstractmethod
    def execute(self, plan: Any, cell: Any, feasibility: Any, **options: Any) -> Any:
        """Run the plan's checked motion and return an execution report."""


#: Kind name -> base class.
KINDS: dict[str, type[Backend]] = {
    cls.kind: cls for cls in (Generator, VLM, Renderer, Assigner, Executor)
}
