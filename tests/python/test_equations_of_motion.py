"""Compare flexgait's equations of motion with an independent SymPy derivation.

    J(q) qdd + B(q, qdot) + K(q) + G(q, qdot) = U

The first group of tests validates the SymPy reference on its own (symmetry and
positive definiteness of J, B against Christoffel symbols of a finite-difference
J, K against dV/dq, energy conservation of a free-flight simulation, standing
posture kinematics).  The second group compares the library with the reference
(skipped when ``flexgait`` is not importable).

Run with ``-s`` to see a table of maximum relative errors per quantity.
"""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from sympy_reference import NQ, PARAMETER_DEFAULTS, Reference  # noqa: E402

RTOL = 1e-9          # relative to the size (max abs) of each quantity
N_STATES = 20

PARAMETER_SETS = {
    "default": {},
    # the set suggested in the brief
    "modified": {"mass_hat": 50.0, "com_thigh": 0.18, "foot_height": 0.07},
    # every parameter changed, to catch any swapped or ignored parameter
    "all_changed": {
        "gravity": 9.81,
        "mass_hat": 45.0,
        "mass_thigh": 7.3,
        "mass_shank": 3.4,
        "mass_foot": 0.9,
        "length_hat": 0.55,
        "length_thigh": 0.44,
        "length_shank": 0.40,
        "length_foot": 0.13,
        "com_hat": 0.30,
        "com_thigh": 0.21,
        "com_shank": 0.17,
        "com_foot": 0.06,
        "inertia_hat": 1.2,
        "inertia_thigh": 0.11,
        "inertia_shank": 0.035,
        "inertia_foot": 0.0003,
        "foot_height": 0.065,
        "heel_offset": 0.045,
        "contact_stiffness": 5e8,
        "contact_damping": 3.0,
        "contact_smoothing": 0.02,
        "friction_coefficient": 0.8,
        "friction_velocity": 0.03,
    },
}

# max relative error per (parameter set, quantity) and its tolerance, checked and printed at the end
# The comparisons fill ERRORS and test_zz_report_errors checks it: they must share a process, so
# under pytest-xdist the module is one group (scripts/test.sh runs --dist loadgroup).
pytestmark = pytest.mark.xdist_group("equations_of_motion")

ERRORS: dict = {}
TOLERANCES: dict = {}


def rel_err(actual, expected):
    actual = np.asarray(actual, float)
    expected = np.asarray(expected, float)
    assert actual.shape == expected.shape, (actual.shape, expected.shape)
    scale = max(np.max(np.abs(expected)), 1e-300)
    return float(np.max(np.abs(actual - expected)) / scale)


def record(pset, name, err, rtol):
    key = (pset, name)
    # a NaN must stick (max(0.0, nan) would drop it)
    ERRORS[key] = err if np.isnan(err) else max(ERRORS.get(key, 0.0), err)
    TOLERANCES[key] = rtol


def check(pset, name, actual, expected, rtol=RTOL, state=None):
    err = rel_err(actual, expected)
    record(pset, name, err, rtol)
    if not err <= rtol:  # NaN fails too
        a = np.asarray(actual, float)
        e = np.asarray(expected, float)
        scale = max(np.max(np.abs(e)), 1e-300)
        bad = np.argwhere(np.abs(a - e) > rtol * scale)
        lines = [f"{name} [{pset}] rel err {err:.3e} > {rtol:.1e}; "
                 f"{len(bad)} bad entries (index: library vs reference):"]
        for idx in bad[:20]:
            idx = tuple(idx)
            lines.append(f"  {idx}: {a[idx]!r} vs {e[idx]!r}")
        if state is not None:
            lines.append(f"  state q={np.array2string(state[0], precision=6)}"
                         f" qd={np.array2string(state[1], precision=6)}")
        pytest.fail("\n".join(lines))


def random_states(n, seed, y_range=(1.6, 1.8)):
    """Gait-like random states; with the default y range the feet are in the air."""
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(n):
        q = np.empty(NQ)
        q[0] = rng.uniform(-0.2, 0.2)
        q[1] = rng.uniform(-1.0, 1.0)
        q[2] = rng.uniform(*y_range)
        for side in (0, 1):
            q[3 + 3 * side] = rng.uniform(-0.3, 0.3)   # ankle
            q[4 + 3 * side] = rng.uniform(0.0, 1.0)    # knee
            q[5 + 3 * side] = rng.uniform(-0.5, 0.5)   # hip
        qd = rng.uniform(-2.0, 2.0, NQ)
        states.append((q, qd))
    return states


