"""The paper's step-size check (§4: Δt = 1e-5 s, and 10x larger and smaller) on our model.

A 5 mm drop onto the ground under PD (1500 N m/rad, 10 N m s/rad), 1 s, forward Euler at
several steps against CVODE at tight tolerances; prints the largest deviation of positions
and velocities, and the stiffest eigenvalue of df/dx at standing (forward Euler needs
dt < 2/|lambda|). Run: python bench/step_size_check.py
"""

import numpy as np

import flexgait as fg


def main() -> None:
    model = fg.make_model()
    stand = fg.standing_state(model)
    x0 = stand.copy()
    x0[2] += 0.005
    law = fg.PDControl(stand[:9], P=(1500, 1500, 1500), D=10.0)
    lam = np.linalg.eigvals(fg.rhs_jacobian(model, law, stand))
    stiff = lam[np.argmax(np.abs(lam))]
    print(f"stiffest eigenvalue of df/dx standing: {stiff.real:.4g} 1/s -> forward Euler stable for dt < {2 / abs(stiff):.3g} s")
    t_eval = np.linspace(0.0, 1.0, 1001)
    ref = fg.simulate(model, x0, (0.0, 1.0), law, "cvode", rtol=1e-10, atol=1e-12, t_eval=t_eval)
    print(f"{'dt (s)':>8} {'status':>9} {'max |dq| (m, rad)':>18} {'max |domega|':>13} {'max |ankle speed|':>18}")
    print(f"{'cvode':>8} {ref.status:>9} {'-':>18} {'-':>13} {np.abs(ref.x[:, 12]).max():18.3f}")
    for dt in (1e-4, 5e-5, 1e-5, 1e-6):
        r = fg.simulate(model, x0, (0.0, 1.0), law, "euler", dt=dt, t_eval=t_eval)
        n = min(len(r.t), len(ref.t))
        d = np.abs(r.x[:n] - ref.x[:n]).max(axis=0)
        print(f"{dt:8.0e} {r.status:>9} {d[:9].max():18.3e} {d[9:].max():13.3e} {np.abs(r.x[:, 12]).max():18.3f}")


if __name__ == "__main__":
    main()
