"""TCP front end of the controller emulator: the Epson RC+ side of Sec. 13.2.1 (steps 4-6).

In the thesis, a thread in the virtual environment sends the robot's joint configuration as a
string over TCP/IP to an Epson RC+ program, which decodes it and runs the motion command
(Sec. 13.2.1). :class:`ReplayServer` plays that program: it reads :mod:`~selfconf.replay.spel`
command lines and executes them on one emulated :class:`~selfconf.replay.motion.Robot`, whose
servo loop runs in real time (times ``time_scale``) in the same asyncio loop.

Protocol: one reply line per command line, in order: ``OK [...]``, ``ERR <code> <reason>``, or for
``Where`` the state line ``JS t=<s> q=<6 deg> qd=<6 deg/s> busy=<0|1> estop=<0|1>``. After
``Stream On <hz>`` the server also pushes ``PUSH JS ...`` lines to that connection (dropped, not
queued, while the client does not read); ``Stream Off`` stops them, ``Quit`` closes the connection.

Safety (none of these moves the arm toward the refused target):

* a malformed, non-ASCII or oversized line (> :data:`~selfconf.replay.spel.MAX_LINE` bytes; it is
  read in bounded chunks and discarded up to its newline, so no line can exhaust memory), a
  non-finite number, a joint target outside Table 13.1, a Speed/Accel/SpeedS/AccelS above its
  bound, an unreachable point or an infeasible Move: ``ERR``, nothing queued;
* a streamed ``J`` target refused for any reason (malformed, non-finite, out of range, queue full)
  triggers the emergency stop (the stream can no longer be trusted): ``ERR ...; e-stop``; the arm
  decelerates to rest (:meth:`~selfconf.replay.motion.Robot.emergency_stop`), every motion command
  is then refused with ``ERR 30`` until ``Reset`` (itself refused with ``ERR 31`` until busy=0).

Clients: several may connect (at most ``max_clients``; the next gets ``ERR 41`` and is closed).
All of them may command the one robot; lines are executed atomically in arrival order (one event
loop), so e.g. any client's ``EStop`` stops the arm for everyone.
"""

from __future__ import annotations

import asyncio
import threading
from collections.abc import AsyncIterator, Callable
from typing import Any

from selfconf.replay import spel
from selfconf.replay.motion import MotionConfig, Robot
from selfconf.replay.spel import E_CLIENTS, E_ESTOP, E_LINE, MAX_LINE, CommandError

_CHUNK = 4096
_PUSH_BUFFER = 1 << 20   # bytes queued to a client beyond which pushed states are dropped


class Controller:
    """Executes command lines on one :class:`Robot` and formats the replies (no I/O)."""

    def __init__(self, robot: Robot):
        self.robot = robot

    def handle(self, line: bytes | str) -> tuple[str, spel.Command | None]:
        """Parse and execute one line; returns (reply, parsed command or None)."""
        cmd = None
        try:
            cmd = spel.parse(line)
            return self.execute(cmd), cmd
        except CommandError as err:
            if (err.stream or isinstance(cmd, spel.StreamJ)) and err.code != E_ESTOP:
                self.robot.emergency_stop(f"refused stream target: {err.reason}")
                return f"{err.reply()}; e-stop", cmd
            return err.reply(), cmd

    def execute(self, cmd: spel.Command) -> str:
        """Run a parsed command; raises :class:`CommandError` when the robot refuses it."""
        r = self.robot
        match cmd:
            case spel.Go(spel.JointTarget() as t, till):
                r.go(t.rad, till)
            case spel.Go(spel.PointTarget() as t, till):
                r.go_point(t.m, till)
            case spel.Move(spel.JointTarget() as t, till):
                r.move_joints(t.rad, till)
            case spel.Move(spel.PointTarget() as t, till):
                r.move_point(t.m, till)
            case spel.StreamJ(t):
                r.stream(t.rad)
            case spel.SetCP(on):
                r.set_cp(on)
            case spel.Speed(pct):
                r.set_speed(pct)
            case spel.Accel(acc, dec):
                r.set_accel(acc, dec)
            case spel.SpeedS(v):
                r.set_speeds(v)
            case spel.AccelS(acc, dec):
                r.set_accels(acc, dec)
            case spel.SetSw(bit, on):
                r.set_input(bit, on)
            case spel.SwQuery(bit):
                return f"OK Sw({bit})={int(r.inputs[bit])}"
            case spel.Where():
                return r.state().line()
            case spel.FaultQuery():
                return f"OK {r.fault or 'none'}"
            case spel.EStop():
                r.emergency_stop("EStop command")
            case spel.Reset():
                r.reset()
            case spel.Quit():
                return "OK bye"
            case spel.StreamCmd() | spel.Wait():
                pass        # per connection / the clock: the server acts on it
        return "OK"


