"""Lazy re-exports: a package names its public names, each module loads on first use.

A package's ``__init__`` lists ``name -> module`` and gets the module
``__getattr__`` and ``__dir__`` (PEP 562) from `lazy_exports`; static type
checkers read the same names from an ``if TYPE_CHECKING:`` import block. So
``import t2a.render`` is cheap and ``t2a.render.render_mesh`` imports
`t2a.render.api` (and numpy, Pillow) only then.
"""

from __future__ import annotations

import importlib
import sys
import warnings
from collections.abc import Callable, Iterable, Mapping
from typing import Any

__all__ = ["deprecated_names", "lazy_exports"]


def lazy_exports(
    package: str, names: Mapping[str, str], *, subpackages: Iterable[str] = ()
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The ``__getattr__`` and ``__dir__`` of ``package``, whose ``names`` map each
    public name to the module that defines it.

    A name is imported on first use and cached in the package, so it costs one
    import. Each of ``subpackages`` is an attribute too, imported on first use
    (the import itself sets it). ``dir()`` lists the names, the subpackages and
    the package's ``__all__``.
    """
    lazy_packages = frozenset(subpackages)

    def __getattr__(name: str) -> Any:
        if name in lazy_packages:
            return importlib.import_module(f"{package}.{name}")
        module = names.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        public = getattr(sys.modules[package], "__all__", ())
        return sorted({*names, *lazy_packages, *public})

    return __getattr__, __dir__


def deprecated_names(module: str, renamed: Mapping[str, tuple[Any, str]]) -> Callable[[str], Any]:
    """The ``__getattr__`` of ``module`` that still answers to old names.

    ``renamed`` maps each old name to ``(the object, its new dotted name)``; using
    an old name returns the object with a `DeprecationWarning` naming the new one.
    """

    def __getattr__(name: str) -> Any:
        if name not in renamed:
            raise AttributeError(f"module {module!r} has no attribute {name!r}")
        value, new = renamed[name]
        warnings.warn(f"{module}.{name} is deprecated; use {new}", DeprecationWarning, stacklevel=2)
        return value

    return __getattr__
