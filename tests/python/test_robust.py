"""Bad input is refused with errors naming the argument: one test per reproduction of the
robustness work (crashes, NaN passed on, unhelpful errors), plus pickling round trips."""

from __future__ import annotations

import pickle
import subprocess
import sys

import numpy as np
import pytest

import flexgait as fg
from flexgait import cli, floquet, gait

nan, inf = float("nan"), float("inf")


@pytest.fixture(scope="module")
def setup():
    model = fg.make_model()
    ref = gait.default_gait()
    orbit = gait.constraint_orbit(model, ref)
    cyc = gait.reference_cycle(model, ref, orbit, samples=256)
    return model, ref, orbit, cyc


def _in_child(code: str) -> subprocess.CompletedProcess:
    """Runs code in a fresh interpreter: a crash there is a signal, not the end of pytest."""
    prelude = ("import numpy as np, flexgait as fg\nfrom flexgait import gait, floquet\nnan, inf = np.nan, np.inf\n"
               "model = fg.make_model()\n"
               "ref = gait.default_gait()\ncyc = gait.reference_cycle(model, ref, gait.constraint_orbit(model, ref), "
               "samples=64)\nlaw = gait.TrackingLaw(model, cyc, 1500.0, 10.0)\nx0 = cyc.state(0.0)\n")
    return subprocess.run([sys.executable, "-c", prelude + code], capture_output=True, text=True, timeout=300)


CRASHES = {
    "cyc.state(nan)": "t must be finite", "cyc.state(inf)": "t must be finite", "cyc.state(0.0, nan)": "phi0 must be finite",
    "cyc.evaluate(nan)": "t must be finite", "cyc.feedforward(model, nan)": "t must be finite",
    "fg.rhs(model, law, x0, nan)": "t must be finite", "fg.rhs(model, law, x0, -inf)": "t must be finite",
    "fg.rhs_jacobian(model, law, x0, inf)": "t must be finite",
    "gait.TrackingLaw(model, cyc, 1500.0, 10.0, nan)": "phi0 must be finite",
    "floquet.floquet(model, cyc, 1500.0, phi0=nan)": "phi0 must be finite",
    "floquet.variational_grid(model, cyc, nan, 200)": "phi0 must be finite",
    "floquet.stability_map(model, cyc, [1500], [1500], [1500], phi0=nan, steps=20)": "phi0 must be finite",
    "floquet.monodromy(model, law, x0, nan, 1.0)": "t0 must be finite",
    "floquet.stability_map(model, cyc, [1500], [1500], [1500], D=nan, steps=20)": "D must be finite and >= 0",
    "floquet.stability_map(model, cyc, [1500], [1500], [1500], D=inf, steps=20)": "D must be finite and >= 0",
    "floquet.stability_map(model, cyc, [1500], [1500], [1500], D=-10, steps=20)": "D must be finite and >= 0",
}


def test_former_crashes_raise_value_errors_naming_the_argument():
    code = "results = []\n"
    for call in CRASHES:
        code += (f"try:\n    {call}\n    results.append('no error')\nexcept ValueError as e:\n"
                 f"    results.append(str(e))\n")
    code += "import json; print(json.dumps(results))\n"
    proc = _in_child(code)
    assert proc.returncode == 0, f"the child died ({proc.returncode}): {proc.stderr[-2000:]}"
    import json

    for (call, want), got in zip(CRASHES.items(), json.loads(proc.stdout.splitlines()[-1])):
        assert want in got, f"{call}: {got}"


def test_worker_thread_exception_reaches_the_caller(setup):
    model, _, _, cyc = setup
    grid = floquet.variational_grid(model, cyc, 0.0, 20)
    # Gains of a grid axis are checked before the workers start; all threads.
    with pytest.raises(ValueError, match=r"Pk\[1\] must be finite and >= 0, got -5"):
        floquet.stability_map(model, cyc, [1500.0], [1500.0, -5.0], [1500.0], grid=grid)
    with pytest.raises(ValueError, match="Pa must not be empty"):
        floquet.stability_map(model, cyc, [], [1500.0], [1500.0], grid=grid)


