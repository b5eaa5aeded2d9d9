"""Synchronous socket client of the controller emulator (:mod:`selfconf.replay.server`).

It plays the virtual-environment side of Sec. 13.2.1 (step 4): it streams joint configurations as
strings (``J`` lines, degrees as in Appendix B) and can record the emulated robot's side from the
``PUSH JS`` lines of ``Stream On``.
"""

from __future__ import annotations

import socket
import time
from collections import deque

import numpy as np

from selfconf.replay.motion import JointState


class Client:
    """One connection: :meth:`send` a command line, get its reply line; pushed states are kept."""

    def __init__(self, host: str, port: int, timeout: float = 10.0):
        self.sock = socket.create_connection((host, port), timeout=timeout)
        self.sock.settimeout(timeout)
        self._buf = bytearray()
        self.pushed: deque[JointState] = deque(maxlen=1_000_000)

    def _readline(self) -> str:
        while (i := self._buf.find(b"\n")) < 0:
            data = self.sock.recv(65536)
            if not data:
                raise ConnectionError("server closed the connection")
            self._buf += data
        line = bytes(self._buf[:i]).decode("ascii")
        del self._buf[:i + 1]
        return line

    def _reply(self) -> str:
        """The next non-pushed line (pushed ``PUSH JS`` lines are parsed into :attr:`pushed`)."""
        while (line := self._readline()).startswith("PUSH "):
            self.pushed.append(JointState.parse(line))
        return line

    def send_raw(self, data: bytes) -> None:
        """Send bytes as they are (no newline added): for tests of the server's input handling."""
        self.sock.sendall(data)

    def send(self, cmd: str) -> str:
        """Send one command line and return its reply line (without newline)."""
        if "\n" in cmd:
            raise ValueError("one command per send; no newline")
        self.sock.sendall(cmd.encode("ascii") + b"\n")
        return self._reply()

    def replies(self, n: int) -> list[str]:
        """Read the replies of ``n`` lines sent with :meth:`send_raw`."""
        return [self._reply() for _ in range(n)]

    def joint_state(self) -> JointState:
        """``Where``: the emulated robot's joint state."""
        reply = self.send("Where")
        if not reply.startswith("JS "):
            raise RuntimeError(f"Where refused: {reply}")
        return JointState.parse(reply)

    def stream_joints(self, q_rad) -> str:
        """Stream one joint configuration (rad) as a ``J`` line in degrees; returns the reply."""
        return self.send("J " + " ".join(f"{x:.9f}" for x in np.rad2deg(np.asarray(q_rad, float))))

    def read_pushed(self, n: int) -> list[JointState]:
        """Wait (socket timeout) until ``n`` pushed states are held; pop and return them."""
        while len(self.pushed) < n:
            line = self._readline()
            if not line.startswith("PUSH "):
                raise RuntimeError(f"unexpected line while waiting for pushed states: {line}")
            self.pushed.append(JointState.parse(line))
        return [self.pushed.popleft() for _ in range(n)]

    def wait_idle(self, timeout: float = 30.0, poll: float = 0.01) -> JointState:
        """Poll ``Where`` until the arm is at rest with an empty queue (busy=0)."""
        end = time.monotonic() + timeout
        while (state := self.joint_state()).busy:
            if time.monotonic() > end:
                raise TimeoutError(f"robot still busy after {timeout} s")
            time.sleep(poll)
        return state

    def close(self) -> None:
        self.sock.close()

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
