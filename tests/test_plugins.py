"""Plugins: registration through hooks, entry points, clashes, unknown names, the CLI.

A broken plugin (one that fails to load, a hook that raises or registers
something that is no backend, a name two plugins use) is listed by `t2a plugins`
and fails only the name it breaks; every other backend keeps working.
"""

from __future__ import annotations

import json
import os
import re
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


def test_name_clash_names_both_origins(fresh_plugins, capsys):
    t2a.plugins.register_plugin(InProcessPlugin(), name="first")
    t2a.plugins.register_plugin(InProcessPlugin(), name="second")
    with pytest.raises(t2a.BackendClashError) as info:
        t2a.get_generator("cone-test")
    assert "plugin first" in str(info.value) and "plugin second" in str(info.value)
    assert t2a.get_generator("parametric").name == "parametric"
    assert main(["plugins"]) == 0
    broken = capsys.readouterr().out.split("broken:")[1]
    row = next(line for line in broken.splitlines() if "cone-test" in line)
    assert row.split()[:2] == ["generator", "cone-test"]
    assert "plugin first, plugin second" in row and "two generators are named" in row


def test_registering_a_non_backend_is_listed_and_fails_only_its_name(fresh_plugins):
    class Bad:
        @hookimpl
        def register_vlms(self, register):
            register(object())
            register(Cone())  # a generator registered as a VLM, under its name

    t2a.plugins.register_plugin(Bad(), name="bad")
    assert "heuristic" in {b.name for b in t2a.plugins.list_backends("assigner")}
    reasons = [(b.kind, b.name, b.reason) for b in t2a.plugins.list_broken("vlm")]
    assert [(kind, name) for kind, name, _ in reasons] == [("vlm", None), ("vlm", "cone-test")]
    assert all(r.startswith("plugin bad registered") for _, _, r in reasons)
    with pytest.raises(t2a.PluginError, match=r"plugin bad registered .*not a t2a\.plugins\.VLM"):
        t2a.get_vlm("cone-test")
    with pytest.raises(t2a.UnknownBackendError, match=r"may belong to a plugin that is broken"):
        t2a.get_vlm("elsewhere")


def test_a_hook_that_raises_is_listed_with_its_cause(fresh_plugins):
    class Crashing:
        @hookimpl
        def register_renderers(self, register):
            raise ZeroDivisionError("division by zero")

    t2a.plugins.register_plugin(Crashing(), name="crashing")
    assert t2a.get_renderer("default").name == "default"
    (broken,) = t2a.plugins.list_broken()
    assert (broken.kind, broken.name, broken.origin) == ("renderer", None, "plugin crashing")
    assert "register_renderers hook failed: ZeroDivisionError: division by zero" in broken.reason
    assert isinstance(broken.error.__cause__, ZeroDivisionError)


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


def test_a_hook_that_looks_up_a_backend_is_told_when_to_do_it(fresh_plugins):
    class Eager:
        @hookimpl
        def register_generators(self, register):
            t2a.get_generator("parametric")

    t2a.plugins.register_plugin(Eager(), name="eager")
    (broken,) = t2a.plugins.list_broken()
    assert "looked up a backend while the registry is being built" in broken.reason
    assert t2a.get_generator("parametric").name == "parametric"


