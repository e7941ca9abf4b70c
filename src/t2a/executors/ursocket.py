"""Send a URScript program to a UR controller's secondary client interface.

The controller runs a program received as plain text on TCP port 30002 at
once (it must be a ``def``…``end`` block). Nothing is read back: the port
streams robot state, which t2a does not parse.
"""

from __future__ import annotations

import socket

from t2a.errors import ExecutionError

__all__ = ["SECONDARY_PORT", "send_program"]

#: The controller's secondary client interface.
SECONDARY_PORT = 30002


def send_program(text: str, host: str, port: int = SECONDARY_PORT, *, timeout: float = 5.0) -> int:
    """Send ``text`` to ``host:port`` and close the connection.

    Args:
        text: the URScript program (ASCII).
        host: controller or URSim address.
        port: 30002 (secondary interface) unless told otherwise.
        timeout: seconds for connecting and sending.

    Returns:
        The number of bytes sent.

    Raises:
        ExecutionError: the program is not ASCII, or the controller cannot be reached.
    """
    try:
        data = text.encode("ascii")
    except UnicodeEncodeError as exc:
        raise ExecutionError(
            f"the program has a non-ASCII character at {exc.start}; URScript is ASCII"
        ) from None
    if not data.endswith(b"\n"):
        data += b"\n"
    try:
        with socket.create_connection((host, port), timeout=timeout) as sock:
            sock.sendall(data)
            sock.shutdown(socket.SHUT_WR)
    except OSError as exc:
        raise ExecutionError(
            f"could not send the program to {host}:{port}: {exc}. Check that the controller "
            f"(or URSim) is on, reachable, and in remote control mode."
        ) from exc
    return len(data)
