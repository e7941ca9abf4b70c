"""``vlm_log.jsonl``: every model exchange of a run, one JSON object a line, never a key.

Each line is a `LogEntry`: the task, the provider and model, the exact system
and user texts, the earlier turns, the SHA-256 of every image, the raw reply
(or the error), and how long the call took. The `replay` provider answers
from such a file, so a run can be repeated exactly without a network.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from datetime import datetime, timezone
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from t2a.errors import ProviderError
from t2a.providers.base import redact

__all__ = ["LOG_NAME", "LogEntry", "VLMLog", "read_log"]

#: File name of the log inside a run folder.
LOG_NAME = "vlm_log.jsonl"


class LogEntry(BaseModel):
    """One model call as it happened.

    Attributes:
        time: when the call finished, ISO 8601 in UTC.
        task: the `vlm` assigner's ``"parts"``, ``"labels"`` or ``"feedback"``, the
            `parts` generator's ``"program"``, or None outside those tasks.
        provider: the `vlm` backend's name.
        model: the model name the provider was asked for.
        system: the system text sent.
        user: the user text sent in the last turn.
        history: earlier ``(role, text)`` turns, oldest first.
        image_sha256: hex SHA-256 of each image sent, in order.
        reply: the raw reply, or None when the call failed.
        error: why the call failed (keys scrubbed), or None.
        seconds: wall time of the call, seconds.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    time: str = Field(default_factory=lambda: datetime.now(timezone.utc).isoformat())
    task: str | None = None
    provider: str
    model: str | None = None
    system: str
    user: str
    history: tuple[tuple[str, str], ...] = ()
    image_sha256: tuple[str, ...] = ()
    reply: str | None = None
    error: str | None = None
    seconds: float = Field(default=0.0, ge=0)


class VLMLog:
    """Appends `LogEntry` lines to a ``vlm_log.jsonl`` file.

    Each entry is written with one ``write`` call and flushed, so a crash
    loses at most the line being written. Every text field is scrubbed of
    API-key values before it is written.
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)

    def append(self, entry: LogEntry) -> None:
        """Write one entry at the end of the file (creating it and its folder)."""
        data = entry.model_dump(mode="json")
        for name in ("system", "user", "reply", "error"):
            if isinstance(data.get(name), str):
                data[name] = redact(data[name], patterns=False)
        data["history"] = [[role, redact(text, patterns=False)] for role, text in data["history"]]
        line = json.dumps(data, ensure_ascii=False, sort_keys=True) + "\n"
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path, "a", encoding="utf-8") as handle:
            handle.write(line)
            handle.flush()

    def __iter__(self) -> Iterator[LogEntry]:
        return iter(read_log(self.path))


def read_log(path: str | os.PathLike[str]) -> list[LogEntry]:
    """Every entry of a ``vlm_log.jsonl`` file, in order.

    Raises:
        ProviderError: the file is missing, or a line is not a valid entry
            (the message names the line).
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ProviderError(
            f"no VLM log at {path}; point to the vlm_log.jsonl of a run that used a model"
        ) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ProviderError(f"cannot read the VLM log {path}: {exc}") from None
    entries = []
    for number, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            entries.append(LogEntry.model_validate(json.loads(line)))
        except (json.JSONDecodeError, ValidationError) as exc:
            first = str(exc).splitlines()[0]
            raise ProviderError(
                f"line {number} of the VLM log {path} is not a log entry ({first}); "
                f"the file is damaged: record the run again"
            ) from None
    return entries
