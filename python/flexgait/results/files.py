"""Self-describing result files: every simulation, analysis and sweep as an xarray Dataset in
NetCDF (HDF5 through h5netcdf), with named coordinates and units (P_a, P_k, P_h in N m/rad,
phi_on, w in s, time in s, the 18 state names) and, in its attributes, the resolved study
configuration (TOML), the flexgait version, the git commit where known and the wall time.

``flexgait.load(path)`` reads one back (into memory; the file is closed); ``flexgait report``
re-plots from such files without recomputing. Complex multipliers are stored as real and
imaginary parts (NetCDF has no complex type).

Every file is checked: its first 512 bytes are an HDF5 user block (HDF5 and netCDF readers
skip it) holding the SHA-256 of the rest of the file, so a flipped bit anywhere, a truncation or
a file written by another program is an error naming the file on load, never a figure of
garbage. The files a result was computed from (gait, body, data) are recorded by their SHA-256
in its ``inputs`` attribute and the body's parameter values in ``body`` (input_files).
"""

from __future__ import annotations

import datetime
import hashlib
import json
import os
import subprocess

import numpy as np

from .. import _core
from ..core.names import STATE_UNITS, STATES

__all__ = ["load", "save", "provenance", "KINDS", "CHECKSUM_HEADER", "file_sha256", "input_files", "verify_file",
           "DamagedFile"]

# What a file holds: its "kind" attribute, and the figure flexgait report draws from it.
KINDS = ("simulation", "floquet", "stability_map", "root_locus", "eigenvectors", "coefficients", "window_map", "gain_map",
         "traces", "continuation", "structure")



def _xr():
    try:
        import xarray as xr
    except ModuleNotFoundError:  # pragma: no cover - a dependency of the package
        raise ModuleNotFoundError("flexgait result files need xarray and h5netcdf: pip install xarray h5netcdf") from None
    return xr


def git_commit() -> str:
    """The commit of the source tree flexgait runs from, or "unknown" (an installed wheel)."""
    env = os.environ.get("FLEXGAIT_GIT_COMMIT")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        out = subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() if out.returncode == 0 else "unknown"


def provenance(config_toml: str = "", wall_time: float = float("nan"), command: str = "", inputs: dict | None = None,
               body: dict | None = None) -> dict:
    """The attributes every result file carries: ``inputs`` the files it was computed from
    (input_files), ``body`` the model's parameter values {name: value} (so the file redraws
    without its parameter file)."""
    out = {"flexgait_version": _core.__version__, "git_commit": git_commit(), "config": config_toml,
           "wall_time_s": float(wall_time), "command": command,
           "created_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")}
    if inputs is not None:
        out["inputs"] = inputs
    if body is not None:
        out["body"] = body
    return out


class DamagedFile(ValueError):
    """A result or cell file whose contents do not match its checksum, or that cannot be read."""


