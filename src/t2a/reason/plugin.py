"""Built-in assigners: `heuristic`, `rule` and `random`, registered like any plugin."""

from __future__ import annotations

from typing import Any

from t2a.plugins.hookspecs import hookimpl

__all__ = ["register_assigners"]


@hookimpl
def register_assigners(register: Any) -> None:
    """Register the offline heuristic and the paper's two baselines."""
    from t2a.reason.baselines import RandomAssigner, RuleAssigner
    from t2a.reason.heuristic.assigner import HeuristicAssigner

    register(HeuristicAssigner())
    register(RuleAssigner())
    register(RandomAssigner())
