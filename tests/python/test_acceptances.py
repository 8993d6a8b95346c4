"""Issue 31 (items 11, 12 and bounded memory): inputs that were silently accepted, errors that
did not say what was wrong, and study sizes that ran out of memory. Each case is now an error
naming the argument or study key, the rule and the value (or documented behaviour)."""

from __future__ import annotations

import math
import pathlib

import numpy as np
import pytest

import flexgait as fg
from flexgait import cli, floquet, gait
from flexgait import intermittent as it
from flexgait.cli import study
from flexgait.cli.errors import InputError

ROOT = pathlib.Path(__file__).resolve().parents[2]
MAX_GAIN = 1e6  # flexgait.core.checks.MAX_GAIN


def _cli(capsys, *argv):
    """(exit code, stderr) of flexgait.cli.main in-process."""
    code = cli.main(list(argv))
    return code, capsys.readouterr().err.strip()


@pytest.fixture(scope="module")
def fx():
    model = fg.make_model()
    ref = gait.default_gait()
    cycle = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref), samples=64)
    return model, cycle


# --- silent acceptances ------------------------------------------------------------------------

@pytest.mark.parametrize("key", ["integrator.rtol", "integrator.atol"])
@pytest.mark.parametrize("value", ["10", "1", "1.0"])
def test_a_tolerance_must_be_below_one(key, value):
    with pytest.raises(InputError, match=rf"{key} must be < 1, got {float(value):g}"):
        study.resolve(None, [f"{key}={value}"])


@pytest.mark.parametrize("key", ["gains.P", "gains.D", "stability_map.upper", "stability_map.lower", "gain_map.upper",
                                 "gain_map.lower", "intermittent.P", "intermittent.P_plus", "intermittent.D_plus",
                                 "below_edge.P", "check_reference.P", "analogue.P", "design_gait.P"])
def test_every_gain_key_has_the_one_upper_bound(key):
    upper = [f"{key.split('.')[0]}.upper={MAX_GAIN:g}"] if key.endswith(".lower") else []
    assert study.resolve(None, [f"{key}={MAX_GAIN:g}"] + upper)  # the bound itself is a gain
    with pytest.raises(InputError, match=rf"{key} .*must be <= 1e\+06 .*MAX_GAIN.*got 1e\+300"):
        study.resolve(None, [f"{key}=1e300"])


def test_the_gain_bound_is_one_constant():
    from flexgait.core import checks

    assert checks.MAX_GAIN == MAX_GAIN
    with pytest.raises(ValueError, match="P must be <= 1e"):
        checks.gain(1e300, "P")


def test_the_api_refuses_huge_gains(fx):
    model, cycle = fx
    with pytest.raises(ValueError, match=r"P must be <= 1e\+06.*1e\+300"):
        floquet.floquet(model, cycle, 1e300)
    with pytest.raises(ValueError, match=r"D must be <= 1e\+06"):
        floquet.floquet(model, cycle, 1500.0, D=1e308)
    with pytest.raises(ValueError, match=r"Pa\[1\] must be <= 1e\+06"):
        floquet.stability_map(model, cycle, [0.0, 1e300], [1.0], [1.0], steps=20)
    with pytest.raises(ValueError, match=r"P_plus must be <= 1e\+06"):
        it.LCC(model, cycle, 200.0, 10.0, 1e300, 10.0, 0.003, 0.1)
    with pytest.raises(ValueError, match=r"P\[2\] must be <= 1e\+06"):
        it.make_law("PD", model, cycle, [1.0, 1.0, 1e300])


@pytest.mark.parametrize("key", ["output.folder", "gait.name"])
def test_empty_strings_are_refused_where_they_mean_nothing(key):
    with pytest.raises(InputError, match=rf"{key} must not be empty"):
        study.resolve(None, [f'{key}=""'])


def test_empty_strings_with_a_documented_meaning_stay():
    c = study.resolve(None, ['body.parameters=""', 'compare.normative=""', 'sweep.scheduler=""'])
    assert c["body"]["parameters"] == c["compare"]["normative"] == c["sweep"]["scheduler"] == ""


def test_a_study_file_may_carry_another_commands_keys_by_design(tmp_path, capsys):
    f = tmp_path / "s.toml"
    f.write_text("[root_locus]\npoints = 5\n[gains]\nD = 12\n")
    assert _cli(capsys, "floquet", str(f), "--print-config")[0] == 0  # floquet does not read root_locus: fine
    code, err = _cli(capsys, "floquet", "--set", "root_locus.points=5", "--print-config")
    assert code == 2 and "root_locus.points" in err and "does not read" in err
    f.write_text("[root_locus]\npoints = 1\n")  # but still checked
    code, err = _cli(capsys, "floquet", str(f), "--print-config")
    assert code == 2 and "root_locus.points" in err
    readme = (ROOT / "docs" / "cli" / "README.md").read_text()
    assert "may carry the sections of other commands" in readme


