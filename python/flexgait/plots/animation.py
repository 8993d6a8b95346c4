"""A stick-figure animation of a simulation: GRF arrows, the intermittent controller's
on-periods as a lamp, GIF (Pillow) or MP4 (ffmpeg)."""

from __future__ import annotations

import math
import os

import numpy as np
import shutil
import subprocess
from dataclasses import dataclass

from .. import _core
from ..core.checks import count, file_path, number, vector
from .style import GRF_COLOR, LIMB, LIMB_COLOR, fmt_number, limb_chain, pyplot

__all__ = ["Animation", "animate"]


@dataclass
class Animation:
    """What ``animate`` wrote: ``path``; ``t``, the time (s) of each frame; ``on``, whether the
    intermittent controller acts in each frame (None without a law); ``size``, (width, height)
    in pixels; ``indicator_box``, (left, top, right, bottom) pixels of the inside of the
    "controller on" lamp (green while on, white while off; None without a law)."""

    path: str
    t: np.ndarray
    on: np.ndarray | None
    size: tuple
    indicator_box: tuple | None

    @property
    def n_frames(self) -> int:
        return len(self.t)


_MAX_FRAMES = 20000


def _samples(result):
    """(t, x) of a SimulationResult, an IntermittentRun (its .result) or anything with t and x."""
    if hasattr(result, "result") and not hasattr(result, "x"):
        result = result.result
    if not (hasattr(result, "t") and hasattr(result, "x")):
        raise TypeError(f"result must be a SimulationResult (flexgait.simulate) or an IntermittentRun, got "
                        f"{type(result).__name__}")
    try:
        t = np.asarray(result.t, dtype=float)
        x = np.asarray(result.x, dtype=float)
    except (TypeError, ValueError):
        raise TypeError("result: t and x must be arrays of numbers") from None
    if t.ndim != 1 or len(t) == 0:
        raise ValueError(f"result has no samples (t has shape {t.shape})")
    if x.shape != (len(t), 18):
        raise ValueError(f"result.x must have shape ({len(t)}, 18) to match result.t, got {x.shape}")
    if not np.all(np.isfinite(t)):
        raise ValueError("result.t has non-finite times")
    if np.any(np.diff(t) < 0):
        raise ValueError("result.t must be sorted")
    bad = ~np.all(np.isfinite(x), axis=1)
    if bad.any():
        raise ValueError(f"result.x has non-finite states (NaN or inf), first at t = {t[np.argmax(bad)]:.6g} s")
    return t, x


