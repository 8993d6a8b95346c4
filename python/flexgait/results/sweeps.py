"""Sweeps cut into cells, run on a concurrent.futures executor — local worker processes by
default, a Dask distributed cluster on request — and stored cell by cell, so that an interrupted
sweep resumes where it stopped and loses no finished cell.

The store is a folder of one ``.cell`` file per finished cell (a checksum line, then the
arrays as ``.npz``) beside a ``manifest.json`` naming the study it belongs to and the contents of its
input files. Per-cell files rather than a Zarr store: the driver (never a worker)
writes each file whole under a temporary name and renames it, so a kill at any instant leaves
only whole cells; workers need no access to the driver's disk (a Dask cluster elsewhere), and no
dependency beyond NumPy. The finished sweep becomes one NetCDF file (flexgait.results) and the
folder is removed.

Cells are computed independently, each in one thread, so a sweep's numbers do not depend on the
executor or the number of workers.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import shutil
import signal
import sys
import threading
import time
from concurrent.futures import FIRST_COMPLETED, Future, wait

import numpy as np

from ..core.checks import choice, count

__all__ = ["Executor", "CellStore", "run_cells", "SweepInterrupted", "SweepFailed", "context", "with_context",
           "install_context", "stability_map_cell",
           "window_cell", "gain_cell", "structure_cell"]


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C during a sweep: ``done`` of ``total`` cells are in ``folder``; the same call resumes."""

    def __init__(self, message, done=0, total=0, folder=""):
        super().__init__(message)
        self.done, self.total, self.folder = done, total, folder


class SweepFailed(RuntimeError):
    """A cell failed or a worker died; the finished cells are kept for a rerun."""


# --- the executor -------------------------------------------------------------------------------

# How often a worker looks whether its driver is still there (s): a driver killed by SIGKILL
# cannot stop its workers, so they stop themselves.
WATCH_DRIVER_S = 0.5


def _die_with(driver: int) -> None:
    """Ends this worker process when the driver (pid ``driver``) dies, however it dies: on
    Linux the kernel's parent-death signal (at once, even while a cell holds the GIL in the
    core), everywhere a thread that polls the parent pid."""
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            PR_SET_PDEATHSIG = 1
            ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        except (OSError, AttributeError):  # pragma: no cover - no prctl: the thread below still watches
            pass
    if os.getppid() != driver:  # the driver died before the signal was armed
        os._exit(1)

    def watch():
        while os.getppid() == driver:
            time.sleep(WATCH_DRIVER_S)
        os._exit(1)

    threading.Thread(target=watch, name="flexgait-driver-watch", daemon=True).start()


def _worker_start(preload, driver: int):
    # Ctrl-C is the driver's: it stops the sweep and keeps the cells; a worker that caught it
    # would die mid-cell and break the pool with a traceback per process.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with(driver)
    if preload is not None:
        preload[0](*preload[1])


class _Inline:
    """The executor of a single-process run: each submit runs at once in this process."""

    def submit(self, fn, *args):
        f = Future()
        try:
            f.set_result(fn(*args))
        except KeyboardInterrupt:
            raise
        except BaseException as err:  # noqa: BLE001 - handed to the caller through the future
            f.set_exception(err)
        return f

    def shutdown(self, wait=True, cancel_futures=False):
        pass


