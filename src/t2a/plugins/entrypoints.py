"""Entry-point plugins: which to load (``T2A_PLUGINS``), loading them, checking their hooks.

Nothing here raises for a broken plugin: `load_entry_point` returns what went
wrong, for the registry to list, and a name in ``T2A_PLUGINS`` that matches
nothing, or a hook function that matches no t2a hook, gives a `t2a.T2AWarning`.
"""

from __future__ import annotations

import difflib
import os
import re
import warnings
from importlib import metadata
from typing import Any

import pluggy

from t2a.errors import PluginError, T2AWarning, one_line, short_repr
from t2a.plugins import hookspecs

__all__ = ["load_entry_point", "wanted_entry_points", "warn_unknown_hooks"]


def _canonical(name: str) -> str:
    """A distribution name as packaging compares them (``T2A_Pyramid`` is ``t2a-pyramid``)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def wanted_entry_points() -> list[metadata.EntryPoint]:
    """The ``t2a`` entry points that ``T2A_PLUGINS`` selects (all when it is unset).

    Warns:
        T2AWarning: a name in ``T2A_PLUGINS`` is no installed entry point or distribution.
    """
    every = list(metadata.entry_points(group=hookspecs.PROJECT))
    selected = os.environ.get("T2A_PLUGINS")
    if selected is None:
        return every
    names = {n.strip() for n in selected.split(",") if n.strip()}
    wanted = {_canonical(n) for n in names}
    chosen = [
        ep
        for ep in every
        if ep.name in names or (ep.dist is not None and _canonical(ep.dist.name) in wanted)
    ]
    matched = {ep.name for ep in chosen} | {_canonical(ep.dist.name) for ep in chosen if ep.dist}
    installed = ", ".join(sorted({ep.name for ep in every})) or "none"
    for name in sorted(names):
        if name not in matched and _canonical(name) not in matched:
            warnings.warn(
                f"T2A_PLUGINS names {name!r}, but no installed t2a plugin has that entry-point "
                f"or distribution name (installed entry points: {installed}); it is ignored",
                T2AWarning,
                stacklevel=2,
            )
    return chosen


def warn_unknown_hooks(
    pm: pluggy.PluginManager, plugin: Any, origin: str, stacklevel: int = 2
) -> None:
    """Warn about ``plugin``'s hook functions that match no t2a hook (pluggy never calls them).

    This is pluggy's ``check_pending`` for one plugin, as warnings that name
    every such function, where it came from, and the hook it probably meant;
    ``stacklevel`` as for ``warnings.warn``, counted from the caller.
    """
    hooks = [name for name, caller in vars(pm.hook).items() if caller.has_spec()]
    for caller in pm.get_hookcallers(plugin) or ():
        impls = [impl for impl in caller.get_hookimpls() if impl.plugin is plugin]
        if caller.has_spec() or all(impl.optionalhook for impl in impls):
            continue
        close = difflib.get_close_matches(caller.name, hooks, n=1)
        hint = f"did you mean {close[0]}?" if close else "the hooks are " + ", ".join(hooks)
        warnings.warn(
            f"{origin} has a hook function {caller.name!r} that is no t2a hook, so it is never "
            f"called; {hint}",
            T2AWarning,
            stacklevel=stacklevel + 1,
        )


def load_entry_point(
    pm: pluggy.PluginManager, ep: metadata.EntryPoint, origins: dict[int, str]
) -> tuple[str, PluginError] | None:
    """Load one entry-point plugin and register it with ``pm`` (and its origin in ``origins``).

    Returns:
        None when it worked; otherwise where the plugin comes from and the error
        that says why it cannot be used (the cause chained).
    """
    dist = ep.dist
    where = f"{dist.name} {dist.version}" if dist is not None else f"entry point {ep.name}"
    what = f"the t2a plugin {ep.name!r} from {where}"
    taken = pm.get_plugin(ep.name)
    if taken is not None:
        return where, _unusable(f"{what} clashes: {origins[id(taken)]} has that name too", None)
    try:
        plugin = ep.load()
    except Exception as exc:
        return where, _unusable(f"{what} failed to load: {one_line(exc)}", exc)
    if pm.is_registered(plugin):
        return where, _unusable(
            f"{what} names {short_repr(plugin)}, already the plugin {pm.get_name(plugin)!r}", None
        )
    try:
        pm.register(plugin, name=ep.name)
    except pluggy.PluginValidationError as exc:
        return where, _unusable(f"{what} has a hook that does not fit: {one_line(exc)}", exc)
    origins[id(plugin)] = where
    warn_unknown_hooks(pm, plugin, where)
    return None


def _unusable(problem: str, cause: BaseException | None) -> PluginError:
    error = PluginError(f"{problem}. Fix or uninstall it, or leave it out with T2A_PLUGINS.")
    error.__cause__ = cause
    return error