def file_sha256(path) -> str:
    """The SHA-256 (hex) of a file's bytes."""
    h = hashlib.sha256()
    with open(os.fspath(path), "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def input_files(files: dict) -> dict:
    """{study key: {"path": absolute path, "sha256": digest}} of the files a result depends on,
    from {study key: path or None}; a key whose path is empty or None, or names no file, is left
    out (the computation reports a missing file itself). The one record of "what was read"
    that result files, sweep stores and reuse decisions compare."""
    out = {}
    for key, path in files.items():
        if path and os.path.isfile(os.fspath(path)):
            out[key] = {"path": os.path.abspath(os.fspath(path)), "sha256": file_sha256(path)}
    return out


# The user block: HDF5 finds its superblock at 512 and ignores what precedes it.
USER_BLOCK = 512
CHECKSUM_HEADER = b"flexgait result; sha256 of the bytes after the first 512: "
_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"


def _write_netcdf(ds, path: str) -> None:
    """ds as NetCDF4 after a 512-byte user block, then the block set to the checksum."""
    import h5netcdf
    from xarray.backends import H5NetCDFStore

    store = H5NetCDFStore(h5netcdf.File(path, "w", userblock_size=USER_BLOCK))
    try:
        ds.dump_to_store(store)
    finally:
        store.close()
    h = hashlib.sha256()
    with open(path, "r+b") as fh:
        fh.seek(USER_BLOCK)
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
        fh.seek(0)
        fh.write(_user_block(h.hexdigest()))


def _user_block(digest: str) -> bytes:
    return (CHECKSUM_HEADER + digest.encode() + b"\n").ljust(USER_BLOCK, b"\0")


def verify_file(path) -> None:
    """Checks a result file against the checksum in its user block: DamagedFile naming the file
    and what is wrong (a changed byte, a truncation, no checksum: an older flexgait's file or
    another program's)."""
    path = os.fspath(path)
    with open(path, "rb") as fh:
        head = fh.read(USER_BLOCK)
        h = hashlib.sha256()
        size = len(head)
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
            size += len(block)
    if head.startswith(_HDF5_SIGNATURE):
        raise DamagedFile(f"{path!r} carries no checksum: written by another program or by a flexgait "
                          "from before result checksums (flexgait.load(path, verify=False) reads it unchecked)")
    if not head.startswith(CHECKSUM_HEADER):
        raise DamagedFile(f"{path!r} is not a flexgait result file, or its first bytes are damaged (no flexgait "
                          "checksum header)")
    stored = head[len(CHECKSUM_HEADER):len(CHECKSUM_HEADER) + 64].decode("ascii", "replace")
    # the whole block is compared, padding included: no byte of the file goes unchecked
    if size <= USER_BLOCK or head != _user_block(h.hexdigest()):
        raise DamagedFile(f"{path!r} is damaged: its contents do not match its checksum ({size} bytes; sha256 "
                          f"{h.hexdigest()[:16]}..., recorded {stored[:16]}...); compute the result again")


def save(ds, path, **attrs) -> str:
    """Writes ``ds`` (an xarray Dataset with a "kind" attribute) to NetCDF at ``path`` with
    ``attrs`` added (dicts and lists as JSON) and the file's checksum (verify_file); written to a
    temporary file and renamed, so a file at ``path`` is whole."""
    path = os.fspath(path)
    if ds.attrs.get("kind") not in KINDS:
        raise ValueError(f"save: the dataset needs a 'kind' attribute, one of {', '.join(KINDS)}")
    ds = ds.copy()
    ds.attrs.update({k: (json.dumps(v) if isinstance(v, (dict, list, tuple)) else v) for k, v in attrs.items()})
    for k, v in list(ds.attrs.items()):
        if isinstance(v, bool):
            ds.attrs[k] = int(v)
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    tmp = path + ".part"
    _write_netcdf(ds, tmp)
    os.replace(tmp, path)
    return path


def load(path, verify: bool = True):
    """The result file at ``path`` as an xarray Dataset (in memory). FileNotFoundError if there
    is none; DamagedFile (a ValueError) naming the file if its checksum does not match (a
    flipped bit, a truncation) or it carries none, ValueError if it is not a flexgait result
    file. ``verify=False`` skips the checksum (a file of a flexgait before checksums)."""
    xr = _xr()
    path = os.fspath(path)
    if os.path.isdir(path):
        raise ValueError(f"{path!r} is a folder, not a result file")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"no result file at {path!r}")
    if verify:
        verify_file(path)
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            ds = ds.load()
    except Exception as err:  # noqa: BLE001 - HDF5 reports damage as many types; each names this file
        raise ValueError(f"{path!r} is not a flexgait result file (NetCDF): {type(err).__name__}: {err}") from None
    if ds.attrs.get("kind") not in KINDS:
        raise ValueError(f"{path!r} is not a flexgait result file: no 'kind' attribute")
    return ds


