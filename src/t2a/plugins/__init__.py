"""Plugins: the hooks, the backend base classes, and the registry."""

from t2a.plugins.backends import KINDS, VLM, Assigner, Backend, Executor, Generator, Renderer
from t2a.plugins.hookspecs import hookimpl
from t2a.plugins.registry import (
    BackendInfo,
    BrokenPlugin,
    get_assigner,
    get_backend,
    get_executor,
    get_generator,
    get_plugin_manager,
    get_renderer,
    get_vlm,
    list_backends,
    list_broken,
    register_plugin,
    reset,
    unregister_plugin,
)

__all__ = [
    "KINDS",
    "VLM",
    "Assigner",
    "Backend",
    "BackendInfo",
    "BrokenPlugin",
    "Executor",
    "Generator",
    "Renderer",
    "get_assigner",
    "get_backend",
    "get_executor",
    "get_generator",
    "get_plugin_manager",
    "get_renderer",
    "get_vlm",
    "hookimpl",
    "list_backends",
    "list_broken",
    "register_plugin",
    "reset",
    "unregister_plugin",
]
