"""The shape of the object table: `ObjectFunction` and its `PartFunction` s.

The tables themselves are `t2a.reason.heuristic.objects` (everyday objects)
and `t2a.reason.heuristic.objects_built` (built things: stairs, houses,
beds...), merged there into one public `OBJECTS`.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["ObjectFunction", "PartFunction", "part"]


@dataclass(frozen=True)
class PartFunction:
    """One part of an object.

    Attributes:
        name: the part's name as reported in `t2a.Assignment.parts` ("seat").
        finder: the geometric rule that finds it (a key of `t2a.reason.heuristic.locate.FINDERS`).
        panel: True when the part needs a panel for the object to do its job.
        why: one sentence: what the part does and why it needs (or not) a surface.
        words: canonical part words (keys of `t2a.reason.heuristic.objects.PART_WORDS`)
            a person may call it by.
        stacked: True when the part is a stack of levels (a shelf's boards): then
            "the top" or "the bottom one" said of the object means its top or bottom level.
    """

    name: str
    finder: str
    panel: bool
    why: str
    words: tuple[str, ...]
    stacked: bool = False


@dataclass(frozen=True)
class ObjectFunction:
    """What an object is for, part by part.

    Attributes:
        name: the object's name ("chair").
        words: nouns and noun phrases that name it (lower case, singular).
        purpose: one sentence on what the object is for.
        parts: its parts, panel parts first.
        uses: words (lower case, singular) of what the object is for ("sit", "book"):
            a prompt that names no object but one of these asks for it.
    """

    name: str
    words: tuple[str, ...]
    purpose: str
    parts: tuple[PartFunction, ...]
    uses: tuple[str, ...] = ()

    @property
    def panel_parts(self) -> tuple[PartFunction, ...]:
        """The parts that need a panel."""
        return tuple(p for p in self.parts if p.panel)

    def part(self, word: str) -> PartFunction | None:
        """The part a canonical part word refers to on this object, or None."""
        for p in self.parts:
            if p.name == word:
                return p
        for p in self.parts:
            if word in p.words:
                return p
        return None

    @property
    def part_names(self) -> tuple[str, ...]:
        """Every part name, in table order."""
        return tuple(p.name for p in self.parts)


def part(
    name: str, finder: str, panel: bool, why: str, *words: str, stacked: bool = False
) -> PartFunction:
    """A `PartFunction` whose words are its own name and ``words``."""
    return PartFunction(name, finder, panel, why, (name, *words), stacked)
