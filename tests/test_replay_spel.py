"""SPEL+-style command parser of the controller emulator (Appendix B; selfconf.replay.spel)."""

from __future__ import annotations

import numpy as np
import pytest

from selfconf.replay import spel
from selfconf.replay.spel import CommandError, parse

VALID = [
    "Go JA(0, 0, 0, 0, -90, 0)",
    "go ja(10,-20,30,40,-50,60) till Sw(1) = On",
    "Go P(500, 0, 700)",
    "Move JA(1e1, 0, 0, 0, -90, 0) Till Sw(2)=Off Or Sw(3) And Sw(4) = 1",
    "Move P(450.5, 10, 650)",
    "J 1 2 3 4 5 6",
    "J 1,2,3,4,5,6",
    "CP On", "CP Off", "Speed 50", "Accel 50, 20", "Accel 30", "SpeedS 250", "AccelS 1000, 500",
    "SetSw 3, On", "Sw(3)", "Where", "JointState", "Fault", "Stream On 50", "Stream Off",
    "EStop", "Reset", "Quit",
]


def test_valid_commands_parse_to_typed_objects():
    cmds = [parse(line) for line in VALID]
    assert cmds[0] == spel.Go(spel.JointTarget((0.0, 0.0, 0.0, 0.0, -90.0, 0.0)))
    assert cmds[1].till == spel.Condition((((1, True),),))
    assert cmds[2] == spel.Go(spel.PointTarget((500.0, 0.0, 700.0)))
    assert cmds[3].till == spel.Condition((((2, False),), ((3, True), (4, True))))
    assert isinstance(cmds[4], spel.Move) and np.allclose(cmds[4].target.m, [0.4505, 0.01, 0.65])
    assert cmds[5] == cmds[6] == spel.StreamJ(spel.JointTarget((1.0, 2.0, 3.0, 4.0, 5.0, 6.0)))
    assert np.allclose(cmds[5].target.rad, np.deg2rad([1, 2, 3, 4, 5, 6]))
    assert cmds[7:9] == [spel.SetCP(True), spel.SetCP(False)]
    assert cmds[9:12] == [spel.Speed(50.0), spel.Accel(50.0, 20.0), spel.Accel(30.0, 30.0)]
    assert cmds[12:14] == [spel.SpeedS(250.0), spel.AccelS(1000.0, 500.0)]
    assert cmds[14:16] == [spel.SetSw(3, True), spel.SwQuery(3)]
    assert cmds[16] == cmds[17] == spel.Where()
    assert cmds[19:21] == [spel.StreamCmd(50.0), spel.StreamCmd(0.0)]
    assert [type(c) for c in cmds[21:]] == [spel.EStop, spel.Reset, spel.Quit]
    # bytes, CRLF and surrounding blanks are accepted
    assert parse(b"  where \r") == spel.Where()


def test_condition_evaluation():
    cond = parse("Go JA(0,0,0,0,-90,0) Till Sw(1) And Sw(2) = Off Or Sw(5)").till
    bits = [False] * spel.N_INPUTS
    assert not cond.holds(bits)
    bits[1] = True
    assert cond.holds(bits)
    bits[2] = True
    assert not cond.holds(bits)
    bits[5] = True
    assert cond.holds(bits)


@pytest.mark.parametrize("line, code", [
    ("", spel.E_PARSE),
    ("Go", spel.E_PARSE),
    ("Go JA(1,2,3,4,5)", spel.E_PARSE),
    ("Go JA(1,2,3,4,5,6,7)", spel.E_PARSE),
    ("Go JA(1,2,3,4,5,x)", spel.E_PARSE),
    ("Go JA(1,2,3,4,5,6) Till", spel.E_PARSE),
    ("Go JA(1,2,3,4,5,6) Till Sw(99)", spel.E_RANGE),
    ("Go JA(1,2,3,4,5,6) Till Foo", spel.E_PARSE),
    ("Go JA(1,2,3,4,5,6) trailing", spel.E_PARSE),
    ("Go JA(1,2,3,4,5,nan)", spel.E_NONFINITE),
    ("Move P(inf, 0, 0)", spel.E_NONFINITE),
    ("J 1 2 3 4 5 1e999", spel.E_NONFINITE),
    ("J 1 2 3 4 5", spel.E_PARSE),
    ("J 1_0 2 3 4 5 6", spel.E_PARSE),
    ("Speed", spel.E_PARSE),
    ("Speed fast", spel.E_PARSE),
    ("Accel 1, 2, 3", spel.E_PARSE),
    ("CP Maybe", spel.E_PARSE),
    ("SetSw 16, On", spel.E_RANGE),
    ("SetSw 1", spel.E_PARSE),
    ("Stream On 0", spel.E_LIMIT),
    ("Stream On 100000", spel.E_LIMIT),
    ("Where now", spel.E_PARSE),
    ("Launch", spel.E_PARSE),
    ("Go JA(1,2,3,4,5,6)\x00", spel.E_PARSE),
    ("Go JA(\u0661,2,3,4,5,6)", spel.E_ASCII),
    ("Speed 5\u00b0", spel.E_ASCII),
    ("x" * (spel.MAX_LINE + 1), spel.E_LINE),
])
def test_bad_lines_are_refused_with_a_code(line, code):
    with pytest.raises(CommandError) as err:
        parse(line)
    assert err.value.code == code
    reply = err.value.reply()
    assert reply.startswith(f"ERR {code} ") and reply.isascii() and "\n" not in reply


def test_stream_flag_marks_refused_J_lines():
    for line in ["J 1 2 3", "J 1 2 3 4 5 nan", "j\t1 2 3 4 5 \u00e9"]:
        with pytest.raises(CommandError) as err:
            parse(line)
        assert err.value.stream, line
    with pytest.raises(CommandError) as err:
        parse("Go JA(nan,0,0,0,0,0)")
    assert not err.value.stream


def _only_command_errors(line) -> None:
    try:
        cmd = parse(line)
    except CommandError as err:
        assert err.reply().isascii() and "\n" not in err.reply()
    else:
        assert isinstance(cmd, spel.Command)


def test_fuzz_random_bytes_and_mutations_never_crash():
    """Seeded fuzz: random bytes, printable noise, truncations and splices of valid lines, unicode."""
    rng = np.random.default_rng(1234)
    for _ in range(2000):
        _only_command_errors(rng.integers(0, 256, rng.integers(0, 80), dtype=np.uint8).tobytes())
    alphabet = np.array(list("GoMvJAPTilSw()=,. -+eE0123456789nafOOnCPRd\t"))
    for _ in range(2000):
        _only_command_errors("".join(rng.choice(alphabet, rng.integers(0, 60))))
    for line in VALID:
        for cut in range(len(line) + 1):
            _only_command_errors(line[:cut])
        for _ in range(20):
            i = int(rng.integers(0, len(line) + 1))
            junk = rng.choice(["nan", "inf", "-", ",", "(", ")", "\u00e9", "\U0001f916", "1e400", " "])
            _only_command_errors(line[:i] + junk + line[i:])
    for n in (spel.MAX_LINE, spel.MAX_LINE + 1, 10 * 1024 * 1024):
        _only_command_errors(b"J " + b"9" * n)
