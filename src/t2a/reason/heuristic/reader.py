"""Reading a person's feedback request ("no panels on the backrest") without a model.

`parse_request` turns the words into a `t2a.reason.heuristic.request.FeedbackRequest`:
each clause has an operation (*set*, *add* or *remove*) and targets (a part
word with an optional "bottom two"-style selection, label numbers, "all", or
"the rest"). `t2a.reason.heuristic.request.apply_request` then applies it.

The reading is by keywords and grammar cues (`t2a.reason.heuristic.cues`), not
a phrase table: negations (no, not, without, remove, take off, leave bare...)
make *remove*; "also", "too", "add", "as well", "plus" and a request that opens
with "and" make *add*; "only", "just", "nothing but" and a plain "put panels on
X" make *set* (the new full set, as in the paper's task 3). "except", "apart
from" and "but" after "everything" invert the clause before them. Words it
cannot place raise `t2a.AssignmentError` with phrasings that work; nothing is
guessed silently.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Literal

from t2a._text import clean_request, find_phrases, tokens
from t2a.errors import AssignmentError
from t2a.reason.heuristic import cues
from t2a.reason.heuristic.request import (
    Edit,
    FeedbackRequest,
    Op,
    Selection,
    Target,
    suggestions,
)

__all__ = ["parse_request"]

_DETERMINERS = ("the", "its", "my", "this", "that", "a")

# Clause boundaries; "!" marks an exception ("except ..."), "^" a soft one ("but ..."),
# "," a list item that keeps the operation before it unless it has its own.
_SPLITS: tuple[tuple[re.Pattern[str], str], ...] = (
    (re.compile(r"[.;!?]+"), " | "),
    (re.compile(r"\b(?:except(?: for)?|apart from|other than|save for|aside from)\b"), " |! "),
    (re.compile(r"\bbut\b"), " |^ "),
    (re.compile(r"\b(?:however|though|although|whereas|while|instead)\b"), " | "),
    (re.compile(r",\s*(?=(?:and\s+)?(?:not|no|nothing|none|nowhere|never)\b)"), " | "),
    (re.compile(r"\band(?=\s+(?:not|no|nothing|nowhere)\b)"), " | "),
    (re.compile(r"(?:,\s*|\band\s+)(?=(?:also|plus|add)\b)"), " | "),
    (re.compile(r"(?<=\w)\s+(?=also\b)"), " | "),
    (re.compile(r","), " |, "),
)


def _clauses(text: str) -> list[tuple[str, str]]:
    t = " " + re.sub(r"[|^!]", ".", text.lower()).replace("’", "'").replace("-", " ") + " "
    t = t.replace("'", "")
    t = re.sub(r"\bas well\b", " aswell ", t)
    t = re.sub(r"\bnothing but\b", " only ", t)
    # Idioms whose ordinals count nothing.
    t = re.sub(r"\b(?:on|at) second thoughts?\b|\bfirst of all\b|\bfirst off\b", " ", t)
    t = re.sub(r"\bdo not\b|\bdon t\b", " dont ", t)
    t = re.sub(r"\bnone of\b|\bno more\b", " no ", t)
    for pattern, repl in _SPLITS:
        t = pattern.sub(repl, t)
    out = []
    for piece in t.split("|"):
        mark = ""
        if piece and piece[0] in "!^,":
            mark, piece = piece[0], piece[1:]
        if piece.strip() or mark:
            out.append((mark, piece.strip()))
    return out


def _targets(words: list[str], raw: str) -> tuple[list[Target], set[int]]:
    """Targets in one clause's words, and the word positions they used."""
    used: set[int] = set()
    found: list[tuple[int, Target]] = []
    for m in cues.LABELS.finditer(raw):
        numbers = tuple(int(n) for n in cues.DIGITS.findall(m.group(1)))
        found.append((m.start(), Target("labels", labels=numbers, text=m.group(0).strip())))
        for n in numbers:
            used.update(i for i, w in enumerate(words) if w == str(n))
    used.update(i for i, w in enumerate(words) if re.fullmatch(cues.LABEL_WORDS, w))
    hits = find_phrases(words, cues.PART_PHRASES)
    # "top"/"bottom" right before another part word select levels of it.
    selectors = {i for i, (s, e, c) in enumerate(hits) if c in ("top", "bottom")}
    for k, (start, end, canon) in enumerate(hits):
        if k in selectors and (
            (start > 0 and words[start - 1] == "from")
            or (start > 1 and words[start - 2 : start] == ["from", "the"])
            or words[end : end + 1] == ["of"]
        ):
            used.update(range(start, end))
            continue
        if k in selectors and k + 1 < len(hits):
            gap = words[end : hits[k + 1][0]]
            if all(w in cues.NUMBERS or w.isdigit() or w in ("the", "most") for w in gap):
                continue
        tail = words[end : end + 2]
        number = cues.number(tail[0]) if tail else None
        count = 1 if number is None else number
        stop = end + (0 if number is None else 1)
        if (
            k in selectors
            and (stop > end or words[end : end + 1] in (["one"], ["ones"], ["level"]))
            and (k + 1 >= len(hits) or hits[k + 1][0] > stop + 1)
        ):
            # "the top one", "the bottom two": levels of the part named before;
            # resolved by parse_request.
            if words[stop : stop + 1] in (["one"], ["ones"], ["level"]):
                stop += 1
            used.update(range(start, stop))
            side: Literal["bottom", "top"] = "top" if canon == "top" else "bottom"
            found.append(
                (
                    start,
                    Target(
                        "part",
                        part="~" + canon,
                        select=Selection(side, count),
                        text=" ".join(words[start:stop]),
                    ),
                )
            )
            continue
        select, first = _selection(words, start, hits, k)
        used.update(range(first, end))
        text = " ".join(words[first:end])
        found.append((start, Target("part", part=canon, select=select, text=text)))
    found.sort(key=lambda item: item[0])
    return [t for _, t in found], used


