"""Base classes of the five backend kinds.

A backend is a small object with a ``name`` (unique within its kind), a
one-line ``description``, a typed nested ``Options`` model
(``extra="forbid"``, each field with a ``description``) for its keyword
options, and, when it needs an optional dependency, the modules it
``requires`` and the t2a ``extra`` that installs them. Subclass the kind's
base class and implement its one method; later stages call only that method.

The base classes guard the methods a subclass implements: an exception that is
not a `t2a.T2AError` becomes a `t2a.StageError` naming the stage and the
backend (the cause chained), and a generator's result is checked to be a
usable `t2a.Mesh`. A `T2AError` raised on purpose passes unchanged.
"""

from __future__ import annotations

import functools
import importlib.util
import inspect
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from typing import Any, ClassVar

from pydantic import BaseModel, ConfigDict, ValidationError

from t2a.errors import GeneratorError, StageError, T2AError, validation_summary

__all__ = ["KINDS", "VLM", "Assigner", "Backend", "Executor", "Generator", "Renderer"]


class Backend(ABC):
    """Common ground of every backend."""

    #: The backend kind; set by each kind's base class.
    kind: ClassVar[str]
    #: The name users pick it by; unique within its kind.
    name: ClassVar[str]
    #: One line for `t2a plugins`.
    description: ClassVar[str] = ""
    #: Modules the backend imports when it runs (``("google.genai",)``); while one
    #: is not installed the backend is listed as unavailable.
    requires: ClassVar[tuple[str, ...]] = ()
    #: The t2a extra that installs ``requires``: ``pip install "t2a[EXTRA]"``.
    extra: ClassVar[str] = ""
    #: The methods of the kind that subclasses implement; each is guarded.
    _calls: ClassVar[tuple[str, ...]] = ()
    #: The stage a failure of this kind is reported under (`t2a.StageError.stage`).
    _stage: ClassVar[str] = ""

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

    @classmethod
    def missing(cls) -> tuple[str, ...]:
        """The modules of ``requires`` that are not installed (looked up, not imported)."""
        return tuple(module for module in cls.requires if not _installed(module))

    def __init_subclass__(cls, **kwargs: Any) -> None:
        """Guard the kind's methods (``_calls``) that this subclass defines."""
        super().__init_subclass__(**kwargs)
        for call in cls._calls:
            method = cls.__dict__.get(call)
            if inspect.isfunction(method) and not getattr(method, "__isabstractmethod__", False):
                setattr(cls, call, _guarded(method))

    def _returned(self, result: Any) -> Any:
        """What a guarded method hands back: ``result``, once the kind has checked it."""
        return result

    def _who(self) -> str:
        """``generator 'cone' (from t2a-cone 1.0)``: the kind, the name and, once
        registered, where the backend came from."""
        from t2a.plugins.registry import origin_of

        origin = origin_of(self)
        name = getattr(self, "name", type(self).__name__)
        return f"{self.kind} {name!r}" + (f" (from {origin})" if origin else "")


def _installed(module: str) -> bool:
    """True when ``module`` can be imported (its parent packages are imported to tell)."""
    try:
        return importlib.util.find_spec(module) is not None
    except ImportError:  # a parent package is missing
        return False


def _guarded(method: Callable[..., Any]) -> Callable[..., Any]:
    """``method`` whose failures other than `T2AError` become a `StageError` naming
    the backend, and whose result the kind checks (`Backend._returned`)."""

    @functools.wraps(method)
    def guarded(self: Backend, *args: Any, **kwargs: Any) -> Any:
        try:
            result = method(self, *args, **kwargs)
        except T2AError:
            raise
        except Exception as exc:
            raise StageError(self._stage, exc, backend=self._who()) from exc
        return self._returned(result)

    return guarded


class Generator(Backend):
    """Text (or a file) to a `t2a.Mesh`."""

    kind = "generator"
    _calls = ("generate",)
    _stage = "generate"

    @abstractmethod
    def generate(self, prompt: str, *, seed: int = 0, **options: Any) -> Any:
        """Make a mesh for ``prompt``; the same prompt and seed give the same mesh.

        Callers get the result checked: a `t2a.Mesh` with at least one triangle
        and valid, finite arrays, or a `t2a.GeneratorError` naming the generator.
        """

    def _returned(self, result: Any) -> Any:
        """``result`` if it is a usable `t2a.Mesh`; a `GeneratorError` says what is not."""
        from t2a.models import Mesh

        if not isinstance(result, Mesh):
            raise GeneratorError(
                f"{self._who()} returned {type(result).__name__}, not a t2a.Mesh; "
                f"its generate() must return t2a.Mesh"
            )
        try:  # a Mesh made with model_construct skipped validation
            Mesh.model_validate(dict(result))
        except ValidationError as exc:
            raise GeneratorError(
                f"{self._who()} returned an unusable mesh: {validation_summary(exc)}"
            ) from exc
        if len(result.faces) == 0:
            raise GeneratorError(f"{self._who()} returned a mesh with no triangles")
        return result


class VLM(Backend):
    """One multimodal call to a vision-language model."""

    kind = "vlm"
    _calls = ("complete",)
    _stage = "assign"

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

    def model_name(self, options: Any) -> str | None:
        """The model that ``options`` (validated by `parse_options`) select, as
        recorded in the log and the `t2a.Assignment`; None when it names none.

        By default the ``model`` option, for backends whose ``Options`` have one;
        a provider with a default model returns that when the option is unset.
        """
        model = getattr(options, "model", None)
        return model if isinstance(model, str) else None


class Renderer(Backend):
    """Pictures for people and for the VLM."""

    kind = "renderer"
    _calls = ("render_mesh", "render_labels")
    _stage = "render"

    @abstractmethod
    def render_mesh(self, mesh: Any, **options: Any) -> bytes:
        """A shaded axonometric PNG of a mesh."""

    @abstractmethod
    def render_labels(self, faces: Any, **options: Any) -> Any:
        """Labeled views of both sides of the labeled faces, with anchors and visibility."""


class Assigner(Backend):
    """Decides which labeled regions get a component."""

    kind = "assigner"
    _calls = ("assign",)
    _stage = "assign"
    #: Whether it can revise an assignment after feedback. `t2a.feedback` hands
    #: a request for one that cannot (the ``rule`` and ``random`` baselines) to
    #: the ``heuristic``.
    revises: ClassVar[bool] = True

    @abstractmethod
    def assign(self, context: Any) -> Any:
        """Return a `t2a.Assignment` for the context (and, for feedback, its request)."""


class Executor(Backend):
    """Runs a checked plan: simulates it, writes a program, or drives a robot."""

    kind = "executor"
    _calls = ("execute",)
    _stage = "execute"

    @abstractmethod
    def execute(self, plan: Any, cell: Any, feasibility: Any, **options: Any) -> Any:
        """Run the plan's checked motion and return an execution report."""


#: Kind name -> base class.
KINDS: dict[str, type[Backend]] = {
    cls.kind: cls for cls in (Generator, VLM, Renderer, Assigner, Executor)
}