class Executor:
    """A context manager giving a concurrent.futures-style executor:

    - ``workers`` local processes (0: every core; 1: this process alone);
    - ``scheduler="tcp://host:8786"``: the Dask distributed cluster at that address;
    - ``dask="local"``: a Dask LocalCluster of ``workers`` single-threaded processes.

    ``preload``: (fn, args) each worker runs before its first cell (with_context: the driver's
    model and x_r, so that workers need not find the orbit again)."""

    def __init__(self, workers: int = 0, scheduler: str = "", dask: str = "", preload=None):
        workers = count(workers, "workers", 0)
        choice(dask, "dask", ("", "local"))
        if not isinstance(scheduler, str):
            raise TypeError(f"scheduler must be a Dask scheduler's address ('' for none), got {type(scheduler).__name__}")
        self.workers = workers or os.cpu_count() or 1
        self.scheduler, self.dask = scheduler, dask
        self.preload = preload  # (fn, args) run once in each worker before its first cell
        self._client = self._cluster = self._pool = None

    @property
    def kind(self) -> str:
        if self.scheduler:
            return f"Dask scheduler {self.scheduler}"
        if self.dask:
            return f"Dask LocalCluster, {self.workers} workers"
        return "this process" if self.workers == 1 else f"{self.workers} local processes"

    def __enter__(self):
        if self.scheduler or self.dask:
            try:
                from distributed import Client, LocalCluster
            except ModuleNotFoundError:
                raise SweepFailed("a Dask cluster needs the 'distributed' package: pip install 'dask[distributed]'") from None
            if self.scheduler:
                try:
                    self._client = Client(self.scheduler, timeout="10s")
                except (OSError, TimeoutError, ValueError) as err:
                    raise SweepFailed(f"cannot reach the Dask scheduler {self.scheduler!r}: {err}") from None
            else:
                self._cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1, processes=True,
                                             dashboard_address=None, silence_logs=40)
                self._client = Client(self._cluster)
            if self.preload is not None:
                self._client.run(self.preload[0], *self.preload[1])  # the workers there now; later ones build it
            self._pool = self._client.get_executor()
        elif self.workers == 1:
            self._pool = _Inline()
        else:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            # spawn: the parent may run threads (the core's parallel maps), which fork does not copy safely
            self._pool = ProcessPoolExecutor(self.workers, mp_context=multiprocessing.get_context("spawn"),
                                             initializer=_worker_start, initargs=(self.preload, os.getpid()))
        return self._pool

    def terminate(self, pending=()):
        """Stops the workers now (Ctrl-C, a failure): running cells are abandoned. The futures of
        a process pool are not cancelled here: its manager thread fails them itself when the
        workers die, and a cancelled one makes it raise InvalidStateError."""
        procs = getattr(self._pool, "_processes", None)
        if procs is None:  # Dask: cancelling is how its cells stop
            for fut in pending:
                fut.cancel()
            return
        for p in list(procs.values()):
            try:
                p.terminate()
            except (OSError, AttributeError):
                pass

    def __exit__(self, *exc):
        if self._pool is not None:
            try:
                self._pool.shutdown(wait=exc[0] is None, cancel_futures=True)
            except TypeError:  # Dask's executor has no cancel_futures
                self._pool.shutdown(wait=exc[0] is None)
        if self._client is not None:
            self._client.close()
        if self._cluster is not None:
            self._cluster.close()
        return False


# --- the store ----------------------------------------------------------------------------------

