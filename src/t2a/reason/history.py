"""`History`: the revisions of one design's assignment, with undo and redo.

Revision 0 is the first assignment; each feedback request appends the next.
Undo steps back (the undone revisions stay available to redo until a new
request is made). A history round-trips through JSON, so a run folder can
keep it.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

from t2a.errors import AssignmentError
from t2a.models import Assignment, LabeledFaces

__all__ = ["History"]


class History:
    """An undoable list of assignment revisions.

    Args:
        first: revision 0 (optional; `push` it later otherwise).
    """

    def __init__(self, first: Assignment | None = None) -> None:
        self._revisions: list[Assignment] = []
        self._redo: list[Assignment] = []
        if first is not None:
            self.push(first)

    # --- reading -----------------------------------------------------------------
    @property
    def current(self) -> Assignment:
        """The revision in force."""
        if not self._revisions:
            raise AssignmentError("the history is empty; assign first (t2a.assign)")
        return self._revisions[-1]

    @property
    def revisions(self) -> tuple[Assignment, ...]:
        """Every revision in force, oldest first."""
        return tuple(self._revisions)

    def __len__(self) -> int:
        return len(self._revisions)

    def __iter__(self) -> Iterator[Assignment]:
        return iter(self._revisions)

    @property
    def can_undo(self) -> bool:
        """True when there is a revision before the current one."""
        return len(self._revisions) > 1

    @property
    def can_redo(self) -> bool:
        """True when an undone revision can be restored."""
        return bool(self._redo)

    # --- changing ----------------------------------------------------------------
    def push(self, assignment: Assignment) -> Assignment:
        """Append the next revision; its ``revision`` must follow the current one.

        A push after an undo forgets the undone revisions.
        """
        expected = len(self._revisions)
        if assignment.revision != expected:
            raise AssignmentError(
                f"this history expects revision {expected} next, got revision "
                f"{assignment.revision}; make it with t2a.feedback(history.current, ...)"
            )
        self._revisions.append(assignment)
        self._redo.clear()
        return assignment

    def feedback(self, text: str, faces: LabeledFaces, **kwargs: Any) -> Assignment:
        """Revise the current assignment with `t2a.feedback` and push the result."""
        from t2a.reason.assign import feedback

        return self.push(feedback(self.current, text, faces, **kwargs))

    def undo(self) -> Assignment:
        """Step back one revision and return the one now in force."""
        if not self.can_undo:
            raise AssignmentError("nothing to undo: this is the first assignment")
        self._redo.append(self._revisions.pop())
        return self.current

    def redo(self) -> Assignment:
        """Restore the last undone revision and return it."""
        if not self._redo:
            raise AssignmentError("nothing to redo")
        self._revisions.append(self._redo.pop())
        return self.current

    # --- serialising -------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-ready data: the revisions in force and the undone ones."""
        return {
            "revisions": [a.model_dump(mode="json") for a in self._revisions],
            "undone": [a.model_dump(mode="json") for a in self._redo],
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> History:
        """Rebuild a history from `to_dict` data; `AssignmentError` if it is malformed."""
        try:
            history = cls()
            history._revisions = [Assignment.model_validate(a) for a in data["revisions"]]
            history._redo = [Assignment.model_validate(a) for a in data.get("undone", [])]
        except (KeyError, TypeError, ValueError) as exc:
            raise AssignmentError(f"not a saved assignment history: {exc}") from None
        numbers = [a.revision for a in history._revisions]
        if numbers != list(range(len(numbers))):
            raise AssignmentError(
                f"a saved history must hold revisions 0, 1, 2...; it holds {numbers}"
            )
        return history

    def to_json(self) -> str:
        """JSON text of `to_dict`."""
        return json.dumps(self.to_dict(), indent=2)

    @classmethod
    def from_json(cls, text: str) -> History:
        """Rebuild a history from `to_json` text."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise AssignmentError(f"not a saved assignment history: {exc}") from None
        return cls.from_dict(data)