def json_attr(ds, name: str, default=None):
    """An attribute stored as JSON (lists, dicts), decoded; ValueError naming the file and the
    attribute if it is not JSON."""
    v = ds.attrs.get(name)
    if v is None:
        return default
    try:
        return json.loads(v)
    except (TypeError, ValueError) as err:
        source = ds.encoding.get("source") or "the result"
        raise ValueError(f"{source}: its attribute {name!r} is not the JSON flexgait writes ({err})") from None


# --- datasets of flexgait's results ---------------------------------------------------------------

def simulation_dataset(result, P=None, D=None, law: str = ""):
    """A SimulationResult: x over (time, state), the events, status and counters."""
    xr = _xr()
    ev = list(result.events)
    ds = xr.Dataset(
        {"x": (("time", "state"), np.asarray(result.x)),
         "event_time": (("event",), np.array([e.t for e in ev], float)),
         "event_kind": (("event",), np.array([e.kind for e in ev], dtype=str)),
         "event_point": (("event",), np.array([getattr(e, "point", "") or "" for e in ev], dtype=str))},
        coords={"time": ("time", np.asarray(result.t), {"units": "s"}),
                "state": ("state", np.array(STATES, dtype=str)),
                "state_unit": ("state", np.array(STATE_UNITS, dtype=str))},
        attrs={"kind": "simulation", "status": result.status, "message": result.message,
               "t_final": float(result.t_final), "fall_cycle": int(result.fall_cycle), "law": law,
               "n_steps": int(result.n_steps), "n_rhs": int(result.n_rhs), "sim_wall_time_s": float(result.wall_time)})
    ds["event_time"].attrs["units"] = "s"
    if P is not None:
        ds.attrs["P"] = json.dumps([float(v) for v in np.ravel(P)])
    if D is not None:
        ds.attrs["D"] = float(D)
    return ds


def floquet_dataset(analyses: dict, D: float, phi0: float):
    """Floquet analyses at several gain sets: {label: (gains (3,), FloquetAnalysis)}."""
    xr = _xr()
    labels = list(analyses)
    G = np.array([analyses[k][0] for k in labels], float).reshape(len(labels), 3)
    M = np.array([np.asarray(analyses[k][1].multipliers) for k in labels]).reshape(len(labels), -1)
    return xr.Dataset(
        {"gains": (("gain_set", "joint"), G, {"units": "N m/rad"}),
         "multiplier_real": (("gain_set", "mode"), M.real), "multiplier_imag": (("gain_set", "mode"), M.imag),
         "max_multiplier": (("gain_set",), np.array([analyses[k][1].max_multiplier for k in labels])),
         "n_unstable": (("gain_set",), np.array([analyses[k][1].n_unstable for k in labels], int)),
         "unit_index": (("gain_set",), np.array([analyses[k][1].unit_index for k in labels], int))},
        coords={"gain_set": np.array(labels, dtype=str), "joint": np.array(["ankle", "knee", "hip"])},
        attrs={"kind": "floquet", "D": float(D), "phi0": float(phi0)})


def stability_map_dataset(smap):
    xr = _xr()
    return xr.Dataset(
        {"max_multiplier": (("P_a", "P_k", "P_h"), smap.max_multiplier)},
        coords={n: (n, v, {"units": "N m/rad"}) for n, v in (("P_a", smap.Pa), ("P_k", smap.Pk), ("P_h", smap.Ph))},
        attrs={"kind": "stability_map", "D": float(smap.D), "phi0": float(smap.phi0)})


def stability_map_from(ds):
    from ..floquet.maps import StabilityMap

    return StabilityMap(ds["P_a"].values, ds["P_k"].values, ds["P_h"].values, ds["max_multiplier"].values,
                        float(ds.attrs["D"]), float(ds.attrs["phi0"]))


def _plain(v):
    if isinstance(v, (np.floating, float)):
        return float(v)
    if isinstance(v, (np.integer, int)) and not isinstance(v, bool):
        return int(v)
    if isinstance(v, np.ndarray):
        return [_plain(x) for x in v]
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    if isinstance(v, complex):
        return [v.real, v.imag]
    return v