def _output(path):
    """(path, kind "gif" | "mp4", ffmpeg executable or None), checked before any frame is drawn."""
    path = file_path(path, "path")
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"path {path!r}: the animation is written as .gif (Pillow) or .mp4 (ffmpeg); got suffix "
                         f"{suffix or 'none'!r}")
    ffmpeg = None
    if suffix == ".mp4":
        ffmpeg = shutil.which("ffmpeg")
        if ffmpeg is None:
            raise ValueError(f"path {path!r}: writing MP4 needs ffmpeg on PATH, and there is none; install ffmpeg or "
                             "write a .gif")
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path):
        raise ValueError(f"path {path!r} is a folder, not a file")
    if not os.path.isdir(folder):
        raise ValueError(f"path {path!r}: its folder {folder!r} does not exist")
    if not os.access(folder, os.W_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise ValueError(f"path {path!r} is not writable")
    return path, suffix[1:], ffmpeg


def animate(model, result, path, *, fps: float = 25.0, law=None, speed: float = 1.0, t_range=None,
            size=(640, 360), grf_scale: float | None = None, title: str = "", progress=None) -> Animation:
    """Writes a stick-figure animation of ``result`` (a SimulationResult from flexgait.simulate,
    or an IntermittentRun) to ``path``: .gif through Pillow, .mp4 through ffmpeg (on PATH).

    Frames every ``speed / fps`` seconds of simulated time (``speed`` 1: real time, 0.5: slow
    motion) over ``t_range`` (default: the whole result), the states interpolated linearly from
    the result's time grid (CVODE's need not be uniform). Each frame: the body (blue: left limb,
    red: right), the ground with marks every 0.1 m (labels every metre), the ground reaction
    force at each loaded contact point as an arrow (``grf_scale`` m per N; default: the body
    weight as 0.4 m), the time, and the camera centred on the hip. With ``law`` (an
    IntermittentLaw, flexgait.intermittent.SMC or LCC, or any law with ``in_window``), a lamp
    at the top right is green while U_int acts and a strip at the bottom shows the on-periods
    with the frame's time. ``size``: (width, height) of the frames in pixels (an MP4 pads odd
    sides by one: H.264 wants even ones). ``progress``: None or a callable, called as
    progress(frames done, frames) after each frame (a progress bar). Returns an Animation.

    A bad argument is an error naming it, raised before any frame is drawn: a TypeError for one
    of the wrong type (a string for fps, a law without in_window), a ValueError for a bad value
    (empty result, non-finite states, fps or speed not > 0, a path not .gif or .mp4, .mp4 without
    ffmpeg, a folder that does not exist or cannot be written)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.collections import LineCollection
    from matplotlib.figure import Figure
    from matplotlib.patches import FancyArrowPatch, Rectangle

    t_all, x_all = _samples(result)
    fps = number(fps, "fps", 0.0, strict=True)
    speed = number(speed, "speed", 0.0, strict=True)
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be None or a callable, got {type(progress).__name__}")
    if law is not None and not callable(getattr(law, "in_window", None)):
        raise TypeError(f"law must be an intermittent law with in_window (flexgait.intermittent.SMC or LCC), got "
                        f"{type(law).__name__}")
    if isinstance(size, (str, bytes)) or not hasattr(size, "__len__"):
        raise TypeError(f"size must be (width, height) in pixels, got {type(size).__name__}")
    if len(size) != 2:
        raise ValueError(f"size must be (width, height) in pixels, got {size!r}")
    w_px, h_px = (count(v, "size (pixels)", 32, 4096) for v in size)
    if t_range is None:
        t0, t1 = float(t_all[0]), float(t_all[-1])
    else:
        t0, t1 = (float(v) for v in vector(t_range, "t_range (start, end in seconds)", 2))
        if not (t_all[0] <= t0 <= t1 <= t_all[-1]):
            raise ValueError(f"t_range must lie inside the result's times [{t_all[0]:g}, {t_all[-1]:g}] s with start <= "
                             f"end, got {t_range!r}")
    if grf_scale is None:
        grf_scale = 0.4 / float(model.body_weight)
    grf_scale = number(grf_scale, "grf_scale", 0.0, strict=True)
    dt = speed / fps
    n = int(math.floor((t1 - t0) / dt + 1e-9)) + 1
    if n > _MAX_FRAMES:
        raise ValueError(f"{n} frames is more than {_MAX_FRAMES}: lower fps, raise speed or animate a t_range")
    path, kind, ffmpeg = _output(path)
    if kind == "gif" and fps > 100:
        raise ValueError(f"fps must be <= 100 for a GIF (its frame delay counts hundredths of a second), got {fps:g}")

    tf = t0 + dt * np.arange(n)
    xf = np.column_stack([np.interp(tf, t_all, x_all[:, k]) for k in range(18)])
    pts = _core.body_points(model, xf[:, :9])
    F = _core.contact_forces(model, xf[:, :9], xf[:, 9:])  # (n, 4, 2)
    contact = ("heel_left", "toe_left", "heel_right", "toe_right")  # the order of contact_forces
    on = np.asarray(law.in_window(tf), dtype=bool) if law is not None else None

    dpi = 100
    k = max(0.5, min(w_px / 640, h_px / 360))  # text and lines keep their share of a smaller frame
    fig = Figure(figsize=(w_px / dpi, h_px / dpi), dpi=dpi)  # not pyplot's: nothing to close, no global state
    canvas = FigureCanvasAgg(fig)
    strip = 0.07 if law is not None else 0.0
    ax = fig.add_axes((0.0, strip, 1.0, 1.0 - strip))
    ax.set_axis_off()
    y_lo, y_hi = -0.18, 1.55
    # equal scales in x and y: the view's width follows from the axes' shape in pixels
    half_width = 0.5 * (y_hi - y_lo) * w_px / (h_px * (1.0 - strip))
    ax.set_ylim(y_lo, y_hi)
    xs_all = np.concatenate([v[:, 0] for v in pts.values()])
    g0, g1 = math.floor(xs_all.min() - half_width) - 1, math.ceil(xs_all.max() + half_width) + 1
    ax.plot([g0, g1], [0.0, 0.0], color="k", lw=1.0 * k)
    marks = np.arange(math.floor(g0 * 10), math.ceil(g1 * 10) + 1) / 10.0
    ax.add_collection(LineCollection([((m, 0.0), (m, -0.03 if round(m * 10) % 10 else -0.06)) for m in marks],
                                     colors="0.4", linewidths=0.6))
    for m in range(g0, g1 + 1):
        ax.text(m, -0.08, f"{m} m", ha="center", va="top", fontsize=7 * k, color="0.4", clip_on=True)
    hat, = ax.plot([], [], color="0.15", lw=3.0 * k, solid_capstyle="round")
    limbs = {side: ax.plot([], [], color=c, lw=2.0 * k, solid_joinstyle="round")[0] for side, c in LIMB_COLOR.items()}
    arrows = []
    for _ in contact:
        a = FancyArrowPatch((0, 0), (0, 0), arrowstyle="-|>", mutation_scale=10 * k, color=GRF_COLOR, lw=1.6 * k)
        ax.add_patch(a)
        arrows.append(a)
    clock = ax.text(0.02, 0.96, "", transform=ax.transAxes, ha="left", va="top", fontsize=10 * k, family="monospace")
    ax.text(0.02, 0.87, f"arrows: GRF ({fmt_number(round(100 * grf_scale * float(model.body_weight)))} cm = body weight)",
            transform=ax.transAxes, ha="left", va="top", fontsize=7 * k, color=GRF_COLOR)
    if title:
        ax.text(0.5, 0.96, title, transform=ax.transAxes, ha="center", va="top", fontsize=9 * k)
    lamp = cursor = None
    if law is not None:
        lamp = Rectangle((0.93, 0.86), 0.045, 0.08, transform=ax.transAxes, facecolor="w", edgecolor="0.3", lw=1.0 * k)
        ax.add_patch(lamp)
        ax.text(0.92, 0.90, "U_int", transform=ax.transAxes, ha="right", va="center", fontsize=9 * k)
        tl = fig.add_axes((0.02, 0.015, 0.96, strip - 0.025))
        tl.set_xlim(t0, t1 if t1 > t0 else t0 + dt)
        tl.set_ylim(0, 1)
        tl.set_xticks([])
        tl.set_yticks([])
        ts = np.linspace(t0, max(t1, t0 + dt), 4000)
        tl.fill_between(ts, 0, 1, where=np.asarray(law.in_window(ts), dtype=bool), color="tab:green", lw=0, step="mid")
        cursor = tl.axvline(t0, color="k", lw=1.5 * k)
    ax.set_xlim(-half_width, half_width)

    frames, proc, box = [], None, None
    if kind == "mp4":
        even_w, even_h = w_px + w_px % 2, h_px + h_px % 2  # H.264 in yuv420p wants even sides
        cmd = [ffmpeg, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{w_px}x{h_px}",
               "-r", f"{fps:g}", "-i", "-", "-vf", f"pad={even_w}:{even_h}", "-pix_fmt", "yuv420p", "-vcodec",
               "libx264", path]
        proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        for i in range(n):
            p = {k: v[i] for k, v in pts.items()}
            hat.set_data(*np.array([p["hat_top"], p["hip"]]).T)
            for side, line in limbs.items():
                line.set_data(*np.array(limb_chain(p, side)).T)
            for a, name, f in zip(arrows, contact, F[i]):
                a.set_visible(bool(np.hypot(*f) > 1.0))
                a.set_positions(tuple(p[name]), tuple(p[name] + grf_scale * f))
            cx = float(p["hip"][0])
            ax.set_xlim(cx - half_width, cx + half_width)
            clock.set_text(f"t = {tf[i]:.3f} s")
            if lamp is not None:
                lamp.set_facecolor("tab:green" if on[i] else "w")
                cursor.set_xdata([tf[i], tf[i]])
            canvas.draw()
            rgb = np.asarray(canvas.buffer_rgba())[:, :, :3]
            if box is None and lamp is not None:
                bb = lamp.get_window_extent()
                H = rgb.shape[0]
                inset = 3  # pixels: stay off the lamp's edge line and its antialiasing
                box = (int(math.ceil(bb.x0)) + inset, int(math.ceil(H - bb.y1)) + inset,
                       int(math.floor(bb.x1)) - inset, int(math.floor(H - bb.y0)) - inset)
            if proc is not None:
                try:
                    proc.stdin.write(np.ascontiguousarray(rgb).tobytes())
                except BrokenPipeError:  # ffmpeg stopped early; its own message says why
                    break
            else:
                from PIL import Image

                # the fast octree palette: Pillow's default median cut takes most of the time
                frames.append(Image.fromarray(np.array(rgb)).quantize(256, method=Image.Quantize.FASTOCTREE))
            if progress is not None:
                progress(i + 1, n)
        size_px = (rgb.shape[1], rgb.shape[0])
        if proc is not None:
            try:
                proc.stdin.close()
            except BrokenPipeError:
                pass
            err = proc.stderr.read().decode(errors="replace")
            if proc.wait() != 0:
                raise ValueError(f"ffmpeg could not write {path!r}: {err.strip()}")
        else:
            try:
                frames[0].save(path, save_all=True, append_images=frames[1:], duration=1000.0 / fps, loop=0)
            except OSError as err:
                raise ValueError(f"cannot write the animation to {path!r}: {err}") from None
    finally:
        if proc is not None and proc.poll() is None:
            proc.kill()
            proc.wait()
    return Animation(path, tf, on, size_px, box)

