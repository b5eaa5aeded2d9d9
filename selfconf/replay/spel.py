"""Parser of the SPEL+-style command subset of the controller emulator (Appendix B, Sec. 13.2.1).

One command per line, ASCII, ``\\n``-terminated (a trailing ``\\r`` is tolerated), at most
:data:`MAX_LINE` bytes without the newline. Keywords are case-insensitive; numbers are decimal
(``12``, ``-1.5``, ``2e-3``). Joint angles are in degrees and Cartesian points in mm on the wire,
as the joint targets of Appendix B; :mod:`selfconf.replay.motion` works in rad and m.

Grammar (``[...]`` optional, ``|`` alternatives, ``<cond>`` below)::

    Go JA(j1, j2, j3, j4, j5, j6) [Till <cond>]    PTP to joint angles (deg), synchronized TVP
    Go P(x, y, z) [Till <cond>]                    PTP to a flange position (mm), orientation held
    Move JA(j1, ..., j6) [Till <cond>]             straight line to the pose FK(JA), at SpeedS/AccelS
    Move P(x, y, z) [Till <cond>]                  straight line to a flange position, orientation held
    J j1 j2 j3 j4 j5 j6                            streamed joint target (deg; spaces or commas), a
                                                   PTP segment always blended (continuous path)
    CP On | CP Off                                 continuous path on / off (Sec. 13.1.1, Fig. 13.4)
    Speed s                                        PTP speed, percent (1..100) of the Table 13.1 speeds
    Accel a[, d]                                   PTP acceleration[, deceleration], percent (1..100)
    SpeedS v                                       Move speed, mm/s (> 0, bounded by the robot)
    AccelS a[, d]                                  Move acceleration[, deceleration], mm/s^2
    SetSw n, On|Off                                set emulated input bit n (0..15)
    Sw(n)                                          query input bit n -> ``OK Sw(n)=0|1``
    Where | JointState                             query -> ``JS t=.. q=.. qd=.. busy=.. estop=..``
    Fault                                          query the e-stop reason -> ``OK <reason>|none``
    Stream On hz | Stream Off                      push ``PUSH JS ...`` lines at hz (0 < hz <= 500)
    Wait t                                         SPEL+'s Wait: reply after t s (0 <= t <= 60); on
                                                   an ``external`` clock it advances the emulated
                                                   time by t instead (lock-step replay)
    EStop                                          emergency stop
    Reset                                          clear the emergency stop (once the arm is halted)
    Quit                                           close this connection

    <cond> := <and> {Or <and>};  <and> := <term> {And <term>};  <term> := Sw(n) [= On|Off|1|0]

``Till`` follows SPEL+'s ``Move P1 Till Sw(1) = On``: while the motion runs, the condition is
checked every servo tick; once true, the arm decelerates to rest on its path (Appendix B, Till).

Errors are :class:`CommandError` with a numeric code (the ``ERR <code> <reason>`` reply).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

#: Longest accepted line, bytes, without the newline.
MAX_LINE = 1024
#: Number of emulated input bits (``SetSw`` / ``Sw``).
N_INPUTS = 16
#: Largest ``Stream On`` rate, Hz.
MAX_STREAM_HZ = 500.0
#: Longest ``Wait``, s.
MAX_WAIT_S = 60.0

E_PARSE, E_LINE, E_ASCII = 10, 11, 12          # malformed, oversized, non-ASCII line
E_RANGE, E_LIMIT, E_REACH, E_NONFINITE = 20, 21, 22, 23   # joint range, speed/accel, IK, NaN/inf
E_ESTOP, E_STOPPING, E_QUEUE, E_CLIENTS = 30, 31, 40, 41  # e-stop on, still stopping, queue, clients


class CommandError(ValueError):
    """A refused command: ``code`` (the ``E_*`` constants) and a reason naming the problem.

    ``stream`` is true when the refused line was a streamed ``J`` target (its refusal triggers the
    emergency stop, see :mod:`selfconf.replay.server`).
    """

    def __init__(self, code: int, reason: str, stream: bool = False):
        super().__init__(f"{code} {reason}")
        self.code, self.reason, self.stream = code, reason, stream

    def reply(self) -> str:
        """The ``ERR <code> <reason>`` reply line (no newline)."""
        return f"ERR {self.code} {self.reason}"


@dataclass(frozen=True)
class Condition:
    """A ``Till`` condition in disjunctive form: OR over AND-groups of (input bit, wanted level)."""

    any_of: tuple[tuple[tuple[int, bool], ...], ...]

    def holds(self, inputs) -> bool:
        """Whether the condition is true for the input bits ``inputs`` (a sequence of bools)."""
        return any(all(bool(inputs[b]) == level for b, level in group) for group in self.any_of)


@dataclass(frozen=True)
class JointTarget:
    """Joint angles, deg (Appendix B, ``JA``)."""

    deg: tuple[float, ...]

    @property
    def rad(self) -> np.ndarray:
        return np.deg2rad(np.array(self.deg))


@dataclass(frozen=True)
class PointTarget:
    """Flange position in the base frame, mm (orientation is held)."""

    mm: tuple[float, ...]

    @property
    def m(self) -> np.ndarray:
        return np.array(self.mm) / 1000.0


@dataclass(frozen=True)
class Go:
    """PTP motion (Appendix B, ``Go``): joints interpolated with one synchronized TVP."""

    target: JointTarget | PointTarget
    till: Condition | None = None


@dataclass(frozen=True)
class Move:
    """Linear motion (Appendix B, ``Move``): straight TCP line at ``SpeedS``/``AccelS``."""

    target: JointTarget | PointTarget
    till: Condition | None = None


@dataclass(frozen=True)
class StreamJ:
    """A streamed joint configuration (Sec. 13.2.1, step 4), deg: a continuous-path PTP target."""

    target: JointTarget


@dataclass(frozen=True)
class SetCP:
    on: bool


@dataclass(frozen=True)
class Speed:
    percent: float


@dataclass(frozen=True)
class Accel:
    accel: float
    decel: float


@dataclass(frozen=True)
class SpeedS:
    mm_s: float


@dataclass(frozen=True)
class AccelS:
    accel: float
    decel: float


@dataclass(frozen=True)
class SetSw:
    bit: int
    on: bool


@dataclass(frozen=True)
class SwQuery:
    bit: int


@dataclass(frozen=True)
class Where:
    pass


@dataclass(frozen=True)
class FaultQuery:
    pass


@dataclass(frozen=True)
class StreamCmd:
    """``Stream On hz`` (``hz > 0``) or ``Stream Off`` (``hz == 0``)."""

    hz: float


@dataclass(frozen=True)
class Wait:
    """``Wait t``: t seconds (SPEL+'s Wait statement; see :class:`selfconf.replay.server.ReplayServer`)."""

    seconds: float


@dataclass(frozen=True)
class EStop:
    pass


@dataclass(frozen=True)
class Reset:
    pass


@dataclass(frozen=True)
class Quit:
    pass


Command = (Go | Move | StreamJ | SetCP | Speed | Accel | SpeedS | AccelS | SetSw | SwQuery | Where
           | FaultQuery | StreamCmd | Wait | EStop | Reset | Quit)

_NUMBER = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|[+-]?(?:nan|inf|infinity)", re.I)
_MOTION = re.compile(r"(go|move)\s+(ja|p)\s*\((.*?)\)\s*(?:till\s+(.*))?", re.I | re.S)
_TERM = re.compile(r"sw\s*\(\s*(\d+)\s*\)\s*(?:=\s*(on|off|1|0))?", re.I)
_STREAM_LINE = re.compile(rb"\s*j(?:\s|$)", re.I)
_LEVEL = {"on": True, "1": True, "off": False, "0": False}


def number(tok: str, what: str) -> float:
    """Parse one finite decimal number; ``what`` names it in the error."""
    tok = tok.strip()
    if not _NUMBER.fullmatch(tok):
        raise CommandError(E_PARSE, f"{what}: {tok[:40]!r} is not a number")
    val = float(tok)
    if not math.isfinite(val):
        raise CommandError(E_NONFINITE, f"{what}: non-finite value {tok!r}")
    return val


def _numbers(text: str, n: int, what: str, sep: str = r"\s*,\s*") -> tuple[float, ...]:
    toks = re.split(sep, text.strip()) if text.strip() else []
    if len(toks) != n:
        raise CommandError(E_PARSE, f"{what} needs {n} values, got {len(toks)}")
    return tuple(number(t, f"{what} value {i + 1}") for i, t in enumerate(toks))


def _bit(tok: str) -> int:
    bit = int(tok)
    if not 0 <= bit < N_INPUTS:
        raise CommandError(E_RANGE, f"input bit {bit} outside 0..{N_INPUTS - 1}")
    return bit


def _level(tok: str) -> bool:
    try:
        return _LEVEL[tok.strip().lower()]
    except KeyError:
        raise CommandError(E_PARSE, f"level {tok.strip()[:20]!r} is not On/Off") from None


def _condition(text: str) -> Condition:
    groups = []
    for alt in re.split(r"\s+or\s+", text.strip(), flags=re.I):
        terms = []
        for term in re.split(r"\s+and\s+", alt.strip(), flags=re.I):
            m = _TERM.fullmatch(term.strip())
            if not m:
                raise CommandError(E_PARSE, f"Till condition {term.strip()[:40]!r} is not Sw(n) [= On|Off]")
            terms.append((_bit(m[1]), _level(m[2] or "on")))
        groups.append(tuple(terms))
    return Condition(tuple(groups))


def _pair(args: str, what: str) -> tuple[float, float]:
    """``a[, d]`` with the deceleration defaulting to the acceleration."""
    toks = args.split(",")
    if len(toks) > 2:
        raise CommandError(E_PARSE, f"{what} takes 1 or 2 values, got {len(toks)}")
    acc = number(toks[0], f"{what} acceleration")
    return acc, number(toks[1], f"{what} deceleration") if len(toks) == 2 else acc


def _target(kind: str, args: str) -> JointTarget | PointTarget:
    if kind.lower() == "ja":
        return JointTarget(_numbers(args, 6, "JA"))
    return PointTarget(_numbers(args, 3, "P"))


def _parse_text(line: str) -> Command:
    head, rest = re.match(r"(\S+)\s*(.*)", line, re.S).groups()
    key = head.lower()
    if key in ("go", "move"):
        m = _MOTION.fullmatch(line)
        if not m:
            raise CommandError(E_PARSE, f"{head} needs JA(j1,...,j6) or P(x,y,z) [Till <cond>]")
        till = _condition(m[4]) if m[4] is not None else None
        return (Go if key == "go" else Move)(_target(m[2], m[3]), till)
    if key == "j":
        return StreamJ(JointTarget(_numbers(rest, 6, "J", sep=r"[\s,]+")))
    noarg = {"where": Where, "jointstate": Where, "fault": FaultQuery, "estop": EStop,
             "reset": Reset, "quit": Quit}
    if key in noarg:
        if rest:
            raise CommandError(E_PARSE, f"{head} takes no arguments")
        return noarg[key]()
    if key == "cp":
        return SetCP(_level(rest))
    if key == "speed":
        return Speed(number(rest, "Speed"))
    if key == "accel":
        return Accel(*_pair(rest, "Accel"))
    if key == "speeds":
        return SpeedS(number(rest, "SpeedS"))
    if key == "accels":
        return AccelS(*_pair(rest, "AccelS"))
    if key == "setsw":
        m = re.fullmatch(r"(\d+)\s*,\s*(\w+)", rest)
        if not m:
            raise CommandError(E_PARSE, "SetSw needs 'n, On|Off'")
        return SetSw(_bit(m[1]), _level(m[2]))
    m = _TERM.fullmatch(line)
    if m and m[2] is None:
        return SwQuery(_bit(m[1]))
    if key == "wait":
        t = number(rest, "Wait")
        if not 0.0 <= t <= MAX_WAIT_S:
            raise CommandError(E_LIMIT, f"Wait {t:g} s outside [0, {MAX_WAIT_S:g}]")
        return Wait(t)
    if key == "stream":
        m = re.fullmatch(r"(on)\s+(\S+)|(off)", rest, re.I)
        if not m:
            raise CommandError(E_PARSE, "Stream needs 'On <hz>' or 'Off'")
        if m[3]:
            return StreamCmd(0.0)
        hz = number(m[2], "Stream rate")
        if not 0.0 < hz <= MAX_STREAM_HZ:
            raise CommandError(E_LIMIT, f"Stream rate {hz:g} Hz outside (0, {MAX_STREAM_HZ:g}]")
        return StreamCmd(hz)
    raise CommandError(E_PARSE, f"unknown command {head[:40]!r}")


def parse(line: bytes | str) -> Command:
    """Parse one command line (without its newline) into a typed command.

    Raises :class:`CommandError` for an oversized, non-ASCII, control-character, empty or malformed
    line, a non-finite number, or a value outside its grammar range (percent, input bit, rate).
    The robot's limits (joint ranges, Speed/Accel percent, SpeedS/AccelS maxima) are checked by
    :class:`selfconf.replay.motion.Robot`, which is their single authority.
    """
    raw = bytes(line) if not isinstance(line, str) else line.encode("utf-8", "surrogatepass")
    stream = bool(_STREAM_LINE.match(raw))
    try:
        if len(raw) > MAX_LINE:
            raise CommandError(E_LINE, f"line of {len(raw)} bytes longer than {MAX_LINE}")
        if not raw.isascii():
            raise CommandError(E_ASCII, "line is not ASCII")
        text = raw.decode("ascii").rstrip("\r")
        if any(ord(c) < 32 and c != "\t" or ord(c) == 127 for c in text):
            raise CommandError(E_PARSE, "control character in line")
        text = text.strip()
        if not text:
            raise CommandError(E_PARSE, "empty line")
        return _parse_text(text)
    except CommandError as err:
        err.stream = stream
        raise
