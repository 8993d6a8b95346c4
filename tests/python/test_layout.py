"""The package's layout rules (docs/architecture.md) that lint-imports does not check: `python -m
flexgait` is the only entry point (no module has an ``if __name__ == "__main__"`` block), and no
module grows past MAX_LINES (a module that does is split by what it owns)."""

from __future__ import annotations

import ast
import pathlib

import pytest

PACKAGE = pathlib.Path(__file__).resolve().parents[2] / "python" / "flexgait"
MAX_LINES = 650  # docs/architecture.md: "about 600 lines"
MODULES = sorted(PACKAGE.rglob("*.py"))


def _name(path: pathlib.Path) -> str:
    return str(path.relative_to(PACKAGE.parent))


def _is_main_guard(node: ast.AST) -> bool:
    """``if __name__ == "__main__":`` (either side, == or in)."""
    if not isinstance(node, ast.If) or not isinstance(node.test, ast.Compare):
        return False
    parts = [node.test.left, *node.test.comparators]
    names = any(isinstance(p, ast.Name) and p.id == "__name__" for p in parts)
    main = any(isinstance(p, ast.Constant) and p.value == "__main__" for p in parts)
    return names and main


def test_the_package_is_found():
    assert (PACKAGE / "__init__.py").is_file() and len(MODULES) > 20, PACKAGE


@pytest.mark.parametrize("path", MODULES, ids=_name)
def test_no_main_block(path):
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    guards = [n.lineno for n in ast.walk(tree) if _is_main_guard(n)]
    assert not guards, (f"{_name(path)}:{guards[0]}: an `if __name__ == \"__main__\"` block; the only entry point is "
                        "`python -m flexgait` (flexgait/__main__.py, a subcommand in flexgait/cli/commands)")


@pytest.mark.parametrize("path", MODULES, ids=_name)
def test_module_size(path):
    lines = len(path.read_text(encoding="utf-8").splitlines())
    assert lines <= MAX_LINES, f"{_name(path)} has {lines} lines (at most {MAX_LINES}): split it by what it owns"
