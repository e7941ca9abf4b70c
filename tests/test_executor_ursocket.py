"""ursocket: the program arrives whole at a TCP server on 127.0.0.1."""

from __future__ import annotations

import socket
import threading

import pytest

import t2a
from robot_plans import block_plan
from t2a.executors import validate_urscript
from t2a.executors.ursocket import send_program


class _Server:
    """A one-shot TCP server that records what it receives."""

    def __init__(self) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.listen(1)
        self.sock.settimeout(10)
        self.port = self.sock.getsockname()[1]
        self.data = b""
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        conn, _ = self.sock.accept()
        with conn:
            while chunk := conn.recv(65536):
                self.data += chunk
        self.sock.close()

    def result(self) -> str:
        self.thread.join(10)
        return self.data.decode("ascii")


def test_program_arrives_whole(fresh_plugins):
    plan = block_plan(1, 1, 1, top_panels=True)
    server = _Server()
    rep = t2a.get_executor("ursocket").execute(plan, None, None, host="127.0.0.1", port=server.port)
    got = server.result()
    assert got == rep.program
    assert got.startswith("def t2a_build():\n") and got.endswith("\nend\n")
    assert validate_urscript(got) == []
    assert rep.stats["bytes"] == len(got)


def test_program_with_a_turn_arrives_whole(fresh_plugins):
    import math

    from test_executor_turntable_script import with_turns

    plan = block_plan(2, 1, 1, top_panels=False)
    report = with_turns(t2a.check_plan(plan), {1: math.pi / 2})
    server = _Server()
    rep = t2a.get_executor("ursocket").execute(
        plan, None, report, host="127.0.0.1", port=server.port
    )
    got = server.result()
    assert got == rep.program and validate_urscript(got) == []
    assert got.count("def t2a_turn_table(target):") == 1 and "t2a_turn_table(90000)" in got


def test_unreachable_controller_is_a_clear_error():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # closed again: nobody listens there
    with pytest.raises(t2a.ExecutionError, match=f"127.0.0.1:{port}"):
        send_program("def a():\n  sleep(1)\nend\n", "127.0.0.1", port, timeout=1.0)


def test_non_ascii_program_is_refused():
    with pytest.raises(t2a.ExecutionError, match="ASCII"):
        send_program("def a():\n  sleep(1) # é\nend\n", "127.0.0.1", 1)
