"""TCP front end of the controller emulator (selfconf.replay.server / client), Sec. 13.2.1."""

from __future__ import annotations

import asyncio
import socket
import threading
import time

import numpy as np
import pytest

from selfconf.replay import spel
from selfconf.replay.client import Client
from selfconf.replay.motion import Robot
from selfconf.replay.server import Controller, ServerThread, read_lines

HOME_DEG = (0.0, 0.0, 0.0, 0.0, -90.0, 0.0)


def _garbage(rng: np.random.Generator, n: int) -> list[bytes]:
    """Seeded bad lines (no newline inside): random bytes, NaN/inf, out-of-range, truncated, unicode."""
    lines = [rng.integers(0, 256, rng.integers(1, 200), dtype=np.uint8).tobytes().replace(b"\n", b"")
             for _ in range(n)]
    lines += [b"Go JA(0,0,0,0,nan,0)", b"Go JA(0,0,0,0,-90,inf)", b"Go JA(500,0,0,0,-90,0)",
              b"Move P(5000,0,0)", b"Go JA(0,0,0", b"Speed 1000", b"SpeedS 1e9", b"AccelS -5",
              "Go JA(0,0,0,0,-90,\u0660)".encode(), "\U0001f916".encode(), b"\x00\xff\xfe", b"",
              b"Stream On 1e6", b"Till Sw(1)"]
    return lines


def test_controller_replies_one_line_and_garbage_never_moves():
    ctl = Controller(Robot())
    rng = np.random.default_rng(99)
    for line in _garbage(rng, 3000):
        reply, _ = ctl.handle(line)
        assert reply.startswith("ERR ") and reply.isascii() and "\n" not in reply, (line, reply)
    ctl.robot.step(1.0)
    assert np.allclose(np.rad2deg(ctl.robot.q), HOME_DEG) and not ctl.robot.busy


def test_controller_stream_refusal_is_an_estop():
    ctl = Controller(Robot())
    assert ctl.handle(b"Go JA(0,66,0,0,-90,0)")[0].startswith("ERR 20")   # plain command: no e-stop
    assert not ctl.robot.estop
    for bad in (b"J 0 0 0 0 -90 500", b"J 0 0 0 0 -90", b"J 0 0 0 0 -90 nan"):
        reply, _ = ctl.handle(bad)
        assert reply.startswith("ERR ") and reply.endswith("; e-stop") and ctl.robot.estop
        assert ctl.handle(b"Go JA(10,0,0,0,-90,0)")[0].startswith("ERR 30")
        assert ctl.handle(b"Fault")[0].startswith("OK refused stream target")
        assert ctl.handle(b"Reset")[0] == "OK" and not ctl.robot.estop
    assert ctl.handle(b"Sw(2)")[0] == "OK Sw(2)=0"
    assert ctl.handle(b"SetSw 2, On")[0] == "OK" and ctl.handle(b"Sw(2)")[0] == "OK Sw(2)=1"
    assert ctl.handle(b"Where")[0].startswith("JS t=0.000000 q=0.000000,")


def test_read_lines_bounds_oversized_lines():
    async def run(chunks: list[bytes]) -> list:
        reader = asyncio.StreamReader()
        for c in chunks:
            reader.feed_data(c)
        reader.feed_eof()
        return [line async for line in read_lines(reader, max_line=16)]
    big = [b"a" * 5000] * 200 + [b"\nWhere\n"]
    assert asyncio.run(run([b"Where\nSpe", b"ed 5\n", b"x" * 17 + b"\n", b"y" * 16 + b"\n"])) == \
        [b"Where", b"Speed 5", None, b"y" * 16]
    assert asyncio.run(run(big)) == [None, b"Where"]
    assert asyncio.run(run([b"no newline at eof"])) == []


def _poll_where(client: Client, stop: threading.Event, out: list) -> None:
    while not stop.is_set():
        out.append(client.send("Where"))