def root_locus_dataset(locus, D: float):
    """A RootLocus: the tracked multipliers and gains over p, and its events (LocusEvent) as
    JSON records of their fields in the "events" attribute (complex numbers as [re, im])."""
    import dataclasses

    xr = _xr()
    M = np.asarray(locus.multipliers)
    events = [{f.name: _plain(getattr(e, f.name)) for f in dataclasses.fields(e)} for e in locus.events]
    return xr.Dataset(
        {"gains": (("p", "joint"), locus.gains, {"units": "N m/rad"}),
         "multiplier_real": (("p", "mode"), M.real), "multiplier_imag": (("p", "mode"), M.imag)},
        coords={"p": ("p", locus.p, {"units": "N m/rad"}), "joint": np.array(["ankle", "knee", "hip"])},
        attrs={"kind": "root_locus", "D": float(D), "unit_column": int(locus.unit_column),
               "events": json.dumps(events)})


def root_locus_from(ds):
    """The RootLocus of a root_locus dataset, its events as LocusEvent. A file written before
    events were records (dicts with their words in English, no "direction") is read too: its
    events are found again in its multipliers by root_locus's rule and each +1 crossing keeps
    the classification the file holds (that one takes the model). ValueError, naming the file,
    for events this version cannot read."""
    from ..floquet.locus import RootLocus

    M = ds["multiplier_real"].values + 1j * ds["multiplier_imag"].values
    locus = RootLocus(ds["p"].values, ds["gains"].values, M, int(ds.attrs["unit_column"]), [])
    records = json_attr(ds, "events", [])
    source = ds.encoding.get("source") or "the root-locus dataset"
    if any(isinstance(r, dict) and "direction" not in r and "detail" in r for r in records):
        locus.events = _events_before_records(locus, records, source)
    else:
        locus.events = [_locus_event(r, source) for r in records]
    return locus


def _locus_event(record, source: str):
    """A LocusEvent from its JSON record (root_locus_dataset)."""
    import dataclasses

    from ..floquet.locus import LocusEvent

    names = {f.name for f in dataclasses.fields(LocusEvent)}
    required = {f.name for f in dataclasses.fields(LocusEvent) if f.default is dataclasses.MISSING}
    if not isinstance(record, dict) or set(record) - names or required - set(record):
        raise ValueError(f"{source}: a root-locus event this flexgait cannot read (fields "
                         f"{sorted(record) if isinstance(record, dict) else type(record).__name__}; expected "
                         f"{sorted(names)}); compute it again with `flexgait root-locus`")
    kw = dict(record)
    try:
        for k in ("multiplier", "partner", "parity", "past_multiplier"):
            if kw.get(k) is not None:
                kw[k] = complex(*kw[k])
        for k in ("gains", "past_gains"):
            if kw.get(k) is not None:
                kw[k] = tuple(float(v) for v in kw[k])
        kw["samples"] = tuple(int(i) for i in kw["samples"])
        kw["p"] = float(kw["p"])
    except (TypeError, ValueError) as err:
        raise ValueError(f"{source}: a root-locus event with a malformed field: {err}") from None
    return LocusEvent(**kw)


# How a +1 crossing's mode read in the files of the version before (the words of the "mode" key).
_MODE_BEFORE_RECORDS = (r"^(?P<mode>symmetric|antisymmetric) mode \((?P<shift>leg swap(?: \+ half-period shift)?): "
                        r"mu = [^;]*; lambda = [^ ]* at P = \([^)]*\); residual (?P<residual>[^ )]+)\)$")