def test_tracking_law_validates_gains_in_cpp(setup):
    model, _, _, cyc = setup
    with pytest.raises(ValueError, match=r"P\[3\] \(ankle_left\) must be finite and >= 0, got nan"):
        gait.TrackingLaw(model, cyc, nan, 10.0)
    with pytest.raises(ValueError, match=r"D\[4\] \(knee_left\) must be finite and >= 0, got -1"):
        gait.TrackingLaw(model, cyc, 1500.0, (10.0, -1.0, 10.0))
    with pytest.raises(ValueError, match=r"P\[1\] \(x\) must be 0: the HAT is unactuated"):
        gait.TrackingLaw(model, cyc, np.r_[0, 5.0, 0, np.full(6, 1500.0)], 10.0)


def test_kinematics_refuse_nan(setup):
    model = setup[0]
    q = np.zeros(9)
    q[3] = nan
    for f in (fg.center_of_mass, fg.mass_matrix, fg.gravity, fg.body_points):
        with pytest.raises(ValueError, match=r"q has a non-finite entry 3 \(ankle_left\)"):
            f(model, q)
    for f in (fg.coriolis, fg.ground_reaction, fg.contact_forces, fg.contact_points):
        with pytest.raises(ValueError, match=r"q has a non-finite entry 3"):
            f(model, q, np.zeros(9))
    with pytest.raises(ValueError, match=r"omega has a non-finite entry 0 \(dtheta\)"):
        fg.coriolis(model, np.zeros(9), np.r_[nan, np.zeros(8)])
    with pytest.raises(ValueError, match=r"non-finite entry 9 \(dtheta\)"):
        fg.state_derivative(model, np.tile(np.r_[np.zeros(9), nan, np.zeros(8)], (3, 1)), np.zeros((3, 9)))
    with pytest.raises(ValueError, match=r"omega has a non-finite entry 8 \(dhip_right\)"):
        fg.contact_forces(model, np.zeros((2, 9)), np.c_[np.zeros((2, 8)), [0.0, inf]])
    assert fg.STATES[9] == "dtheta"


def test_reference_series_refuse_nan(setup):
    ref = setup[1]
    with pytest.raises(ValueError, match="t must be finite, got nan"):
        ref.evaluate(np.array([0.0, nan]))
    with pytest.raises(ValueError, match="t must be finite"):
        ref.joints[0].evaluate(nan)
    with pytest.raises(ValueError, match="dt must be finite"):
        ref.joints[0].shifted(inf)


def test_monodromy_options_one_validation(setup):
    model, _, _, cyc = setup
    law = gait.TrackingLaw(model, cyc, 1500.0, 10.0)
    x0 = cyc.state(0.0)
    with pytest.raises(ValueError, match="fd_step must be finite and > 0, got 0"):
        floquet.monodromy(model, law, x0, 0.0, 0.01, "finite_difference", fd_step=0)
    for method in ("variational", "finite_difference"):
        with pytest.raises(ValueError, match="rtol must be finite and > 0, got 0"):
            floquet.monodromy(model, law, x0, 0.0, 0.01, method, rtol=0)
    with pytest.raises(ValueError, match="rtol must be finite and > 0, got 0"):
        floquet.floquet(model, cyc, 1500.0, rtol=0)
    with pytest.raises(ValueError, match="rtol must be finite and > 0, got 0"):
        fg.simulate(model, x0, (0, 0.01), law, "cvode", rtol=0)
    grid = floquet.variational_grid(model, cyc, 0.0, 20)
    with pytest.raises(ValueError, match=r"D\[3\] \(ankle_left\) must be finite and >= 0, got -10"):
        floquet.monodromy_affine(grid, 1500.0, -10.0)


def test_coefficients_refuse_nan(setup):
    model, _, _, cyc = setup
    fl = floquet.floquet(model, cyc, 1500.0, rtol=1e-6, atol=1e-8)
    for c in (fl.coefficients, floquet.analyze_monodromy(fl.monodromy).coefficients):
        with pytest.raises(ValueError, match=r"x_err has a non-finite entry 0 \(theta\)"):
            c(np.full(18, nan))


