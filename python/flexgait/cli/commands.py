"""The bodies of the ``flexgait`` subcommands: resolve, compute (experiments), save (results),
draw (report), print one summary line per result."""

from __future__ import annotations

import json
import os
import time

import numpy as np

from .. import results
from .._cli import InputError, check_writable_dir
from . import experiments as ex
from . import report, study


class _Out:
    """The output folder of a command: results/*.nc and figures/ inside it."""

    def __init__(self, config: dict, args, command: str):
        self.folder = config["output"]["folder"]
        check_writable_dir(self.folder, "output.folder")
        self.config, self.command, self.t0 = config, command, time.time()
        self.toml = study.to_toml(config)
        self.svg = config["output"]["svg"]
        self.quiet = getattr(args, "quiet", False)

    def save(self, ds, name: str, figures: bool = True) -> str:
        path = results.save(ds, os.path.join(self.folder, f"{name}.nc"),
                            **results.provenance(self.toml, time.time() - self.t0, f"flexgait {self.command}"))
        print(f"result: {path}")
        if figures and self.config["output"]["figures"]:
            for f in report.save_figures(ds, os.path.join(self.folder, "figures"), name, self.svg):
                print(f"figure: {f}")
        return path

    def cells(self, name: str) -> str:
        return os.path.join(self.folder, f"{name}.cells")


def run(args, config) -> int:
    if config is not None and args.print_config:
        print(study.to_toml(config), end="")
        return 0
    return globals()["_" + args.command.replace("-", "_")](args, config)


def _fmt(z) -> str:
    return f"{z.real:.4f}{z.imag:+.4f}i" if abs(z.imag) > 1e-9 else f"{z.real:.4f}"


def _simulate(args, config) -> int:
    out = _Out(config, args, "simulate")
    ds = ex.simulation(config)
    T = ds.attrs["period"]
    what = (f"falls at t = {ds.attrs['t_final']:.3f} s ({ds.attrs['t_final'] / T:.2f} T)" if ds.attrs["status"] == "fall"
            else f"walks {ds.attrs['cycles']} cycle{'s' if ds.attrs['cycles'] != 1 else ''}, dist(x, x_r) over the last "
                 f"{ds.attrs['dist']:.2e}")
    print(f"{ds.attrs['law']} at P = {config['gains']['P']}, D = {config['gains']['D']:g}: {what}; "
          f"{ds.attrs['n_steps']} steps in {ds.attrs['sim_wall_time_s']:.2f} s")
    out.save(ds, "simulation")
    return 0


def _floquet(args, config) -> int:
    out = _Out(config, args, "floquet")
    ds = ex.floquet_at(config, {"P": config["gains"]["P"]})
    m = ds["multiplier_real"].values[0] + 1j * ds["multiplier_imag"].values[0]
    m = m[np.argsort(-np.abs(m))]
    mm = float(ds["max_multiplier"].values[0])
    print(f"P = {config['gains']['P']}, D = {config['gains']['D']:g}: {'stable' if mm < 1 else 'unstable'}, max |mu| "
          f"(unit one excluded) {mm:.4f}, {int(ds['n_unstable'].values[0])} unstable; largest: "
          + ", ".join(_fmt(z) for z in m[:5]))
    out.save(ds, "floquet", figures=False)
    return 0


def _stability_map(args, config) -> int:
    out = _Out(config, args, "stability-map")
    n = config["stability_map"]["points"]
    print(f"stability map {n}^3 over [{config['stability_map']['lower']:g}, {config['stability_map']['upper']:g}]^3 "
          f"N m/rad on {ex.executor(config, preload=False).kind}")
    t0 = time.time()
    ds, store = ex.stability_map(config, out.cells("stability_map"), not out.quiet)
    smap = results.stability_map_from(ds)
    pa, pk, ph, mm = smap.most_stable() if np.isfinite(smap.max_multiplier).all() else (np.nan,) * 4
    print(f"{100 * smap.stable.mean():.1f} % stable; most stable at (Pa, Pk, Ph) = ({pa:g}, {pk:g}, {ph:g}), max |mu| "
          f"{mm:.4f}; {time.time() - t0:.1f} s")
    out.save(ds, "stability_map")
    store.remove()
    return 0


def _root_locus(args, config) -> int:
    out = _Out(config, args, "root-locus")
    ds = ex.root_locus(config)
    for e in results.json_attr(ds, "events", []):
        print(f"  P = {e['gains'][0]:7.1f}: {e['kind']}, {e['detail']}" + (f"; {e['mode']}" if "mode" in e else ""))
    out.save(ds, "root_locus")
    return 0


