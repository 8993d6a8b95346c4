"""The gait-design command:

    python -m flexgait.design [-o gait.json] [--normative CSV] [--floquet [P ...]]
                              [--set KEY=VALUE ...] [--param KEY=VALUE ...]

designs the gait of flexgait.design.GaitDesign (with overrides), finds its constraint-model
orbit, prints the walking measures (flexgait.measures) and writes the gait file
(docs/designed_gait.md). ``python -m flexgait.design`` runs this module's ``main``.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import fields

import numpy as np

from ..._core import PAPER_D
from ...design import GaitDesign, design_reference

__all__ = ["main"]


HELP = "design a walking gait (its own flags)"
SECTIONS = None


def _split(flag: str, item: str) -> tuple[str, str]:
    key, eq, value = item.partition("=")
    if not eq or not key:
        raise ValueError(f"{flag} {item!r}: expected KEY=VALUE")
    return key, value


def _number(flag: str, key: str, value: str, kind=float):
    try:
        v = kind(value)
    except ValueError:
        what = "an integer" if kind is int else "a number"
        raise ValueError(f"{flag} {key}={value}: {key} must be {what}, got {value!r}") from None
    return v


def _design_overrides(items: list[str]) -> dict:
    types = {f.name: f.type for f in fields(GaitDesign)}
    over = {}
    for item in items:
        key, value = _split("--set", item)
        if key not in types:
            raise ValueError(f"--set {item}: unknown GaitDesign key '{key}'; known: {', '.join(sorted(types))}")
        # annotations are strings under `from __future__ import annotations`
        kind = int if types[key] in ("int", int) else float
        over[key] = _number("--set", key, value, kind)
    return over


def _model_overrides(items: list[str]) -> dict:
    from ...core import parameter_info

    known = {info["name"] for info in parameter_info()}
    params = {}
    for item in items:
        key, value = _split("--param", item)
        if key not in known:
            raise ValueError(f"--param {item}: unknown model parameter '{key}'; known: {', '.join(sorted(known))}")
        params[key] = _number("--param", key, value)
    return params


def _build(flag: str, build, overrides: dict):
    """build(**overrides), or a ValueError that says which override the builder refused: the
    single override that fails on its own, else all of them together."""
    try:
        return build(**overrides)
    except ValueError as err:
        culprits = []
        for key, value in overrides.items():
            try:
                build(**{key: value})
            except ValueError:
                culprits.append((key, value))
        named = culprits or list(overrides.items())
        given = " ".join(f"{flag} {k}={v!r}" for k, v in named)
        raise ValueError(f"{given}{'' if culprits or len(named) < 2 else ' (together)'}: {err}") from None


def main(argv=None) -> int:
    """Designs the gait of GaitDesign (with overrides), finds its constraint-model orbit, prints
    the walking measures and writes the gait file. A bad --set or --param exits with 2 and a
    one-line error naming the key and the value."""
    from ...core import make_model
    from ...gait import OrbitOptions, constraint_orbit
    from ...gait.measures import measure_walking

    ap = argparse.ArgumentParser(prog="python -m flexgait.design", description=main.__doc__)
    ap.add_argument("-o", "--output", help="gait file to write (JSON)")
    ap.add_argument("--normative", help="normative curves (CSV) to report the RMS deviation from")
    ap.add_argument("--floquet", type=float, nargs="*", metavar="P",
                    help="also the full model's Floquet multipliers at these P gains (D = 10; default 1500 700)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a GaitDesign field")
    ap.add_argument("--param", action="append", default=[], metavar="KEY=VALUE",
                    help="override a model parameter (docs/model.md), e.g. contact_damping=10")
    a = ap.parse_args(argv)
    try:
        over = _design_overrides(a.set)
        defaults = GaitDesign().to_dict()
        design = _build("--set", lambda **o: GaitDesign.from_dict({**defaults, **o}), over)
        model = _build("--param", make_model, _model_overrides(a.param))
    except ValueError as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    ref, hat, g = design_reference(model, design, name="flexgait walking (ground-frame design)")
    print(f"design: largest ZMP error {1e3 * g.zmp_error:.4f} mm")
    opt = OrbitOptions()
    opt.transient_cycles = 0
    orbit = constraint_orbit(model, ref, hat_guess=hat, options=opt)
    print(f"constraint-model orbit: {orbit.message}")
    if orbit.converged:
        for line in measure_walking(model, ref, orbit, a.normative).lines():
            print("  " + line)
    if orbit.converged and a.floquet is not None:
        from ...floquet import floquet
        from ...gait import reference_cycle

        cycle = reference_cycle(model, ref, orbit)
        for P in a.floquet or (1500.0, 700.0):
            f = floquet(model, cycle, P, PAPER_D)
            top = ", ".join(f"{z.real:.4g}{z.imag:+.3g}i" if abs(z.imag) > 1e-9 else f"{z.real:.4g}"
                            for z in f.multipliers[:4])
            print(f"  full model, P = {P:g}, D = 10: max |multiplier| {f.max_multiplier:.4g} "
                  f"({'stable' if f.stable else 'unstable'}); largest: {top}")
    if a.output:
        if not orbit.converged:
            print("error: no orbit, no gait file written", file=sys.stderr)
            return 1
        ref.hat_start = np.asarray(orbit.x0)[[0, 1, 2, 9, 10, 11]]
        ref.save(a.output)
        print(f"wrote {a.output}")
    return 0 if orbit.converged else 1


