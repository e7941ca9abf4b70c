"""The paper's two baselines: `rule` (every upward face) and `random` (a seeded subset).

Both ignore the prompt's meaning, as in the paper's Experiments: the rule
assumes horizontal surfaces are the functional ones (right on tables and
shelves, wrong on chairs, lamps and bins); random picks labels blindly.
Neither reads feedback; `t2a.feedback` revises their assignments with the
heuristic (see `t2a.reason.assign.feedback`).
"""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from t2a.errors import AssignmentError
from t2a.models import Assignment
from t2a.plugins.backends import Assigner
from t2a.reason.context import AssignContext

__all__ = ["RandomAssigner", "RuleAssigner", "random_count"]


def _upward(context: AssignContext) -> list[int]:
    return sorted(
        r.label for r in context.faces.regions if r.label is not None and r.direction == "+z"
    )


class RuleAssigner(Assigner):
    """The paper's rule-based baseline: panels on every upward-facing labeled face."""

    name = "rule"
    description = "paper baseline: panels on every upward-facing labeled face"
    revises = False

    def assign(self, context: AssignContext) -> Assignment:
        """Every labeled +z region, whatever the prompt."""
        self.parse_options(context.options)
        if context.is_feedback:
            raise AssignmentError("the rule baseline does not revise; use method='heuristic'")
        labels = _upward(context)
        return Assignment(
            prompt=context.prompt,
            component=context.component,
            labels=tuple(labels),
            method=self.name,
            notes=(
                f"rule: all {len(labels)} upward-facing labeled faces "
                "(the paper's rule-based baseline; the prompt is not read)",
            ),
        )


def random_count(n_labels: int, n_upward: int) -> int:
    """How many labels `random` draws by default: as many as the rule would pick.

    That keeps the two baselines the same size, so they differ only in which
    faces they choose. At least one label is drawn when any exists.
    """
    if n_labels == 0:
        return 0
    return int(min(n_labels, max(1, n_upward)))


class RandomAssigner(Assigner):
    """The paper's random baseline: a seeded random subset of the labels."""

    name = "random"
    description = "paper baseline: a seeded random subset of the labels"
    revises = False

    class Options(BaseModel):
        """Options of the random baseline.

        Attributes:
            seed: seed of the generator; the same seed and faces give the same labels.
            count: how many labels to draw; default: as many as the rule baseline picks
                (the number of upward-facing labels), at least 1.
            fraction: draw this fraction of all labels instead (rounded, at least 1).
        """

        model_config = ConfigDict(extra="forbid")
        seed: int = 0
        count: int | None = Field(default=None, ge=0)
        fraction: float | None = Field(default=None, gt=0, le=1)

    def assign(self, context: AssignContext) -> Assignment:
        """A uniform random subset of the labels, without replacement."""
        opts = self.parse_options(context.options)
        if context.is_feedback:
            raise AssignmentError("the random baseline does not revise; use method='heuristic'")
        every = context.faces.labels
        if opts.count is not None and opts.fraction is not None:
            raise AssignmentError("give the random baseline either count or fraction, not both")
        if opts.count is not None:
            k = min(opts.count, len(every))
            how = f"count={opts.count}"
        elif opts.fraction is not None:
            k = min(len(every), max(1, round(opts.fraction * len(every))))
            how = f"fraction={opts.fraction}"
        else:
            k = random_count(len(every), len(_upward(context)))
            how = "as many as the rule baseline picks"
        rng = np.random.default_rng(opts.seed)
        chosen = rng.choice(np.array(every, dtype=int), size=k, replace=False) if k else []
        return Assignment(
            prompt=context.prompt,
            component=context.component,
            labels=tuple(int(x) for x in chosen),
            method=self.name,
            notes=(f"random: {k} of {len(every)} labels ({how}), seed {opts.seed}",),
        )