class CellStore:
    """A folder of finished cells of one study (``key``: anything JSON-serialisable that
    determines the cells' values — the resolved settings and the SHA-256 of every file read,
    results.input_files). Opening a folder written for another key discards its cells, saying
    what changed, so a resumed sweep never mixes two studies' cells; a cell file that cannot be
    read or belongs to another store is set aside (``.damaged``) and computed again. The folder
    is held (results.locks.FolderLock) while the store is open."""

    def __init__(self, folder: str, key, log=None):
        self.folder = os.fspath(folder)
        self.key = json.dumps(key, sort_keys=True, default=str)
        self.digest = hashlib.sha256(self.key.encode()).hexdigest()[:16]
        self.log = log or (lambda text: print(text, file=sys.stderr, flush=True))
        from .locks import LOCK_INFO, FolderLock

        # held before its manifest is read: a run that finds another's cells stale must not
        # delete them while that run is still writing
        self.lock = FolderLock(self.folder, "a sweep's cell store")
        manifest = os.path.join(self.folder, "manifest.json")
        if os.path.isfile(manifest):
            try:
                with open(manifest) as fh:
                    old = json.load(fh)
            except (OSError, ValueError) as err:
                old = {"unreadable": str(err)}
            if not isinstance(old, dict) or old.get("digest") != self.digest:
                self.log(f"{self.folder}: its cells were computed for other inputs ({_changed(old, key)}); computing "
                         "them again")
                for f in os.listdir(self.folder):  # the files, not the folder: the lock is on the folder
                    if f != LOCK_INFO:
                        path = os.path.join(self.folder, f)
                        shutil.rmtree(path) if os.path.isdir(path) else os.remove(path)
        if not os.path.isfile(manifest):
            with open(manifest + ".part", "w") as fh:
                json.dump({"digest": self.digest, "key": json.loads(self.key)}, fh, indent=1)
            os.replace(manifest + ".part", manifest)

    def _path(self, cell_id: str) -> str:
        return os.path.join(self.folder, f"{cell_id}{CELL_SUFFIX}")

    def done(self) -> set:
        return {f[:-len(CELL_SUFFIX)] for f in os.listdir(self.folder) if f.endswith(CELL_SUFFIX)}

    def write(self, cell_id: str, values: dict) -> None:
        """Stores a cell: a line with the SHA-256 of the rest, then the arrays as .npz (the zip's
        own CRC leaves its headers unchecked)."""
        buf = io.BytesIO()
        np.savez(buf, **{k: np.asarray(v) for k, v in values.items()}, **{_STORE: np.array(self.digest)})
        body = buf.getvalue()
        tmp = self._path(cell_id) + ".part"
        with open(tmp, "wb") as fh:
            fh.write(_CELL_HEADER + hashlib.sha256(body).hexdigest().encode() + b"\n" + body)
        os.replace(tmp, self._path(cell_id))

    def read(self, cell_id: str) -> dict:
        """The values of a stored cell; DamagedFile naming the file if any byte of it changed
        (its checksum), it is cut short, or it belongs to another store."""
        from .files import DamagedFile

        path = self._path(cell_id)
        with open(path, "rb") as fh:
            data = fh.read()
        head, _, body = data.partition(b"\n")
        if not head.startswith(_CELL_HEADER) or head[len(_CELL_HEADER):] != hashlib.sha256(body).hexdigest().encode():
            raise DamagedFile(f"{path}: its contents do not match its checksum (damaged or cut short)")
        try:
            with np.load(io.BytesIO(body)) as z:
                values = {k: z[k] for k in z.files}
        except Exception as err:  # noqa: BLE001 - checked bytes that NumPy cannot read: another writer's
            raise DamagedFile(f"{path}: {type(err).__name__}: {err}") from None
        if str(values.pop(_STORE, "")) != self.digest:
            raise DamagedFile(f"{path}: a cell of another store")
        return values

    def check(self) -> list:
        """Reads every stored cell; each that cannot be read is renamed ``.damaged`` (reported
        through ``log``) so that it is computed again. Returns the set-aside cells' ids."""
        from .files import DamagedFile

        bad = []
        for cid in sorted(self.done()):
            try:
                self.read(cid)
            except DamagedFile as err:
                os.replace(self._path(cid), self._path(cid) + ".damaged")
                self.log(f"damaged cell set aside and computed again: {err}")
                bad.append(cid)
        return bad

    def remove(self) -> None:
        self.lock.release()
        shutil.rmtree(self.folder, ignore_errors=True)


CELL_SUFFIX = ".cell"
_STORE = "__flexgait_store__"  # each cell file names its store: a cell copied from another is refused
_CELL_HEADER = b"flexgait cell; sha256 of the bytes after this line: "


def _changed(old, key) -> str:
    """What differs between a manifest's key and ``key``: the top-level entries, and the input
    files by name."""
    if not isinstance(old, dict) or "key" not in old:
        return "its manifest is unreadable" if isinstance(old, dict) and "unreadable" in old else "no manifest key"
    before, now = old["key"], json.loads(json.dumps(key, sort_keys=True, default=str))
    if not isinstance(before, dict) or not isinstance(now, dict):
        return "another study"
    diff = []
    for k in sorted(set(before) | set(now)):
        if before.get(k) == now.get(k):
            continue
        if k == "inputs" and isinstance(before.get(k), dict) and isinstance(now.get(k), dict):
            for f in sorted(set(before[k]) | set(now[k])):
                if before[k].get(f) != now[k].get(f):
                    diff.append(f"the contents of {f} = {(now[k].get(f) or before[k].get(f))['path']}")
        else:
            diff.append(k)
    return "changed: " + ", ".join(diff) if diff else "another study"


