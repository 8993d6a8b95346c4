"""Independent SymPy reference for the planar seven-link biped (Fu et al. 2014).

The equations of motion

    J(q) qdd + B(q, qdot) + K(q) + G(q, qdot) = U

are derived here from the kinetic and potential energy (Lagrange's equations),
starting only from the kinematic description of the model, *not* from the
library's implementation.  Model parameters are SymPy symbols, so the derivation
and lambdification happen once (cached) and any parameter set can be evaluated
by binding numeric values (see :class:`Reference`).

Generalized coordinates
    q = (theta, x, y, ankle_l, knee_l, hip_l, ankle_r, knee_r, hip_r)
where (x, y) is the HAT centre of mass.

Derivation outline
    * body CoM positions p_b(q) and absolute body angles phi_b(q) (linear in q)
    * CoM Jacobians  Jv_b = dp_b/dq,  angular Jacobians  Jw_b = dphi_b/dq
    * J = sum_b m_b Jv_b^T Jv_b + I_b Jw_b^T Jw_b         (= d^2 T / dqdot^2)
    * T = 1/2 qdot^T J qdot,  momentum  P = J qdot        (= dT/dqdot)
    * B = (dP/dq) qdot - dT/dq   (Lagrange: d/dt dT/dqdot - dT/dq - J qdd)
    * K = dV/dq with V = sum_b m_b g y_b
    * contact points p_c(q), Jacobians Jc = dp_c/dq, velocities Jc qdot,
      G = -sum_c Jc^T F_c with the smoothed Hunt-Crossley-like contact law
      (evaluated numerically in numpy, it is a pointwise formula).
"""

from __future__ import annotations

import functools

import numpy as np
import sympy as sp

PARAMETER_DEFAULTS = {
    "gravity": 9.8,
    "mass_hat": 40.548,
    "mass_thigh": 6.882,
    "mass_shank": 3.162,
    "mass_foot": 0.682,
    "length_hat": 0.536,
    "length_thigh": 0.420,
    "length_shank": 0.379,
    "length_foot": 0.122,
    "com_hat": 0.332,
    "com_thigh": 0.200,
    "com_shank": 0.154,
    "com_foot": 0.050,
    "inertia_hat": 1.09933,
    "inertia_thigh": 0.09485,
    "inertia_shank": 0.03001,
    "inertia_foot": 0.00014,
    "foot_height": 0.06,
    "heel_offset": 0.05,
    "contact_stiffness": 1e9,
    "contact_damping": 5.0,
    "contact_smoothing": 0.01,
    "friction_coefficient": 1.0,
    "friction_velocity": 0.02,
}

# Parameters that enter the symbolic (kinematic / inertial / gravity) part.
SYMBOLIC_PARAMETERS = [
    "gravity",
    "mass_hat", "mass_thigh", "mass_shank", "mass_foot",
    "length_thigh", "length_shank", "length_foot",
    "com_hat", "com_thigh", "com_shank", "com_foot",
    "inertia_hat", "inertia_thigh", "inertia_shank", "inertia_foot",
    "foot_height", "heel_offset",
]

COORDINATES = ["theta", "x", "y",
               "ankle_l", "knee_l", "hip_l",
               "ankle_r", "knee_r", "hip_r"]
CONTACT_NAMES = ["heel_l", "toe_l", "heel_r", "toe_r"]
NQ = 9