def _events_before_records(locus, records, source: str) -> list:
    """The events of a file written before they were records: found again in its multipliers
    (RootLocus.find_events, the rule that wrote them), each +1 crossing's classification taken
    from the record at the same p (kind, parity, and the mode and residual from its words)."""
    import dataclasses
    import re

    from ..floquet.locus import UNIT_KINDS

    stale = (f"{source}: its root-locus events, written by an older flexgait, do not match its multipliers; "
             "compute it again with `flexgait root-locus`")
    unit = [r for r in records if isinstance(r, dict) and r.get("kind") in UNIT_KINDS]
    out = []
    for e in locus.find_events():
        if e.kind in UNIT_KINDS:
            r = next((r for r in unit if abs(float(r.get("p", np.nan)) - e.p) <= 1e-9 * (1.0 + abs(e.p))), None)
            if r is None:
                raise ValueError(stale + f" (no +1 crossing at p = {e.p:g} among them)")
            words = str(r.get("mode", ""))
            if words != "no left-right symmetry":
                m = re.match(_MODE_BEFORE_RECORDS, words)
                if m is None or not isinstance(r.get("parity"), list):
                    raise ValueError(stale + f" (a +1 crossing's mode reads {words!r})")
                e = dataclasses.replace(e, kind=r["kind"], parity=complex(*r["parity"]), mode=m["mode"],
                                        residual=float(m["residual"]),
                                        symmetry_phase=0.5 if m["shift"].endswith("shift") else 0.0)
        out.append(e)
    return out


def continuation_dataset(cont):
    """A Continuation (flexgait.floquet.continuation): every branch's points along one "point"
    dimension (``branch`` says whose), their gains, multipliers, stroboscopic states (NaN past a
    branch's period), distance from x_r and amplitude; the branches (period, origin, parent,
    why they ended) and their events (BranchEvent fields) as JSON records."""
    import dataclasses

    xr = _xr()
    B = cont.branches
    k = max(b.period for b in B)
    states = np.full((sum(len(b.p) for b in B), k, 18), np.nan)
    i = 0
    for b in B:
        states[i:i + len(b.p), :b.period] = b.states
        i += len(b.p)
    cat = lambda f: np.concatenate([np.asarray(f(b)) for b in B])  # noqa: E731
    M = cat(lambda b: b.multipliers)
    branches = [{"period": b.period, "origin": b.origin, "parent": b.parent, "stop": b.stop} for b in B]
    events = [dict({f.name: _plain(getattr(e, f.name)) for f in dataclasses.fields(e)}, branch=j)
              for j, b in enumerate(B) for e in b.events]
    return xr.Dataset(
        {"branch": (("point",), np.concatenate([np.full(len(b.p), j) for j, b in enumerate(B)])),
         "gains": (("point", "joint"), cat(lambda b: b.gains), {"units": "N m/rad"}),
         "multiplier_real": (("point", "mode"), M.real), "multiplier_imag": (("point", "mode"), M.imag),
         "states": (("point", "strobe", "state"), states),
         "distance": (("point",), cat(lambda b: b.distance), {"units": "1 (rad, m, rad/s, m/s)"}),
         "amplitude": (("point",), cat(lambda b: b.amplitude), {"units": "1 (rad, m, rad/s, m/s)"})},
        coords={"p": ("point", cat(lambda b: b.p), {"units": "N m/rad"}), "joint": np.array(["ankle", "knee", "hip"]),
                "state": np.array(STATES, dtype=str)},
        attrs={"kind": "continuation", "D": float(cont.D), "phi0": float(cont.phi0), "period": float(cont.period_T),
               "start": json.dumps(_plain(cont.start)), "direction": json.dumps(_plain(cont.direction)),
               "branches": json.dumps(branches), "events": json.dumps(events), "wall_time": float(cont.wall_time)})