def run_cells(task, cells, store: CellStore, executor: Executor, progress: bool = True, label: str = "cells") -> dict:
    """Runs ``task(*args)`` for every (cell_id, args) of ``cells`` not yet in ``store``, writing
    each result (a dict of arrays) as it arrives; returns {cell_id: result} for every cell.

    Ctrl-C raises SweepInterrupted after stopping the workers (the stored cells stay); a cell's
    exception or a dead worker raises SweepFailed naming it."""
    cells = list(cells)
    store.check()
    done = store.done()
    todo = [(cid, args) for cid, args in cells if cid not in done]
    total = len(cells)
    bar = None
    if progress and todo:
        from tqdm import tqdm

        bar = tqdm(total=total, initial=total - len(todo), desc=label, unit="cell", file=sys.stderr,
                   dynamic_ncols=True, leave=False, disable=None)  # None: no bar when stderr is not a terminal
    try:
        with executor as pool:
            pending = {}

            def collect(fut):
                cid = pending.pop(fut)
                try:
                    values = fut.result()
                except KeyboardInterrupt:
                    raise
                except Exception as err:  # noqa: BLE001 - reported with the cell's name
                    if type(err).__name__ == "BrokenProcessPool":
                        raise SweepFailed(f"a worker process died ({err}); {len(store.done())} of {total} "
                                          f"{label} are stored in {store.folder}: run again to resume") from None
                    raise SweepFailed(f"cell {cid} failed: {type(err).__name__}: {err}") from None
                store.write(cid, values)
                if bar is not None:
                    bar.update(1)

            try:
                for cid, args in todo:
                    fut = pool.submit(task, *args)
                    pending[fut] = cid
                    if isinstance(pool, _Inline):  # computed already: store it before the next one starts
                        collect(fut)
                while pending:
                    finished, _ = wait(list(pending), timeout=0.2, return_when=FIRST_COMPLETED)
                    for fut in finished:
                        collect(fut)
            except KeyboardInterrupt:
                executor.terminate(list(pending))
                n = len(store.done())
                raise SweepInterrupted(f"interrupted: {n} of {total} {label} are stored in {store.folder}; run the "
                                       "same command again to resume", n, total, store.folder) from None
            except SweepFailed:
                executor.terminate()
                raise
    finally:
        if bar is not None:
            bar.close()
    return {cid: store.read(cid) for cid, _ in cells}


# --- what a worker computes ------------------------------------------------------------------------

_CONTEXTS: dict = {}


class StudyContext:
    """The model, gait, constraint orbit and x_r of a study, and its variational grid, built on
    first use: a plain simulation never needs the grid, a Floquet cell always does."""

    def __init__(self, spec: dict, model, reference, orbit, cycle):
        self.spec, self.model, self.reference, self.orbit, self.cycle = spec, model, reference, orbit, cycle
        self._grid = None

    @property
    def grid(self):
        if self._grid is None:
            from .. import _core

            self._grid = _core.variational_grid(self.model, self.cycle, float(self.spec.get("phi0", 0.0)),
                                                int(self.spec.get("steps", _core.VARIATIONAL_GRID_STEPS)))
        return self._grid


def context(spec: dict) -> StudyContext:
    """The model, gait, constraint orbit and x_r of ``spec`` (parameters, gait, speed,
    hat_samples, phi0, steps) and its variational grid (on first use), built once per process
    and reused by its cells."""
    key = json.dumps(dict(spec, files=_spec_files(spec)), sort_keys=True)
    if key not in _CONTEXTS:
        from .. import _core, gait
        from ..core import make_model

        model = make_model(spec.get("parameters") or None)
        ref = gait.gait_from_argument(model, spec.get("gait") or None)
        orbit = gait.constraint_orbit(model, ref, start_speed=float(spec.get("speed", 0.0)))
        if not orbit.converged:
            raise RuntimeError(f"no periodic orbit of the constraint model: {orbit.message}")
        cycle = gait.reference_cycle(model, ref, orbit, samples=int(spec.get("hat_samples", _core.REFERENCE_SAMPLES)))
        _CONTEXTS.clear()  # one study per worker at a time: keep memory flat
        _CONTEXTS[key] = StudyContext(spec, model, ref, orbit, cycle)
    return _CONTEXTS[key]