def _derive():
    """Symbolic derivation. Returns dict of sympy objects."""
    q = sp.Matrix(sp.symbols("q0:9", real=True))
    qd = sp.Matrix(sp.symbols("qd0:9", real=True))
    P = {name: sp.Symbol(name, real=True) for name in SYMBOLIC_PARAMETERS}

    theta, x, y = q[0], q[1], q[2]
    e_hat = sp.Matrix([sp.sin(theta), sp.cos(theta)])
    com = sp.Matrix([x, y])
    hip = com - P["com_hat"] * e_hat

    # bodies: list of (mass, inertia, com position (2x1), absolute angle)
    bodies = [(P["mass_hat"], P["inertia_hat"], com, theta)]
    contacts = []
    h = P["foot_height"]
    tf = sp.sqrt(P["length_foot"] ** 2 - h ** 2)
    for side in (0, 1):
        ankle_a, knee_a, hip_a = q[3 + 3 * side], q[4 + 3 * side], q[5 + 3 * side]
        phi_t = hip_a - theta
        u_t = sp.Matrix([sp.sin(phi_t), -sp.cos(phi_t)])
        thigh_com = hip + P["com_thigh"] * u_t
        knee = hip + P["length_thigh"] * u_t

        phi_s = phi_t - knee_a
        u_s = sp.Matrix([sp.sin(phi_s), -sp.cos(phi_s)])
        shank_com = knee + P["com_shank"] * u_s
        ankle = knee + P["length_shank"] * u_s

        phi_f = phi_s + ankle_a
        e = sp.Matrix([sp.cos(phi_f), sp.sin(phi_f)])
        n = sp.Matrix([-sp.sin(phi_f), sp.cos(phi_f)])
        toe = ankle + tf * e - h * n
        heel = ankle - P["heel_offset"] * e - h * n
        foot_com = ankle + (P["com_foot"] / P["length_foot"]) * (toe - ankle)

        bodies.append((P["mass_thigh"], P["inertia_thigh"], thigh_com, phi_t))
        bodies.append((P["mass_shank"], P["inertia_shank"], shank_com, phi_s))
        bodies.append((P["mass_foot"], P["inertia_foot"], foot_com, phi_f))
        contacts.extend([heel, toe])

    # Inertia matrix from CoM Jacobians (equals Hessian of T w.r.t. qdot).
    J = sp.zeros(NQ, NQ)
    V = sp.Integer(0)
    for m, inertia, p, phi in bodies:
        Jv = p.jacobian(q)
        Jw = sp.Matrix([[sp.diff(phi, qi) for qi in q]])
        J += m * (Jv.T * Jv) + inertia * (Jw.T * Jw)
        V += m * P["gravity"] * p[1]

    # Lagrange's equations: d/dt(dT/dqd) - dT/dq = J qdd + B.
    momentum = J * qd                        # dT/dqdot
    T = (qd.T * momentum)[0, 0] / 2
    dmom_dq = momentum.jacobian(q)           # d(J qd)/dq
    B = dmom_dq * qd - sp.Matrix([sp.diff(T, qi) for qi in q])
    K = sp.Matrix([sp.diff(V, qi) for qi in q])

    contact_pos = sp.Matrix([[c[0], c[1]] for c in contacts])     # 4x2
    contact_jac = [c.jacobian(q) for c in contacts]               # 4 x (2x9)
    contact_jac_stack = sp.Matrix.vstack(*contact_jac)            # 8x9
    body_pos = sp.Matrix([[b[2][0], b[2][1]] for b in bodies])    # 7x2

    return dict(q=q, qd=qd, P=P, J=J, B=B, K=K, T=T, V=V,
                contact_pos=contact_pos, contact_jac=contact_jac_stack,
                body_pos=body_pos)


@functools.lru_cache(maxsize=None)
def _lambdified():
    d = _derive()
    q, qd = list(d["q"]), list(d["qd"])
    par = [d["P"][n] for n in SYMBOLIC_PARAMETERS]

    def lam(args, expr):
        return sp.lambdify(args, expr, modules="numpy", cse=True)

    return dict(
        J=lam([q, par], d["J"]),
        B=lam([q, qd, par], d["B"]),
        K=lam([q, par], d["K"]),
        T=lam([q, qd, par], d["T"]),
        V=lam([q, par], d["V"]),
        contact_pos=lam([q, par], d["contact_pos"]),
        contact_jac=lam([q, par], d["contact_jac"]),
        body_pos=lam([q, par], d["body_pos"]),
    )


