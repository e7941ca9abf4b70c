"""The plugin manager and the backend registry built from it.

Loading is lazy and idempotent: the first lookup registers the built-in
plugins, then the ``t2a`` entry points of installed distributions, and asks
each plugin's hooks for its backends, remembering where each came from.

``T2A_PLUGINS`` restricts which entry-point plugins load: unset loads all;
a comma-separated list loads only the entry points (or distributions) named;
an empty value loads none. Built-in backends always load. A name in it that
matches no installed entry point gives a `t2a.T2AWarning`.

One broken plugin does not break the others. An entry point that fails to
load, a hook that raises, a registration that is not a backend, and two
backends of one kind under one name are each recorded as a `BrokenPlugin`:
`t2a plugins` lists them, other names resolve as usual, and asking for the
broken name raises its `t2a.PluginError` (a `t2a.BackendClashError` for a
clash). A hook function whose name is no t2a hook (``register_generator``)
is never called, so it gives a `t2a.T2AWarning` saying so.
"""

from __future__ import annotations

import importlib
import re
from dataclasses import dataclass, field
from typing import Any

import pluggy
from pydantic.fields import FieldInfo
from pydantic_core import to_jsonable_python

from t2a.errors import BackendClashError, PluginError, UnknownBackendError, one_line, short_repr
from t2a.plugins import hookspecs
from t2a.plugins.backends import KINDS, Backend
from t2a.plugins.entrypoints import load_entry_point, wanted_entry_points, warn_unknown_hooks