def test_a_law_runs_only_on_its_model(setup):
    model, ref, _, cyc = setup
    other = fg.make_model(mass_hat=45.0)
    law = gait.TrackingLaw(model, cyc, 1500.0, 10.0)
    x0 = cyc.state(0.0)
    for call in (lambda: fg.rhs(other, law, x0), lambda: fg.rhs_jacobian(other, law, x0),
                 lambda: fg.simulate(other, x0, (0, 0.01), law), lambda: floquet.monodromy(other, law, x0, 0.0, 0.01),
                 lambda: fg.rhs(other, gait.ConstraintModelLaw(model, ref), x0)):
        with pytest.raises(ValueError, match="law was built for another model"):
            call()
    same = pickle.loads(pickle.dumps(model))  # another object with equal parameters is fine
    assert np.all(np.isfinite(fg.rhs(same, law, x0)))


def test_parameter_types_are_named():
    for bad, kind in (("45", "str"), (None, "NoneType"), (True, "bool")):
        with pytest.raises(TypeError, match=f"mass_hat must be a number, got {kind}"):
            fg.make_model(mass_hat=bad)
    with pytest.raises(TypeError, match="mass_hat must be a number, got str"):
        fg.Parameters().set("mass_hat", "1")
    assert fg.make_model(mass_hat=np.float32(41.5)).parameters.mass_hat == 41.5
    with pytest.raises(TypeError, match="parameters must be a file path, got bool"):
        fg.make_model(True)


def test_simulate_option_types_are_named(setup):
    model = setup[0]
    x = fg.standing_state(model)
    law = fg.standing_control(model, x)
    with pytest.raises(TypeError, match="fall must be a FallCriteria or None, got str"):
        fg.simulate(model, x, (0, 0.01), law, fall="x")
    with pytest.raises(TypeError, match="t_span entry must be a number, got str"):
        fg.simulate(model, x, ("a", 1.0), law)
    with pytest.raises(TypeError, match="t_eval must be an array of numbers, got str"):
        fg.simulate(model, x, (0, 0.01), law, t_eval="abc")
    with pytest.raises(ValueError, match="fall.max_tilt must be finite and > 0"):
        fg.FallCriteria(max_tilt=nan)


def test_parameter_files(tmp_path):
    cases = {
        "nan.toml": ("mass_hat = nan\n", "parameter 'mass_hat' must be finite and > 0, got nan"),
        "big.toml": ("mass_hat = 1e400\n", "parameter 'mass_hat' must be finite and > 0, got inf"),
        "str.toml": ('mass_hat = "x"\n', "parameter 'mass_hat' must be a number, got str"),
        "bool.toml": ("mass_hat = true\n", "parameter 'mass_hat' must be a number, got bool"),
        "big.json": ('{"mass_hat": 1e400}', "'mass_hat': the number 1e400 is beyond the range of a double"),
        "dup.json": ('{"mass_hat": 41, "mass_hat": 42}', "duplicate key 'mass_hat'"),
        "UPPER.TOML": ("mass_hat = 41.0\n", None),
        "bin.json": (bytes(range(255, -1, -1)), "not valid JSON"),
        "bin.toml": (bytes(range(255, -1, -1)), "not valid TOML"),
    }
    for name, (text, want) in cases.items():
        p = tmp_path / name
        (p.write_bytes if isinstance(text, bytes) else p.write_text)(text)
        if want is None:
            assert fg.load_parameters(p).mass_hat == 41.0
            continue
        with pytest.raises(ValueError) as err:
            fg.load_parameters(p)
        assert want in str(err.value) and str(p) in str(err.value), (name, str(err.value))
    with pytest.raises(FileNotFoundError):
        fg.Parameters.load_json(str(tmp_path / "missing.json"))