def contact_law(pos, vel, p):
    """Contact force (Fx, Fy) for each row of pos/vel (n x 2 arrays)."""
    pos = np.asarray(pos, float)
    vel = np.asarray(vel, float)
    F = np.zeros_like(pos)
    for i in range(pos.shape[0]):
        yc = pos[i, 1]
        if yc >= 0.0:
            continue
        depth = -yc
        z = 1.0 - p["contact_damping"] * vel[i, 1]
        fy = (p["contact_stiffness"] * depth ** 3 * 0.5
              * (z + np.sqrt(z * z + p["contact_smoothing"] ** 2)))
        r = vel[i, 0] / p["friction_velocity"]
        fx = -p["friction_coefficient"] * fy * r / np.sqrt(1.0 + r * r)
        F[i] = (fx, fy)
    return F


class Reference:
    """Numeric evaluation of the SymPy-derived model for one parameter set."""

    def __init__(self, params=None, **overrides):
        p = dict(PARAMETER_DEFAULTS)
        if params:
            p.update(params)
        p.update(overrides)
        unknown = set(p) - set(PARAMETER_DEFAULTS)
        if unknown:
            raise KeyError(f"unknown parameters: {sorted(unknown)}")
        self.params = p
        self._par = [float(p[n]) for n in SYMBOLIC_PARAMETERS]
        self._f = _lambdified()

    @staticmethod
    def _v(a):
        a = np.asarray(a, dtype=float).reshape(-1)
        assert a.shape == (NQ,)
        return list(a)

    def mass_matrix(self, q):
        return np.asarray(self._f["J"](self._v(q), self._par), float)

    def coriolis(self, q, qd):
        return np.asarray(self._f["B"](self._v(q), self._v(qd), self._par), float).reshape(NQ)

    def gravity(self, q):
        return np.asarray(self._f["K"](self._v(q), self._par), float).reshape(NQ)

    def kinetic_energy(self, q, qd):
        return float(self._f["T"](self._v(q), self._v(qd), self._par))

    def potential_energy(self, q):
        return float(self._f["V"](self._v(q), self._par))

    def energy(self, q, qd):
        return self.kinetic_energy(q, qd) + self.potential_energy(q)

    def body_com_positions(self, q):
        """7x2: hat, thigh_l, shank_l, foot_l, thigh_r, shank_r, foot_r."""
        return np.asarray(self._f["body_pos"](self._v(q), self._par), float)

    def contact_jacobians(self, q):
        """(4, 2, 9): d p_c / dq for heel_l, toe_l, heel_r, toe_r."""
        Jc = np.asarray(self._f["contact_jac"](self._v(q), self._par), float)
        return Jc.reshape(4, 2, NQ)

    def contact_points(self, q, qd):
        pos = np.asarray(self._f["contact_pos"](self._v(q), self._par), float).reshape(4, 2)
        vel = self.contact_jacobians(q) @ np.asarray(qd, float)
        return pos, vel

    def contact_forces(self, q, qd):
        pos, vel = self.contact_points(q, qd)
        return contact_law(pos, vel, self.params)

    def ground_reaction(self, q, qd):
        F = self.contact_forces(q, qd)
        Jc = self.contact_jacobians(q)
        return -np.einsum("cij,ci->j", Jc, F)

    def forward_dynamics(self, q, qd, U):
        rhs = (np.asarray(U, float) - self.coriolis(q, qd) - self.gravity(q)
               - self.ground_reaction(q, qd))
        return np.linalg.solve(self.mass_matrix(q), rhs)


if __name__ == "__main__":  # quick timing / smoke check
    import time

    t0 = time.perf_counter()
    ref = Reference()
    ref.mass_matrix(np.zeros(NQ))
    print(f"derivation + lambdify: {time.perf_counter() - t0:.2f} s")