# ---------------------------------------------------------------------------
# reference fixtures and self-tests (no library needed)
# ---------------------------------------------------------------------------

@pytest.fixture(scope="module", params=list(PARAMETER_SETS))
def pset(request):
    return request.param


@pytest.fixture(scope="module")
def ref(pset):
    return Reference(PARAMETER_SETS[pset])


@pytest.fixture(scope="module")
def ref_default():
    return Reference()


def test_reference_mass_matrix_spd(ref):
    for q, _ in random_states(N_STATES, 1):
        J = ref.mass_matrix(q)
        assert np.allclose(J, J.T, rtol=0, atol=1e-14 * np.abs(J).max())
        assert np.linalg.eigvalsh(J).min() > 0


def test_reference_total_mass(ref):
    """The (x, y) block of J is total mass times identity (x, y is a point of the HAT)."""
    p = ref.params
    m = p["mass_hat"] + 2 * (p["mass_thigh"] + p["mass_shank"] + p["mass_foot"])
    for q, _ in random_states(3, 2):
        J = ref.mass_matrix(q)
        np.testing.assert_allclose(J[1:3, 1:3], m * np.eye(2), atol=1e-12 * m)


def _fd_mass_matrix_derivatives(ref, q, h=1e-6):
    dJ = np.empty((NQ, NQ, NQ))  # dJ[i, j, k] = d J_ij / d q_k
    for k in range(NQ):
        dq = np.zeros(NQ)
        dq[k] = h
        dJ[:, :, k] = (ref.mass_matrix(q + dq) - ref.mass_matrix(q - dq)) / (2 * h)
    return dJ


def test_reference_coriolis_matches_christoffel(ref):
    """B_i = sum_jk (dJ_ij/dq_k - 1/2 dJ_jk/dq_i) qd_j qd_k (finite-difference J)."""
    for q, qd in random_states(5, 3):
        dJ = _fd_mass_matrix_derivatives(ref, q)
        B_chr = (np.einsum("ijk,j,k->i", dJ, qd, qd)
                 - 0.5 * np.einsum("jki,j,k->i", dJ, qd, qd))
        B = ref.coriolis(q, qd)
        assert rel_err(B, B_chr) < 1e-7
        # B is quadratic in qdot
        np.testing.assert_allclose(ref.coriolis(q, 2.5 * qd), 6.25 * B, rtol=1e-12,
                                   atol=1e-12 * np.abs(B).max())
        assert np.all(ref.coriolis(q, np.zeros(NQ)) == 0)


def test_reference_gravity_is_potential_gradient(ref):
    for q, _ in random_states(5, 4):
        h = 1e-6
        K_fd = np.array([(ref.potential_energy(q + h * e) - ref.potential_energy(q - h * e))
                         / (2 * h) for e in np.eye(NQ)])
        assert rel_err(ref.gravity(q), K_fd) < 1e-7
        p = ref.params
        m = p["mass_hat"] + 2 * (p["mass_thigh"] + p["mass_shank"] + p["mass_foot"])
        assert ref.gravity(q)[2] == pytest.approx(m * p["gravity"], rel=1e-13)
        assert ref.gravity(q)[1] == pytest.approx(0.0, abs=1e-12)


def test_reference_standing_posture_kinematics(ref):
    """All joint angles zero, theta = 0: a straight vertical chain with flat feet."""
    p = ref.params
    x0, y0 = 0.3, 1.5
    q = np.zeros(NQ)
    q[1], q[2] = x0, y0
    hip_y = y0 - p["com_hat"]
    ankle_y = hip_y - p["length_thigh"] - p["length_shank"]
    h = p["foot_height"]
    tf = np.sqrt(p["length_foot"] ** 2 - h ** 2)
    coms = ref.body_com_positions(q)
    expected = np.array([
        [x0, y0],
        [x0, hip_y - p["com_thigh"]],
        [x0, hip_y - p["length_thigh"] - p["com_shank"]],
        [x0 + p["com_foot"] / p["length_foot"] * tf,
         ankle_y - p["com_foot"] / p["length_foot"] * h],
    ])
    np.testing.assert_allclose(coms[:4], expected, atol=1e-14)
    np.testing.assert_allclose(coms[4:], expected[1:], atol=1e-14)
    pos, vel = ref.contact_points(q, np.zeros(NQ))
    heel = [x0 - p["heel_offset"], ankle_y - h]
    toe = [x0 + tf, ankle_y - h]
    np.testing.assert_allclose(pos, [heel, toe, heel, toe], atol=1e-14)
    assert np.all(vel == 0)

    # theta lean with hip = theta keeps the thigh vertical, HAT tilts forward
    q2 = q.copy()
    q2[0] = 0.1
    coms2 = ref.body_com_positions(q2)
    hip = np.array([x0, y0]) - p["com_hat"] * np.array([np.sin(0.1), np.cos(0.1)])
    phi_t = -0.1  # hip - theta
    np.testing.assert_allclose(
        coms2[1], hip + p["com_thigh"] * np.array([np.sin(phi_t), -np.cos(phi_t)]),
        atol=1e-14)


