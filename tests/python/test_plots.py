"""Figures fit to print (plain numbers, round ticks, no overlap, the locus's events marked) and
the stick-figure animation (frames, on-window lamp, bad input)."""

import os
import shutil
import sys
import types

import numpy as np
import pytest
from PIL import Image

import flexgait as fg
from flexgait import floquet, gait, plots
from flexgait import intermittent as it

plt = plots.style.pyplot()


@pytest.fixture(scope="module")
def cycle(model):
    return gait.reference_cycle(model, gait.designed_gait())


@pytest.fixture(scope="module")
def locus(model, cycle):
    grid = floquet.variational_grid(model, cycle, 0.0, 1000)  # coarse: the figure, not the numbers, is tested
    # P from 3000 down to 200 by 50: where the designed gait regains stability, loses it, and a pair collides
    return floquet.root_locus(model, cycle, p=np.linspace(-1500.0, 1300.0, 57), grid=grid)


def _texts(fig):
    """Every string drawn on the figure: titles, labels, tick labels, legends, annotations."""
    fig.canvas.draw()
    return [t.get_text() for t in fig.findobj(lambda a: hasattr(a, "get_text") and callable(a.get_text))]


def _overlap(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def test_numbers_read_plainly_and_ticks_are_round():
    assert plots.fmt_number(np.float64(3000.0)) == "3000"
    assert plots.fmt_number(428.5714285) == "429"
    assert plots.fmt_number(np.float64(0.25)) == "0.25"
    assert plots.fmt_number(-1.5e-5) == "-1.5e-05"
    assert list(plots.round_ticks(0.0, 1500.0, 4)) == [0, 500, 1000, 1500]
    assert list(plots.round_ticks(0.05, 0.15, 5)) == pytest.approx([0.05, 0.075, 0.1, 0.125, 0.15])
    for lo, hi in ((0.0, 1400.0), (100.0, 1500.0), (0.003, 0.75), (-1500.0, 1500.0), (12.3, 12.31)):
        ticks = plots.round_ticks(lo, hi, 5)
        assert 2 <= len(ticks) <= 5 and ticks.min() >= lo - 1e-12 and ticks.max() <= hi + 1e-12, (lo, hi, ticks)
        step = ticks[1] - ticks[0]
        mantissa = step / 10.0 ** np.floor(np.log10(step))
        assert min(abs(mantissa - m) for m in (1, 2, 2.5, 5)) < 1e-9, (lo, hi, ticks)


def test_root_locus_legend_is_plain_and_events_are_marked(locus):
    fig = plots.root_locus_plot(locus)
    texts = _texts(fig)
    assert not [t for t in texts if "np." in t or "float64" in t]
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "start: P = 3000" in legend and "end: P = 200" in legend
    marks = plots.locus_marks(locus)
    # every event has one mark (a complex pair's two crossings are one event), in the order of p
    assert [m["event"] for m in marks] == locus.events
    # root_locus lists a complex pair's crossing once (its upper member), not once per member
    ns = [(round(e.p, 6), e.direction) for e in locus.events if e.kind == "neimark_sacker"]
    assert ns and len(ns) == len(set(ns)) == len([m for m in marks if m["kind"] == "neimark_sacker"])
    assert {m["kind"] for m in marks} >= {"neimark_sacker", "transcritical", "collision"}
    assert {m["stability"] for m in marks} == {"lost", "regained", None}
    artists = {a.get_gid(): a for a in fig.axes[0].get_lines() if (a.get_gid() or "").startswith("locus-event-")}
    assert len(artists) == len(marks)
    for k, m in enumerate(marks, 1):
        a = artists[f"locus-event-{k}"]
        assert a.get_label() == m["label"] and m["label"] in legend
        assert len(a.get_xdata()) == len(m["points"]) > 0
        e = m["event"]
        assert m["points"][0] == e.multiplier  # where root_locus placed the event, not placed again
        if m["kind"] == "neimark_sacker":  # both multipliers of the pair, on the unit circle
            z = np.sort_complex(m["points"])
            assert len(z) == 2 and abs(z[0] - np.conj(z[1])) < 1e-9 and np.allclose(np.abs(z), 1.0)
            assert e.multiplier.imag > 0 and e.samples[1] == e.samples[0] + 1
        elif m["kind"] == "collision":  # the pair just turned real: both its members
            assert len(m["points"]) == 2 and np.all(m["points"].imag == 0) and m["points"][1] == e.partner
        else:  # a real multiplier through +1
            assert list(m["points"]) == [1.0] and m["kind"] in floquet.UNIT_KINDS
    # stability is lost where the largest multiplier first exceeds 1 after the stable stretch
    mm = locus.max_multiplier()
    i = next(i for i in range(1, len(mm)) if mm[i - 1] < 1.0 <= mm[i])
    P_hi, P_lo = locus.gains[i - 1, 0], locus.gains[i, 0]
    lost = [m for m in marks if m["stability"] == "lost"]
    assert len(lost) == 1 and P_lo <= lost[0]["gains"][0] <= P_hi
    assert lost[0]["direction"] == lost[0]["event"].direction == "out"
    assert lost[0]["label"].endswith("stability lost") and "leaves the unit circle" in lost[0]["label"]
    assert f"P = {plots.fmt_number(lost[0]['gains'][0])}:" in lost[0]["label"]
    plt.close(fig)


def test_marks_and_the_claimed_loss_read_fields_not_words(locus, monkeypatch):
    """Where figure 4 places its marks, which one is the loss of stability, and the loss claim
    2 reports come from the events' fields: with the words of every event changed they are the
    same (a consumer that matched "leaves the unit circle" would lose them)."""
    from flexgait import results
    from flexgait.report import claims

    def row(rows):
        return next(r for r in rows if r["item"] == 2)

    before = plots.locus_marks(locus)
    claim = row(claims.claim_rows({"root_locus": results.root_locus_dataset(locus, fg.PAPER_D)}))
    for name in ("describe", "detail", "mode_text"):
        monkeypatch.setattr(floquet.LocusEvent, name, lambda self: "words changed")
    after = plots.locus_marks(locus)
    assert [(m["p"], m["kind"], m["stability"]) for m in after] == [(m["p"], m["kind"], m["stability"]) for m in before]
    for a, b in zip(after, before):
        np.testing.assert_array_equal(a["points"], b["points"])
    assert [m["stability"] for m in after].count("lost") == 1
    changed = row(claims.claim_rows({"root_locus": results.root_locus_dataset(locus, fg.PAPER_D)}))
    loss = next(e for e in locus.events if e.p > 0 and e.direction == "out")
    assert f"stability lost at P = {loss.gains[0]:.0f} by a {loss.kind} crossing" in claim["ours"]
    assert f"stability lost at P = {loss.gains[0]:.0f} by a {loss.kind} crossing" in changed["ours"]
    assert (changed["holds"], changed["why"]) == (claim["holds"], claim["why"])
    assert "words changed" in changed["ours"]  # the words are the events' own, rendered


def _smap(axis, rng):
    n = len(axis)
    values = rng.uniform(0.4, 1.4, (n, n, n))
    values[:, 0, :] = 2.0  # the first Pk section: no stable cell
    return floquet.StabilityMap(axis, axis, axis, values, fg.PAPER_D, 0.0)


def test_stability_map_sections_round_ticks_plain_titles_no_overlap(rng):
    smap = _smap(np.linspace(0.0, 1500.0, 8), rng)
    fig = plots.stability_map_sections(smap)
    fig.canvas.draw()
    axes = [a for a in fig.axes if a.get_label() != "<colorbar>"]
    assert [a.get_title() for a in axes] == ["Pk = 0", "Pk = 429", "Pk = 1071", "Pk = 1500"]
    for ax in axes:
        assert [t.get_text() for t in ax.get_xticklabels()] == ["0", "500", "1000", "1500"]
    assert [t.get_text() for t in axes[0].get_yticklabels()] == ["0", "500", "1000", "1500"]
    assert "no stable cell" in [t.get_text() for t in axes[0].texts]
    renderer = fig.canvas.get_renderer()
    sup = fig._suptitle.get_window_extent(renderer)
    for ax in axes:
        assert not _overlap(sup, ax.title.get_window_extent(renderer))
    labels = [ax.xaxis.label.get_window_extent(renderer) for ax in axes] + [axes[0].yaxis.label.get_window_extent(renderer)]
    assert all(b.y0 >= 0 and b.x0 >= 0 and b.x1 <= fig.bbox.x1 for b in labels)  # inside the page
    for a, b in zip(axes, axes[1:]):  # neighbouring panels' tick labels stay apart
        assert not _overlap(a.get_tightbbox(renderer), b.get_position().transformed(fig.transFigure))
    plt.close(fig)
    # an awkward grid: the ticks stay inside it and round
    smap = _smap(np.linspace(100.0, 1400.0, 6), rng)
    fig = plots.stability_map_sections(smap, pk_indices=[1, 5])
    fig.canvas.draw()
    ticks = fig.axes[0].get_xticks()
    assert ticks.min() >= 100 and ticks.max() <= 1400 and np.all(np.mod(ticks, 100) == 0)
    with pytest.raises(ValueError, match="pk_indices"):
        plots.stability_map_sections(smap, pk_indices=[6])
    plt.close("all")


def test_other_figures_print_numbers_plainly(rng):
    phases = np.linspace(0.0, 1.0, 5, endpoint=False)
    fig = plots.eigenvector_phase_plot(phases, rng.uniform(-1, 1, (5, 3, 18)))
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    first, second = fig.axes[0], fig.axes[1]
    assert [t.get_text() for t in second.get_yticklabels() if t.get_visible() and t.get_text()] == []
    assert not _overlap(first.get_tightbbox(renderer), second.get_position().transformed(fig.transFigure))
    plt.close(fig)
    t = np.linspace(0.0, 3.0, 301)
    fig = plots.coefficient_trace_plot(t, rng.normal(size=(301, 18)), np.arange(0, 301, 100))
    assert not [s for s in _texts(fig) if "float64" in s]
    plt.close(fig)
    # a trace whose settings hold per-joint gains and NumPy numbers
    n = 50
    tr = types.SimpleNamespace(
        name="LCC", P=np.float64(200.0), period=1.0, t=np.linspace(0, 2, n), err=np.zeros((n, 18)), c=np.zeros((n, 3)),
        multipliers=np.array([2.0, 0.5, 0.1]), strobe=np.array([0, 25]), grf=np.zeros((n, 2)), on=np.zeros(n, bool),
        fell=False, fall_time=float("nan"), double_support=[(0.0, 0.1)], outcome=lambda: "walks 2 cycles",
        settings={"P_plus": (500.0, 400.0, 300.0), "D_plus": np.float64(10.0), "phi_on": np.float64(0.003), "w": 0.1})
    fig = plots.intermittent_trace_figure(tr)
    title = fig._suptitle.get_text()
    assert "P = 200, P+ = (500, 400, 300), D+ = 10, φ_on = 0.003, w = 0.1 s" in title
    plt.close(fig)


def test_figure10_ticks_stay_on_the_grid(rng):
    phi, w = np.linspace(0.0, 0.95, 20), np.linspace(0.0114, 0.17, 20)
    wm = it.WindowMap(phi, w, ratio={"SMC": rng.uniform(0, 1, (20, 20))}, predicted={}, dist={})
    study = types.SimpleNamespace(map=wm, ds_intervals=[(0.0, 0.1)], ends_near=lambda name: np.ones((20, 20), bool),
                                  min_w_fraction=lambda name: 0.044)
    fig = plots.figure10_window_map(study)
    fig.canvas.draw()
    ax = fig.axes[0]
    yt = ax.get_yticks()
    assert yt.min() >= w[0] and yt.max() <= w[-1] and len(yt) >= 2
    labels = [t.get_text() for t in ax.get_yticklabels()]
    assert all(len(s.replace("0.", "")) <= 3 for s in labels), labels  # like 0.05, not 0.0114286
    plt.close(fig)


def test_save_figure_names_files_after_the_paper(tmp_path, rng):
    fig = plots.stability_map_sections(_smap(np.linspace(0.0, 1500.0, 4), rng))
    paths = plots.save_figure(fig, tmp_path, 3, formats=("png", "svg"), dpi=40)
    assert [p.rsplit("/", 1)[1] for p in paths] == ["fig3_stability_map.png", "fig3_stability_map.svg"]
    assert all((tmp_path / p.rsplit("/", 1)[1]).stat().st_size > 1000 for p in paths)
    with pytest.raises(ValueError, match="figure must be one of"):
        plots.save_figure(fig, tmp_path, 7)
    with pytest.raises(ValueError, match="formats"):
        plots.save_figure(fig, tmp_path, 3, formats=("jpg",))
    plt.close(fig)


# --- animation -----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def lcc_run(model, cycle):
    law = it.LCC(model, cycle, 200.0, 10.0, 500.0, 10.0, 0.003, 0.1)
    return law, fg.simulate(model, cycle.state(0.0), (0.0, 1.0), law, "cvode")


def _lamp_colour(frame, box):
    left, top, right, bottom = box
    return np.asarray(frame.convert("RGB"))[top:bottom, left:right].reshape(-1, 3).mean(axis=0)


def test_animate_writes_the_frames_with_the_controller_lamp(model, lcc_run, tmp_path):
    law, r = lcc_run
    path = tmp_path / "walk.gif"
    calls = []
    a = plots.animate(model, r, path, fps=10, law=law, size=(320, 180), progress=lambda i, n: calls.append((i, n)))
    assert calls == [(i, 11) for i in range(1, 12)]
    assert a.n_frames == 11 and np.allclose(a.t, np.linspace(0.0, 1.0, 11)) and a.size == (320, 180)
    np.testing.assert_array_equal(a.on, law.in_window(a.t))
    assert a.on.any() and not a.on.all()  # frames inside a window and outside
    with Image.open(path) as im:
        assert im.n_frames == 11 and im.size == (320, 180)
        left, top, right, bottom = a.indicator_box
        assert 0 <= left < right <= 320 and 0 <= top < bottom <= 180 and (right - left) * (bottom - top) >= 16
        for k in range(im.n_frames):
            im.seek(k)
            r_, g, b = _lamp_colour(im, a.indicator_box)
            if a.on[k]:
                assert g > r_ + 60 and g > b + 60, (k, (r_, g, b))  # green
            else:
                assert min(r_, g, b) > 230, (k, (r_, g, b))  # white
    # frames at half speed, from an IntermittentRun-like holder, no law: no lamp
    b = plots.animate(model, types.SimpleNamespace(result=r), tmp_path / "slow.gif", fps=10, speed=2.0, t_range=(0.2, 1.0),
                      size=(160, 90))
    assert b.n_frames == 5 and np.allclose(b.t, [0.2, 0.4, 0.6, 0.8, 1.0]) and b.on is None and b.indicator_box is None
    with Image.open(tmp_path / "slow.gif") as im:
        assert im.n_frames == 5 and im.size == (160, 90)


def test_animate_camera_follows_the_body(model, lcc_run, tmp_path):
    # the body stays in the middle third of the frame while the hip moves about 1 m
    law, r = lcc_run
    a = plots.animate(model, r, tmp_path / "c.gif", fps=2, size=(320, 180))
    hip = fg.body_points(model, np.array([np.interp(a.t, r.t, r.x[:, k]) for k in range(9)]).T)["hip"][:, 0]
    assert hip[-1] - hip[0] > 0.8
    with Image.open(tmp_path / "c.gif") as im:
        for k in range(im.n_frames):
            im.seek(k)
            # rows between the texts at the top and the hip: only the HAT's dark line is there
            px = np.asarray(im.convert("RGB"))[35:70].astype(int)
            dark = np.nonzero((px.max(axis=2) < 90).any(axis=0))[0]
            assert len(dark) and 107 < dark.min() <= dark.max() < 213, (k, dark)


def test_animate_refuses_bad_input(model, lcc_run, tmp_path, monkeypatch):
    law, r = lcc_run
    with pytest.raises(ValueError, match="no samples"):
        plots.animate(model, types.SimpleNamespace(t=np.array([]), x=np.zeros((0, 18))), tmp_path / "a.gif")
    x = r.x.copy()
    x[5, 3] = np.nan
    with pytest.raises(ValueError, match=r"non-finite states .* t = 0\.005"):
        plots.animate(model, types.SimpleNamespace(t=r.t, x=x), tmp_path / "a.gif")
    with pytest.raises(ValueError, match=r"shape \(1001, 18\)"):
        plots.animate(model, types.SimpleNamespace(t=r.t, x=r.x[:, :9]), tmp_path / "a.gif")
    for fps in (0, -5, float("nan")):
        with pytest.raises(ValueError, match="fps"):
            plots.animate(model, r, tmp_path / "a.gif", fps=fps)
    with pytest.raises(TypeError, match="fps"):  # a wrong type is a TypeError (flexgait.core.checks)
        plots.animate(model, r, tmp_path / "a.gif", fps="25")
    with pytest.raises(ValueError, match="speed"):
        plots.animate(model, r, tmp_path / "a.gif", speed=0)
    with pytest.raises(ValueError, match="does not exist"):
        plots.animate(model, r, tmp_path / "no" / "such" / "a.gif")
    with pytest.raises(ValueError, match=r"\.gif .* \.mp4"):
        plots.animate(model, r, tmp_path / "a.avi")
    with pytest.raises(ValueError, match="t_range"):
        plots.animate(model, r, tmp_path / "a.gif", t_range=(0.5, 3.0))
    with pytest.raises(TypeError, match="law"):
        plots.animate(model, r, tmp_path / "a.gif", law=object())
    with pytest.raises(TypeError, match="progress"):
        plots.animate(model, r, tmp_path / "a.gif", progress=True)
    with pytest.raises(TypeError, match="size"):
        plots.animate(model, r, tmp_path / "a.gif", size=(320.5, 180))
    with pytest.raises(ValueError, match="size"):
        plots.animate(model, r, tmp_path / "a.gif", size=(10, 10))
    monkeypatch.setattr(plots.animation.shutil, "which", lambda name: None)
    with pytest.raises(ValueError, match="ffmpeg"):
        plots.animate(model, r, tmp_path / "a.mp4")
    assert not list(tmp_path.iterdir())  # refused before anything was written


def _fake_ffmpeg(folder, body):
    folder.mkdir()
    exe = folder / "ffmpeg"
    exe.write_text("#!" + sys.executable + "\nimport sys\n" + body)
    exe.chmod(0o755)
    return folder


def test_animate_pipes_mp4_frames_to_ffmpeg(model, lcc_run, tmp_path, monkeypatch):
    # a stand-in ffmpeg that records what it was given: the frames' bytes and the arguments
    law, r = lcc_run
    folder = _fake_ffmpeg(tmp_path / "bin", "data = sys.stdin.buffer.read()\n"
                                            "open(sys.argv[-1], 'w').write(str(len(data)) + ' ' + ' '.join(sys.argv[1:]))\n")
    monkeypatch.setenv("PATH", str(folder) + os.pathsep + os.environ.get("PATH", ""))
    a = plots.animate(model, r, tmp_path / "walk.mp4", fps=5, law=law, size=(161, 90))
    n_bytes, *args = (tmp_path / "walk.mp4").read_text().split()
    assert a.n_frames == 6 and int(n_bytes) == 6 * 161 * 90 * 3
    assert args[args.index("-s") + 1] == "161x90" and args[args.index("-r") + 1] == "5"
    assert "pad=162:90" in args  # odd sides padded for H.264
    folder = _fake_ffmpeg(tmp_path / "bad", "sys.stdin.buffer.read(); sys.stderr.write('no encoder'); sys.exit(1)\n")
    monkeypatch.setenv("PATH", str(folder))
    with pytest.raises(ValueError, match="ffmpeg could not write .*no encoder"):
        plots.animate(model, r, tmp_path / "bad.mp4", fps=5, size=(160, 90))
    folder = _fake_ffmpeg(tmp_path / "early", "sys.stderr.write('bad option'); sys.exit(1)\n")  # never reads a frame
    monkeypatch.setenv("PATH", str(folder))
    with pytest.raises(ValueError, match="ffmpeg could not write .*bad option"):
        plots.animate(model, r, tmp_path / "early.mp4", fps=5, size=(160, 90))


@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="no ffmpeg on PATH")
def test_animate_writes_a_real_mp4(model, lcc_run, tmp_path):
    law, r = lcc_run
    plots.animate(model, r, tmp_path / "walk.mp4", fps=5, law=law, size=(160, 90))
    head = (tmp_path / "walk.mp4").read_bytes()[:12]
    assert head[4:8] == b"ftyp"  # an MP4 container