def _selection(
    words: list[str], start: int, hits: list[tuple[int, int, str]], k: int
) -> tuple[Selection | None, int]:
    """A "bottom two" / "second from the top" selection around a part word."""
    first = start
    end_word: Literal["bottom", "top", "middle"] | None = None
    count: int | None = None
    nth: int | None = None
    i = start - 1
    while i >= 0 and start - i <= 4:
        w = words[i]
        if w in cues.LOW:
            end_word = "bottom"
        elif w in cues.HIGH:
            end_word = "top"
        elif w in cues.MIDDLE:
            end_word = "middle"
        elif cues.number(w) is not None:
            count = cues.number(w)
        elif w in cues.ORDINALS:
            nth = cues.ORDINALS[w]
        elif w not in ("the", "most", "very"):
            break
        first = i
        i -= 1
    after = words[hits[k][1] : hits[k][1] + 4]
    if "from" in after and ("top" in after or "bottom" in after):
        end_word = "top" if "top" in after else "bottom"
    if end_word is None and nth is None:
        return None, start
    if end_word is None:
        end_word = "bottom"
    return _levels(end_word, count, nth), first


def _levels(
    end: Literal["bottom", "top", "middle"], count: int | None, nth: int | None
) -> Selection:
    """The selection for an end, a count and an ordinal: "the first two" is a count of
    two from that end, "the second (one)" the second level, "the third two" is refused."""
    if nth is not None and count is not None and count != 1:
        if nth != 1:
            raise AssignmentError(
                f"I cannot tell which levels 'the {nth} {count}' means; say 'the bottom "
                f"{count}', 'the top {count}' or 'the level {nth} from the bottom'"
            )
        return Selection(end, count)
    if nth is not None:
        return Selection(end, 1, nth)
    return Selection(end, 1 if count is None else count)


