"""The output folder of a study command: results/*.nc, figures/ and the cell stores of sweeps."""

from __future__ import annotations

import os
import time

from .. import results
from ..report import save_figures
from ..results.locks import FolderInUse, FolderLock
from . import study
from .errors import InputError, check_writable_dir

__all__ = ["Output", "hold"]


def hold(folder: str, option: str, command: str) -> FolderLock:
    """The output folder, created if needed and held for this run: a second run into it is an
    InputError naming the run that holds it."""
    check_writable_dir(folder, option)
    try:
        return FolderLock(folder, f"flexgait {command}")
    except FolderInUse as err:
        raise InputError(f"{option}: {err}") from None


def provenance(config: dict, toml: str, wall_time: float, command: str) -> dict:
    """results.provenance of a command's result: its configuration, the input files' digests and
    the body's parameter values."""
    from . import experiments

    return results.provenance(toml, wall_time, command, inputs=experiments.input_files(config),
                              body=experiments.body(config))


class Output:
    """The output folder of a command (held while it runs): its result files and figures/."""

    def __init__(self, config: dict, args, command: str):
        self.folder = config["output"]["folder"]
        self.lock = hold(self.folder, "output.folder", command)
        self.config, self.command, self.t0 = config, command, time.time()
        self.toml = study.to_toml(config)
        self.svg = config["output"]["svg"]
        self.quiet = getattr(args, "quiet", False)

    def save(self, ds, name: str, figures: bool = True) -> str:
        path = results.save(ds, os.path.join(self.folder, f"{name}.nc"),
                            **provenance(self.config, self.toml, time.time() - self.t0, f"flexgait {self.command}"))
        print(f"result: {path}")
        if figures and self.config["output"]["figures"]:
            for f in save_figures(ds, os.path.join(self.folder, "figures"), name, self.svg):
                print(f"figure: {f}")
        return path

    def cells(self, name: str) -> str:
        return os.path.join(self.folder, f"{name}.cells")
