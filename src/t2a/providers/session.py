"""One conversation with a `vlm` provider: calls, the log, and corrective turns.

`open_session` picks the provider and checks its options before any call;
`ModelSession.call` sends one turn, records it (the run's ``vlm_log.jsonl``
and the `t2a.Exchange` list); `ModelSession.ask` reads and checks a reply and,
when it cannot be used, asks again in the same conversation with a corrective
turn that says what was wrong. The `vlm` assigner and the `parts` generator
both talk to models through it.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from t2a.errors import ProviderError, T2AError
from t2a.models import Exchange
from t2a.plugins.backends import VLM
from t2a.providers.base import image_sha256
from t2a.providers.log import LogEntry, VLMLog

__all__ = ["ModelSession", "Problem", "Unanswered", "open_session"]

T = TypeVar("T")


@dataclass(frozen=True)
class Problem:
    """Why a reply cannot be used, as said to the model in the corrective turn.

    Attributes:
        text: what was wrong, one or more sentences.
        kind: the caller's own classification (the `vlm` assigner marks labels
            that are not offered), kept for the error it raises.
    """

    text: str
    kind: str = ""


class Unanswered(Exception):
    """No usable reply after the corrective turns.

    Attributes:
        replies: every reply of the conversation, oldest first.
        problem: what was wrong with the last one.
    """

    def __init__(self, replies: list[str], problem: Problem) -> None:
        super().__init__(problem.text)
        self.replies = replies
        self.problem = problem


@dataclass
class ModelSession:
    """One provider, its options, and what was exchanged with it."""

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
        images: tuple[bytes, ...] = (),
        history: tuple[tuple[str, str], ...] = (),
    ) -> str:
        """Send one turn and return the reply text; the exchange is logged either way."""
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
        task: str,
        system: str,
        user: str,
        images: tuple[bytes, ...],
        answer: Callable[[str], tuple[T | None, Problem | None]],
        correction: Callable[[Problem], str],
    ) -> T:
        """Ask, read and check; on an unusable reply ask again in the same conversation.

        Args:
            task: the task name recorded with each exchange.
            system: the system text of every turn.
            user: the first user turn.
            images: PNG images of the first user turn.
            answer: reads a reply into ``(value, None)``, or ``(None, problem)``.
            correction: the corrective user turn for a problem.

        Raises:
            Unanswered: the last reply was still unusable after `corrections` turns.
        """
        history: tuple[tuple[str, str], ...] = ()
        replies: list[str] = []
        problem: Problem | None = None
        for turn in range(self.corrections + 1):
            reply = self.call(task, system, user, images, history)
            replies.append(reply)
            value, problem = answer(reply)
            if problem is None:
                if turn:
                    self.notes.append(f"task {task}: answered after {turn} correction(s)")
                return value  # type: ignore[return-value]
            history = (*history, ("user", user), ("assistant", reply))
            user = correction(problem)
        assert problem is not None
        raise Unanswered(replies, problem)


def open_session(
    provider: str,
    model: str | None,
    options: Mapping[str, Any],
    *,
    corrections: int = 1,
    log: Path | None = None,
) -> ModelSession:
    """A session with the `vlm` backend ``provider``; its options are checked now.

    Args:
        provider: a registered `vlm` backend ("gemini", "openai", "anthropic", "replay").
        model: the model to ask; None for the provider's default.
        options: the provider's other options (``base_url``, ``timeout``, ``recording``...).
        corrections: corrective turns after an unusable reply.
        log: a ``vlm_log.jsonl`` to append every exchange to; None for no log.

    Raises:
        UnknownBackendError: no such provider.
        T2AError: an option the provider does not take (the message lists its options).
    """
    from t2a.plugins import get_vlm

    backend = get_vlm(provider)
    provider_options = dict(options)
    if model is not None:
        provider_options["model"] = model
    parsed = backend.parse_options(provider_options)  # bad options fail before any call
    return ModelSession(
        backend=backend,
        provider=provider,
        model=backend.model_name(parsed),
        options=provider_options,
        corrections=corrections,
        log=VLMLog(log) if log is not None else None,
    )