def continuation_from(ds):
    """The Continuation of a continuation dataset. ValueError naming the file for records this
    version cannot read."""
    import dataclasses

    from ..floquet.continuation import Branch, BranchEvent, Continuation

    source = ds.encoding.get("source") or "the continuation dataset"
    fields = {f.name for f in dataclasses.fields(BranchEvent)}
    records, events = json_attr(ds, "branches", []), json_attr(ds, "events", [])
    br = ds["branch"].values
    M = ds["multiplier_real"].values + 1j * ds["multiplier_imag"].values
    out = []
    try:
        for j, r in enumerate(records):
            sel = br == j
            k = int(r["period"])
            evs = []
            for e in events:
                if e["branch"] != j:
                    continue
                e = {n: v for n, v in e.items() if n in fields}
                e["gains"], e["state"] = tuple(e["gains"]), np.asarray(e["state"], float)
                e["multiplier"] = complex(*e["multiplier"])
                evs.append(BranchEvent(**e))
            out.append(Branch(k, ds["p"].values[sel], ds["gains"].values[sel], ds["states"].values[sel][:, :k],
                              M[sel], ds["distance"].values[sel], evs, r["origin"], r["parent"], r["stop"]))
    except (KeyError, TypeError, ValueError) as err:
        raise ValueError(f"{source}: its branches or events cannot be read ({type(err).__name__}: {err})") from None
    return Continuation(out, tuple(json_attr(ds, "start")), tuple(json_attr(ds, "direction")), float(ds.attrs["D"]),
                        float(ds.attrs["phi0"]), float(ds.attrs["period"]), float(ds.attrs["wall_time"]))


def structure_dataset(smap):
    """A StructureMap (flexgait.experiments.structure_map): per configuration ("point") its gait,
    the varied parameters, the loss's P and kind, x_r's dominant multiplier at 700, the falls and
    the realism count as variables to look at; the whole of each point as a JSON record (what
    structure_from reads back)."""
    from ..experiments.structure import point_record

    xr = _xr()
    P = smap.points
    col = lambda f: np.array([f(p) for p in P])  # noqa: E731
    data = {"gait": (("point",), col(lambda p: p.gait).astype(str)),
            "loss_p": (("point",), col(lambda p: p.loss_p), {"units": "N m/rad"}),
            "loss_kind": (("point",), col(lambda p: p.loss_kind or "").astype(str)),
            "max_stable": (("point",), col(lambda p: p.max_stable)),
            "dominant_real": (("point",), col(lambda p: p.dominant.real)),
            "dominant_imag": (("point",), col(lambda p: p.dominant.imag)),
            "fall_below": (("point",), col(lambda p: p.fall_below), {"units": "cycles"}),
            "fall_unstable": (("point",), col(lambda p: p.fall_unstable), {"units": "cycles"}),
            "realism_met": (("point",), col(lambda p: p.realism_met)),
            "paper_structure": (("point",), col(lambda p: p.paper_structure))}
    units = {r["name"]: r["unit"] for r in _core.parameter_info()}
    for name, _ in smap.axes:
        data[name] = (("point",), col(lambda p: p.parameters[name]), {"units": units[name]})
    return xr.Dataset(data, attrs={"kind": "structure", "gaits": json.dumps(list(smap.gaits)),
                                   "axes": json.dumps([[n, list(v)] for n, v in smap.axes]),
                                   "points": json.dumps([point_record(p) for p in P])})


def structure_from(ds):
    """The StructureMap of a structure dataset. ValueError naming the file for records this
    version cannot read."""
    from ..experiments.structure import StructureMap, point_from_record

    source = ds.encoding.get("source") or "the structure dataset"
    try:
        return StructureMap(tuple(json_attr(ds, "gaits")), tuple((n, tuple(v)) for n, v in json_attr(ds, "axes")),
                            tuple(point_from_record(r) for r in json_attr(ds, "points")))
    except (KeyError, TypeError, ValueError) as err:
        raise ValueError(f"{source}: its configurations cannot be read ({type(err).__name__}: {err})") from None