def _spec_files(spec: dict) -> dict:
    """The contents (SHA-256) of the gait and parameter files of ``spec``: a file changed since
    the context was built gives another context, never the stale one."""
    from ..gait.registry import gait_file
    from .files import input_files

    return input_files({"parameters": spec.get("parameters") or None, "gait": gait_file(spec.get("gait") or None)})


def install_context(spec: dict, payload: bytes) -> None:
    """Makes the pickled (model, reference, x_r) of ``spec`` this process's context (its
    variational grid built here on first use): what with_context sends to every worker."""
    import pickle

    model, ref, cycle = pickle.loads(payload)
    _CONTEXTS.clear()
    _CONTEXTS[json.dumps(dict(spec, files=_spec_files(spec)), sort_keys=True)] = StudyContext(spec, model, ref, None,
                                                                                              cycle)


def with_context(spec: dict):
    """The ``preload`` of an Executor whose cells use context(spec): built once here, sent to
    each worker pickled (about 0.5 MB) instead of every worker finding the orbit again."""
    import pickle

    ctx = context(spec)
    return install_context, (spec, pickle.dumps((ctx.model, ctx.reference, ctx.cycle)))


def stability_map_cell(spec: dict, Pa: float, Pk, Ph, D: float) -> dict:
    """One Pa plane of a stability map: max multipliers over Pk x Ph (one thread)."""
    from .. import _core

    ctx = context(spec)
    values, _ = _core.max_multiplier_map(ctx.grid, np.array([Pa], float), np.asarray(Pk, float),
                                         np.asarray(Ph, float), float(D), 1)
    return {"max_multiplier": values[0]}


def window_cell(spec: dict, controller: str, P, D: float, phi_on: float, w, settings: dict, cycles: int,
                method: str) -> dict:
    """One phi_on row of figure 10 for one controller: N_fall / cycles and dist of each w
    (flexgait.intermittent.window_run) and the linear prediction of the row
    (flexgait.intermittent.linear_window_map, one thread)."""
    from ..intermittent import linear_window_map, window_run

    ctx = context(spec)
    kind, _, basis = controller.partition("-")
    predicted = linear_window_map(ctx.model, ctx.cycle, P, D, [phi_on], w, kind, settings["P_plus"],
                                  settings["D_plus"], basis or "onset", grid=ctx.grid, workers=1)[0]
    rows = [window_run(ctx.model, ctx.cycle, controller, P, D, settings["P_plus"], settings["D_plus"], phi_on, ww,
                       cycles, method) for ww in w]
    return {"ratio": np.array([r[0] for r in rows]), "predicted": predicted, "dist": np.array([r[1] for r in rows])}


def gain_cell(spec: dict, controller: str, gains, D: float, settings: dict, cycles: int, method: str,
              pd_max: float) -> dict:
    """One unstable gain set of figure 11 for one controller (intermittent_study.gain_run)."""
    from ..experiments.study import gain_run

    ctx = context(spec)
    return gain_run(ctx.model, ctx.cycle, ctx.grid, controller, np.asarray(gains, float), D, settings, cycles, method,
                    pd_max)


def structure_cell(spec: dict, gait: str, parameters: dict, D: float, criticality: bool) -> dict:
    """One configuration of a structure map (experiments.structure.structure_point) on the
    body of ``spec``, as its JSON record."""
    from ..experiments.structure import point_record, structure_point

    p = structure_point(gait, parameters, D, criticality, spec.get("parameters") or None)
    return {"record": np.array(json.dumps(point_record(p)))}
