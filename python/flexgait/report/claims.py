"""The paper's seven claims (docs/claims.md): their titles, the paper's numbers, and the rule
that decides from the result files whether each holds on a flexgait gait ("yes", "partly",
"no"), with what we measure and why it differs."""

from __future__ import annotations

import json

import numpy as np

from typing import TYPE_CHECKING

from .. import results
from .claims_page import claim_titles

if TYPE_CHECKING:
    from ..experiments.study import GainStudy, WindowStudy

__all__ = ["CLAIM_TITLES", "claim_rows", "intermittent_claims", "simulation_outcome", "bifurcation_text"]

# The claims' titles are the headings of the claims page (claims.md beside this module).
CLAIM_TITLES = claim_titles()


def _mult(ds, label):
    i = list(ds["gain_set"].values).index(label)
    m = ds["multiplier_real"].values[i] + 1j * ds["multiplier_imag"].values[i]
    unit = int(ds["unit_index"].values[i])
    others = np.delete(m, unit)
    return others[np.argsort(-np.abs(others))], float(ds["max_multiplier"].values[i])


def simulation_outcome(ds) -> str:
    T = float(ds.attrs["period"])
    if ds.attrs["status"] == "fall":
        return f"falls at {float(ds.attrs['t_final']) / T:.2f} T"
    return f"walks {int(ds.attrs['cycles'])} cycles (dist {float(ds.attrs['dist']):.1e})"


def _through(event) -> str:
    return "-1" if event.kind == "flip" else "+1"


