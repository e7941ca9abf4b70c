"""Plugins: registration through hooks, entry points, clashes, unknown names, the CLI."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

import t2a
import t2a.plugins
from t2a.cli import main
from t2a.plugins import Generator, hookimpl

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "plugin"


class Cone(Generator):
    name = "cone-test"
    description = "a test generator"

    def generate(self, prompt, *, seed=0, **options):
        raise NotImplementedError


class InProcessPlugin:
    @hookimpl
    def register_generators(self, register):
        register(Cone())


def test_in_process_plugin_is_found_and_listed(fresh_plugins, capsys):
    plugin = InProcessPlugin()
    t2a.plugins.register_plugin(plugin, name="cone-plugin")
    t2a.plugins.get_plugin_manager().check_pending()
    assert isinstance(t2a.get_generator("cone-test"), Cone)
    info = [b for b in t2a.plugins.list_backends("generator") if b.name == "cone-test"]
    assert info[0].origin == "plugin cone-plugin"
    assert main(["plugins", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    assert {
        "kind": "generator",
        "name": "cone-test",
        "origin": "plugin cone-plugin",
        "description": "a test generator",
    } in listed
    t2a.plugins.unregister_plugin(plugin)
    with pytest.raises(t2a.UnknownBackendError):
        t2a.get_generator("cone-test")


def test_unknown_name_lists_known_names(fresh_plugins):
    t2a.plugins.register_plugin(InProcessPlugin(), name="cone-plugin")
    with pytest.raises(t2a.UnknownBackendError, match="cone-test") as info:
        t2a.get_generator("nope")
    assert "nope" in str(info.value)
    assert isinstance(info.value, LookupError)


def test_name_clash_names_both_origins(fresh_plugins):
    t2a.plugins.register_plugin(InProcessPlugin(), name="first")
    t2a.plugins.register_plugin(InProcessPlugin(), name="second")
    with pytest.raises(t2a.BackendClashError) as info:
        t2a.get_generator("cone-test")
    assert "plugin first" in str(info.value) and "plugin second" in str(info.value)


def test_registering_a_non_backend_is_an_error(fresh_plugins):
    class Bad:
        @hookimpl
        def register_vlms(self, register):
            register(object())

    t2a.plugins.register_plugin(Bad(), name="bad")
    with pytest.raises(t2a.PluginError, match=r"not a t2a\.plugins\.VLM"):
        t2a.plugins.list_backends()


def _fake_distribution(tmp_path: Path, name: str, entry: str) -> Path:
    """Real entry-point metadata on sys.path: a .dist-info folder beside the source."""
    site = tmp_path / "site"
    info = site / f"{name.replace('-', '_')}-0.1.0.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 0.1.0\n")
    (info / "entry_points.txt").write_text(f"[t2a]\n{entry}\n")
    return site


def test_example_plugin_loads_through_entry_point_metadata(
    fresh_plugins, tmp_path, monkeypatch, capsys
):
    site = _fake_distribution(tmp_path, "t2a-pyramid", "pyramid = t2a_pyramid.plugin")
    monkeypatch.syspath_prepend(str(EXAMPLE / "src"))
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.delenv("T2A_PLUGINS", raising=False)
    mesh = t2a.get_generator("pyramid").generate("a pyramid with 4 steps")
    assert mesh.part_names == ("step1", "step2", "step3", "step4")
    assert mesh.extents[2] == pytest.approx(0.4)
    assert main(["plugins"]) == 0
    out = capsys.readouterr().out
    line = next(row for row in out.splitlines() if "pyramid" in row)
    assert line.split()[:3] == ["generator", "pyramid", "t2a-pyramid"]


def test_T2A_PLUGINS_restricts_entry_points(fresh_plugins, tmp_path, monkeypatch):
    site = _fake_distribution(tmp_path, "t2a-pyramid", "pyramid = t2a_pyramid.plugin")
    monkeypatch.syspath_prepend(str(EXAMPLE / "src"))
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.setenv("T2A_PLUGINS", "")
    assert "pyramid" not in {b.name for b in t2a.plugins.list_backends()}
    t2a.plugins.reset()
    monkeypatch.setenv("T2A_PLUGINS", "pyramid")
    assert "pyramid" in {b.name for b in t2a.plugins.list_backends()}


def test_broken_entry_point_is_a_clear_error(fresh_plugins, tmp_path, monkeypatch):
    site = _fake_distribution(tmp_path, "t2a-broken", "broken = no_such_module_here")
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.setenv("T2A_PLUGINS", "broken")
    with pytest.raises(t2a.PluginError, match=r"broken.*t2a-broken 0\.1\.0.*failed to load"):
        t2a.plugins.list_backends()


def test_cli_error_is_one_line_and_exit_2(fresh_plugins, tmp_path, monkeypatch, capsys):
    site = _fake_distribution(tmp_path, "t2a-broken", "broken = no_such_module_here")
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.setenv("T2A_PLUGINS", "broken")
    assert main(["plugins"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("t2a: error:") and err.count("\n") == 1
    with pytest.raises(t2a.PluginError):
        main(["--debug", "plugins"])


@pytest.mark.slow
def test_pip_install_example_plugin_shows_in_t2a_plugins(tmp_path):
    """The real thing: pip installs the example package; a new process lists it."""
    target = tmp_path / "target"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "--target",
            str(target),
            str(EXAMPLE),
        ],
        check=True,
    )
    env = {**os.environ, "PYTHONPATH": str(target)}
    env.pop("T2A_PLUGINS", None)
    code = textwrap.dedent("""
        import sys
        from t2a.cli import main
        sys.exit(main(["plugins", "--json"]))
    """)
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, check=True, capture_output=True, text=True
    ).stdout
    rows = json.loads(out)
    assert {
        "kind": "generator",
        "name": "pyramid",
        "origin": "t2a-pyramid 0.1.0",
        "description": "stepped pyramid; 'a pyramid with 4 steps' (example plugin)",
    } in rows