def _intermittent(args, config) -> int:
    out = _Out(config, args, "intermittent")
    ex.check_intermittent_sizes(config, ex.context(config))
    P = ex.intermittent_P(config)
    if args.experiment == "traces":
        ds = ex.traces(config)
        for i, n in enumerate(ds["controller"].values):
            ft = float(ds["fall_time"].values[i])
            print(f"  {str(n):9s} at P = {P[0]:g}: " + (f"falls at {ft / ds.attrs['period']:.2f} T" if np.isfinite(ft)
                                                       else f"walks {int(ds['cycles'].values[i])} cycles"))
        out.save(ds, "traces")
    elif args.experiment == "window-map":
        ds, store = ex.window_map(config, out.cells("window_map"), not out.quiet)
        ws = results.window_study_from(ds)
        for n in ws.map.ratio:
            print(f"  {n:9s}: min stabilizing w {100 * ws.min_w_fraction(n):.1f} % T; "
                  f"{int((ws.map.ratio[n] >= 1).sum())}/{ws.map.ratio[n].size} cells walk")
        out.save(ds, "window_map")
        store.remove()
    else:
        ds, store = ex.gain_map(config, out.cells("gain_map"), not out.quiet)
        gs = results.gain_study_from(ds)
        for n in gs.results:
            print(f"  {n:9s}: walks {int(gs.stabilized(n).sum())}/{len(gs.gains)} unstable cells")
        out.save(ds, "gain_map")
        store.remove()
    return 0


def _paths(items) -> list[str]:
    out = []
    for p in items:
        if os.path.isdir(p):
            inner = os.path.join(p, "results")
            folder = inner if os.path.isdir(inner) else p
            out += [os.path.join(folder, f) for f in sorted(os.listdir(folder)) if f.endswith(".nc")]
        elif os.path.isfile(p):
            out.append(p)
        else:
            raise InputError(f"no result file or folder at {p!r}")
    if not out:
        raise InputError("no result files (.nc) in " + ", ".join(map(repr, items)))
    return out


def _report(args, config) -> int:
    paths = _paths(args.results)
    loaded = {}
    for p in paths:
        try:
            loaded[os.path.splitext(os.path.basename(p))[0]] = (p, results.load(p))
        except ValueError as err:
            raise InputError(str(err)) from None
    for stem, (p, ds) in loaded.items():
        folder = args.out or os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(p)))
                                          if os.path.basename(os.path.dirname(os.path.abspath(p))) == "results"
                                          else os.path.dirname(os.path.abspath(p)), "figures")
        for f in report.save_figures(ds, folder, stem, args.svg):
            print(f"figure: {f}")
    # a reproduction folder (its results/ beside the report) gets its report redrawn too
    for item in args.results:
        if os.path.isdir(os.path.join(item, "results")):
            res = report.load_folder(os.path.join(item, "results"))
            figs = sorted(os.path.join(item, "figures", f) for f in os.listdir(os.path.join(item, "figures")))
            anim = next((f for f in figs if f.endswith(".gif")), None)
            md, html_path, _ = report.write_report(item, res, [f for f in figs if f.endswith(".png")],
                                                   _header_of(res), anim)
            print(f"report: {md}\nreport: {html_path}")
    return 0


def _header_of(res: dict) -> dict:
    any_ds = next(iter(res.values()))
    return {"version": any_ds.attrs.get("flexgait_version", ""), "commit": any_ds.attrs.get("git_commit", ""),
            "preset": any_ds.attrs.get("preset", ""),
            "wall": max(float(d.attrs.get("wall_time_s", np.nan)) for d in res.values()),
            "workers": any_ds.attrs.get("workers", ""), "created": any_ds.attrs.get("created_utc", "")}


def _animate(args, config) -> int:
    try:
        ds = results.load(args.result)
    except (FileNotFoundError, ValueError) as err:
        raise InputError(str(err)) from None
    if ds.attrs["kind"] != "simulation":
        raise InputError(f"{args.result}: an animation needs a simulation result, this one is a {ds.attrs['kind']}")
    if not (np.isfinite(args.fps) and args.fps > 0):
        raise InputError(f"--fps must be > 0, got {args.fps}")
    path = animate_dataset(ds, args.output, fps=args.fps)
    print(f"animation: {path}")
    return 0


class _Windows:
    """The on-periods of an intermittent controller as recorded in a result file (its ``on``
    samples), in the form plots.animate reads from a law."""

    def __init__(self, t, on):
        self.t, self.on = np.asarray(t, float), np.asarray(on, float)

    def in_window(self, t):
        i = np.clip(np.searchsorted(self.t, np.asarray(t, float), side="right") - 1, 0, len(self.t) - 1)
        return self.on[i] > 0.5


def animate_dataset(ds, path: str, fps: float = 25.0, t_end: float | None = None) -> str:
    """A simulation result file's animation (flexgait.plots.animate), with the controller's
    on-periods when it recorded any."""
    from types import SimpleNamespace

    from .. import plots

    t, x = ds["time"].values, ds["x"].values
    on = ds["on"].values if "on" in ds else np.zeros(len(t))
    law = _Windows(t, on) if on.any() else None
    t_range = None if t_end is None else (float(t[0]), float(min(t[-1], t[0] + t_end)))
    title = f"{ds.attrs.get('law', '')} at P = {json.loads(ds.attrs['P'])[0]:g}" if "P" in ds.attrs else ""
    try:
        return plots.animate(report._model(ds), SimpleNamespace(t=t, x=x), path, fps=fps, law=law, t_range=t_range,
                             title=title).path
    except ValueError as err:
        raise InputError(str(err)) from None


def _reproduce(args, config) -> int:
    from .reproduce import reproduce

    return reproduce(args, config)
