"""The `parts` generator: a language model writes a part program, through each official SDK
against loopback servers; corrective turns, refusals, replay, and the run folder's parts.json."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

import t2a
from providers_wire import WIRES, Reply, WireServer
from t2a.generators.part_examples import EXAMPLES
from t2a.generators.part_program import part_program_schema

KEYS = {
    "gemini": "AIzaTESTKEY-0123456789abcdefghij",
    "openai": "sk-test-openai-0123456789",
    "anthropic": "sk-ant-test-0123456789",
}
ALL_KEY_VARS = ("GEMINI_API_KEY", "GOOGLE_API_KEY", "OPENAI_API_KEY", "ANTHROPIC_API_KEY")


@pytest.fixture(params=sorted(KEYS))
def name(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    for var in ALL_KEY_VARS:
        monkeypatch.delenv(var, raising=False)
    monkeypatch.setenv(WIRES[request.param].key_env, KEYS[request.param])
    return request.param


def fenced(program: dict) -> str:
    return "Here is the part program:\n```json\n" + json.dumps(program, indent=1) + "\n```"


def floating(program: dict) -> dict:
    """``program`` with its first part lifted 0.5 m off the rest."""
    bad = copy.deepcopy(program)
    x, y, z = bad["parts"][0]["at"]
    bad["parts"][0]["at"] = [x, y, z + 0.5]
    return bad


def options(name: str, server: WireServer, **more: object) -> dict:
    return {"provider": name, "base_url": WIRES[name].base_url(server.url), "model": "m-1", **more}


@pytest.mark.parametrize("thing", sorted(EXAMPLES))
def test_builds_a_chair_a_dog_house_and_a_mug_through_each_sdk(name: str, thing: str) -> None:
    wire = WIRES[name]
    with WireServer([Reply(body=wire.ok(fenced(EXAMPLES[thing])))]) as server:
        mesh = t2a.generate(f"a {thing}", generator="parts", **options(name, server))
    names = {p["name"] for p in EXAMPLES[thing]["parts"]}
    assert set(mesh.part_names) == names and mesh.source == "parts"
    assert mesh.vertices[:, 2].min() == pytest.approx(0.0, abs=1e-9)
    (sent,) = [wire.sent(r) for r in server.requests]
    assert sent.model == "m-1"
    assert f"a {thing}" in sent.turns[0][1] and sent.turns[0][2] == []  # text only
    schema = json.dumps(part_program_schema(), separators=(",", ":"))
    assert schema in sent.system


def test_a_floating_part_is_corrected_in_the_second_turn(name: str) -> None:
    wire = WIRES[name]
    script = [
        Reply(body=wire.ok(fenced(floating(EXAMPLES["chair"])))),
        Reply(body=wire.ok(json.dumps(EXAMPLES["chair"]))),
    ]
    with WireServer(script) as server:
        mesh = t2a.generate("a chair", generator="parts", **options(name, server))
    assert "seat" in mesh.part_names
    second = wire.sent(server.requests[1]).turns
    assert [role for role, _, _ in second] == ["user", wire.assistant_role, "user"]
    assert "'leg'" in second[2][1] and "touches" in second[2][1]  # names the parts apart


def test_a_program_that_stays_invalid_is_a_clear_generator_error(name: str) -> None:
    wire = WIRES[name]
    with (
        WireServer([Reply(body=wire.ok("I would make a nice chair!"))]) as server,
        pytest.raises(t2a.GeneratorError) as caught,
    ):
        t2a.generate("a chair", generator="parts", **options(name, server))
    message = str(caught.value)
    assert "no JSON object" in message and "1 corrective turn" in message
    assert "file-parts" in message and len(server.requests) == 2
    assert KEYS[name] not in message


def test_an_absurd_size_is_refused_with_the_plausible_one() -> None:
    wire = WIRES["openai"]
    giant = copy.deepcopy(EXAMPLES["mug"])
    for part in giant["parts"]:  # a 2 m tall mug: every length times 20
        part["at"] = [20 * v for v in part["at"]]
        shape = part["shape"]
        for key in ("radius", "height", "inner_radius", "tube_radius"):
            if key in shape:
                shape[key] *= 20
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("OPENAI_API_KEY", KEYS["openai"])
        with (
            WireServer([Reply(body=wire.ok(json.dumps(giant)))]) as server,
            pytest.raises(t2a.GeneratorError, match=r"more than the 0\.75 m a mug"),
        ):
            t2a.generate("a coffee mug", generator="parts", **options("openai", server))
    correction = wire.sent(server.requests[1]).turns[2][1]
    assert "2.56 m across" in correction  # its largest extent, handle included


def test_a_schema_break_names_the_field() -> None:
    wire = WIRES["anthropic"]
    bad = copy.deepcopy(EXAMPLES["dog house"])
    bad["parts"][0]["shape"]["size"] = [0.8, -1.0, 0.6]
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("ANTHROPIC_API_KEY", KEYS["anthropic"])
        script = [Reply(body=wire.ok(json.dumps(bad))), Reply(body=wire.ok(json.dumps(bad)))]
        with (
            WireServer(script) as server,
            pytest.raises(t2a.GeneratorError, match=r"parts\.0\.shape"),
        ):
            t2a.generate("a dog house", generator="parts", **options("anthropic", server))


def test_the_log_replays_offline_bit_for_bit(name: str, tmp_path: Path) -> None:
    wire = WIRES[name]
    log = tmp_path / "vlm_log.jsonl"
    script = [
        Reply(body=wire.ok(fenced(floating(EXAMPLES["dog house"])))),
        Reply(body=wire.ok(fenced(EXAMPLES["dog house"]))),
    ]
    with WireServer(script) as server:
        live = t2a.generate("a dog house", generator="parts", **options(name, server, log=log))
    entries = t2a.providers.read_log(log)
    assert [e.task for e in entries] == ["program", "program"]
    assert KEYS[name] not in log.read_text()
    replayed = t2a.generate(
        "a dog house", generator="parts", provider="replay", recording=log, model="m-1"
    )
    assert np.array_equal(live.vertices, replayed.vertices)
    assert np.array_equal(live.faces, replayed.faces)
    assert live.part_names == replayed.part_names
    with pytest.raises(t2a.ProviderError, match="no reply to this call"):
        t2a.generate("a cat house", generator="parts", provider="replay", recording=log)


def test_a_run_keeps_parts_json_and_builds_it_again_from_the_cli(tmp_path: Path) -> None:
    from t2a.cli import main

    wire = WIRES["openai"]
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("OPENAI_API_KEY", KEYS["openai"])
        with WireServer([Reply(body=wire.ok(fenced(EXAMPLES["dog house"])))]) as server:
            design = t2a.Design.from_prompt(
                "a dog house",
                generator="parts",
                vlm="openai",
                model="m-1",
                generator_options={"base_url": wire.base_url(server.url)},
                cubes=6,
                check_robot=False,
                loads="none",
            )
    folder = design.save(tmp_path / "run")
    saved = json.loads((folder / "parts.json").read_text())
    assert saved["object"] == "dog house" and len(saved["parts"]) == 3
    log = [json.loads(line) for line in (folder / "vlm_log.jsonl").read_text().splitlines()]
    assert [e["task"] for e in log] == ["program"] and log[0]["provider"] == "openai"
    assert "tmp" not in json.dumps(json.loads((folder / "design.json").read_text())["options"])
    again = tmp_path / "again"
    parts = str(folder / "parts.json")
    fast = ["--cubes", "6", "--no-check", "--loads", "none"]
    code = main(["run", "a dog house", "--parts", parts, *fast, "--out", str(again), "--json"])
    assert code == 0
    assert json.loads((again / "parts.json").read_text()) == saved
    rebuilt = t2a.Design.load(again)
    assert rebuilt.grid is not None and design.grid is not None
    assert np.array_equal(rebuilt.grid.occupancy, design.grid.occupancy)
    assert t2a.Design.load(folder).part_program.read_bytes() == (folder / "parts.json").read_bytes()


def test_t2a_run_gives_vlm_and_model_to_the_parts_generator(tmp_path: Path, capsys) -> None:
    from t2a.cli import main

    wire = WIRES["anthropic"]
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("ANTHROPIC_API_KEY", KEYS["anthropic"])
        with WireServer([Reply(body=wire.ok(fenced(EXAMPLES["mug"])))]) as server:
            model = ["--vlm", "anthropic", "--model", "claude-test"]
            url = ["--generator-option", f"base_url={server.url}"]
            fast = ["--cubes", "4", "--no-check", "--loads", "none"]
            out = ["--out", str(tmp_path / "r")]
            code = main(["run", "a mug", "--generator", "parts", *model, *url, *fast, *out])
    assert code == 0, capsys.readouterr().err
    (sent,) = [wire.sent(r) for r in server.requests]
    assert sent.model == "claude-test" and sent.key == KEYS["anthropic"]
    assert (tmp_path / "r" / "parts.json").exists()
    assert KEYS["anthropic"] not in (tmp_path / "r" / "vlm_log.jsonl").read_text()


def test_parts_without_a_key_says_which_variable_and_the_offline_ways(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    for var in ALL_KEY_VARS:
        monkeypatch.delenv(var, raising=False)
    with pytest.raises(t2a.ProviderError, match="GEMINI_API_KEY") as caught:
        t2a.generate("a dog house", generator="parts")
    assert "file-parts" in str(caught.value) and "replay" in str(caught.value)


def test_parts_file_with_another_generator_is_refused(tmp_path: Path, capsys) -> None:
    from t2a.cli import main

    out = tmp_path / "r"
    code = main(["run", "a mug", "--parts", "mug.json", "--generator", "parts", "--out", str(out)])
    assert code == 2 and "--parts builds a part program" in capsys.readouterr().err
    assert not out.exists()