def test_intermittent_arguments_refuse_booleans(fx):
    model, cycle = fx
    with pytest.raises(TypeError, match="phi_on"):
        it.LCC(model, cycle, 200.0, 10.0, 500.0, 10.0, False, 0.1)
    with pytest.raises(TypeError, match="phi_on"):
        it.make_law("LCC", model, cycle, 200.0, settings={"phi_on": False})
    with pytest.raises(TypeError, match="P_plus must be a gain"):
        it.LCC(model, cycle, 200.0, 10.0, True, 10.0, 0.003, 0.1)
    with pytest.raises(TypeError, match="w"):
        it.LCC(model, cycle, 200.0, 10.0, 500.0, 10.0, 0.003, True)
    with pytest.raises(TypeError, match="D must be a gain"):
        it.make_law("PD", model, cycle, 200.0, True)


def test_floquet_phase_must_be_in_the_cycle(fx):
    model, cycle = fx
    with pytest.raises(ValueError, match=r"phi0 must lie in \[0, 1\) \(a phase of the cycle\), got 1.5"):
        floquet.floquet(model, cycle, 1500.0, phi0=1.5)
    with pytest.raises(ValueError, match=r"phi_on\[0\] must lie in \[0, 1\)"):
        it.linear_window_map(model, cycle, 200.0, phi_on=[1.5], w=[0.1], controller="LCC")


# --- unclear errors ----------------------------------------------------------------------------

def test_a_failed_run_names_the_law_run(fx):
    model, cycle = fx
    with pytest.raises(RuntimeError, match=r"^run of PD: .*diverged"):
        it.run(model, cycle, it.make_law("PD", model, cycle, 50.0), 2, "rk4", dt=0.05)


def test_a_root_locus_through_negative_gains_names_its_keys(capsys):
    code, err = _cli(capsys, "root-locus", "--set", "root_locus.p_to=3000", "--print-config")
    assert code == 2 and "\n" not in err
    for word in ("root_locus.start", "root_locus.direction", "root_locus.p_from", "root_locus.p_to", "p = 3000",
                 "p = 1500"):
        assert word in err, err


def test_the_library_root_locus_names_p_and_gains(fx):
    model, cycle = fx
    with pytest.raises(ValueError, match=r"at p = 3000: \(-1500, -1500, -1500\)"):
        floquet.root_locus(model, cycle, p=[0.0, 3000.0], steps=20)


def test_a_study_path_that_is_a_directory_says_so(tmp_path):
    with pytest.raises(InputError, match="is a directory"):
        study.resolve(tmp_path)


def test_a_study_file_with_a_byte_order_mark_is_read(tmp_path):
    f = tmp_path / "bom.toml"
    f.write_bytes("\ufeff[gains]\nD = 12\n".encode("utf-8"))
    assert study.resolve(f)["gains"]["D"] == 12.0


def test_standing_control_checks_finiteness_first():
    model = fg.make_model()
    x = fg.standing_state(model)
    with pytest.raises(ValueError, match="D must be finite and >= 0, got nan"):
        fg.standing_control(model, x, D=math.nan)
    with pytest.raises(ValueError, match=r"P\[1\] must be finite"):
        fg.standing_control(model, x, P=[1.0, math.inf, 1.0])
    with pytest.raises(TypeError, match="P must be a gain"):
        fg.standing_control(model, x, P=True)


# --- bounded memory ----------------------------------------------------------------------------

def test_a_simulation_too_big_for_memory_is_refused_up_front():
    with pytest.raises(InputError) as err:
        study.resolve(None, ["simulate.cycles=20000", "simulate.samples_per_cycle=100000"])
    for word in ("simulate.cycles", "simulate.samples_per_cycle", "20000", "GB", "half"):
        assert word in str(err.value)
    assert study.resolve(None, ["simulate.cycles=100", "simulate.samples_per_cycle=1000"])


def test_intermittent_cycles_too_big_for_memory_are_refused_up_front():
    with pytest.raises(InputError, match="intermittent.cycles"):
        study.resolve(None, ["intermittent.cycles=100000"])


def test_the_memory_estimate_is_measured():
    assert 297 <= study.SAMPLE_BYTES <= 4000
    assert study.memory_bound() > 0


def test_max_steps_is_a_study_key():
    c = study.resolve(None, [])
    assert c["integrator"]["max_steps"] == 1_000_000_000
    assert study.resolve(None, ["integrator.max_steps=0"])["integrator"]["max_steps"] == 0
    with pytest.raises(InputError, match="integrator.max_steps must be >= 0, got -1"):
        study.resolve(None, ["integrator.max_steps=-1"])
    with pytest.raises(InputError, match="integrator.max_steps must be an integer"):
        study.resolve(None, ["integrator.max_steps=1.5"])


def test_gains_accept_numpy_arrays(fx):
    model, cycle = fx
    law = it.make_law("PD", model, cycle, np.full(3, 700.0))
    assert law is not None