def _bare_selection(words: list[str]) -> Selection | None:
    """A level named without its part ("but the lowest", "the top two")."""
    end: Literal["bottom", "top", "middle"] | None = None
    count: int | None = None
    nth: int | None = None
    for w in words:
        if end is None and w in cues.LOW:
            end = "bottom"
        elif end is None and w in cues.HIGH:
            end = "top"
        elif end is None and w in cues.MIDDLE:
            end = "middle"
        elif cues.number(w) is not None:
            count = cues.number(w)
        elif w in cues.ORDINALS:
            nth = cues.ORDINALS[w]
    if end is None:
        return None
    return _levels(end, count, nth)


def _said_as_level(words: list[str]) -> bool:
    """Whether a top or bottom word is used as a noun phrase ("the highest (one)")."""
    return any(
        w in cues.LOW | cues.HIGH and i > 0 and words[i - 1] in ("the", "very")
        for i, w in enumerate(words)
    )


def _unplaceable(words: list[str]) -> list[str]:
    """Position words naming a side ("the left side", "front"), not verbs ("left bare")."""
    odd = []
    for i, w in enumerate(words):
        if w not in cues.UNPLACEABLE:
            continue
        before = words[i - 1] if i else ""
        after = words[i + 1] if i + 1 < len(words) else ""
        if (
            w in ("left", "right")
            and before not in ("the", "on", "to", "at", "its")
            and after
            not in (
                "side",
                "hand",
                "half",
                "end",
                "one",
            )
        ):
            continue
        odd.append(w)
    return sorted(set(odd))


def _anaphora(target: Target, last_part: str | None) -> Target:
    """Resolve "the top one" to a level of the part named before.

    With no part named before it stays a level of the part word "top" or "bottom":
    the object decides what that is (its top, or the top level of its shelves).
    """
    if target.kind != "part" or not (target.part or "").startswith("~"):
        return target
    end = str(target.part)[1:]
    if last_part is None:
        return Target("part", part=end, select=target.select, text=target.text)
    return Target("part", part=last_part, select=target.select, text=target.text)


def _op(words: list[str]) -> tuple[Op, bool]:
    """The clause's own operation, and whether it had an operation word at all."""
    ws = set(words)
    neg = bool(ws & cues.NEGATIONS) or ("take" in ws and ws & {"off", "away", "out"} != set())
    only = bool(ws & cues.ONLY)
    add = bool(ws & cues.ADDS)
    if only and neg:
        return ("remove" if ws & cues.REMOVAL_VERBS else "set"), True
    if neg:
        return "remove", True
    if only:
        return "set", True
    if add:
        return "add", True
    return "set", False


def parse_request(text: str) -> FeedbackRequest:
    """Read a feedback request into edits.

    Args:
        text: the person's words ("panels only on the seat, not the backrest").

    Returns:
        the `FeedbackRequest`, with at least one edit.

    Raises:
        AssignmentError: the request is not a string, is empty or is not valid
            text (`t2a._text.clean_request`: control characters and escape
            sequences are read as spaces, bytes that are not UTF-8 refused), asks
            for zero levels, names something after "on", "from", "to"... that is
            no part or label it knows, says what to do but not where, uses
            left/right/front, or has nothing it can read. The message suggests
            phrasings that work.
    """
    text = clean_request(text)
    reading = _Reading(text)
    clauses = _clauses(text)
    for k, (mark, clause) in enumerate(clauses):
        lists_next = k + 1 < len(clauses) and clauses[k + 1][0] == ","
        reading.read(mark, clause, lists_next)
    if reading.unknown:
        names = ", ".join(repr(u) for u in dict.fromkeys(reading.unknown))
        raise AssignmentError(
            f"I could not understand {names} in the request {text!r}: it names no part "
            "I know. " + suggestions()
        )
    if not reading.edits:
        raise AssignmentError(f"I could not understand the request {text!r}. " + suggestions())
    return FeedbackRequest(text=text, edits=tuple(reading.edits))


