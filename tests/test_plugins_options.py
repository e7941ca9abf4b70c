"""`t2a plugins --options`, and backends listed as unavailable while their extra is missing."""

from __future__ import annotations

import json

import pytest
from pydantic import BaseModel, ConfigDict, Field

import t2a
import t2a.plugins
from t2a.cli import main
from t2a.plugins import Generator


class NeedsSDK(Generator):
    """A generator whose SDK is not installed."""

    name = "needs-sdk"
    description = "needs an SDK"
    requires = ("t2a_no_such_sdk.client",)
    extra = "nosuch"

    class Options(BaseModel):
        model_config = ConfigDict(extra="forbid")

        host: str = Field(description="where the service runs")
        retries: int = Field(default=3, ge=0, description="attempts after the first")

    def generate(self, prompt, *, seed=0, **options):
        raise t2a.GeneratorError('install it: pip install "t2a[nosuch]"')


class NoExtra(NeedsSDK):
    name = "no-extra"
    extra = ""


class SDKPlugin:
    @t2a.hookimpl
    def register_generators(self, register):
        register(NeedsSDK())
        register(NoExtra())


@pytest.fixture
def sdk_plugin(fresh_plugins):
    plugin = SDKPlugin()
    t2a.plugins.register_plugin(plugin, name="sdk-plugin")
    yield plugin
    t2a.plugins.unregister_plugin(plugin)


def test_options_are_listed_with_type_default_and_description(capsys):
    assert main(["plugins", "--options", "--kind", "generator"]) == 0
    lines = capsys.readouterr().out.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("generator  parametric"))
    assert lines[at + 1] == "    sections (int, default 32): segments around round parts"
    assert "    path (Path, required)" in lines  # the file generator's


def test_options_in_json_keep_the_plain_rows_without_the_flag(capsys):
    assert main(["plugins", "--json", "--kind", "executor"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert all("options" not in row for row in plain)
    assert main(["plugins", "--json", "--options", "--kind", "executor"]) == 0
    rows = {row["name"]: row for row in json.loads(capsys.readouterr().out)}
    options = {o["name"]: o for o in rows["ursocket"]["options"]}
    assert options["host"] == {
        "name": "host",
        "type": "str",
        "required": True,
        "default": None,
        "description": "",
    }
    assert options["port"]["default"] == 30002 and options["port"]["type"] == "int"
    assert isinstance(options["gripper"]["default"], dict)  # a nested model, as JSON


def test_a_backend_without_its_extra_is_listed_as_unavailable(sdk_plugin, capsys):
    info = {b.name: b for b in t2a.plugins.list_backends("generator")}
    assert info["needs-sdk"].missing == ("t2a_no_such_sdk.client",)
    assert info["needs-sdk"].install == 'pip install "t2a[nosuch]"'
    assert info["no-extra"].install == "pip install t2a_no_such_sdk.client"
    assert info["parametric"].missing == () and info["parametric"].install is None
    assert main(["plugins", "--kind", "generator"]) == 0
    out = capsys.readouterr().out
    usable, unavailable = out.split("unavailable: 2")
    assert "needs-sdk" not in usable and "parametric" in usable
    row = next(line for line in unavailable.splitlines() if line.startswith("generator  needs-sdk"))
    assert row.endswith('pip install "t2a[nosuch]" (missing: t2a_no_such_sdk.client)')
    assert main(["plugins", "--json", "--kind", "generator"]) == 0
    rows = {row["name"]: row for row in json.loads(capsys.readouterr().out)}
    assert rows["needs-sdk"]["install"] == 'pip install "t2a[nosuch]"'
    assert rows["needs-sdk"]["missing"] == ["t2a_no_such_sdk.client"]
    # still registered: using it gives the backend's own advice
    with pytest.raises(t2a.GeneratorError, match=r"t2a\[nosuch\]"):
        t2a.get_generator("needs-sdk").generate("x")
