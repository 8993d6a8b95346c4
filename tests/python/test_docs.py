"""docs/model.md lists every parameter with its default, unit and rule."""

import pathlib
import re

import flexgait as fg

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "model.md"


def test_parameter_table_matches_the_library():
    rows = {}
    for line in DOC.read_text().splitlines():
        m = re.match(r"\| `(\w+)` \| ([^|]+) \| ([^|]+) \| ([^|]+) \| ([^|]+) \| ([^|]+) \|$", line)
        if m and m.group(1) in {i["name"] for i in fg.parameter_info()} and m.group(5).strip() in (">= 0", "> 0"):
            rows[m.group(1)] = [g.strip() for g in m.groups()[1:]]
    rules = {"positive": "> 0", "nonnegative": ">= 0"}
    for info in fg.parameter_info():
        assert info["name"] in rows, f"docs/model.md is missing parameter {info['name']}"
        default, unit, symbol, rule, description = rows[info["name"]]
        assert float(default) == info["default"], info["name"]
        assert unit == info["unit"] and symbol == info["paper_symbol"], info["name"]
        assert rule == rules[info["rule"]] and description == info["description"], info["name"]
    assert len(rows) == len(fg.parameter_info())
