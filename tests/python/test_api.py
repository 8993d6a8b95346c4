"""The Python layer: parameters, shapes, errors, batches, exact Jacobian."""

import json
import math
import pickle

import numpy as np
import pytest

import flexgait as fg
from conftest import contact_state, random_state


def test_defaults_are_table_1(model):
    p = model.parameters
    assert p.mass_hat == 40.548 and p.mass_thigh == 6.882 and p.mass_shank == 3.162 and p.mass_foot == 0.682
    assert (p.length_foot, p.length_shank, p.length_thigh, p.length_hat) == (0.122, 0.379, 0.420, 0.536)
    assert (p.com_foot, p.com_shank, p.com_thigh, p.com_hat) == (0.050, 0.154, 0.200, 0.332)
    assert (p.inertia_foot, p.inertia_shank, p.inertia_thigh, p.inertia_hat) == (0.00014, 0.03001, 0.09485, 1.09933)
    assert model.total_mass == pytest.approx(62.0, rel=1e-12)
    assert model.body_weight == pytest.approx(62.0 * 9.8, rel=1e-12)


def test_parameter_overrides_and_unknown_keys():
    m = fg.make_model(mass_hat=45.0)
    assert m.parameters.mass_hat == 45.0
    assert m.total_mass == pytest.approx(62.0 - 40.548 + 45.0)
    with pytest.raises(ValueError, match=r"unknown parameter 'mass_haat' \(did you mean 'mass_hat'\?\)"):
        fg.Parameters(mass_haat=1.0)
    with pytest.raises(ValueError, match="'mass_foot' must be finite and > 0"):
        fg.make_model(mass_foot=-0.5)
    with pytest.raises(ValueError, match="'inertia_hat' must be finite and > 0"):
        fg.Parameters(inertia_hat=0.0)
    with pytest.raises(ValueError, match="'gravity'"):
        fg.Parameters(gravity=math.nan)
    names = [i["name"] for i in fg.parameter_info()]
    assert len(names) == len(set(names)) == 24
    assert {"name": "mass_hat", "unit": "kg", "paper_symbol": "m0"}.items() <= fg.parameter_info()[1].items()


def test_parameter_files(tmp_path):
    j = tmp_path / "body.json"
    j.write_text(json.dumps({"mass_thigh": 7.0, "contact_damping": 2.5}))
    p = fg.load_parameters(j)
    assert p.mass_thigh == 7.0 and p.contact_damping == 2.5 and p.mass_hat == 40.548
    t = tmp_path / "body.toml"
    t.write_text("mass_thigh = 7.0\ncontact_damping = 2.5\n")
    assert fg.Parameters.from_file(t) == p
    assert fg.make_model(str(t)).parameters == p
    # Round trip of every value.
    q = fg.Parameters(mass_foot=0.7, heel_offset=0.045)
    (tmp_path / "rt.json").write_text(q.to_json())
    assert fg.load_parameters(tmp_path / "rt.json").to_dict() == q.to_dict()
    bad = tmp_path / "bad.toml"
    bad.write_text("mass_thihg = 7.0\n")
    with pytest.raises(ValueError, match="unknown parameter 'mass_thihg'.*mass_thigh"):
        fg.load_parameters(bad)
    (tmp_path / "neg.json").write_text('{"length_thigh": -0.4}')
    with pytest.raises(ValueError, match="neg.json.*'length_thigh' must be finite and > 0"):
        fg.load_parameters(tmp_path / "neg.json")
    (tmp_path / "str.json").write_text('{"length_thigh": "long"}')
    with pytest.raises(ValueError, match="must be a number"):
        fg.load_parameters(tmp_path / "str.json")
    with pytest.raises(FileNotFoundError, match="nope.json"):
        fg.load_parameters(tmp_path / "nope.json")


def test_pickle_round_trip(model):
    m2 = pickle.loads(pickle.dumps(model))
    assert m2.parameters == model.parameters
    p = fg.Parameters(mass_hat=41.0)
    assert pickle.loads(pickle.dumps(p)) == p