def claim_rows(res: dict) -> list[dict]:
    """Claims 1-7: {item, claim, paper, ours, holds, why} from the loaded result datasets
    ``res`` (name -> Dataset, as written by flexgait reproduce); "not yet built" where missing."""
    rows = {}
    fq, loc = res.get("floquet"), res.get("root_locus")
    stable_band, loss = None, None
    if loc is not None:
        lr = results.root_locus_from(loc)
        stable_band = lr.stable_band()
        loss = lr.first_loss()
    if fq is not None and "sim_P1500" in res and "sim_P700" in res:
        m15, x15 = _mult(fq, "P1500")
        m7, x7 = _mult(fq, "P700")
        s15, s7 = res["sim_P1500"], res["sim_P700"]
        falls7 = s7.attrs["status"] == "fall"
        ours = (f"P = 1500: max |mu| {x15:.3f}, {simulation_outcome(s15)}; P = 700: max |mu| {x7:.3f}, {simulation_outcome(s7)}")
        why = "as the paper"
        if "sim_analogue" in res:
            a = res["sim_analogue"]
            Pa = json.loads(a.attrs["P"])[0]
            ours += f"; the analogue P = {Pa:g}: {simulation_outcome(a)}"
        band = (f" (stable on the diagonal for P in [{stable_band[0]:g}, {stable_band[1]:g}])"
                if stable_band else "")
        if not falls7 and x7 < 1:
            why = (f"our default gait is stable at 700{band}; the paper's role of 700 is played by the analogue "
                   "(docs/intermittent.md)")
        elif not falls7:
            why = (f"x_r is unstable at 700 as the paper's{band}, but PD from the paper's start does not fall: it "
                   "settles on another cycle near x_r (docs/floquet.md, 'Below the edge'); the paper's role of 700 "
                   "is played by the analogue (docs/intermittent.md)")
        holds = "yes" if (x15 < 1 and s15.attrs["status"] != "fall" and falls7) else \
            "partly" if (x15 < 1 and s15.attrs["status"] != "fall") else "no"
        rows[1] = dict(paper="1500 stable; 700 falls within a few steps", ours=ours, holds=holds, why=why)
    if loc is not None:
        lr = results.root_locus_from(loc)
        unit = lr.multipliers[:, lr.unit_column]
        unit_err = float(np.abs(unit - 1.0).max())
        below = [e for e in lr.events if e.p > 0]
        coll = [e for e in below if e.kind == "collision"]
        ev = "; ".join(f"P = {e.gains[0]:.0f}: {e.kind} ({e.detail()})" for e in below[:4])
        ours = (f"unit multiplier within {unit_err:.1e} of 1; " +
                (f"stability lost at P = {loss.gains[0]:.0f} by a {loss.kind} crossing" if loss else
                 "stability not lost on the path") + (f"; events: {ev}" if ev else ""))
        if loss is not None and res.get("continuation") is not None:
            ours += "; " + bifurcation_text(results.continuation_from(res["continuation"]))
        ns = loss is not None and loss.kind == "neimark_sacker"
        holds = "yes" if ns and coll and unit_err < 1e-3 else "partly" if unit_err < 1e-3 and loss else "no"
        why = "as the paper" if holds == "yes" else (
            (f"our cycle loses stability by one real multiplier through {_through(loss)} ({loss.kind}), not a "
             "complex pair; the contact law and gait differ from the paper's" if loss and not ns else "") or
            "no collision of a complex pair on the path")
        rows[2] = dict(paper="unit multiplier; NS at ~890; collision ~645; real unstable below", ours=ours,
                       holds=holds, why=why)
    sm = res.get("stability_map")
    if sm is not None:
        smap = results.stability_map_from(sm)
        st = smap.stable
        G = np.array(np.meshgrid(smap.Pa, smap.Pk, smap.Ph, indexing="ij"))
        if st.any():
            pa, pk, ph, mmin = smap.most_stable()
            min_ph, min_pk = float(G[2][st].min()), float(G[1][st].min())
            low_ph = bool((st & (G[2] <= 200)).any())
            corner = (pa, pk, ph) == (smap.Pa.max(), smap.Pk.max(), smap.Ph.max())
            ours = (f"{100 * st.mean():.0f} % of {st.size} cells stable; lowest stable Ph {min_ph:g}, lowest stable "
                    f"Pk {min_pk:g}; stable cells with Ph <= 200: {'yes' if low_ph else 'none'}; most stable at "
                    f"({pa:g}, {pk:g}, {ph:g}) with max |mu| {mmin:.3f}")
            checks = {"needs Ph > 750": min_ph > 750, "most stable not at the corner": not corner,
                      "second region near Ph = 100": low_ph}
            n_ok = sum(checks.values())
            holds = "yes" if n_ok == len(checks) else "partly" if n_ok else "no"
            why = "; ".join(f"{k}: {'yes' if v else 'no'}" for k, v in checks.items()) + \
                f" (grid {len(smap.Pa)}^3: a coarse grid can miss the thin second region)"
        else:
            ours, holds, why = "no stable cell on the grid", "no", "the grid holds no stable gain set"
        rows[3] = dict(paper="Ph > 750, Pk > 450; second region at Ph ~ 100; most stable ~(300, 1400, 1300)",
                       ours=ours, holds=holds, why=why)
    if fq is not None:
        m7, x7 = _mult(fq, "P700")
        top = ", ".join(f"{z.real:.3f}{z.imag:+.3f}i" if abs(z.imag) > 1e-9 else f"{z.real:.3f}" for z in m7[:3])
        pair_out = abs(m7[0].imag) > 1e-9 and abs(m7[0]) > 1
        ours = f"P = 700: dominant {top}"
        ev = res.get("eigenvectors")
        if ev is not None:
            v = ev["vector"].values[:, 0, :]
            jumps = np.linalg.norm(np.diff(v, axis=0), axis=1)
            big = ev["phi0"].values[1:][jumps > 4 * np.median(jumps)] if len(jumps) else []
            ours += (f"; mode-1 vector jumps (> 4x the median step) at phi0 = " +
                     (", ".join(f"{p:.3f}" for p in big) if len(big) else "none"))
        holds = "yes" if pair_out else "no"
        why = "as the paper" if pair_out else (
            f"our cycle is stable at 700 (max |mu| {x7:.3f}); where it is unstable (below the loss of stability) a "
            "single real multiplier leaves, not a pair" if x7 < 1 else
            f"the dominant multiplier at 700 is real ({m7[0].real:.3f}), not a complex pair" +
            (f": the cycle lost stability at P = {loss['gains'][0]:.0f} by one real multiplier through "
             f"{_through(loss)} ({loss['kind']})" if loss else ""))
        rows[4] = dict(paper="complex pair |lambda| > 1 and a real lambda_3 < 1", ours=ours, holds=holds, why=why)
    tr, wm, gm = res.get("traces"), res.get("window_map"), res.get("gain_map")
    if tr is not None or wm is not None or gm is not None:
        traces = {k: v for k, v in results.traces_from(tr).items() if k != "PD"} if tr is not None else {}
        headline = "SMC-phase" if "SMC-phase" in traces or tr is None else next(
            (k for k in traces if k.startswith("SMC")), "SMC-phase")
        ws = results.window_study_from(wm) if wm is not None else None
        gs = results.gain_study_from(gm) if gm is not None else None
        if ws is not None and headline not in ws.map.ratio:
            ws = None
        for c in intermittent_claims(traces, ws, gs, headline=headline):
            rows[c["item"]] = dict(paper=c["paper"], ours=c["ours"], holds=c["holds"], why=c["why"])
    out = []
    for item in range(1, 8):
        r = rows.get(item, dict(paper="", ours="not yet built", holds="not yet built", why="its experiment has not run"))
        out.append(dict(item=item, claim=CLAIM_TITLES[item], **r))
    return out


def _pct(fraction: float) -> str:
    return f"{100 * fraction:.1f} % T" if np.isfinite(fraction) else "none on the grid"


