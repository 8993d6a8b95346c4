"""Results that outlive the process: self-describing result files (NetCDF through xarray: every
simulation, analysis and sweep with its configuration and provenance, ``files``) and sweeps cut
into cells that resume after Ctrl-C and run on local processes or a Dask cluster (``sweeps``)."""

from __future__ import annotations

from . import sweeps
from .files import (GAIN_FIELDS, KINDS, continuation_dataset, continuation_from, structure_dataset, structure_from, DamagedFile, file_sha256, input_files, verify_file, floquet_dataset, gain_map_dataset, gain_study_from, git_commit, json_attr, load, provenance,
                    root_locus_dataset, root_locus_from, save, simulation_dataset, stability_map_dataset,
                    stability_map_from, traces_dataset, traces_from, window_map_dataset, window_study_from)

__all__ = ["KINDS", "GAIN_FIELDS", "DamagedFile", "file_sha256", "input_files", "verify_file", "save", "load", "provenance", "git_commit", "json_attr", "simulation_dataset", "floquet_dataset",
           "stability_map_dataset", "stability_map_from", "root_locus_dataset", "root_locus_from",
           "window_map_dataset", "window_study_from", "gain_map_dataset", "gain_study_from", "traces_dataset",
           "traces_from", "continuation_dataset", "continuation_from", "structure_dataset", "structure_from", "sweeps"]