def test_server_two_clients_garbage_estop_and_streamed_path():
    rng = np.random.default_rng(2024)
    with ServerThread(port=0) as srv:
        assert srv.host == "127.0.0.1" and srv.port > 0
        with Client(srv.host, srv.port) as a, Client(srv.host, srv.port) as b:
            # A sends garbage (and a 10 MB line without newline, then its newline) while B polls
            stop, polled = threading.Event(), []
            poller = threading.Thread(target=_poll_where, args=(b, stop, polled))
            poller.start()
            lines = _garbage(rng, 300)
            a.send_raw(b"\n".join(lines) + b"\n")
            replies = a.replies(len(lines))
            a.send_raw(b"J " + b"9" * (10 * 1024 * 1024))
            a.send_raw(b"\n")
            replies += a.replies(1)
            stop.set()
            poller.join(30)
            assert all(r.startswith("ERR ") for r in replies)
            assert replies[-1] == f"ERR {spel.E_LINE} line longer than {spel.MAX_LINE} bytes"
            assert polled and all(r.startswith("JS ") for r in polled)
            assert a.send("Where").startswith("JS ")       # A is still served
            assert not b.joint_state().estop and not b.joint_state().busy

            # B streams a joint path and records the emulated robot's side
            for cmd in ("Speed 100", "Accel 100", "Stream On 100"):
                assert b.send(cmd) == "OK"
            path = [np.deg2rad([0.5 * k, -0.25 * k, 0.25 * k, 0.0, -90.0 + 0.5 * k, 0.0])
                    for k in range(1, 21)]
            assert all(b.stream_joints(q) == "OK" for q in path)
            final = b.wait_idle(timeout=30)
            assert np.allclose(final.q, path[-1], atol=1e-7) and not final.estop
            pushed = b.read_pushed(3) + list(b.pushed)
            assert len(pushed) >= 3
            assert all(np.all(np.isfinite(s.q)) for s in pushed)
            assert all(s1.t >= s0.t for s0, s1 in zip(pushed, pushed[1:]))
            assert b.send("Stream Off") == "OK"

            # an out-of-range streamed target from A e-stops the one robot for every client
            assert a.stream_joints(np.deg2rad([0, 0, 0, 0, -90, 400])).endswith("; e-stop")
            assert b.joint_state().estop
            assert b.send("Go JA(0,0,0,0,-90,0)").startswith(f"ERR {spel.E_ESTOP} ")
            b.wait_idle(timeout=30)
            assert b.send("Reset") == "OK"
            assert b.send("Go JA(0,0,0,0,-90,0)") == "OK"
            back = b.wait_idle(timeout=30)
            assert np.allclose(np.rad2deg(back.q), HOME_DEG, atol=1e-6)

            assert a.send("Quit") == "OK bye"           # closes A only
            with pytest.raises(ConnectionError):
                a.send("Where")
            assert b.send("Where").startswith("JS ")
    with pytest.raises(OSError):                        # stopped: nothing listens any more
        socket.create_connection((srv.host, srv.port), timeout=2).close()


def test_server_client_limit_and_till_over_the_wire():
    with ServerThread(port=0, max_clients=2) as srv:
        with Client(srv.host, srv.port) as a, Client(srv.host, srv.port) as b:
            with Client(srv.host, srv.port) as c:
                with pytest.raises(ConnectionError):    # third client: ERR 41 then closed
                    assert c.send("Where").startswith(f"ERR {spel.E_CLIENTS}")
                    c.send("Where")
            assert a.send("Speed 20") == "OK" and srv.call(lambda robot: robot.speed) == 20.0
            assert a.send("Go JA(120,0,0,0,-90,0) Till Sw(4) = On") == "OK"
            deadline = time.monotonic() + 30
            while np.rad2deg(b.joint_state().q[0]) < 5.0 and time.monotonic() < deadline:
                time.sleep(0.005)
            assert b.send("SetSw 4, On") == "OK"
            state = a.wait_idle(timeout=30)
            assert 5.0 < np.rad2deg(state.q[0]) < 60.0 and not state.estop
