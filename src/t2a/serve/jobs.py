"""Jobs: the long work of `t2a serve` (a new run, feedback, undo) in worker threads.

A `Job` runs one function in its own thread and records the ``Design``
progress callback's ``(stage, event)`` pairs as they come (``"start"``,
``"done"``, ``"k/n"``, ``"long: ..."``; see `t2a.pipeline.design.Design.from_prompt`),
so a page can show them while the job runs (server-sent events,
`t2a.serve.app`). `Jobs` keeps at most one running job per run folder: a
second request on a busy run is told (`RunBusy`) instead of waiting, so two
browser tabs never interleave their writes. The run folder's lock
(`t2a.pipeline.runlock`) still guards against writers in other processes.
"""

from __future__ import annotations

import logging
import secrets
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from t2a.errors import T2AError, one_line

__all__ = ["Job", "Jobs", "Progress", "RunBusy", "describe_event"]

_log = logging.getLogger("t2a.serve")

#: How many finished jobs stay visible (their pages and events), oldest dropped first.
KEEP_FINISHED = 200


class RunBusy(T2AError):
    """A run folder already has a writer; the message says who and what to do."""


@dataclass(frozen=True)
class Progress:
    """One progress report of a job.

    Attributes:
        seconds: time since the job started (s).
        stage: the pipeline stage (`t2a.pipeline.design.STAGES`) or ``"job"``.
        event: ``"start"``, ``"done"``, ``"k/n"`` or ``"long: ..."``.
    """

    seconds: float
    stage: str
    event: str

    @property
    def text(self) -> str:
        """The report as a person reads it (a stage done says when, from the job's start)."""
        if self.event == "done":
            return f"{self.stage}: done at {self.seconds:.1f} s"
        return describe_event(self.stage, self.event)

    @property
    def key(self) -> str:
        """The line of a progress list this report updates: its stage's (a warning
        that the stage will be long has a line of its own)."""
        return f"{self.stage}:long" if self.event.startswith("long: ") else self.stage


def describe_event(stage: str, event: str) -> str:
    """One progress event in words: ``"stability: 3 of 6 build states checked"``."""
    if event.startswith("long: "):
        return f"{stage} will be long: {event[6:]}"
    if event == "start":
        return f"{stage}..."
    if event == "done":
        return f"{stage}: done"
    done, sep, total = event.partition("/")
    if sep and done.isdecimal() and total.isdecimal():
        return f"{stage}: {done} of {total} build states checked"
    return f"{stage}: {event}"


@dataclass
class Job:
    """One piece of work on one run folder, running in its own thread.

    Attributes:
        id: the job's name in URLs (random, unguessable).
        run: the run folder's name (in the server's runs folder).
        kind: what it does, in words ("new run", "feedback", "undo").
        started: when it started (seconds since the epoch).
        state: ``"running"``, ``"done"`` or ``"failed"``.
        error: what went wrong, one line (when failed).
        error_type: the class of the exception that failed it (when failed).
    """

    id: str
    run: str
    kind: str
    started: float = field(default_factory=time.time)
    state: str = "running"
    error: str | None = None
    error_type: type[BaseException] | None = None
    _events: list[Progress] = field(default_factory=list)
    _changed: threading.Condition = field(default_factory=threading.Condition)

    def progress(self, stage: str, event: str) -> None:
        """The ``Design`` progress callback: record ``(stage, event)``."""
        with self._changed:
            self._events.append(Progress(time.time() - self.started, stage, event))
            self._changed.notify_all()

    def events(self, since: int = 0) -> list[Progress]:
        """The progress reports from number ``since`` (from 0) on."""
        with self._changed:
            return self._events[since:]

    @property
    def finished(self) -> bool:
        """True once the job is done or failed."""
        return self.state != "running"

    def wait(self, timeout: float) -> bool:
        """Wait up to ``timeout`` s for the job to finish; True when it has."""
        with self._changed:
            return self._changed.wait_for(lambda: self.finished, timeout=timeout)

    def _finish(self, error: BaseException | None) -> None:
        with self._changed:
            if error is None:
                self.state = "done"
            else:
                self.state, self.error = "failed", one_line(error)
                self.error_type = type(error)
            self._changed.notify_all()


class Jobs:
    """The jobs of one server: at most one running per run folder."""

    def __init__(self) -> None:
        self._jobs: dict[str, Job] = {}
        self._lock = threading.Lock()

    def get(self, job_id: str) -> Job | None:
        """The job called ``job_id``, or None."""
        with self._lock:
            return self._jobs.get(job_id)

    def running(self, run: str) -> Job | None:
        """The job running on run folder ``run``, or None."""
        with self._lock:
            return self._running(run)

    def _running(self, run: str) -> Job | None:
        return next((j for j in self._jobs.values() if j.run == run and not j.finished), None)

    def start(self, run: str, kind: str, work: Callable[[Job], Any]) -> Job:
        """Run ``work(job)`` in a new thread as the job ``kind`` on run folder ``run``.

        An exception ``work`` raises fails the job with its message; a `T2AError`
        says what to do already, anything else is a bug and is named by its type.

        Raises:
            RunBusy: a job of this server is already running on ``run``.
        """
        with self._lock:
            busy = self._running(run)
            if busy is not None:
                since = time.strftime("%H:%M:%S", time.localtime(busy.started))
                raise RunBusy(
                    f"this run is busy: {busy.kind} started at {since} is still running (in "
                    f"another tab or window); wait for it to finish, then reload the page and "
                    f"send your change again"
                )
            job = Job(id=secrets.token_urlsafe(9), run=run, kind=kind)
            self._jobs[job.id] = job
            self._forget_old()
        threading.Thread(
            target=self._run, args=(job, work), name=f"t2a-{kind}", daemon=True
        ).start()
        return job

    @staticmethod
    def _run(job: Job, work: Callable[[Job], Any]) -> None:
        try:
            work(job)
        except BaseException as exc:  # reported on the job's page, never lost
            job._finish(exc)
            if not isinstance(exc, T2AError):  # a bug: its traceback goes to the server's log
                _log.exception("t2a serve: %s on run %r failed", job.kind, job.run)
            if not isinstance(exc, Exception):
                raise
        else:
            job._finish(None)

    def _forget_old(self) -> None:
        finished = sorted((j for j in self._jobs.values() if j.finished), key=lambda j: j.started)
        for job in finished[: max(0, len(finished) - KEEP_FINISHED)]:
            del self._jobs[job.id]