def test_shapes_and_non_finite_input_are_named(model):
    x = fg.standing_state(model)
    with pytest.raises(ValueError, match=r"q must have shape \(9,\), got \(8,\)"):
        fg.mass_matrix(model, np.zeros(8))
    with pytest.raises(ValueError, match=r"x must have shape \(18,\) or \(N, 18\), got \(17,\)"):
        fg.state_derivative(model, np.zeros(17), np.zeros(9))
    bad = x.copy()
    bad[4] = np.nan
    with pytest.raises(ValueError, match=r"non-finite entry 4 \(knee_left\)"):
        fg.state_derivative(model, bad, np.zeros(9))
    with pytest.raises(ValueError, match="U has a non-finite entry 5"):
        fg.state_derivative(model, x, np.array([0, 0, 0, 0, 0, np.inf, 0, 0, 0.0]))
    with pytest.raises(ValueError, match="omega"):
        fg.contact_forces(model, x[:9], np.full(9, np.nan))
    with pytest.raises(ValueError, match=r"dU_dx must have shape \(9, 18\)"):
        fg.state_jacobian(model, x, np.zeros(9), np.zeros((18, 9)))
    with pytest.raises(ValueError, match="P must be"):
        fg.PDControl(x[:9], P=np.ones(4), D=10.0)


def test_batches_match_single_calls(model, rng):
    X = random_state(rng, 50)
    U = rng.uniform(-50, 50, (50, 9))
    F = fg.state_derivative(model, X, U)
    assert F.shape == (50, 18)
    for i in (0, 17, 49):
        np.testing.assert_array_equal(F[i], fg.state_derivative(model, X[i], U[i]))
    C = fg.contact_forces(model, X[:, :9], X[:, 9:])
    assert C.shape == (50, 4, 2)
    pts = fg.body_points(model, X[:, :9])
    assert pts["toe_left"].shape == (50, 2)
    np.testing.assert_array_equal(pts["knee_right"][3], fg.body_points(model, X[3, :9])["knee_right"])


def test_equations_of_motion_close(model, rng):
    for _ in range(20):
        x = contact_state(model, rng)
        q, w = x[:9], x[9:]
        U = rng.uniform(-100, 100, 9)
        qdd = fg.forward_dynamics(model, q, w, U)
        H = fg.coriolis(model, q, w) + fg.gravity(model, q) + fg.ground_reaction(model, q, w)
        J = fg.mass_matrix(model, q)
        scale = 1 + np.linalg.norm(U) + np.linalg.norm(H)
        assert np.linalg.norm(J @ qdd + H - U) < 1e-12 * scale
        assert np.linalg.norm(fg.inverse_dynamics(model, q, w, qdd) - U) < 1e-12 * scale


def test_standing(model):
    x = fg.standing_state(model)
    F = fg.contact_forces(model, x[:9], x[9:])
    assert F[:, 1].sum() == pytest.approx(model.body_weight, rel=1e-9)
    pos, vel = fg.contact_points(model, x[:9], x[9:])
    assert np.all(pos[:, 1] < 0) and -pos[:, 1].min() < 0.01
    np.testing.assert_array_equal(vel, 0.0)
    # Quasi-static: at rest, the joints must supply the torques that hold the posture.
    U = fg.inverse_dynamics(model, x[:9], x[9:], np.zeros(9))
    assert abs(U[1]) < 1e-9 and abs(U[2]) < 1e-9 * model.body_weight


def test_exact_jacobian_matches_finite_differences(model, rng):
    for x in (random_state(rng), contact_state(model, rng)):
        law = fg.PDControl(x[:9], P=(1500, 1500, 1500), D=10.0)
        J = fg.rhs_jacobian(model, law, x)
        h = 1e-6
        Jfd = np.empty((18, 18))
        for j in range(18):
            e = np.zeros(18)
            e[j] = h
            Jfd[:, j] = (fg.rhs(model, law, x + e) - fg.rhs(model, law, x - e)) / (2 * h)
        assert np.abs(J - Jfd).max() < 1e-6 * np.abs(Jfd).max()
        # With U held fixed the gains drop out of the Jacobian: J = J_fixed - [0; J^-1 [P D]].
        J0 = fg.state_jacobian(model, x, law.torque(x))
        Minv = np.linalg.inv(fg.mass_matrix(model, x[:9]))
        np.testing.assert_allclose((J0 - J)[9:, :9], Minv @ np.diag(law.P), rtol=0, atol=1e-9 * np.abs(J).max())
        np.testing.assert_allclose((J0 - J)[9:, 9:], Minv @ np.diag(law.D), rtol=0, atol=1e-9 * np.abs(J).max())


def test_shift_invariance(model, rng):
    x = contact_state(model, rng)
    U = rng.uniform(-50, 50, 9)
    f0 = fg.state_derivative(model, x, U)
    for s in (-2.5, 0.7, 40.0):
        xs = x.copy()
        xs[1] += s
        np.testing.assert_allclose(fg.state_derivative(model, xs, U), f0, rtol=0, atol=1e-9 * np.abs(f0).max())