def window_map_dataset(ws):
    """Figure 10 (flexgait.experiments.WindowStudy): N_fall / cycles, linear prediction and dist
    over (controller, phi_on, w), with the double support of x_r."""
    xr = _xr()
    names = list(ws.map.ratio)
    stack = {k: np.array([getattr(ws.map, k)[n] if n in getattr(ws.map, k) else
                          np.full((len(ws.map.phi_on), len(ws.map.w)), np.nan) for n in names])
             for k in ("ratio", "predicted", "dist")}
    settings = {k: _plain(v) for k, v in ws.map.settings.items()}
    return xr.Dataset(
        {"ratio": (("controller", "phi_on", "w"), stack["ratio"]),
         "predicted": (("controller", "phi_on", "w"), stack["predicted"]),
         "dist": (("controller", "phi_on", "w"), stack["dist"])},
        coords={"controller": np.array(names, dtype=str), "phi_on": ws.map.phi_on,
                "w": ("w", ws.map.w, {"units": "s"})},
        attrs={"kind": "window_map", "period": float(ws.period), "ds_share": float(ws.ds_share),
               "ds_intervals": json.dumps(_plain(ws.ds_intervals)), "settings": json.dumps(settings)})


def window_study_from(ds):
    from ..experiments.study import WindowStudy
    from ..intermittent.runs import WindowMap

    wm = WindowMap(ds["phi_on"].values, ds["w"].values, settings=json_attr(ds, "settings", {}))
    for i, n in enumerate(ds["controller"].values):
        n = str(n)
        wm.ratio[n], wm.predicted[n], wm.dist[n] = (ds[k].values[i] for k in ("ratio", "predicted", "dist"))
    iv = [tuple(a) for a in json_attr(ds, "ds_intervals", [])]

    def mask(phases):
        ph = np.mod(np.asarray(phases, float), 1.0)
        return np.any([(ph >= a) & (ph <= b) for a, b in iv], axis=0) if iv else np.zeros(ph.shape, bool)

    return WindowStudy(wm, iv, float(ds.attrs["ds_share"]), float(ds.attrs["period"]), mask)


GAIN_FIELDS = ("survived", "n_fall", "dist", "effort", "power", "predicted", "refused", "solver_stopped")


def gain_map_dataset(gs):
    """Figure 11 (flexgait.experiments.GainStudy): per unstable gain cell and controller."""
    xr = _xr()
    names = list(gs.results)
    data = {k: (("controller", "cell"), np.array([np.asarray(gs.results[n][k]) for n in names]).reshape(len(names), -1))
            for k in GAIN_FIELDS}
    for k in ("survived", "refused", "solver_stopped"):
        data[k] = (data[k][0], data[k][1].astype(np.int8))
    G = np.asarray(gs.gains, float).reshape(-1, 3)
    return xr.Dataset(
        dict(data, pd_max=(("cell",), np.asarray(gs.pd_max, float)), reach=(("cell",), np.asarray(gs.reach, float))),
        coords={"controller": np.array(names, dtype=str),
                "P_a": ("cell", G[:, 0], {"units": "N m/rad"}), "P_k": ("cell", G[:, 1], {"units": "N m/rad"}),
                "P_h": ("cell", G[:, 2], {"units": "N m/rad"})},
        attrs={"kind": "gain_map", "cycles": int(gs.cycles), "settings": json.dumps(_plain(gs.settings)),
               "axes": json.dumps(_plain(list(gs.axes)))})


def gain_study_from(ds):
    from ..experiments.study import GainStudy

    G = np.stack([ds["P_a"].values, ds["P_k"].values, ds["P_h"].values], axis=1)
    gs = GainStudy(G, ds["pd_max"].values, ds["reach"].values, tuple(np.asarray(a) for a in json_attr(ds, "axes")),
                   json_attr(ds, "settings", {}), int(ds.attrs["cycles"]))
    for i, n in enumerate(ds["controller"].values):
        r = {k: ds[k].values[i] for k in GAIN_FIELDS}
        for k in ("survived", "refused", "solver_stopped"):
            r[k] = r[k].astype(bool)
        gs.results[str(n)] = r
    return gs