__all__ = [
    "BUILTIN_PLUGINS",
    "BackendInfo",
    "BrokenPlugin",
    "OptionInfo",
    "get_assigner",
    "get_backend",
    "get_executor",
    "get_generator",
    "get_plugin_manager",
    "get_renderer",
    "get_vlm",
    "list_backends",
    "list_broken",
    "origin_of",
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

    @property
    def missing(self) -> tuple[str, ...]:
        """The modules the backend requires that are not installed (none: it is available)."""
        return self.backend.missing()

    @property
    def install(self) -> str | None:
        """What to run to make an unavailable backend available; None when it is."""
        if not self.missing:
            return None
        extra = self.backend.extra
        return f'pip install "t2a[{extra}]"' if extra else "pip install " + " ".join(self.missing)

    def options(self) -> list[OptionInfo]:
        """The fields of the backend's ``Options`` model, in their order."""
        return [OptionInfo.of(n, f) for n, f in self.backend.Options.model_fields.items()]

    def as_dict(self, *, options: bool = False) -> dict[str, Any]:
        """Kind, name, origin and description, for `t2a plugins --json`; for an
        unavailable backend also ``missing`` and ``install``; with ``options``, its
        ``options`` (`OptionInfo.as_dict`)."""
        out: dict[str, Any] = {
            "kind": self.kind,
            "name": self.name,
            "origin": self.origin,
            "description": self.description,
        }
        if self.missing:
            out.update(missing=list(self.missing), install=self.install)
        if options:
            out["options"] = [o.as_dict() for o in self.options()]
        return out


@dataclass(frozen=True)
class OptionInfo:
    """One keyword option of a backend: a field of its ``Options`` model."""

    name: str
    type: str
    required: bool
    default: Any
    description: str

    @classmethod
    def of(cls, name: str, field: FieldInfo) -> OptionInfo:
        """The option of a pydantic field (a default factory is called for its value)."""
        required = field.is_required()
        default = None if required else field.get_default(call_default_factory=True)
        return cls(name, _type_name(field.annotation), required, default, field.description or "")

    def as_dict(self) -> dict[str, Any]:
        """Name, type, required, default (as JSON) and description."""
        return {
            "name": self.name,
            "type": self.type,
            "required": self.required,
            "default": to_jsonable_python(self.default, fallback=repr),
            "description": self.description,
        }


def _type_name(annotation: Any) -> str:
    """``int``, ``str | None``, ``tuple[float, ...]``: a type as it is written."""
    if isinstance(annotation, type) and not getattr(annotation, "__args__", None):
        return annotation.__name__
    return re.sub(r"\b(typing|collections\.abc|pathlib|t2a(\.\w+)*)\.", "", str(annotation))


@dataclass(frozen=True)
class BrokenPlugin:
    """A plugin, or one backend of it, that cannot be used, and the error using it raises.

    ``kind`` and ``name`` are None where they are not known (an entry point
    that failed to import registered nothing).
    """

    kind: str | None
    name: str | None
    origin: str
    error: PluginError

    @property
    def reason(self) -> str:
        """The error's message, on one line."""
        return one_line(self.error)

    def as_dict(self) -> dict[str, str | None]:
        """Kind, name, origin, an empty description and the ``error``, for `t2a plugins --json`."""
        return {
            "kind": self.kind,
            "name": self.name,
            "origin": self.origin,
            "description": "",
            "error": self.reason,
        }


@dataclass
class _Found:
    """What the hooks registered: usable backends by kind and name, and the broken ones."""

    backends: dict[str, dict[str, BackendInfo]]
    broken: list[BrokenPlugin] = field(default_factory=list)


class _State:
    def __init__(self) -> None:
        self.pm: pluggy.PluginManager | None = None
        self.origins: dict[int, str] = {}
        self.unloaded: list[BrokenPlugin] = []
        self.found: _Found | None = None
        self.collecting = False


_state = _State()


def _broken(
    kind: str | None,
    name: str | None,
    origin: str,
    message: str,
    cause: BaseException | None = None,
) -> BrokenPlugin:
    error = PluginError(message)
    error.__cause__ = cause
    return BrokenPlugin(kind, name, origin, error)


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
    unloaded = [
        BrokenPlugin(None, None, *problem)
        for ep in wanted_entry_points()
        if (problem := load_entry_point(pm, ep, origins)) is not None
    ]
    _state.pm, _state.origins, _state.unloaded, _state.found = pm, origins, unloaded, None
    return pm


def register_plugin(plugin: Any, name: str | None = None) -> None:
    """Register an in-process plugin (a module or object with hookimpls).

    Useful in notebooks and tests; installed packages use the entry point.

    Raises:
        PluginError: the name is taken, or a hook function's arguments do not
            match its hook.
    """
    pm = get_plugin_manager()
    try:
        pm.register(plugin, name=name)
    except (pluggy.PluginValidationError, ValueError) as exc:
        shown = name or short_repr(plugin)
        raise PluginError(f"cannot register the plugin {shown}: {one_line(exc)}") from exc
    origin = f"plugin {pm.get_name(plugin)}"
    _state.origins[id(plugin)] = origin
    _state.found = None
    warn_unknown_hooks(pm, plugin, origin, stacklevel=2)  # at the caller's line


def unregister_plugin(plugin: Any) -> None:
    """Remove a plugin registered with `register_plugin`."""
    pm = get_plugin_manager()
    pm.unregister(plugin)
    _state.origins.pop(id(plugin), None)
    _state.found = None


def reset() -> None:
    """Forget every plugin; the next lookup loads them afresh (for tests)."""
    _state.pm, _state.origins, _state.unloaded, _state.found = None, {}, [], None


def _name_of(backend: Any) -> str | None:
    name = getattr(backend, "name", None)
    return name if isinstance(name, str) and name else None


def _registration_problem(backend: Any, kind: str, origin: str) -> str | None:
    """What is wrong with registering ``backend`` as a ``kind`` (None if nothing)."""
    base = KINDS[kind]
    if not isinstance(backend, base):
        return (
            f"{origin} registered {short_repr(backend)} as a {kind}, but it is not a "
            f"t2a.plugins.{base.__name__} instance"
        )
    if _name_of(backend) is None:
        return f"{origin} registered a {kind} with no name"
    return None


def _collect() -> _Found:
    if _state.found is not None:
        return _state.found
    if _state.collecting:
        raise PluginError(
            "a hook looked up a backend while the registry is being built; look it up "
            "when a method of your backend is called, not in the hook or in __init__"
        )
    _state.collecting = True
    try:
        _state.found = _found(get_plugin_manager())
    finally:
        _state.collecting = False
    return _state.found


def _found(pm: pluggy.PluginManager) -> _Found:
    """Ask every plugin's hooks for its backends; record what cannot be used."""
    found = _Found({kind: {} for kind in KINDS}, list(_state.unloaded))
    named: dict[tuple[str, str], list[BackendInfo]] = {}
    for kind, hook_name in _HOOKS.items():
        for impl in getattr(pm.hook, hook_name).get_hookimpls():
            origin = _state.origins.get(id(impl.plugin), f"plugin {impl.plugin_name}")

            def register(backend: Any, *, _kind: str = kind, _origin: str = origin) -> None:
                name, problem = _name_of(backend), _registration_problem(backend, _kind, _origin)
                if problem is not None:
                    found.broken.append(_broken(_kind, name, _origin, problem))
                elif name is not None:
                    info = BackendInfo(_kind, name, _origin, backend.description, backend)
                    named.setdefault((_kind, name), []).append(info)

            try:
                impl.function(register=register)
            except Exception as exc:
                failed = f"{origin}: its {hook_name} hook failed: {one_line(exc)}"
                found.broken.append(_broken(kind, None, origin, failed, exc))
    for (kind, name), infos in named.items():
        if len(infos) == 1:
            found.backends[kind][name] = infos[0]
            continue
        origins = [info.origin for info in infos]
        clash = BackendClashError(kind, name, *origins)
        found.broken.append(BrokenPlugin(kind, name, ", ".join(origins), clash))
    return found


def list_backends(kind: str | None = None) -> list[BackendInfo]:
    """Every usable backend (of one kind, if given), sorted by kind and name."""
    backends = _collect().backends
    kinds = list(KINDS) if kind is None else [_check_kind(kind)]
    return [backends[k][n] for k in kinds for n in sorted(backends[k])]


def list_broken(kind: str | None = None) -> list[BrokenPlugin]:
    """Every broken plugin or backend (of one kind, or of no known kind, if given)."""
    broken = _collect().broken
    if kind is None:
        return list(broken)
    _check_kind(kind)
    return [b for b in broken if b.kind in (None, kind)]


def origin_of(backend: Backend) -> str | None:
    """Where a registered backend came from; None if it is not (yet) registered."""
    found = _state.found
    if found is None:
        return None
    for info in found.backends.get(backend.kind, {}).values():
        if info.backend is backend:
            return info.origin
    return None


def _check_kind(kind: str) -> str:
    if kind not in KINDS:
        raise UnknownBackendError("backend kind", kind, KINDS)
    return kind


def get_backend(kind: str, name: str) -> Any:
    """The backend of ``kind`` called ``name``.

    Raises:
        UnknownBackendError: no such backend; the message lists the others and
            any broken plugin that may have provided it.
        BackendClashError: two plugins registered a backend of that name.
        PluginError: the backend of that name was registered wrongly.
    """
    found = _collect()
    backends = found.backends[_check_kind(kind)]
    if name in backends:
        return backends[name].backend
    for problem in found.broken:
        if problem.kind == kind and problem.name == name:
            raise problem.error.with_traceback(None)
    suspects = [b.reason for b in found.broken if b.kind in (None, kind) and b.name is None]
    raise UnknownBackendError(kind, name, backends, suspects)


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
