"""`Assignment`: which labeled regions get which component, and how that was decided."""

from __future__ import annotations

from pydantic import Field, field_validator

from t2a.models._base import T2AModel

__all__ = ["Assignment", "Exchange"]


class Exchange(T2AModel):
    """One model call as it was made: the exact texts, image hashes and the raw reply."""

    task: str = Field(description="'parts', 'labels' or 'feedback' (the paper's three tasks)")
    system: str
    user: str
    image_sha256: tuple[str, ...] = ()
    reply: str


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

    @field_validator("labels")
    @classmethod
    def _sorted_unique(cls, labels: tuple[int, ...]) -> tuple[int, ...]:
        if any(label < 1 for label in labels):
            raise ValueError("labels are positive integers")
        return tuple(sorted(set(labels)))
