"""The plugin manager and the backend registry built from it.

Loading is lazy and idempotent: the first lookup registers the built-in
plugins, then the ``t2a`` entry points of installed distributions, and asks
each plugin's hooks for its backends, remembering where each came from.

``T2A_PLUGINS`` restricts which entry-point plugins load: unset loads all;
a comma-separated list loads only the entry points (or distributions) named;
an empty value loads none. Built-in backends always load.
"""

from __future__ import annotations

import importlib
import os
from dataclasses import dataclass
from importlib import metadata
from typing import Any

import pluggy

from t2a.errors import BackendClashError, PluginError, UnknownBackendError
from t2a.plugins import hookspecs
from t2a.plugins.backends import KINDS, Backend

__all__ = [
    "BUILTIN_PLUGINS",
    "BackendInfo",
    "get_assigner",
    "get_backend",
    "get_executor",
    "get_generator",
    "get_plugin_manager",
    "get_renderer",
    "get_vlm",
    "list_backends",
    "register_plugin",
    "reset",
    "unregister_plugin",
]

#: Modules of the built-in backends; each implements the hooks like any plugin.
BUILTIN_PLUGINS: tuple[str, ...] = (
    # "t2a.<package>.plugin",
    "t2a.reason.plugin",
    "t2a.generators.plugin",
    "t2a.render.plugin",
    "t2a.providers.plugin",
    "t2a.executors.plugin",
)

BUILTIN = "built-in"
_HOOKS = {kind: f"register_{kind}s" for kind in KINDS}


@dataclass(frozen=True)
class BackendInfo:
    """A registered backend and where it came from."""

    kind: str
    name: str
    origin: str
    description: str
    backend: Backend

    def as_dict(self) -> dict[str, str]:
        """Kind, name, origin and description, for `t2a plugins --json`."""
        return {
            "kind": self.kind,
            "name": self.name,
            "origin": self.origin,
            "description": self.description,
        }


class _State:
    def __init__(self) -> None:
        self.pm: pluggy.PluginManager | None = None
        self.origins: dict[int, str] = {}
        self.backends: dict[str, dict[str, BackendInfo]] | None = None


_state = _State()


def _wanted_entry_points() -> list[metadata.EntryPoint]:
    selected = os.environ.get("T2A_PLUGINS")
    names = None if selected is None else {n.strip() for n in selected.split(",") if n.strip()}
    chosen = []
    for ep in metadata.entry_points(group=hookspecs.PROJECT):
        dist = ep.dist.name if ep.dist is not None else ""
        if names is None or ep.name in names or dist in names:
            chosen.append(ep)
    return chosen


def get_plugin_manager() -> pluggy.PluginManager:
    """The one plugin manager, created and loaded on first use."""
    if _state.pm is not None:
        return _state.pm
    pm = pluggy.PluginManager(hookspecs.PROJECT)
    pm.add_hookspecs(hookspecs)
    origins: dict[int, str] = {}
    for module_name in BUILTIN_PLUGINS:
        module = importlib.import_module(module_name)
        pm.register(module, name=module_name)
        origins[id(module)] = BUILTIN
    for ep in _wanted_entry_points():
        if pm.get_plugin(ep.name) is not None:
            continue
        dist = ep.dist
        where = f"{dist.name} {dist.version}" if dist is not None else f"entry point {ep.name}"
        try:
            plugin = ep.load()
        except Exception as exc:
            raise PluginError(
                f"the t2a plugin {ep.name!r} from {where} failed to load: {exc}. "
                f"Fix or uninstall it, or leave it out with T2A_PLUGINS."
            ) from exc
        pm.register(plugin, name=ep.name)
        origins[id(plugin)] = where
    pm.check_pending()
    _state.pm, _state.origins, _state.backends = pm, origins, None
    return pm


def register_plugin(plugin: Any, name: str | None = None) -> None:
    """Register an in-process plugin (a module or object with hookimpls).

    Useful in notebooks and tests; installed packages use the entry point.
    """
    pm = get_plugin_manager()
    pm.register(plugin, name=name)
    _state.origins[id(plugin)] = f"plugin {pm.get_name(plugin)}"
    _state.backends = None


def unregister_plugin(plugin: Any) -> None:
    """Remove a plugin registered with `register_plugin`."""
    pm = get_plugin_manager()
    pm.unregister(plugin)
    _state.origins.pop(id(plugin), None)
    _state.backends = None


def reset() -> None:
    """Forget every plugin; the next lookup loads them afresh (for tests)."""
    _state.pm, _state.origins, _state.backends = None, {}, None


def _collect() -> dict[str, dict[str, BackendInfo]]:
    if _state.backends is not None:
        return _state.backends
    pm = get_plugin_manager()
    found: dict[str, dict[str, BackendInfo]] = {kind: {} for kind in KINDS}
    for kind, hook_name in _HOOKS.items():
        base = KINDS[kind]
        for impl in getattr(pm.hook, hook_name).get_hookimpls():
            origin = _state.origins.get(id(impl.plugin), f"plugin {impl.plugin_name}")

            def register(
                backend: Any,
                *,
                _kind: str = kind,
                _origin: str = origin,
                _base: type[Backend] = base,
            ) -> None:
                if not isinstance(backend, _base):
                    raise PluginError(
                        f"{_origin} registered {backend!r} as a {_kind}, but it is not a "
                        f"t2a.plugins.{_base.__name__} instance"
                    )
                name = getattr(backend, "name", None)
                if not isinstance(name, str) or not name:
                    raise PluginError(f"{_origin} registered a {_kind} with no name")
                if name in found[_kind]:
                    raise BackendClashError(_kind, name, found[_kind][name].origin, _origin)
                found[_kind][name] = BackendInfo(_kind, name, _origin, backend.description, backend)

            impl.function(register=register)
    _state.backends = found
    return found


def list_backends(kind: str | None = None) -> list[BackendInfo]:
    """Every registered backend (of one kind, if given), sorted by kind and name."""
    backends = _collect()
    kinds = list(KINDS) if kind is None else [_check_kind(kind)]
    return [backends[k][n] for k in kinds for n in sorted(backends[k])]


def _check_kind(kind: str) -> str:
    if kind not in KINDS:
        raise UnknownBackendError("backend kind", kind, KINDS)
    return kind


def get_backend(kind: str, name: str) -> Any:
    """The backend of ``kind`` called ``name``; `UnknownBackendError` lists the others."""
    backends = _collect()[_check_kind(kind)]
    if name not in backends:
        raise UnknownBackendError(kind, name, backends)
    return backends[name].backend


def get_generator(name: str) -> Any:
    """The generator called ``name``."""
    return get_backend("generator", name)


def get_vlm(name: str) -> Any:
    """The VLM provider called ``name``."""
    return get_backend("vlm", name)


def get_renderer(name: str) -> Any:
    """The renderer called ``name``."""
    return get_backend("renderer", name)


def get_assigner(name: str) -> Any:
    """The assigner called ``name``."""
    return get_backend("assigner", name)


def get_executor(name: str) -> Any:
    """The executor called ``name``."""
    return get_backend("executor", name)
