"""The registry: every ``flexgait`` subcommand by name, in the order ``flexgait --help`` lists
them. Each is a module with ``HELP`` (one line), ``SECTIONS`` (the study sections it reads, or
None for a command that takes files instead), optionally ``add_arguments(parser)``, and
``run(args, config) -> exit code``; a module with ``main(argv)`` instead parses its own flags."""

from __future__ import annotations

from . import (animate, design_gait, fit_gait, floquet, intermittent, report, reproduce, root_locus, simulate,
               stability_map)

COMMANDS = {
    "reproduce": reproduce,
    "simulate": simulate,
    "floquet": floquet,
    "stability-map": stability_map,
    "root-locus": root_locus,
    "intermittent": intermittent,
    "report": report,
    "animate": animate,
    "design-gait": design_gait,
    "fit-gait": fit_gait,
}

__all__ = ["COMMANDS"]