async def read_lines(reader: asyncio.StreamReader, max_line: int = MAX_LINE) -> AsyncIterator[bytes | None]:
    """Yield the lines of ``reader`` without their newline; ``None`` for a line over ``max_line``.

    Reads in chunks of 4 KiB and keeps at most ``max_line`` bytes of a line: the rest of an
    oversized line is discarded up to its newline, so memory stays bounded whatever the peer sends.
    """
    buf, dropping = bytearray(), False
    while chunk := await reader.read(_CHUNK):
        while chunk:
            i = chunk.find(b"\n")
            part, chunk = (chunk, b"") if i < 0 else (chunk[:i], chunk[i + 1:])
            if not dropping:
                buf += part
                dropping = len(buf) > max_line
                if dropping:
                    buf.clear()
            if i >= 0:
                yield None if dropping else bytes(buf)
                buf.clear()
                dropping = False


class ReplayServer:
    """asyncio TCP server of the emulator; ``port=0`` binds an ephemeral port (see :attr:`port`).

    ``clock="wall"``: the servo loop runs in real time (times ``time_scale``) and ``Wait t`` replies
    after t s. ``clock="external"``: there is no servo loop; emulated time advances only by ``Wait t``
    (t s of servo ticks, then the reply), so a client that streams targets and waits in turn gets
    the same motion at every run (the lock-step replay of :mod:`selfconf.chapters.ch13.bridge`).
    """

    def __init__(self, host: str = "127.0.0.1", port: int = 0, robot: Robot | None = None,
                 cfg: MotionConfig | None = None, time_scale: float = 1.0, max_clients: int = 16,
                 max_line: int = MAX_LINE, clock: str = "wall"):
        if clock not in ("wall", "external"):
            raise ValueError(f"clock must be 'wall' or 'external', got {clock!r}")
        self.clock = clock
        self.host, self.port = host, port
        self.robot = robot or Robot(cfg)
        self.controller = Controller(self.robot)
        self.time_scale, self.max_clients, self.max_line = time_scale, max_clients, max_line
        self._server: asyncio.base_events.Server | None = None
        self._servo: asyncio.Task | None = None
        self._conns: dict[asyncio.Task, asyncio.StreamWriter] = {}

    async def start(self) -> None:
        """Bind and start serving and the servo loop; :attr:`port` is then the bound port."""
        self._server = await asyncio.start_server(self._handle, self.host, self.port)
        self.port = self._server.sockets[0].getsockname()[1]
        if self.clock == "wall":
            self._servo = asyncio.create_task(self._servo_loop())

    async def stop(self) -> None:
        """Stop accepting, close every connection and stop the servo loop."""
        if self._server is not None:
            self._server.close()
        for writer in self._conns.values():   # the handlers see EOF and return
            writer.close()
        if self._servo is not None:
            self._servo.cancel()
        await asyncio.gather(*self._conns, *([self._servo] if self._servo else []),
                             return_exceptions=True)
        if self._server is not None:
            await self._server.wait_closed()
        self._server = self._servo = None

    async def _servo_loop(self) -> None:
        loop = asyncio.get_running_loop()
        last = loop.time()
        while True:
            await asyncio.sleep(self.robot.h)
            now = loop.time()
            # a stalled loop slips the emulated time (at most 0.1 s per step), it does not burst
            self.robot.step(min(now - last, 0.1) * self.time_scale)
            last = now

    async def _push(self, writer: asyncio.StreamWriter, hz: float) -> None:
        loop = asyncio.get_running_loop()
        due = loop.time()
        while True:
            if writer.transport.get_write_buffer_size() < _PUSH_BUFFER:
                writer.write(f"PUSH {self.robot.state().line()}\n".encode())
            due += 1.0 / hz
            await asyncio.sleep(max(0.0, due - loop.time()))

    async def _handle(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        task = asyncio.current_task()
        self._conns[task] = writer
        push: asyncio.Task | None = None
        try:
            if len(self._conns) > self.max_clients:
                writer.write(f"{CommandError(E_CLIENTS, 'too many clients').reply()}\n".encode())
                await writer.drain()
                return
            async for line in read_lines(reader, self.max_line):
                cmd = None
                if line is None:
                    reply = CommandError(E_LINE, f"line longer than {self.max_line} bytes").reply()
                else:
                    reply, cmd = self.controller.handle(line)
                ok = reply.startswith(("OK", "JS"))
                if isinstance(cmd, spel.Wait) and ok:
                    if self.clock == "external":
                        self.robot.step(cmd.seconds)
                    else:
                        await asyncio.sleep(cmd.seconds / self.time_scale)
                if isinstance(cmd, spel.StreamCmd) and ok:
                    if push is not None:
                        push.cancel()
                    push = asyncio.create_task(self._push(writer, cmd.hz)) if cmd.hz else None
                writer.write(f"{reply}\n".encode())
                await writer.drain()
                if isinstance(cmd, spel.Quit):
                    break
        except (ConnectionError, OSError):
            pass
        finally:
            if push is not None:
                push.cancel()
            writer.close()
            self._conns.pop(task, None)


class ServerThread:
    """A :class:`ReplayServer` in a background thread, for synchronous callers.

    ``with ServerThread(port=0) as srv: Client(srv.host, srv.port)``; keyword arguments go to
    :class:`ReplayServer`. :meth:`call` runs a function on the robot inside the server's loop.
    """

    def __init__(self, **kwargs: Any):
        self.server = ReplayServer(**kwargs)
        self._loop = asyncio.new_event_loop()
        self._thread = threading.Thread(target=self._run, name="replay-server", daemon=True)
        self._ready = threading.Event()
        self._error: BaseException | None = None

    @property
    def host(self) -> str:
        return self.server.host

    @property
    def port(self) -> int:
        return self.server.port

    def _run(self) -> None:
        asyncio.set_event_loop(self._loop)
        try:
            self._loop.run_until_complete(self.server.start())
        except BaseException as exc:  # noqa: BLE001 - reported to the starting thread
            self._error = exc
            self._ready.set()
            return
        self._ready.set()
        self._loop.run_forever()

    def start(self, timeout: float = 10.0) -> ServerThread:
        self._thread.start()
        if not self._ready.wait(timeout):
            raise TimeoutError("replay server did not start")
        if self._error is not None:
            raise RuntimeError(f"replay server failed to start: {self._error}") from self._error
        return self

    def call(self, fn: Callable[[Robot], Any], timeout: float = 10.0) -> Any:
        """Run ``fn(robot)`` in the server's loop (thread-safe) and return its result."""
        async def run():
            return fn(self.server.robot)
        return asyncio.run_coroutine_threadsafe(run(), self._loop).result(timeout)

    def stop(self, timeout: float = 10.0) -> None:
        if self._thread.is_alive():
            asyncio.run_coroutine_threadsafe(self.server.stop(), self._loop).result(timeout)
            self._loop.call_soon_threadsafe(self._loop.stop)
            self._thread.join(timeout)
        self._loop.close()

    def __enter__(self) -> ServerThread:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()


def main(argv=None) -> None:
    """Run the emulator as a standalone TCP server: ``python -m selfconf.replay.server [--port 5000]``."""
    import argparse

    ap = argparse.ArgumentParser(description="Epson VT6 controller emulator (SPEL+-style commands over TCP)")
    ap.add_argument("--host", default="127.0.0.1", help="bind address (default: loopback only)")
    ap.add_argument("--port", type=int, default=5000, help="0: an ephemeral port")
    ap.add_argument("--clock", choices=("wall", "external"), default="wall")
    args = ap.parse_args(argv)

    async def serve():
        srv = ReplayServer(args.host, args.port, clock=args.clock)
        await srv.start()
        print(f"controller emulator listening on {srv.host}:{srv.port} ({srv.clock} clock); Ctrl-C stops it",
              flush=True)
        try:
            await asyncio.Event().wait()
        finally:
            await srv.stop()

    try:
        asyncio.run(serve())
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
