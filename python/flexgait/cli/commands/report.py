"""``flexgait report``: figures (and, for a reproduction folder, the report) from result files,
no recomputation."""

from __future__ import annotations

import os

import numpy as np

from ... import results
from ... import report
from ..errors import InputError, check_writable_dir

HELP = "figures (and, for a reproduction folder, the report) from result files, no recomputation"
SECTIONS = None


def add_arguments(p) -> None:
    p.add_argument("results", nargs="+", help="result files (.nc) or folders of them")
    p.add_argument("--out", help="folder for the figures (default: beside the results)")
    p.add_argument("--svg", action="store_true", help="also SVG figures")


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


def run(args, config) -> int:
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
        check_writable_dir(folder, "--out")
        try:
            drawn = report.save_figures(ds, folder, stem, args.svg)
        except (KeyError, IndexError, ValueError, TypeError) as err:  # a file flexgait did not write as it reads
            raise InputError(f"{p}: a {ds.attrs['kind']} result this flexgait cannot draw "
                             f"({type(err).__name__}: {err})") from None
        for f in drawn:
            print(f"figure: {f}")
    # a reproduction folder (its results/ beside the report) gets its report redrawn too
    for item in args.results:
        if os.path.isdir(os.path.join(item, "results")):
            try:
                res = report.load_folder(os.path.join(item, "results"))
            except ValueError as err:
                raise InputError(str(err)) from None
            fig_dir = os.path.join(item, "figures")
            check_writable_dir(fig_dir, "RESULTS")  # a copied results/ without its figures/ is still a report
            figs = sorted(os.path.join(fig_dir, f) for f in os.listdir(fig_dir))
            anim = next((f for f in figs if f.endswith(".gif")), None)
            try:
                md, html_path, _ = report.write_report(item, res, [f for f in figs if f.endswith(".png")],
                                                       header_of(res), anim)
            except (KeyError, IndexError, ValueError, TypeError) as err:
                raise InputError(f"{item}: its result files do not hold what the report reads "
                                 f"({type(err).__name__}: {err})") from None
            print(f"report: {md}\nreport: {html_path}")
    return 0


def header_of(res: dict) -> dict:
    any_ds = next(iter(res.values()))
    return {"version": any_ds.attrs.get("flexgait_version", ""), "commit": any_ds.attrs.get("git_commit", ""),
            "preset": any_ds.attrs.get("preset", ""),
            "wall": max(float(d.attrs.get("wall_time_s", np.nan)) for d in res.values()),
            "workers": any_ds.attrs.get("workers", ""), "created": any_ds.attrs.get("created_utc", "")}