def test_a_change_of_stability_without_an_event_is_still_marked():
    # a locus whose tracking registered no crossing: the largest multiplier still goes through 1
    p = np.linspace(0.0, 100.0, 11)
    M = np.zeros((11, 18), complex)
    M[:, 0] = 1.0  # the x translation
    M[:, 1] = np.linspace(0.5, 1.5, 11)
    locus = floquet.RootLocus(p, np.c_[1000 - p, 1000 - p, 1000 - p], M, 0, [])
    (mark,) = plots.locus_marks(locus)
    assert mark["stability"] == "lost" and mark["p"] == pytest.approx(50.0) and mark["points"] == pytest.approx([1.0])
    assert mark["label"] == "1. P = 950: the largest multiplier crosses 1 — stability lost"
    fig = plots.root_locus_plot(locus)
    assert mark["label"] in [t.get_text() for t in fig.legends[0].get_texts()]
    plt.close(fig)


def test_gaits_side_by_side(model, cycle, tmp_path):
    normative = gait.reference_cycle(model, gait.load_gait(gait.NORMATIVE_GAIT))
    fig = plots.compare_gaits(model, {"default": cycle, "normative": normative})
    texts = _texts(fig)
    # the CoM excursions in the legend are the cycles' own
    for name, c in (("default", cycle), ("normative", normative)):
        y = fg._core.body_points(model, c.state(np.linspace(0, c.period, 400))[:, :9])["hat_com"][:, 1]
        assert f"{name}: {100 * (y.max() - y.min()):.1f} cm peak to peak" in texts
    assert "normative ±1 SD" in texts and "typical pattern (template)" in texts
    assert len(fig.axes) == 6 + 2  # six curve panels, one stick picture per gait
    lo, hi = fig.axes[1].get_ylim()  # knee: the normative band lies inside
    assert lo < 0.0 and hi > 60.0
    with pytest.raises(ValueError, match="at least one"):
        plots.compare_gaits(model, {})
    with pytest.raises(ValueError, match="at most 5 gaits"):
        plots.compare_gaits(model, {str(i): cycle for i in range(6)})
    for bad, error in ((0, ValueError), (1, ValueError), (2.5, TypeError), (float("nan"), TypeError), (True, TypeError)):
        with pytest.raises(error, match="samples must be an integer"):
            plots.compare_gaits(model, {"default": cycle}, samples=bad)
    plt = plots.style.pyplot()
    plt.close("all")


def test_check_reference_compare_names_a_bad_gait(tmp_path, capsys):
    from flexgait import cli

    code = cli.main(["check-reference", "--set", 'check_reference.methods=["cvode"]', "--out", str(tmp_path),
                     "--set", f"compare.gaits=['{tmp_path / 'none.json'}']"])
    assert code == 2
    assert "compare.gaits" in capsys.readouterr().err
