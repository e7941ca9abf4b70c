"""The `vlm` assigner: the paper's three VLM tasks over a `vlm` provider.

A first assignment is two calls:

1. function-aware part selection: the paper's task-1 prompt with the user's
   description and the component type, and the shaded axonometric view
   (``context.images.view``); the reply ``Parts = [...]`` names the parts;
2. geometry-aware label mapping: the task-2 prompt with the description and
   those parts, and the labeled views of both sides (``context.images.labels``);
   the reply ``Labels = [...]`` names the labeled regions.

Feedback (``context.request`` set, ``context.previous`` the assignment to
revise) is one call, task 3: the paper's prompt with the request, plus the
current labels (the documented extension in `t2a.reason.vlm.prompts`), and the
labeled views; the reply is the new full set of labels (empty is allowed).

Every reply is read tolerantly (`t2a.reason.vlm.parse`) and checked against the
offered labels. A reply that cannot be read, names no part or label, or names
a label that is not offered gets one corrective follow-up turn in the same
conversation; if that fails too, a `t2a.ProviderError` (unreadable) or
`t2a.AssignmentError` (labels not offered) shows the replies.

API keys are scrubbed (`t2a.providers.base.redact`) from every copy of model
text that is kept: the log, the `Exchange` records, the parts and notes of the
`Assignment`, and the errors that quote replies.

Options (``context.options``): ``provider`` (a `vlm` backend, default
``"gemini"``), ``model``, ``log`` (a ``vlm_log.jsonl`` path to append every
exchange to), ``corrections`` (follow-up turns, default 1); every other option
goes to the provider (``timeout``, ``retries``, ``base_url``, ``api_key_env``,
``recording`` for `replay`...), which validates it. Feedback on an assignment
made by `vlm` asks the same provider and model unless ``provider`` is given.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

from pydantic import ConfigDict, Field

from t2a._text import clean_request
from t2a.errors import AssignmentError, ProviderError, T2AError
from t2a.models import Assignment
from t2a.plugins.backends import Assigner
from t2a.providers.base import redact
from t2a.providers.session import ModelSession, Problem, Unanswered, open_session
from t2a.reason.context import AssignContext
from t2a.reason.vlm import prompts
from t2a.reason.vlm.parse import Reading, read_labels, read_parts

__all__ = ["VLMAssigner", "VLMAssignerOptions"]

T = TypeVar("T")

_TASK_NUMBER = {"parts": 1, "labels": 2, "feedback": 3}
_NOT_OFFERED = "labels not offered"


class VLMAssignerOptions(Assigner.Options):
    """Options of the `vlm` assigner; unknown ones are passed to the provider.

    Attributes:
        provider: name of the `vlm` backend to ask.
        model: model name for the provider; None for its default.
        log: ``vlm_log.jsonl`` to append every exchange to; None for no log.
        corrections: corrective follow-up turns after an unusable reply.
    """

    model_config = ConfigDict(extra="allow")

    provider: str = "gemini"
    model: str | None = None
    log: Path | None = None
    corrections: int = Field(default=1, ge=0, le=3)


def _ask(
    session: ModelSession,
    prompt: prompts.TaskPrompt,
    images: tuple[bytes, ...],
    read: Callable[[str], Reading[T]],
    check: Callable[[T], Problem | None],
    offered: tuple[int, ...] = (),
) -> T:
    """Ask, read and check; on an unusable reply ask again in the same conversation."""

    def answer(reply: str) -> tuple[T | None, Problem | None]:
        reading = read(reply)
        if reading.value is None:
            return None, Problem(reading.problem or "it could not be read")
        return reading.value, check(reading.value)

    try:
        return session.ask(
            prompt.task,
            prompt.system,
            prompt.user,
            images,
            answer,
            lambda problem: prompts.correction(prompt.task, problem.text, offered),
        )
    except Unanswered as failed:
        raise _unanswered(session, prompt.task, failed) from None


def _unanswered(session: ModelSession, task: str, failed: Unanswered) -> T2AError:
    """The error for a task that got no usable reply; replies and problem shown without keys."""
    replies = failed.replies
    shown = " ".join(f"{i}) {redact(r)[:300]!r}" for i, r in enumerate(replies, start=1))
    why = redact(failed.problem.text)
    number = _TASK_NUMBER.get(task, 0)
    what = f"the {session.provider} model {session.model or '(default)'}"
    advice = "Try again, another model (model=...), or method='heuristic'."
    if failed.problem.kind == _NOT_OFFERED:
        return AssignmentError(
            f"{what} answered task {number} ({task}) with labels that are not in "
            f"the image, after {len(replies) - 1} corrective turn(s): {why}. "
            f"Its replies: {shown}. {advice}"
        )
    return ProviderError(
        f"{what} gave no usable answer to task {number} ({task}) after "
        f"{len(replies) - 1} corrective turn(s): {why}. Its replies: {shown}. {advice}"
    )


def _label_check(
    offered: tuple[int, ...], *, allow_empty: bool
) -> Callable[[tuple[int, ...]], Problem | None]:
    allowed = set(offered)

    def check(labels: tuple[int, ...]) -> Problem | None:
        if not labels and not allow_empty:
            return Problem("it names no label")
        bad = [label for label in labels if label not in allowed]
        if bad:
            listed = ", ".join(map(str, bad))
            return Problem(f"label(s) {listed} are not in the image", kind=_NOT_OFFERED)
        return None

    return check


def _parts_check(parts: tuple[str, ...]) -> Problem | None:
    return None if parts else Problem("it names no part")


class VLMAssigner(Assigner):
    """The paper's method: tasks 1 and 2 for a first assignment, task 3 for feedback."""

    name = "vlm"
    description = (
        "the paper's VLM tasks (parts from the shaded view, labels from the labeled views, "
        "feedback); option provider= (default gemini)"
    )

    class Options(VLMAssignerOptions):
        """`VLMAssignerOptions`."""

    def _session(self, context: AssignContext) -> ModelSession:
        given = dict(context.options)
        previous = context.previous
        if context.is_feedback and previous is not None and previous.method == self.name:
            # Revise with the model that made the assignment unless told otherwise.
            if "provider" not in given and previous.provider:
                given["provider"] = previous.provider
            if (
                "model" not in given
                and previous.model
                and given.get("provider") == previous.provider
            ):
                given["model"] = previous.model
        opts = self.parse_options(given)
        return open_session(
            opts.provider,
            opts.model,
            opts.model_extra or {},
            corrections=opts.corrections,
            log=opts.log,
        )

    def assign(self, context: AssignContext) -> Assignment:
        """Run tasks 1 and 2, or task 3 when the context carries a request."""
        offered = tuple(context.faces.labels)
        if not offered:
            raise AssignmentError(
                "the labeled faces offer no label (no region is reachable), so there is "
                "nothing to assign; check the voxel grid and the labelling options"
            )
        session = self._session(context)
        if context.is_feedback:
            return self._feedback(context, session, offered)
        view = context.images.view
        if not view:
            raise AssignmentError(
                "task 1 needs the shaded view of the mesh, but the context has no mesh and "
                "no view image; pass the mesh, or images with a view"
            )
        labeled = _labeled_views(context)
        parts = _ask(
            session,
            prompts.parts_prompt(context.prompt, context.component),
            (view,),
            read_parts,
            _parts_check,
        )
        labels = _ask(
            session,
            prompts.labels_prompt(context.prompt, parts),
            labeled,
            read_labels,
            _label_check(offered, allow_empty=False),
            offered,
        )
        notes = [
            f"task 1: parts {', '.join(parts)}",
            f"task 2: labels {', '.join(map(str, sorted(labels)))}",
            *session.notes,
        ]
        return Assignment(
            prompt=context.prompt,
            component=context.component,
            labels=labels,
            parts=parts,
            method=self.name,
            provider=session.provider,
            model=session.model,
            exchanges=tuple(session.exchanges),
            revision=0,
            notes=tuple(notes),
        )

    def _feedback(
        self, context: AssignContext, session: ModelSession, offered: tuple[int, ...]
    ) -> Assignment:
        previous = context.previous
        if previous is None:
            raise AssignmentError(
                "feedback needs the assignment to revise (context.previous); "
                "make a first assignment with t2a.assign, then give feedback on it"
            )
        request = clean_request(context.request or "")
        labeled = _labeled_views(context)
        labels = _ask(
            session,
            prompts.feedback_prompt(context.prompt, request, previous.labels, context.component),
            labeled,
            read_labels,
            _label_check(offered, allow_empty=True),
            offered,
        )
        before = ", ".join(map(str, previous.labels)) or "none"
        after = ", ".join(map(str, sorted(labels))) or "none"
        return Assignment(
            prompt=context.prompt,
            component=context.component,
            labels=labels,
            parts=(),
            method=self.name,
            provider=session.provider,
            model=session.model,
            exchanges=tuple(session.exchanges),
            revision=previous.revision + 1,
            feedback=request,
            notes=(f"task 3: labels {before} -> {after} after {request!r}", *session.notes),
        )


def _labeled_views(context: AssignContext) -> tuple[bytes, ...]:
    views = tuple(image for image in context.images.labels if image)
    if not views:
        raise AssignmentError(
            "tasks 2 and 3 need the labeled views of both sides, but the images hold none; "
            "render them with the renderer or pass images with labels"
        )
    return views