def test_reference_contact_velocity_is_position_derivative(ref_default):
    ref = ref_default
    for q, qd in random_states(3, 5):
        h = 1e-6
        p_plus, _ = ref.contact_points(q + h * qd, qd)
        p_minus, _ = ref.contact_points(q - h * qd, qd)
        _, vel = ref.contact_points(q, qd)
        assert rel_err(vel, (p_plus - p_minus) / (2 * h)) < 1e-7


def test_reference_energy_conservation_free_flight(ref_default):
    """Free flight under gravity (no contact, U = 0) conserves T + V."""
    from scipy.integrate import solve_ivp

    ref = ref_default
    q0, qd0 = random_states(1, 6, y_range=(2.5, 2.5))[0]

    def rhs(t, s):
        q, qd = s[:NQ], s[NQ:]
        return np.concatenate([qd, ref.forward_dynamics(q, qd, np.zeros(NQ))])

    sol = solve_ivp(rhs, (0.0, 0.3), np.concatenate([q0, qd0]), method="DOP853",
                    rtol=1e-11, atol=1e-11, dense_output=False,
                    t_eval=np.linspace(0, 0.3, 7))
    assert sol.success
    # stayed airborne
    for s in sol.y.T:
        pos, _ = ref.contact_points(s[:NQ], s[NQ:])
        assert pos[:, 1].min() > 0
    E = np.array([ref.energy(s[:NQ], s[NQ:]) for s in sol.y.T])
    T0 = ref.kinetic_energy(q0, qd0)
    assert np.max(np.abs(E - E[0])) < 1e-7 * T0


def test_reference_contact_law():
    p = dict(PARAMETER_DEFAULTS)
    from sympy_reference import contact_law
    pos = np.array([[0.0, 0.01], [0.0, -0.003], [0.0, -0.002], [0.0, 0.0]])
    vel = np.array([[0.1, -0.1], [0.02, -0.1], [-0.05, 0.3], [0.0, -1.0]])
    F = contact_law(pos, vel, p)
    assert np.all(F[[0, 3]] == 0)
    z = 1 - 5.0 * -0.1
    fy = 1e9 * 0.003 ** 3 * 0.5 * (z + np.sqrt(z * z + 1e-4))
    assert F[1, 1] == pytest.approx(fy, rel=1e-14)
    r = 0.02 / p["friction_velocity"]
    assert F[1, 0] == pytest.approx(-fy * r / np.sqrt(1.0 + r * r), rel=1e-14)
    assert F[2, 0] > 0


# ---------------------------------------------------------------------------
# library comparison
# ---------------------------------------------------------------------------

@pytest.fixture(scope="module")
def fg():
    return pytest.importorskip("flexgait")


@pytest.fixture(scope="module")
def model(fg, pset):
    params = fg.Parameters(**PARAMETER_SETS[pset])
    return fg.Model(params)


def contact_states(fg, model, ref, n, seed):
    """States near standing, lowered 2-4 mm, with small perturbations."""
    rng = np.random.default_rng(seed)
    x0 = np.asarray(fg.standing_state(model), float)
    assert x0.shape == (2 * NQ,)
    states = []
    for _ in range(n):
        q = x0[:NQ].copy()
        qd = x0[NQ:].copy()
        q[2] -= rng.uniform(0.002, 0.004)
        q[0] += rng.uniform(-0.01, 0.01)
        q[1] += rng.uniform(-0.01, 0.01)
        q[3:] += rng.uniform(-0.004, 0.004, 6)
        qd += rng.uniform(-0.05, 0.05, NQ)
        states.append((q, qd))
    return states