def test_broken_entry_point_is_listed_and_the_others_still_load(
    fresh_plugins, tmp_path, monkeypatch, capsys
):
    site = _fake_distribution(tmp_path, "t2a-broken", "broken = no_such_module_here")
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.delenv("T2A_PLUGINS", raising=False)
    assert t2a.get_generator("parametric").name == "parametric"
    (broken,) = t2a.plugins.list_broken()
    assert (broken.kind, broken.name, broken.origin) == (None, None, "t2a-broken 0.1.0")
    assert re.search(
        r"'broken' from t2a-broken 0\.1\.0 failed to load: .*no_such_module_here", broken.reason
    )
    assert isinstance(broken.error.__cause__, ModuleNotFoundError)
    assert main(["plugins"]) == 0
    out = capsys.readouterr().out
    row = out.split("broken: 1")[1].splitlines()[2]
    assert row.split()[:4] == ["?", "?", "t2a-broken", "0.1.0"] and "failed to load" in row
    assert main(["plugins", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert rows[-1]["origin"] == "t2a-broken 0.1.0" and "failed to load" in rows[-1]["error"]
    assert {"parametric", "heuristic"} <= {row["name"] for row in rows}


def test_using_a_name_a_broken_plugin_may_own_says_so_in_one_line(
    fresh_plugins, tmp_path, monkeypatch, capsys
):
    site = _fake_distribution(tmp_path, "t2a-pyramid", "pyramid = no_such_module_here")
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.setenv("T2A_PLUGINS", "pyramid")
    with pytest.raises(t2a.UnknownBackendError, match=r"t2a-pyramid 0\.1\.0 failed to load"):
        t2a.get_generator("pyramid")
    assert main(["run", "a pyramid", "--generator", "pyramid", "--out", "unused"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("t2a: error: unknown generator 'pyramid'") and err.count("\n") == 1
    assert "t2a-pyramid 0.1.0 failed to load" in err
    with pytest.raises(t2a.UnknownBackendError):
        main(["--debug", "run", "a pyramid", "--generator", "pyramid", "--out", "unused"])


def test_T2A_PLUGINS_name_that_matches_nothing_warns(fresh_plugins, tmp_path, monkeypatch):
    site = _fake_distribution(tmp_path, "t2a-pyramid", "pyramid = t2a_pyramid.plugin")
    monkeypatch.syspath_prepend(str(EXAMPLE / "src"))
    monkeypatch.syspath_prepend(str(site))
    monkeypatch.setenv("T2A_PLUGINS", "pyramd, T2A_Pyramid")
    with pytest.warns(t2a.T2AWarning, match=r"T2A_PLUGINS names 'pyramd'.*installed.*pyramid") as w:
        names = {b.name for b in t2a.plugins.list_backends()}
    assert len(w) == 1  # the distribution name, spelt loosely, matches
    assert "pyramid" in names


def _plugin_module(tmp_path: Path, monkeypatch, name: str, source: str) -> None:
    """A plugin module ``name`` on sys.path, with an entry point of that name."""
    (tmp_path / f"{name}.py").write_text(textwrap.dedent(source))
    monkeypatch.syspath_prepend(str(tmp_path))
    dist = name.replace("_", "-")
    monkeypatch.syspath_prepend(str(_fake_distribution(tmp_path, dist, f"{name} = {name}")))
    monkeypatch.setenv("T2A_PLUGINS", name)


def test_misspelt_hook_name_warns_with_the_right_name(fresh_plugins, tmp_path, monkeypatch):
    _plugin_module(
        tmp_path,
        monkeypatch,
        "t2a_misspelt",
        """
        import t2a

        @t2a.hookimpl
        def register_generator(register):
            raise AssertionError("never called")
        """,
    )
    with pytest.warns(t2a.T2AWarning) as caught:
        t2a.plugins.list_backends()
    (message,) = [str(w.message) for w in caught]
    assert message.startswith("t2a-misspelt 0.1.0 has a hook function 'register_generator'")
    assert "never called; did you mean register_generators?" in message
    assert t2a.plugins.list_broken() == []


def test_hook_with_wrong_arguments_is_listed(fresh_plugins, tmp_path, monkeypatch):
    _plugin_module(
        tmp_path,
        monkeypatch,
        "t2a_badargs",
        """
        import t2a

        @t2a.hookimpl
        def register_generators(registry):
            pass
        """,
    )
    (broken,) = t2a.plugins.list_broken()
    assert broken.origin == "t2a-badargs 0.1.0"
    assert "has a hook that does not fit" in broken.reason and "registry" in broken.reason

    class InProcess:
        @hookimpl
        def register_generators(self, registry):
            pass

    with pytest.raises(t2a.PluginError, match="cannot register the plugin mine"):
        t2a.plugins.register_plugin(InProcess(), name="mine")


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
