"""The heuristic's revision (task 3): a feedback request applied to the object's parts.

`revise` reads the request (`t2a.reason.heuristic.reader.parse_request`),
finds each target on the labeled faces (a part by its finder, levels of a
stacked part by `t2a.reason.heuristic.locate.tiers`, labels as given) and
applies the edits (`t2a.reason.heuristic.request.apply_request`). What cannot
be found or reached raises `t2a.AssignmentError` with phrasings that work.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

from t2a.errors import AssignmentError, T2AWarning
from t2a.models import Assignment
from t2a.reason.context import AssignContext
from t2a.reason.heuristic.descriptors import Descriptors
from t2a.reason.heuristic.locate import Located, Locator, tiers
from t2a.reason.heuristic.objects import ObjectFunction, PartFunction
from t2a.reason.heuristic.reader import parse_request
from t2a.reason.heuristic.request import Selection, Target, apply_request, suggestions

__all__ = ["revise"]


def revise(
    context: AssignContext, obj: ObjectFunction, d: Descriptors, loc: Locator, *, method: str
) -> Assignment:
    """The next revision of ``context.previous`` after ``context.request``.

    Args:
        context: a feedback context (``previous`` and ``request`` set).
        obj: the object the prompt asks for.
        d: the descriptors of ``context.faces``.
        loc: the finders over ``d``.
        method: the assigner's name, recorded in the result.
    """
    previous = context.previous
    assert previous is not None and context.request is not None
    names = obj.part_names
    try:
        request = parse_request(context.request)
    except AssignmentError as exc:
        raise AssignmentError(
            str(exc).split(" Try, for example")[0] + " " + suggestions(names)
        ) from None
    every = {int(x) for x in d.label[d.labeled]}
    resolve = _Resolve(obj, d, loc, every)
    labels, notes = apply_request(request, set(previous.labels), every, resolve)
    part_labels = {p.name: {int(d.label[i]) for i in loc.find(p.finder).regions} for p in obj.parts}
    parts = tuple(p for p in names if part_labels[p] & labels)
    return Assignment(
        prompt=context.prompt,
        component=context.component,
        labels=tuple(sorted(labels)),
        parts=parts,
        method=method,
        revision=previous.revision + 1,
        feedback=context.request,
        notes=(f"read {context.request!r} as: {request.describe()}", *notes),
    )


def _level_of(target: Target, part: str, stacked: bool) -> Selection | None:
    """The levels a target asks for on a part.

    "top" and "bottom" said without a part ("not the top one", "only the bottom")
    name a level of a stacked part (a shelf's boards), and the whole part they
    stand for on other objects (a lamp's shade); an object's own part called
    "top" keeps any selection asked for.
    """
    word = target.part
    if word not in ("top", "bottom") or word == part:
        return target.select
    if not stacked:
        return None
    return target.select or Selection("top" if word == "top" else "bottom")


@dataclass(frozen=True)
class _Resolve:
    """The `t2a.reason.heuristic.request.Resolver` of one object's labeled faces."""

    obj: ObjectFunction
    d: Descriptors
    loc: Locator
    every: set[int]

    def __call__(self, target: Target, standing: set[int] | None) -> tuple[set[int], str]:
        """A target's labels and how they were found (see `Resolver`)."""
        if target.kind == "labels":
            return self._labels(target)
        part = self._part(target)
        got = self._found(part)
        how = got.reason
        if got.unreachable:
            k = len(got.unreachable)
            how += (
                f"; {k} more region{'s' * (k > 1)} of the {part.name} cannot be reached by "
                "the robot (no label) and stay bare"
            )
        select = _level_of(target, part.name, part.stacked)
        if select is None:
            return {int(self.d.label[i]) for i in got.regions}, how
        return self._levels(part, got, select, standing)

    def _labels(self, target: Target) -> tuple[set[int], str]:
        bad = sorted(set(target.labels) - self.every)
        if bad:
            raise AssignmentError(
                f"there is no label {', '.join(map(str, bad))} on this object; "
                f"its labels are 1 to {max(self.every) if self.every else 0}"
            )
        return set(target.labels), f"labels {', '.join(map(str, target.labels))}"

    def _part(self, target: Target) -> PartFunction:
        """The object's part a target names; an error lists the parts there are."""
        assert target.part is not None
        obj, names = self.obj, self.obj.part_names
        part = obj.part(target.part)
        if part is None and target.part in ("top", "bottom"):
            raise AssignmentError(
                f"{target.text!r} names a level, but a {obj.name} has no levels and no "
                f"{target.part}: its parts are {', '.join(names)}. " + suggestions(names)
            )
        if part is None:
            raise AssignmentError(
                f"a {obj.name} has no {target.text!r} that I can find; its parts are "
                f"{', '.join(names)}. " + suggestions(names)
            )
        return part

    def _found(self, part: PartFunction) -> Located:
        """The part found on the labeled faces; an error says why not."""
        got = self.loc.find(part.finder)
        if got:
            return got
        if got.unreachable:
            raise AssignmentError(
                f"the {part.name} of this {self.obj.name} cannot be reached by the robot: "
                f"{got.reason}. Panels go only on labeled faces; choose another part "
                "or name labels from the labeled image, e.g. 'add labels 3 and 5'"
            )
        raise AssignmentError(
            f"I could not find the {part.name} of this {self.obj.name} on the labeled faces "
            f"({got.reason}); name its labels instead, e.g. 'add labels 3 and 5'"
        )

    def _levels(
        self, part: PartFunction, got: Located, select: Selection, standing: set[int] | None
    ) -> tuple[set[int], str]:
        """The selected levels of a found part; a shortfall is taken with a warning."""
        d = self.d
        levels = tiers(d, got.regions)
        n = len(levels)
        counted = f"{n} level{'s' * (n != 1)}"
        if standing is not None:
            # A removal counts among the levels that carry panels now.
            carrying = [g for g in levels if any(int(d.label[i]) in standing for i in g)]
            if carrying and len(carrying) < n:
                levels, n = carrying, len(carrying)
                counted = f"{n} panelled level{'s' * (n != 1)}"
        picked = select.pick(levels)
        if not picked:
            raise AssignmentError(
                f"the {part.name} of this {self.obj.name} has {counted}; there is no {select}"
            )
        chosen = tuple(i for g in picked for i in g)
        how = f"{select} of {counted} of the {part.name}: " + ", ".join(
            str(int(d.label[i])) for i in sorted(chosen)
        )
        if len(picked) < select.wanted:
            short = (
                f"asked for {select} levels of the {part.name}, but only {counted} "
                f"{'is' if n == 1 else 'are'} found on this {self.obj.name}'s labeled faces; "
                f"took {'it' if n == 1 else 'all ' + str(n)}. If it has more, a finer "
                "pitch may separate them, or name labels instead"
            )
            warnings.warn(short, T2AWarning, stacklevel=7)
            how += f" ({short})"
        return {int(d.label[i]) for i in chosen}, how
