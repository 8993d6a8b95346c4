"""The core's option classes (SimulationOptions, MonodromyOptions, OrbitOptions) as keyword
arguments: one copy-and-set rule and one docstring table, both read from the C++ option lists
(the X-macros of include/flexgait/*/options.hpp)."""

from __future__ import annotations

import pickle

__all__ = ["with_options", "options_table"]


def with_options(cls, options, values: dict, caller: str):
    """A copy of ``options`` (an instance of the option class ``cls``, or None for its defaults)
    with ``values`` set; an unknown name is a TypeError naming ``caller`` and the known ones. The
    option classes' own setters check types and ranges."""
    if options is not None and not isinstance(options, cls):
        raise TypeError(f"{caller}: options must be a {cls.__name__} or None, got {type(options).__name__}")
    opt = cls() if options is None else pickle.loads(pickle.dumps(options))
    names = {n for n, v in vars(cls).items() if isinstance(v, property)}  # every field is a property
    for key, value in values.items():
        if key not in names:
            raise TypeError(f"{caller}: unknown option '{key}'; options are {', '.join(sorted(names))}")
        setattr(opt, key, value)
    return opt


def options_table(info) -> str:
    """The fields of an option class (its ``info()``) as docstring lines: name, meaning, unit, default."""
    lines = []
    for i in info:
        default = bool(i["default"]) if i["type"] == "bool" else (int(i["default"]) if i["type"] in ("int", "long") else i["default"])
        lines.append(f"{i['name']} : {i['description']} [{i['unit']}], default {default!r}")
    return "\n    ".join(lines)
