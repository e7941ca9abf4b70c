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

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from pydantic import ConfigDict, Field

from t2a._text import clean_request
from t2a.errors import AssignmentError, ProviderError, T2AError
from t2a.models import Assignment, Exchange
from t2a.plugins.backends import VLM, Assigner
from t2a.providers.base import image_sha256, redact
from t2a.providers.log import LogEntry, VLMLog
from t2a.reason.context import AssignContext
from t2a.reason.vlm import prompts
from t2a.reason.vlm.parse import Reading, read_labels, read_parts

__all__ = ["VLMAssigner", "VLMAssignerOptions"]

T = TypeVar("T")

_TASK_NUMBER = {"parts": 1, "labels": 2, "feedback": 3}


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


@dataclass
class _Problem:
    text: str
    invalid_labels: bool = False


@dataclass
class _Session:
    """One assigner run: the provider, its options, and what was exchanged."""

    backend: VLM
    provider: str
    model: str | None
    options: dict[str, Any]
    corrections: int
    log: VLMLog | None
    exchanges: list[Exchange] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def call(
        self,
        task: str,
        system: str,
        user: str,
        images: tuple[bytes, ...],
        history: tuple[tuple[str, str], ...],
    ) -> str:
        hashes = image_sha256(images)
        started = time.perf_counter()
        try:
            reply = self.backend.complete(system, user, images, history, **self.options)
        except T2AError as exc:
            self._log(task, system, user, history, hashes, None, str(exc), started)
            raise
        if not isinstance(reply, str):
            raise ProviderError(
                f"the {self.provider} provider returned {type(reply).__name__}, not reply text"
            )
        self._log(task, system, user, history, hashes, reply, None, started)
        self.exchanges.append(
            Exchange(task=task, system=system, user=user, image_sha256=hashes, reply=reply)
        )
        return reply

    def _log(
        self,
        task: str,
        system: str,
        user: str,
        history: tuple[tuple[str, str], ...],
        hashes: tuple[str, ...],
        reply: str | None,
        error: str | None,
        started: float,
    ) -> None:
        if self.log is None:
            return
        self.log.append(
            LogEntry(
                task=task,
                provider=self.provider,
                model=self.model,
                system=system,
                user=user,
                history=history,
                image_sha256=hashes,
                reply=reply,
                error=error,
                seconds=max(0.0, time.perf_counter() - started),
            )
        )

    def ask(
        self,
        prompt: prompts.TaskPrompt,
        images: tuple[bytes, ...],
        read: Callable[[str], Reading[T]],
        check: Callable[[T], _Problem | None],
        offered: tuple[int, ...] = (),
    ) -> T:
        """Ask, read and check; on an unusable reply ask again in the same conversation."""
        history: tuple[tuple[str, str], ...] = ()
        user = prompt.user
        replies: list[str] = []
        problem: _Problem | None = None
        for turn in range(self.corrections + 1):
            reply = self.call(prompt.task, prompt.system, user, images, history)
            replies.append(reply)
            reading = read(reply)
            if reading.value is None:
                problem = _Problem(reading.problem or "it could not be read")
            else:
                problem = check(reading.value)
                if problem is None:
                    if turn:
                        self.notes.append(
                            f"task {prompt.task}: answered after {turn} correction(s)"
                        )
                    return reading.value
            history = (*history, ("user", user), ("assistant", reply))
            user = prompts.correction(prompt.task, problem.text, offered)
        assert problem is not None
        # the replies (and the problem, which quotes them) are shown without keys
        shown = " ".join(f"{i}) {redact(r)[:300]!r}" for i, r in enumerate(replies, start=1))
        why = redact(problem.text)
        number = _TASK_NUMBER.get(prompt.task, 0)
        what = f"the {self.provider} model {self.model or '(default)'}"
        advice = "Try again, another model (model=...), or method='heuristic'."
        if problem.invalid_labels:
            raise AssignmentError(
                f"{what} answered task {number} ({prompt.task}) with labels that are not in "
                f"the image, after {len(replies) - 1} corrective turn(s): {why}. "
                f"Its replies: {shown}. {advice}"
            )
        raise ProviderError(
            f"{what} gave no usable answer to task {number} ({prompt.task}) after "
            f"{len(replies) - 1} corrective turn(s): {why}. Its replies: {shown}. {advice}"
        )


def _label_check(
    offered: tuple[int, ...], *, allow_empty: bool
) -> Callable[[tuple[int, ...]], _Problem | None]:
    allowed = set(offered)

    def check(labels: tuple[int, ...]) -> _Problem | None:
        if not labels and not allow_empty:
            return _Problem("it names no label")
        bad = [label for label in labels if label not in allowed]
        if bad:
            listed = ", ".join(map(str, bad))
            return _Problem(f"label(s) {listed} are not in the image", invalid_labels=True)
        return None

    return check


def _parts_check(parts: tuple[str, ...]) -> _Problem | None:
    return None if parts else _Problem("it names no part")


class VLMAssigner(Assigner):
    """The paper's method: tasks 1 and 2 for a first assignment, task 3 for feedback."""

    name = "vlm"
    description = (
        "the paper's VLM tasks (parts from the shaded view, labels from the labeled views, "
        "feedback); option provider= (default gemini)"
    )

    class Options(VLMAssignerOptions):
        """`VLMAssignerOptions`."""

    def _session(self, context: AssignContext) -> _Session:
        from t2a.plugins import get_vlm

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
        backend = get_vlm(opts.provider)
        provider_options = dict(opts.model_extra or {})
        if opts.model is not None:
            provider_options["model"] = opts.model
        parsed = backend.parse_options(provider_options)  # bad options fail before any call
        return _Session(
            backend=backend,
            provider=opts.provider,
            model=backend.model_name(parsed),
            options=provider_options,
            corrections=opts.corrections,
            log=VLMLog(opts.log) if opts.log is not None else None,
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
        parts = session.ask(
            prompts.parts_prompt(context.prompt, context.component),
            (view,),
            read_parts,
            _parts_check,
        )
        labels = session.ask(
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
        self, context: AssignContext, session: _Session, offered: tuple[int, ...]
    ) -> Assignment:
        previous = context.previous
        if previous is None:
            raise AssignmentError(
                "feedback needs the assignment to revise (context.previous); "
                "make a first assignment with t2a.assign, then give feedback on it"
            )
        request = clean_request(context.request or "")
        labeled = _labeled_views(context)
        labels = session.ask(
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