@dataclass
class _Reading:
    """A request read clause by clause: the edits so far and what carries to the next clause."""

    text: str
    edits: list[Edit] = field(default_factory=list)
    unknown: list[str] = field(default_factory=list)
    last_part: str | None = None
    prev_op: Op | None = None
    prev_universal: bool = False

    def read(self, mark: str, clause: str, lists_next: bool) -> None:
        """Read one clause; ``mark`` is its boundary ("!", "^", "," or "") and
        ``lists_next`` whether a list item ("," mark) follows it."""
        words = tokens(clause)
        odd = _unplaceable(words)
        if odd:
            raise AssignmentError(
                f"I cannot tell {', '.join(repr(w) for w in odd)} on the voxel model in "
                f"{self.text!r}: it has no front, back or sides of its own. Name the labels "
                "you see on the labeled image instead, e.g. 'add labels 3 and 5'."
            )
        targets, used = self._targets(words, clause)
        universal = not targets and bool(set(words) & cues.UNIVERSAL)
        rest = bool(set(words) & cues.REST) and (
            bool(set(words) & cues.UNIVERSAL) or "the" in words or bool(set(words) & cues.NEGATIONS)
        )
        op, explicit = self._op(words, mark)
        unknown = _unknown_words(words, used)
        if unknown:
            self.unknown.extend(unknown)
            return
        if rest and not targets:
            targets = [Target("rest", text="everything else")]
        elif universal:
            targets = [Target("all", text="everything")]
        elif not targets and op == "remove" and ("panel" in words or not words):
            targets = [Target("all", text="every panel")]
        if targets:
            self.edits.append(Edit(op, tuple(targets), clause))
            self.prev_op = op
            self.prev_universal = any(t.kind == "all" for t in targets) or bool(
                set(words) & cues.UNIVERSAL
            )
        elif explicit and lists_next:
            # "as well, the legs": the operation carries to the list that follows.
            self.prev_op = op
        elif explicit and op != "remove":
            raise AssignmentError(
                f"I understood that you want to {op} panels in {self.text!r}, but not where. "
                + suggestions()
            )

    def _targets(self, words: list[str], clause: str) -> tuple[list[Target], set[int]]:
        """The clause's targets, levels said without a part resolved, and the words used."""
        targets, used = _targets(words, clause)
        targets = [_anaphora(t, self.last_part) for t in targets]
        if not targets and self.last_part is not None:
            level = _bare_selection(words)
            if level is not None:
                targets = [Target("part", part=self.last_part, select=level, text=str(level))]
        elif not targets and _said_as_level(words):
            # "the uppermost one" with no part before: a level of the part word itself.
            level = _bare_selection(words)
            if level is not None and level.end != "middle":
                targets = [Target("part", part=level.end, select=level, text=str(level))]
        for t in targets:
            if t.kind == "part" and t.part not in ("top", "bottom"):
                self.last_part = t.part
        return targets, used

    def _op(self, words: list[str], mark: str) -> tuple[Op, bool]:
        """The clause's operation, read with the clause before it, and whether it was said."""
        op, explicit = _op(words)
        prev = self.prev_op
        if not explicit and not mark and prev is None and words[:1] == ["and"]:
            # "and the legs" as a whole request continues the current design: add.
            return "add", True
        if mark == "!" and prev is not None:
            op = "set" if prev == "remove" else "remove"
        elif mark == "," and not explicit and prev is not None:
            op = prev
        elif mark == "^" and not explicit and prev is not None:
            if self.prev_universal:
                op = "set" if prev == "remove" else "remove"
            else:
                op = "add" if prev == "remove" else prev
        return op, explicit


def _unknown_words(words: list[str], used: set[int]) -> list[str]:
    """Words after "on", "from", "to"... that could name a target but are none it knows."""
    unknown = []
    for i, w in enumerate(words):
        if w not in cues.PREP_BEFORE_TARGET or i + 1 >= len(words):
            continue
        j = i + 1
        while j < len(words) and words[j] in _DETERMINERS:
            j += 1
        if j < len(words) and j not in used and cues.content(words[j]):
            unknown.append(words[j])
    return unknown
