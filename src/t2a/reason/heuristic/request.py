"""A parsed feedback request and how it changes labels: `FeedbackRequest`, `apply_request`.

`t2a.reason.heuristic.reader.parse_request` turns a person's words into a
`FeedbackRequest`: edits in order, each an operation (*set*, *add* or
*remove*) on targets (a part word with an optional "bottom two"-style
`Selection`, label numbers, "all", or "the rest"). `apply_request` applies the
edits to the current labels, with a callback (`Resolver`) that finds each
target's labels on the object.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

from t2a.errors import AssignmentError

__all__ = [
    "Edit",
    "FeedbackRequest",
    "Op",
    "Resolver",
    "Selection",
    "Target",
    "apply_request",
    "suggestions",
]

Op = Literal["set", "add", "remove"]


@dataclass(frozen=True)
class Selection:
    """Which levels of a part: ``count`` levels from the ``end`` ("bottom" or "top"),
    the ``nth`` level (1-based) counted from that end, or, with ``end="middle"``,
    the middle level (the middle two of an even number)."""

    end: Literal["bottom", "top", "middle"]
    count: int = 1
    nth: int | None = None

    def __post_init__(self) -> None:
        if self.count < 1 or (self.nth is not None and self.nth < 1):
            raise AssignmentError(
                f"'{self.end} {self.count if self.nth is None else self.nth}' selects no level: "
                "ask for one level or more ('the bottom two tiers'), or say "
                "'remove all panels' to clear them."
            )

    @property
    def wanted(self) -> int:
        """How many levels the selection asks for (1 for an nth level or the middle)."""
        return self.count if self.nth is None and self.end != "middle" else 1

    def pick(self, levels: list[tuple[int, ...]]) -> list[tuple[int, ...]]:
        """The chosen levels of levels ordered lowest first."""
        if self.end == "middle":
            n = len(levels)
            return levels[(n - 1) // 2 : n // 2 + 1] if n > 2 else []
        ordered = levels if self.end == "bottom" else levels[::-1]
        if self.nth is not None:
            return ordered[self.nth - 1 : self.nth]
        return ordered[: self.count]

    def __str__(self) -> str:
        if self.end == "middle":
            return "the middle one"
        if self.nth is not None:
            return f"level {self.nth} from the {self.end}"
        return f"the {self.end} {self.count}" if self.count > 1 else f"the {self.end} one"


@dataclass(frozen=True)
class Target:
    """What a clause points at.

    Attributes:
        kind: ``"part"`` (a canonical part word), ``"labels"`` (numbers the person
            read off the labeled image), ``"all"`` (every label) or ``"rest"``
            (every label not named elsewhere in the request).
        part: the canonical part word (a key of `t2a.reason.heuristic.objects.PART_WORDS`).
        labels: the label numbers, for ``kind == "labels"``.
        select: levels of the part ("the bottom two tiers"), or None for all of it.
        text: the words it was read from.
    """

    kind: Literal["part", "labels", "all", "rest"]
    part: str | None = None
    labels: tuple[int, ...] = ()
    select: Selection | None = None
    text: str = ""


@dataclass(frozen=True)
class Edit:
    """One clause: an operation on some targets."""

    op: Op
    targets: tuple[Target, ...]
    text: str


@dataclass(frozen=True)
class FeedbackRequest:
    """A parsed feedback request: its edits in order."""

    text: str
    edits: tuple[Edit, ...]

    def describe(self) -> str:
        """The reading in words: "remove backrest; add labels 3"."""
        parts = []
        for e in self.edits:
            names = []
            for t in e.targets:
                if t.kind == "part" and t.select and t.part == t.select.end:
                    names.append(str(t.select))
                elif t.kind == "part":
                    names.append(f"{t.select} {t.part}" if t.select else str(t.part))
                elif t.kind == "labels":
                    names.append("labels " + ", ".join(map(str, t.labels)))
                else:
                    names.append("everything" if t.kind == "all" else "everything else")
            parts.append(f"{e.op} {' + '.join(names)}")
        return "; ".join(parts)


def suggestions(parts: tuple[str, ...] = ("seat", "backrest")) -> str:
    """Phrasings the offline reader understands, using the object's own part names."""
    a = parts[0] if parts else "seat"
    b = parts[1] if len(parts) > 1 else a
    return (
        f"Try, for example: 'panels only on the {a}', 'no panels on the {b}', "
        f"'also the {b}', 'only the bottom two tiers', 'remove all panels', "
        "or name labels from the labeled image: 'add labels 3 and 5'."
    )


#: Finds a target's labels and says how: ``resolve(target, standing)``. ``standing``
#: is, for a removal that acts on the design as it stands (no *set* or *add* before
#: it in the request), the labels that carry panels now, so that "not the top one"
#: can mean the top one of the panelled levels; None otherwise.
Resolver = Callable[[Target, "set[int] | None"], tuple[set[int], str]]


def apply_request(
    request: FeedbackRequest, current: set[int], every: set[int], resolve: Resolver
) -> tuple[set[int], list[str]]:
    """Apply a parsed request to the current labels.

    The first *set* clause replaces the labels; later *set* clauses and *add*
    clauses add to them; *remove* clauses take away.

    Args:
        request: from `parse_request`.
        current: the labels of the assignment being revised.
        every: every label of the labeled faces.
        resolve: finds a part or label target's labels and says how, or raises
            `t2a.AssignmentError` (see `Resolver`).

    Returns:
        the new labels, and one note per target on how it was read.
    """
    notes: list[str] = []
    resolved: list[tuple[Edit, set[int]]] = []
    positives: set[int] = set()
    standing = True
    for edit in request.edits:
        labels: set[int] = set()
        standing = standing and edit.op == "remove"
        for t in edit.targets:
            if t.kind in ("all", "rest"):
                continue
            got, how = resolve(t, set(current) if standing else None)
            labels |= got
            notes.append(f"{edit.op} {t.text!r}: {how}")
        if edit.op != "remove":
            positives |= labels
        resolved.append((edit, labels))
    result = set(current)
    first_set = True
    for edit, labels in resolved:
        for t in edit.targets:
            if t.kind == "all":
                labels = labels | every
                notes.append(f"{edit.op} everything: all {len(every)} labels")
            elif t.kind == "rest":
                labels = labels | (every - positives)
                notes.append(f"{edit.op} everything else: {len(every - positives)} labels")
        if edit.op == "set":
            result = set(labels) if first_set else result | labels
            first_set = False
        elif edit.op == "add":
            result |= labels
        else:
            result -= labels
    return result & every, notes
