"""flexgait.experiments.structure and ``flexgait structure-map``: x_r's first loss of stability
on the diagonal against the contact and foot parameters the paper does not publish, and the
paper's structure as criteria (docs/floquet.md, "The paper's structure")."""

import json
import math

import numpy as np
import pytest

from flexgait import cli, gait, results
from flexgait.experiments import structure as st
from flexgait.floquet import floquet

pytestmark = pytest.mark.xdist_group("structure")


@pytest.fixture(scope="module")
def default_point():
    return st.structure_point("normative", criticality=True)


def test_the_default_gaits_point_is_its_root_locus_and_its_runs(model, default_point):
    """The shipped configuration: lost by the flip at 1010 (docs/floquet.md), x_r stable just
    above the loss and unstable just below by the CVODES monodromy (not the locus's fast path);
    at 700 the dominant multiplier real, -1.40; PD walks (it settles on the period-2T cycle);
    every realism target met; the flip subcritical: not the paper's structure, for the reasons
    the report gives."""
    p = default_point
    assert p.error is None and p.loss_kind == "flip" and p.loss_p == pytest.approx(1010.2, abs=0.5)
    assert p.criticality == "subcritical"  # the continuation's (test_continuation.py)
    cycle = gait.reference_cycle(model, gait.default_gait())
    assert floquet(model, cycle, p.loss_p + 3.0).max_multiplier < 1.0 < floquet(model, cycle, p.loss_p - 3.0).max_multiplier
    assert p.max_stable == pytest.approx(0.720, abs=2e-3)
    assert p.dominant.real == pytest.approx(-1.402, abs=2e-3) and abs(p.dominant.imag) < 1e-9
    assert math.isnan(p.fall_below) and math.isnan(p.fall_unstable)
    assert p.realism_met == len(p.realism) == 12
    met = dict(p.checks())
    assert [k for k, v in met.items() if not v] == ["by a complex pair", "dominant pair at 700 complex, outside",
                                                     "PD falls at 700 within 10 steps"]
    assert not p.paper_structure
    assert p.line().startswith("normative (shipped parameters): lost at 1010.")


def test_a_contact_parameter_changes_the_kind():
    """Softer ground (k = 3e8 N/m^3): x_r of the same gait is unstable at 1500 and its
    multipliers at 700 a complex pair outside the circle — the map's point is the model's."""
    p = st.structure_point("normative", {"contact_stiffness": 3e8})
    soft = _soft_model()
    cycle = gait.reference_cycle(soft, gait.default_gait())
    assert p.max_stable == pytest.approx(floquet(soft, cycle, 1500.0).max_multiplier, abs=0.05)
    assert p.max_stable > 1.0 and math.isnan(p.loss_p) and p.loss_kind is None
    assert abs(p.dominant) > 1.0 and p.dominant.imag > 0.1
    assert "unstable at 1500" in p.line()


def _soft_model():
    from flexgait import make_model

    return make_model(contact_stiffness=3e8)


def test_fall_cycle_is_the_fall_of_the_papers_start(model):
    """PD from the paper's start falls on the default gait at P = 150 (below the fold at 186,
    docs/floquet.md) within five cycles; at 1500 it walks them (NaN)."""
    cycle = gait.reference_cycle(model, gait.default_gait())
    c = st.fall_cycle(model, cycle, 150.0, 10.0)
    assert 0.0 < c <= st.PAPER_FALL_STEPS / 2
    assert math.isnan(st.fall_cycle(model, cycle, 1500.0, 10.0))


def test_records_and_files_round_trip(default_point, tmp_path):
    r = st.point_record(default_point)
    back = st.point_from_record(json.loads(json.dumps(r)))
    assert st.point_record(back) == r and back.paper_structure == default_point.paper_structure
    smap = st.StructureMap(("normative",), (("contact_damping", (5.0,)),),
                           (st.StructurePoint("normative", {"contact_damping": 5.0}, **{
                               k: getattr(default_point, k) for k in ("max_stable", "loss_p", "loss_kind",
                                                                      "loss_multiplier", "dominant", "fall_below",
                                                                      "fall_unstable", "realism")}),))
    path = results.save(results.structure_dataset(smap), tmp_path / "s.nc")
    ds = results.load(path)
    assert ds["loss_p"].values[0] == default_point.loss_p and ds["contact_damping"].attrs["units"] == "s/m"
    again = results.structure_from(ds)
    assert again == smap
    assert any("0 of 1 configurations have the paper's structure" in line for line in again.lines())
    ds.attrs["points"] = json.dumps([{"gait": "normative"}])
    with pytest.raises(ValueError, match="its configurations cannot be read"):
        results.structure_from(ds)