def traces_dataset(traces: dict):
    """Figures 8-9: one run per controller from the paper's start (flexgait.experiments.Trace),
    padded with NaN to the longest (a fall ends a run early); ``n_samples`` per controller."""
    xr = _xr()
    names = list(traces)
    n = max(len(tr.t) for tr in traces.values())

    def pad(a, fill=np.nan):
        a = np.asarray(a, float)
        out = np.full((n,) + a.shape[1:], fill)
        out[:len(a)] = a
        return out

    first = traces[names[0]]
    return xr.Dataset(
        {"t": (("controller", "sample"), np.array([pad(traces[k].t) for k in names]), {"units": "s"}),
         "x": (("controller", "sample", "state"), np.array([pad(traces[k].x) for k in names])),
         "err": (("controller", "sample", "state"), np.array([pad(traces[k].err) for k in names])),
         "c_real": (("controller", "sample", "mode"), np.array([pad(np.real(traces[k].c)) for k in names])),
         "c_imag": (("controller", "sample", "mode"), np.array([pad(np.imag(traces[k].c)) for k in names])),
         "grf": (("controller", "sample", "foot"), np.array([pad(traces[k].grf) for k in names]), {"units": "N"}),
         "on": (("controller", "sample"), np.array([pad(traces[k].on, 0) for k in names]).astype(np.int8)),
         "multiplier_real": (("controller", "mode"), np.array([np.real(traces[k].multipliers) for k in names])),
         "multiplier_imag": (("controller", "mode"), np.array([np.imag(traces[k].multipliers) for k in names])),
         "n_samples": (("controller",), np.array([len(traces[k].t) for k in names])),
         "fall_time": (("controller",), np.array([traces[k].fall_time for k in names]), {"units": "s"}),
         "cycles": (("controller",), np.array([traces[k].run.cycles for k in names])),
         "run_dist": (("controller",), np.array([traces[k].run.dist for k in names])),
         "effort": (("controller",), np.array([traces[k].run.effort for k in names])),
         "power": (("controller",), np.array([traces[k].run.power for k in names]), {"units": "W"}),
         "P": (("controller",), np.array([traces[k].P for k in names]), {"units": "N m/rad"})},
        coords={"controller": np.array(names, dtype=str), "state": np.array(STATES, dtype=str),
                "foot": np.array(["left", "right"])},
        attrs={"kind": "traces", "period": float(first.period), "settings": json.dumps(_plain(first.settings)),
               "double_support": json.dumps(_plain(first.double_support))})


def traces_from(ds) -> dict:
    """{controller: Trace} back from traces_dataset (``run``: the outcome fields only)."""
    from types import SimpleNamespace

    from ..experiments.study import Trace

    out = {}
    settings = json_attr(ds, "settings", {})
    iv = [tuple(a) for a in json_attr(ds, "double_support", [])]
    for i, name in enumerate(ds["controller"].values):
        k = int(ds["n_samples"].values[i])
        t = ds["t"].values[i, :k]
        cyc = int(ds["cycles"].values[i])
        fall = float(ds["fall_time"].values[i])
        per = float(ds.attrs["period"])
        n_fall = int(np.floor(fall / per)) if np.isfinite(fall) else cyc
        run = SimpleNamespace(cycles=cyc, n_fall=n_fall, survived=n_fall >= cyc, dist=float(ds["run_dist"].values[i]),
                              effort=float(ds["effort"].values[i]), power=float(ds["power"].values[i]))
        c = ds["c_real"].values[i, :k]
        if np.any(ds["c_imag"].values[i, :k]):
            c = c + 1j * ds["c_imag"].values[i, :k]
        strobe = np.flatnonzero(np.isclose(np.mod(t + 1e-9, per), 0.0, atol=1e-6))
        m = ds["multiplier_real"].values[i] + 1j * ds["multiplier_imag"].values[i]
        out[str(name)] = Trace(str(name), float(ds["P"].values[i]), settings, t, ds["x"].values[i, :k],
                               ds["err"].values[i, :k], c, m, strobe, ds["grf"].values[i, :k],
                               ds["on"].values[i, :k].astype(bool), fall, run, per, iv)
    return out