def test_library_standing_state(fg, model, ref, pset):
    """standing_state: all four contact points slightly in the ground, zero velocity,
    and (per the reference) vertical force balance: K_y + G_y = 0."""
    x0 = np.asarray(fg.standing_state(model), float)
    q, qd = x0[:NQ], x0[NQ:]
    pos, _ = ref.contact_points(q, qd)
    assert np.all(pos[:, 1] < 0) and np.all(pos[:, 1] > -0.02), pos
    assert np.all(qd == 0)
    weight = ref.gravity(q)[2]
    vertical = ref.gravity(q)[2] + ref.ground_reaction(q, qd)[2]
    record(pset, "standing K_y+G_y / weight", abs(vertical) / weight, 1e-6)
    assert abs(vertical) < 1e-6 * weight


def test_library_mass_matrix(fg, model, ref, pset):
    for q, qd in random_states(N_STATES, 10):
        J = np.asarray(fg.mass_matrix(model, q), float)
        check(pset, "J", J, ref.mass_matrix(q), state=(q, qd))


def test_library_coriolis(fg, model, ref, pset):
    for q, qd in random_states(N_STATES, 11):
        B = np.asarray(fg.coriolis(model, q, qd), float)
        check(pset, "B", B, ref.coriolis(q, qd), state=(q, qd))


def test_library_gravity(fg, model, ref, pset):
    for q, qd in random_states(N_STATES, 12):
        K = np.asarray(fg.gravity(model, q), float)
        check(pset, "K", K, ref.gravity(q), state=(q, qd))


def test_library_contact_points(fg, model, ref, pset):
    states = random_states(N_STATES // 2, 13) + contact_states(fg, model, ref, N_STATES // 2, 14)
    for q, qd in states:
        pos, vel = fg.contact_points(model, q, qd)
        pos_ref, vel_ref = ref.contact_points(q, qd)
        check(pset, "contact positions", np.asarray(pos, float), pos_ref, state=(q, qd))
        check(pset, "contact velocities", np.asarray(vel, float), vel_ref, state=(q, qd))


def test_library_no_contact_in_flight(fg, model, ref, pset):
    for q, qd in random_states(5, 15):
        assert ref.contact_points(q, qd)[0][:, 1].min() > 0
        assert np.all(np.asarray(fg.contact_forces(model, q, qd)) == 0)
        assert np.all(np.asarray(fg.ground_reaction(model, q, qd)) == 0)


def test_library_contact_forces(fg, model, ref, pset):
    n_active = 0
    for q, qd in contact_states(fg, model, ref, N_STATES, 16):
        F_ref = ref.contact_forces(q, qd)
        n_active += int(np.count_nonzero(F_ref[:, 1]))
        F = np.asarray(fg.contact_forces(model, q, qd), float)
        check(pset, "contact forces", F, F_ref, state=(q, qd))
    assert n_active >= 2 * N_STATES, "perturbed standing states should be in contact"


def test_library_ground_reaction(fg, model, ref, pset):
    for q, qd in contact_states(fg, model, ref, N_STATES, 17):
        G = np.asarray(fg.ground_reaction(model, q, qd), float)
        G_ref = ref.ground_reaction(q, qd)
        assert np.abs(G_ref).max() > 0
        check(pset, "G", G, G_ref, state=(q, qd))


def test_library_forward_dynamics(fg, model, ref, pset):
    rng = np.random.default_rng(18)
    states = random_states(N_STATES // 2, 19) + contact_states(fg, model, ref, N_STATES // 2, 20)
    for q, qd in states:
        U = rng.uniform(-50.0, 50.0, NQ)
        qdd = np.asarray(fg.forward_dynamics(model, q, qd, U), float)
        qdd_ref = ref.forward_dynamics(q, qd, U)
        # J is ill-conditioned (cond ~ 1e4-1e5): allow for the solve's amplification
        check(pset, "qdd (forward dynamics)", qdd, qdd_ref, rtol=1e-8, state=(q, qd))


def test_zz_report_errors():
    """The table of maximum relative errors (visible with -s), run after the comparisons: every
    parameter set that ran has every quantity compared, each error finite and within its
    tolerance (a quantity a comparison skipped, or a NaN, fails here)."""
    if not ERRORS:
        pytest.skip("no library comparisons were run")
    print("\nmax relative error (library vs SymPy reference):")
    for (pset, name), err in sorted(ERRORS.items()):
        print(f"  {pset:12s} {name:24s} {err:.3e}  (tolerance {TOLERANCES[(pset, name)]:.0e})")
    psets, names = {k[0] for k in ERRORS}, {k[1] for k in ERRORS}
    missing = sorted((p, n) for p in psets for n in names if (p, n) not in ERRORS)
    assert not missing, f"quantities not compared: {missing}"
    over = {k: e for k, e in ERRORS.items() if not e <= TOLERANCES[k]}
    assert not over, f"errors above tolerance (or NaN): {over}"