def test_configurations_and_bad_input_are_named():
    configs = st.structure_configurations(["a", "b"], [("contact_damping", [1.0, 2.0]), ("heel_offset", [0.04])])
    assert configs == [("a", {"contact_damping": 1.0, "heel_offset": 0.04}), ("a", {"contact_damping": 2.0, "heel_offset": 0.04}),
                       ("b", {"contact_damping": 1.0, "heel_offset": 0.04}), ("b", {"contact_damping": 2.0, "heel_offset": 0.04})]
    for gaits, axes, match in (([], [], "at least one gait"), ("normative", [], "gaits must be a list"),
                               (["normative"], [("mass_hat", [40.0])], "'mass_hat' is not one of"),
                               (["normative"], [("contact_damping", [])], "empty"),
                               (["normative"], [("contact_damping", [np.nan])], "values of contact_damping"),
                               (["normative"], [("contact_damping", [1.0]), ("contact_damping", [2.0])], "two axes"),
                               (["normative"], [("contact_damping",)], "axes must be")):
        with pytest.raises((ValueError, TypeError), match=match):
            st.structure_configurations(gaits, axes)
    for kwargs, match in (({"parameters": {"length_hat": 1.0}}, "'length_hat' is not one of"),
                          ({"parameters": {"contact_damping": math.inf}}, "contact_damping"),
                          ({"parameters": {"contact_stiffness": -1.0}}, "contact_stiffness"),
                          ({"parameters": "contact_damping=5"}, "parameters must be a dict"),
                          ({"D": -1.0}, "D"), ({"criticality": 1}, "criticality"),
                          ({"gait": "no-such-gait.json"}, "no-such-gait.json")):
        with pytest.raises((ValueError, TypeError, FileNotFoundError), match=match):
            st.structure_point(**kwargs)


def test_the_command_maps_resumes_and_draws(tmp_path, capsys):
    out = tmp_path / "s"
    args = ["structure-map", "--set", 'structure.gaits=["designed"]', "--set", "structure.x=contact_damping",
            "--set", "structure.x_values=[5.0]", "--set", 'structure.y=""', "--set", "structure.y_values=[]",
            "--set", "sweep.workers=1", "--out", str(out)]
    assert cli.main(args) == 0
    text = capsys.readouterr().out
    assert "designed (contact_damping = 5): lost at 335.7 by transcritical" in text  # docs/floquet.md
    assert "0 of 1 configurations have the paper's structure" in text
    smap = results.structure_from(results.load(out / "structure.nc"))
    assert [p.loss_kind for p in smap.points] == ["transcritical"]
    assert (out / "figures" / "structure_map.png").stat().st_size > 10000
    for setting, key in (("structure.y=contact_damping", "structure.x and structure.y must differ"),
                         ("structure.x=mass_hat", "structure.x"),
                         ("structure.x_values=[-1.0]", "structure.x_values: -1 is refused by the core"),
                         ("structure.gaits=[]", "structure.gaits"),
                         ('structure.y=""', "structure.y_values must be []")):
        assert cli.main(["structure-map", "--set", setting, "--out", str(tmp_path / "x")]) == 2
        assert key in capsys.readouterr().err


def test_a_changed_gait_file_is_never_a_stale_cell(tmp_path, capsys):
    """The cell store's key holds the contents of structure.gaits' files: after a gait file
    changes under the same name, the map's finished cells are computed again, not reused."""
    from flexgait.cli import experiments as ex
    from flexgait.cli import study

    g = tmp_path / "g.json"
    g.write_text(open(gait.DESIGNED_GAIT).read())
    config = study.resolve(None, [f'structure.gaits=["{g}"]', "structure.x_values=[5.0]", 'structure.y=""',
                                  "structure.y_values=[]", "sweep.workers=1"])
    folder = str(tmp_path / "cells")
    _, store = ex.structure_map(config, folder, False)
    store.lock.release()  # kept, as an interrupted run leaves it
    _, store = ex.structure_map(config, folder, False)  # the same inputs: reused, nothing said
    store.lock.release()
    assert "computed for other inputs" not in capsys.readouterr().err
    g.write_text(g.read_text().replace('"name": "', '"name": "changed '))
    _, store = ex.structure_map(config, folder, False)
    store.remove()
    assert "its cells were computed for other inputs" in capsys.readouterr().err
