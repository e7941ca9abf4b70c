"""The `heuristic` assigner: the paper's two reasoning steps without a model.

Step 1 (function-aware part selection): recognise the object in the prompt
and look up, in `t2a.reason.functions`, which of its parts need a panel.
Step 2 (geometry-aware label mapping): find those parts on the labeled faces
with the geometric finders of `t2a.reason.locate`. Feedback (task 3) is read
by `t2a.reason.requests` and its part words are found the same way.

It decides from geometry alone: region directions, planes, areas and the
voxel occupancy. It never reads the part names on regions or grids; those are
the ground truth that tests and benchmarks judge it by.
"""

from __future__ import annotations

import warnings

from pydantic import BaseModel, ConfigDict

from t2a.errors import AssignmentError, T2AWarning
from t2a.models import Assignment
from t2a.plugins.backends import Assigner
from t2a.reason.context import AssignContext
from t2a.reason.descriptors import Descriptors, describe
from t2a.reason.functions import GENERIC, OBJECTS, ObjectFunction, known_objects, recognize
from t2a.reason.locate import Locator, tiers
from t2a.reason.requests import Selection, Target, apply_request, parse_request, suggestions

__all__ = ["HeuristicAssigner", "object_for"]


def object_for(prompt: str, override: str | None = None) -> tuple[ObjectFunction, str]:
    """The object function for a prompt, and a note saying how it was chosen.

    Args:
        prompt: the user's description.
        override: an object name from the table that wins over the prompt.

    Raises:
        AssignmentError: ``override`` is not an object the table knows.
    """
    if override is not None:
        for obj in OBJECTS:
            if obj.name == override:
                return obj, f"object {obj.name!r} given as an option"
        raise AssignmentError(
            f"the heuristic knows no object {override!r}; it knows {', '.join(known_objects())}"
        )
    found = recognize(prompt)
    if found is None:
        warnings.warn(
            f"the heuristic does not recognise the object in {prompt!r}; it assumes the broad "
            f"top surfaces are used. Name one of {', '.join(known_objects())} in the prompt, "
            "pass object=..., or use method='vlm'.",
            T2AWarning,
            stacklevel=4,
        )
        return GENERIC, (
            f"no known object in {prompt!r}: assumed the broad top surfaces are what it is used by"
        )
    return found, f"recognised a {found.name} in {prompt!r}: {found.purpose}"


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


class HeuristicAssigner(Assigner):
    """Offline default: a table of object functions plus geometric descriptors."""

    name = "heuristic"
    description = "offline, no model: object-function table + geometry of the labeled faces"
    revises = True

    class Options(BaseModel):
        """Options of the heuristic.

        Attributes:
            object: an object name from the table to use instead of reading the prompt.
        """

        model_config = ConfigDict(extra="forbid")
        object: str | None = None

    def assign(self, context: AssignContext) -> Assignment:
        """First assignment, or the next revision when ``context.is_feedback``."""
        opts = self.parse_options(context.options)
        if context.component != "panel":
            raise AssignmentError(
                f"the heuristic only knows where panels go, not {context.component!r} "
                "components; use component='panel' or method='vlm'"
            )
        obj, how = object_for(context.prompt, opts.object)
        d = describe(context.faces, context.grid)
        loc = Locator(d)
        if context.is_feedback:
            return self._revise(context, obj, d, loc)
        notes = [how]
        labels: set[int] = set()
        parts: list[str] = []
        for part in obj.panel_parts:
            got = loc.find(part.finder)
            if got:
                labels |= {int(d.label[i]) for i in got.regions}
                parts.append(part.name)
                notes.append(f"{part.name} ({part.why}): {got.reason}")
            else:
                notes.append(f"{part.name} not found ({part.why}): {got.reason}")
        skipped = [p.name for p in obj.parts if not p.panel]
        if skipped:
            notes.append("no panels on " + ", ".join(skipped) + " (structure, not surfaces)")
        return Assignment(
            prompt=context.prompt,
            component=context.component,
            labels=tuple(sorted(labels)),
            parts=tuple(parts),
            method=self.name,
            notes=tuple(notes),
        )

    def _revise(
        self, context: AssignContext, obj: ObjectFunction, d: Descriptors, loc: Locator
    ) -> Assignment:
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

        def resolve(target: Target, standing: set[int] | None) -> tuple[set[int], str]:
            if target.kind == "labels":
                bad = sorted(set(target.labels) - every)
                if bad:
                    raise AssignmentError(
                        f"there is no label {', '.join(map(str, bad))} on this object; "
                        f"its labels are 1 to {max(every) if every else 0}"
                    )
                return set(target.labels), f"labels {', '.join(map(str, target.labels))}"
            assert target.part is not None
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
            got = loc.find(part.finder)
            if not got:
                if got.unreachable:
                    raise AssignmentError(
                        f"the {part.name} of this {obj.name} cannot be reached by the robot: "
                        f"{got.reason}. Panels go only on labeled faces; choose another part "
                        "or name labels from the labeled image, e.g. 'add labels 3 and 5'"
                    )
                raise AssignmentError(
                    f"I could not find the {part.name} of this {obj.name} on the labeled faces "
                    f"({got.reason}); name its labels instead, e.g. 'add labels 3 and 5'"
                )
            chosen = got.regions
            how = got.reason
            if got.unreachable:
                k = len(got.unreachable)
                how += (
                    f"; {k} more region{'s' * (k > 1)} of the {part.name} cannot be reached by "
                    "the robot (no label) and stay bare"
                )
            select = _level_of(target, part.name, part.stacked)
            if select is not None:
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
                        f"the {part.name} of this {obj.name} has {counted}; there is no {select}"
                    )
                chosen = tuple(i for g in picked for i in g)
                how = f"{select} of {counted} of the {part.name}: " + ", ".join(
                    str(int(d.label[i])) for i in sorted(chosen)
                )
                if len(picked) < select.wanted:
                    short = (
                        f"asked for {select} levels of the {part.name}, but only {counted} "
                        f"{'is' if n == 1 else 'are'} found on this {obj.name}'s labeled faces; "
                        f"took {'it' if n == 1 else 'all ' + str(n)}. If it has more, a finer "
                        "pitch may separate them, or name labels instead"
                    )
                    warnings.warn(short, T2AWarning, stacklevel=6)
                    how += f" ({short})"
            return {int(d.label[i]) for i in chosen}, how

        labels, notes = apply_request(request, set(previous.labels), every, resolve)
        part_labels = {
            p.name: {int(d.label[i]) for i in loc.find(p.finder).regions} for p in obj.parts
        }
        parts = tuple(p for p in names if part_labels[p] & labels)
        return Assignment(
            prompt=context.prompt,
            component=context.component,
            labels=tuple(sorted(labels)),
            parts=parts,
            method=self.name,
            revision=previous.revision + 1,
            feedback=context.request,
            notes=(f"read {context.request!r} as: {request.describe()}", *notes),
        )