def intermittent_claims(traces: dict, ws: WindowStudy | None, gs: GainStudy | None, headline: str = "SMC-phase") -> list[dict]:
    """Claims 5-7 from computed results: each a dict (item, claim, paper, ours, holds,
    why). ``traces``: name -> Trace at the paper's settings; ``headline``: the SMC basis the
    verdicts use (both are in ``ours``)."""
    rows = []
    smc = {k: v for k, v in traces.items() if k.startswith("SMC")}
    lcc = traces.get("LCC")
    if lcc is not None and smc:
        ours = "; ".join(f"{k}: {v.outcome()}" for k, v in traces.items())
        h = traces[headline]
        holds_smc, holds_lcc = not h.fell, lcc.fell
        why = []
        if not holds_lcc and lcc.ends_near:
            why.append(f"LCC walks too ({lcc.outcome()}): where the unstable mode lies in the joint states "
                       "during the window, pulling the joints to x_r removes it (docs/intermittent.md)")
        elif not holds_lcc:
            why.append(f"LCC does not fall but does not stabilize x_r either ({lcc.outcome()}: on another cycle, "
                       "as continuous PD below the edge)")
        if "SMC-onset" in smc and smc["SMC-onset"].fell:
            why.append("the paper's onset basis fails: the unstable eigenvector turns across the window "
                       "(heel-contact/toe-off jumps), so the frozen projector pushes along the wrong direction")
        rows.append(dict(item=5, claim=CLAIM_TITLES[5], paper="SMC walks, LCC falls", ours=ours,
                         holds=("yes" if holds_smc and holds_lcc else "partly" if holds_smc else "no"),
                         why="; ".join(why) or "as the paper"))
    if ws is not None:
        parts, walk, back = [], {}, {}
        for name in ws.map.ratio:
            walk[name], back[name] = ws.min_w_fraction(name), ws.min_w_fraction_near(name)
            i, n = ws.onsets_in_double_support(name)
            parts.append(f"{name}: min w {_pct(walk[name])} walking ({_pct(back[name])} ending "
                         f"near x_r), {i}/{n} walking cells with phi_on in DS")
        ours = "; ".join(parts) + f"; double support {100 * ws.ds_share:.1f} % T per step"

        def shorter(d):
            a, b = d.get(headline, np.nan), d.get("LCC", np.nan)
            return bool(np.isfinite(a) and (not np.isfinite(b) or a < b))

        in_ds = all(ws.onsets_in_double_support(n)[0] == ws.onsets_in_double_support(n)[1]
                    for n in (headline, "LCC") if n in ws.map.ratio)
        why = [f"shorter SMC window: by N_fall {'yes' if shorter(walk) else 'no'}, by ending near x_r "
               f"{'yes' if shorter(back) else 'no'}"]
        if not in_ds:
            why.append("onsets outside double support walk too (many of them on another cycle, not x_r)")
        ok = shorter(back) and in_ds
        rows.append(dict(item=6, claim=CLAIM_TITLES[6], paper="SMC 3.5 %, LCC 7 %, DS 10 %", ours=ours,
                         holds="yes" if ok else "partly" if shorter(back) or shorter(walk) or in_ds else "no",
                         why="; ".join(why)))
    if gs is not None:
        pd_walks = gs.stabilized("PD") if "PD" in gs.results else np.zeros(len(gs.gains), bool)
        parts, n_st, n_back, reach = [], {}, {}, {}
        for name in gs.results:
            st = gs.stabilized(name)
            n_st[name], n_back[name] = int(st.sum()), int((gs.ends_near(name) & ~pd_walks).sum())
            reach[name] = float(gs.reach[st].max()) if st.any() else float("nan")
            a, b, c = gs.dist_classes(name)
            parts.append(f"{name}: walks {n_st[name]}/{len(gs.gains)}, ends near x_r where PD falls "
                         f"{n_back[name]}, farthest {reach[name]:.0f} N m/rad from the stable region, dist classes "
                         f"{a}/{b}/{c}")
        ours = "; ".join(parts)
        wider_walk = n_st.get(headline, 0) > n_st.get("LCC", 0)
        wider_back = n_back.get(headline, 0) > n_back.get("LCC", 0)
        why = [f"wider by the paper's criterion (no fall): {'yes' if wider_walk else 'no'}; by ending near x_r "
               f"where PD alone falls: {'yes' if wider_back else 'no'}"]
        if "PD" in gs.results:
            why.append(f"continuous PD alone walks in {int(pd_walks.sum())} of these unstable cells (it settles "
                       "on another cycle), so 'no fall' overstates what a controller adds there")
        rows.append(dict(item=7, claim=CLAIM_TITLES[7], paper="SMC >> LCC",
                         ours=ours, holds="yes" if wider_walk and wider_back else "partly" if wider_back or
                         wider_walk else "no", why="; ".join(why)))
    return rows


def bifurcation_text(cont) -> str:
    """What the bifurcation diagram (a Continuation across the first loss) says of it: the
    loss's kind and criticality on x_r's branch and the folds of the branch it sends out."""
    first = cont.first_loss()
    if first is None:
        return "bifurcation diagram: no crossing on x_r's branch in its range"
    text = f"bifurcation diagram: the {first.kind.replace('_', '-')} at P = {first.gains[0]:.1f} is " + (
        first.criticality or ("of undecided criticality (its torus is not followed)" if first.kind == "neimark_sacker"
                              else "of undecided criticality (no branch was switched to)"))
    if first.child is not None:
        child = cont.branches[first.child]
        folds = [e for e in child.events if e.kind == "fold"]
        text += (f"; its period-{child.period}T branch " +
                 (f"folds at P = {folds[0].gains[0]:.1f}" if folds else "has no fold in the range"))
    return text
