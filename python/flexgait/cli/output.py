"""The output folder of a study command: results/*.nc, figures/ and the cell stores of sweeps."""

from __future__ import annotations

import os
import time

from .. import results
from ..report import save_figures
from . import study
from .errors import check_writable_dir

__all__ = ["Output"]


class Output:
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
            for f in save_figures(ds, os.path.join(self.folder, "figures"), name, self.svg):
                print(f"figure: {f}")
        return path

    def cells(self, name: str) -> str:
        return os.path.join(self.folder, f"{name}.cells")
