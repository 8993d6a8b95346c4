"""The main job for now: build the default model and show it standing still.

Run ``python -m flexgait.demo [--parameters FILE]``. Prints the total mass, the inertia matrix
J(q) of the standing posture and the ground reaction forces when it stands still: standing_state
is an equilibrium (the HAT tilt and height solved so that the ground carries the weight under the
centre of mass), held at rest by standing_control's PD law with gravity feed-forward.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

import flexgait as fg


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m flexgait.demo", description=__doc__.splitlines()[0])
    ap.add_argument("--parameters", help="JSON or TOML file of parameter overrides")
    args = ap.parse_args(argv)
    try:
        model = fg.make_model(args.parameters)
    except (ValueError, FileNotFoundError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    p = model.parameters
    print(f"flexgait {fg.__version__} (SUNDIALS {fg.sundials_version()})")
    print(f"model: seven links, total mass {model.total_mass:.3f} kg, body weight {model.body_weight:.2f} N")
    print(f"foot: heel {p.heel_offset * 100:.1f} cm behind and sole {p.foot_height * 100:.1f} cm below the ankle,"
          f" toe {model.toe_forward * 100:.2f} cm ahead (ankle-toe {p.length_foot * 100:.1f} cm)")
    print(f"contact: F = k d^3 (1 - c v), k = {p.contact_stiffness:.3g} N/m^3, c = {p.contact_damping:g} s/m;"
          f" friction mu = {p.friction_coefficient:g}, v0 = {p.friction_velocity:g} m/s")

    x = fg.standing_state(model)
    q, w = x[:9], x[9:]
    pos, _ = fg.contact_points(model, q, w)
    law = fg.standing_control(model, x)
    print(f"\nstanding (all joint angles 0, HAT tilt {q[0] * 1000:.2f} mrad to balance): HAT CoM at y = {q[2]:.5f} m,"
          f" whole-body CoM at y = {fg.center_of_mass(model, q)[1]:.5f} m")

    J = fg.mass_matrix(model, q)
    print("\nmass matrix J(q) of the standing posture (kg, kg m, kg m^2):")
    short = ["theta", "x", "y", "ank_l", "kne_l", "hip_l", "ank_r", "kne_r", "hip_r"]
    print(" " * 7 + "".join(f"{s:>10}" for s in short))
    for name, row in zip(short, J):
        print(f"{name:>7}" + "".join(f"{v + 0.0:10.5f}" for v in row))

    F = fg.contact_forces(model, q, w)
    print("\nground reaction force standing still:")
    print(f"{'point':>11}{'Fx (N)':>10}{'Fy (N)':>10}{'depth (mm)':>12}")
    for name, f, pt in zip(fg.CONTACT_POINTS, F, pos):
        print(f"{name:>11}{f[0] + 0.0:10.3f}{f[1]:10.3f}{-pt[1] * 1000:12.3f}")
    total = F[:, 1].sum()
    print(f"{'total':>11}{F[:, 0].sum() + 0.0:10.3f}{total:10.3f}   = {100 * total / model.body_weight:.6f} % of body weight")
    print(f"held by standing_control (P = 1500, D = 10, gravity feed-forward): max |f(x)| = "
          f"{np.abs(fg.rhs(model, law, x)).max():.1e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
