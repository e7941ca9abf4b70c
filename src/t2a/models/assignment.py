"""`Assignment`: which labeled regions get which component, and how that was decided.

Text that came from a model (the recorded exchanges, the part names, the notes
that quote them) is scrubbed of API keys when a model is made, with the same
`t2a.providers.base.redact` as ``vlm_log.jsonl``, so no stored copy of an
assignment (``design.json``, ``report.html``) holds a key.
"""

from __future__ import annotations

from pydantic import Field, field_validator

from t2a.models.base import T2AModel

__all__ = ["Assignment", "Exchange"]


def _scrub(value: str) -> str:
    from t2a.providers.base import redact  # lazy: the providers import the models

    return redact(value, patterns=False)


class Exchange(T2AModel):
    """One model call as it was made: the exact texts, image hashes and the raw reply.

    API keys in any of the texts are replaced by ``[redacted]`` (see the module).
    """

    task: str = Field(description="'parts', 'labels' or 'feedback' (the paper's three tasks)")
    system: str
    user: str
    image_sha256: tuple[str, ...] = ()
    reply: str

    @field_validator("system", "user", "reply")
    @classmethod
    def _no_keys(cls, text: str) -> str:
        return _scrub(text)


class Assignment(T2AModel):
    """The labels that carry a component, the parts they stand for, and their provenance.

    ``revision`` counts from 0 (the first assignment); each feedback request
    makes the next revision and is kept in ``feedback``.
    """

    prompt: str = Field(description="the user's description of the object")
    component: str = "panel"
    labels: tuple[int, ...] = ()
    parts: tuple[str, ...] = ()
    method: str = Field(description="the assigner that made it: vlm, heuristic, rule, random...")
    provider: str | None = None
    model: str | None = None
    exchanges: tuple[Exchange, ...] = ()
    revision: int = Field(default=0, ge=0)
    feedback: str | None = None
    notes: tuple[str, ...] = Field(default=(), description="human-readable reasons")

    @field_validator("parts", "notes")
    @classmethod
    def _no_keys(cls, texts: tuple[str, ...]) -> tuple[str, ...]:
        return tuple(_scrub(text) for text in texts)

    @field_validator("labels")
    @classmethod
    def _sorted_unique(cls, labels: tuple[int, ...]) -> tuple[int, ...]:
        if any(label < 1 for label in labels):
            raise ValueError("labels are positive integers")
        return tuple(sorted(set(labels)))
