"""The command line's battery (Hypothesis): for every subcommand that reads study keys
(flexgait.cli.commands.COMMANDS; its keys flexgait.cli.study.of(command.SECTIONS)), ``--set
KEY=VALUE`` with a bad or odd value — non-finite, huge, negative, zero, empty strings, wrong types,
lists of the wrong length — through flexgait.cli.main([..., "--print-config"]) in-process. Each
must exit 0 (a value the rule accepts) or 2 with exactly one line on stderr naming the key; never
1 (an unexpected exception) and never a traceback. The API's battery is fuzz_worker.py."""

from __future__ import annotations

import contextlib
import io
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from flexgait import cli
from flexgait.cli import study
from flexgait.cli.commands import COMMANDS

STUDY_COMMANDS = [name for name, command in COMMANDS.items() if command.SECTIONS]

# TOML text of --set values (a bare word is a string): the kinds of bad value a study meets.
NUMBERS = ["nan", "inf", "-inf", "+inf", "1e300", "-1e300", "1e308", "1e6", "1000001", "-1", "-1e-300", "0", "0.0",
           "1", "1.5", "0.999999", "99999999999999999999", "-99999999999999999999"]
OTHERS = ['""', '" "', "x", '"x"', "true", "false", "[]", "[1]", "[1, 2]", "[1, 2, 3, 4]", "[nan, 1, 1]",
          "[1e300, 1, 1]", "[-1, 1, 1]", '["a", "b"]', "[true]", "[[1]]", "{a = 1}", "{}", "1979-05-27", '"\\u0000"',
          "results/x", '"default"', '"analogue"']
VALUES = st.one_of(st.sampled_from(NUMBERS + OTHERS),
                   st.floats(allow_nan=True, allow_infinity=True).map(study.toml_value),
                   st.integers(-(10 ** 20), 10 ** 20).map(str),
                   st.lists(st.sampled_from(["nan", "-1", "0", "1e300", "2", '"x"']), max_size=5)
                   .map(lambda xs: "[" + ", ".join(xs) + "]"),
                   st.text(max_size=8).map(study.toml_value))


MAX_GAIN = 1e6  # flexgait.core.checks.MAX_GAIN
GAIN_KEYS = {"gains.P", "gains.D", "stability_map.lower", "stability_map.upper", "gain_map.lower", "gain_map.upper",
             "intermittent.P", "intermittent.P_plus", "intermittent.D_plus", "below_edge.P", "check_reference.P",
             "analogue.P", "design_gait.P"}
NON_EMPTY = {"output.folder", "gait.name"}


def _main(argv) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main(argv)
        except SystemExit as stop:  # argparse's own errors
            code = stop.code
    return code, out.getvalue(), err.getvalue()


def _numbers(v):
    return [x for x in (v if isinstance(v, list) else [v]) if isinstance(x, (int, float)) and not isinstance(x, bool)]


def check_accepted(key: str, config: dict) -> None:
    """What an accepted configuration is (the rules the battery holds every accepted value to):
    finite numbers, gains in [0, MAX_GAIN], tolerances in (0, 1), no empty name or folder, a root
    locus line of gains."""
    sec, name = key.split(".")
    v = config[sec][name]
    assert all(math.isfinite(x) for x in _numbers(v)), f"{key} = {v!r} accepted: not finite"
    if key in GAIN_KEYS and v != "analogue":
        assert all(0 <= x <= MAX_GAIN for x in _numbers(v)), f"{key} = {v!r} accepted: not a gain in [0, {MAX_GAIN:g}]"
    if key in ("integrator.rtol", "integrator.atol"):
        assert 0 < v < 1, f"{key} = {v!r} accepted: a tolerance must be in (0, 1)"
    if key in NON_EMPTY:
        assert v != "", f"{key} = \"\" accepted"
    if sec == "root_locus":
        r = config["root_locus"]
        for p in (r["p_from"], r["p_to"]):
            g = [a - p * d for a, d in zip(r["start"], r["direction"])]
            assert all(0 <= x <= MAX_GAIN for x in g), f"{key} = {v!r} accepted: gains {g} at p = {p}"


@pytest.mark.parametrize("command", STUDY_COMMANDS)
def test_the_bad_values_of_issue_31_are_refused(command):
    keys = {s.key for s in study.of(COMMANDS[command].SECTIONS)}
    cases = [(k, v) for k in sorted(keys & GAIN_KEYS) for v in ("1e300", "-1", "nan")]
    cases += [(k, '""') for k in sorted(keys & NON_EMPTY)]
    cases += [(k, v) for k in ("integrator.rtol", "integrator.atol") if k in keys for v in ("10", "1")]
    cases += [("root_locus.p_to", "3000")] if "root_locus.p_to" in keys else []
    for key, value in cases:
        code, _, err = _main([command, "--set", f"{key}={value}", "--print-config"])
        assert code == 2 and len(err.strip().splitlines()) == 1 and key in err, (key, value, code, err)


@pytest.mark.parametrize("command", STUDY_COMMANDS)
def test_set_values_exit_0_or_one_line_naming_the_key(command):
    keys = [s.key for s in study.of(COMMANDS[command].SECTIONS)]

    @settings(max_examples=30, deadline=None, database=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(key=st.sampled_from(keys), value=VALUES)
    def one(key, value):
        code, out, err = _main([command, "--set", f"{key}={value}", "--print-config"])
        assert "Traceback" not in err, err
        assert code in (0, 2), f"--set {key}={value}: exit {code}: {err}"
        if code == 0:
            check_accepted(key, study.resolve(None, [f"{key}={value}"]))
        if code == 2:
            lines = err.strip().splitlines()
            assert len(lines) == 1, f"--set {key}={value}: {err}"
            assert key in lines[0], f"--set {key}={value}: the error does not name {key}: {lines[0]}"

    one()


def test_every_study_command_is_in_the_battery():
    assert set(STUDY_COMMANDS) == {n for n, c in COMMANDS.items() if c.SECTIONS}
    assert {"simulate", "floquet", "stability-map", "root-locus", "intermittent"} <= set(STUDY_COMMANDS)