def test_gait_files(setup, tmp_path):
    ref = setup[1]
    text = ref.to_json()
    cases = {
        "name.json": (text.replace(f'"name": "{ref.name}"', '"name": 5'), "'name' must be a string, got 5"),
        "big.json": (text.replace('"period": ', '"period": 1e400, "notes": ', 1),
                     "'period': the number 1e400 is beyond the range of a double"),
        "dup.json": (text.replace('"period": ', '"period": 2.0, "period": ', 1), "duplicate key 'period'"),
    }
    for name, (t, want) in cases.items():
        p = tmp_path / name
        p.write_text(t)
        with pytest.raises(ValueError, match=want):
            gait.load_gait(p)
    p = tmp_path / "bin.json"
    p.write_bytes(b"\xff\xfe\x00" * 10)
    with pytest.raises(ValueError, match="not valid JSON"):
        gait.load_gait(p)
    with pytest.raises(FileNotFoundError):
        gait.JointReference.load(str(tmp_path / "missing").encode() + b"\xff.json")
    with pytest.raises(OSError, match="cannot write gait file"):
        ref.save(str(tmp_path / "no" / "such" / "dir.json"))


def test_gait_csv(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("phase,knee_left_deg\n0,1\nabc,2\n")
    with pytest.raises(ValueError, match=r"bad.csv: line 3, column 'phase': non-number 'abc'"):
        gait.read_gait_csv(bad)
    short = tmp_path / "short.csv"
    short.write_text("phase,knee_left_deg,hip_left_deg\n0,1,2\n0.5,3\n")
    with pytest.raises(ValueError, match=r"line 3, column 'hip_left_deg': missing \(the row is short\)"):
        gait.read_gait_csv(short)
    out = tmp_path / "o.json"
    assert cli.main(["fit-gait", str(short), "-o", str(out)]) == 2
    # time_s: phase = t / period, the period from the argument or the closing last row.
    n = 40
    t = np.linspace(0.0, 1.2, n + 1)
    knee = 20 + 10 * np.sin(2 * np.pi * t / 1.2)
    rows = "".join(f"{ti},{k},{k / 3},{k / 5}\n" for ti, k in zip(t, knee))
    timed = tmp_path / "timed.csv"
    timed.write_text("time_s,knee_left_deg,hip_left_deg,ankle_left_deg\n" + rows)
    phase, angles = gait.read_gait_csv(timed)
    assert gait.gait_csv_period(timed) == pytest.approx(1.2)
    np.testing.assert_allclose(phase, t[:-1] / 1.2)
    assert len(angles["knee_left"]) == n
    phase2, _ = gait.read_gait_csv(timed, period=2.4)
    np.testing.assert_allclose(phase2, t / 2.4)
    assert cli.main(["fit-gait", str(timed), "-o", str(out)]) == 0
    fitted = gait.load_gait(out)
    assert fitted.period == pytest.approx(1.2)
    assert cli.main(["fit-gait", str(timed), "-o", str(tmp_path / "no" / "dir" / "x.json")]) == 2


def test_floquet_helpers_refuse_bad_shapes(setup):
    model, _, _, cyc = setup
    grid = floquet.variational_grid(model, cyc, 0.0, 20)
    smap = floquet.stability_map(model, cyc, 1500.0, [1500.0], [1500.0], grid=grid)  # a scalar axis: one point
    assert smap.max_multiplier.shape == (1, 1, 1)
    with pytest.raises(ValueError, match="p must not be empty"):
        floquet.root_locus(model, cyc, p=[], grid=grid)
    empty = floquet.StabilityMap(np.zeros(0), np.zeros(0), np.zeros(0), np.zeros((0, 0, 0)), 10.0, 0.0)
    with pytest.raises(ValueError, match="the stability map is empty"):
        empty.most_stable()
    with pytest.raises(ValueError, match=r"mode must be an integer in \[0, 16\], got 20"):
        floquet.growth_along_cycle(model, cyc, 1500.0, mode=20)
    with pytest.raises(ValueError, match="perturbation must have 18 entries"):
        floquet.coefficient_traces(model, cyc, 1500.0, perturbation=np.zeros(3))


@pytest.mark.parametrize("argv,want", [
    (["check-reference", "--set", "gait.speed=nan"], "gait.speed must be finite"),
    (["check-reference", "--set", "gait.hat_samples=0"], "gait.hat_samples must be between 16 and"),
    (["check-reference", "--set", "compare.normative=/nonexistent.csv"], "compare.normative: file not found"),
    (["check-reference", "--out", "/proc/flexgait/figures"], "output.folder: cannot create"),
    (["floquet", "--set", "floquet.steps=1001"], "floquet.steps is refused by the core: steps must be even"),
    (["stability-map", "--set", "stability_map.points=0"], "stability_map.points must be between 1 and 200"),
    (["floquet", "--set", "gait.speed=inf"], "gait.speed must be finite"),
    (["floquet", "--out", "/proc/flexgait/figures"], "output.folder: cannot create"),
])
def test_study_commands_check_inputs_first(argv, want, capsys):
    """A bad study key is refused before any work: exit 2, one line naming the command and the key."""
    assert cli.main(argv) == 2
    err = capsys.readouterr()
    assert err.err.startswith(f"flexgait {argv[0]}: error: ") and want in err.err and err.err.count("\n") == 1, err.err
    assert "result:" not in err.out and "P = " not in err.out  # nothing was computed


def test_study_command_argparse_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["stability-map", "--workers", "x"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("flexgait stability-map: error: argument --workers: invalid int value") and err.count("\n") == 1


def test_standing_state_is_an_equilibrium(setup):
    model = setup[0]
    x = fg.standing_state(model)
    law = fg.standing_control(model, x, P=1500.0, D=10.0)
    assert np.abs(fg.rhs(model, law, x)).max() < 1e-9
    np.testing.assert_array_equal(law.u_ff[:3], 0.0)
    r = fg.simulate(model, x, (0.0, 5.0), law, "cvode")
    assert r.success and np.abs(r.x - x).max() < 1e-9
    # The bare PD law about the posture (no feed-forward) does not hold it: u_ff is needed.
    bare = fg.PDControl(x[:9], P=1500.0, D=10.0)
    assert np.abs(fg.rhs(model, bare, x)).max() > 100
    with pytest.raises(ValueError, match="zero velocities"):
        fg.standing_control(model, x + np.r_[np.zeros(9), 0.1, np.zeros(8)])


def test_pickle_round_trips_are_exact(setup):
    model, ref, _, cyc = setup
    for obj in (ref, gait.knee_bend_reference(model)):
        again = pickle.loads(pickle.dumps(obj))
        assert again.to_json() == obj.to_json()
        t = np.linspace(0, 2, 17)
        for a, b in zip(again.evaluate(t), obj.evaluate(t)):
            np.testing.assert_array_equal(a, b)
    c2 = pickle.loads(pickle.dumps(cyc))
    assert (c2.period, c2.speed, c2.x_start, c2.samples, c2.fit_residual) == (
        cyc.period, cyc.speed, cyc.x_start, cyc.samples, cyc.fit_residual)
    t = np.linspace(-1, 3, 101)
    for a, b in zip(c2.evaluate(t), cyc.evaluate(t)):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(c2.state(t, 0.3), cyc.state(t, 0.3))
    x = fg.standing_state(model)
    x0 = x.copy()
    x0[2] += 0.01
    r = fg.simulate(model, x0, (0.0, 0.2), fg.standing_control(model, x), "cvode")
    assert len(r.events) > 0
    r2 = pickle.loads(pickle.dumps(r))
    np.testing.assert_array_equal(r2.t, r.t)
    np.testing.assert_array_equal(r2.x, r.x)
    np.testing.assert_array_equal(r2.x_final, r.x_final)
    assert [repr(e) for e in r2.events] == [repr(e) for e in r.events]
    assert [(e.t, e.kind, e.point, e.foot, e.cycle, e.detail) for e in r2.events] == \
        [(e.t, e.kind, e.point, e.foot, e.cycle, e.detail) for e in r.events]
    for k in ("t_final", "status", "status_code", "message", "fall_cycle", "n_steps", "n_rhs", "n_jacobian",
              "n_error_test_failures", "n_nonlinear_iterations", "wall_time", "success"):
        assert getattr(r2, k) == getattr(r, k), k
