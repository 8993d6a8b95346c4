"""Sphinx configuration of flexgait's documentation site (built by scripts/docs.sh into build/docs/).

The pages are the Markdown files of docs/ (through MyST) with the README as the front page; the
API reference (docs/api/) is autodoc over the installed or in-tree package: one page per
subpackage, its public names (``__all__``) first, then each module's names that the subpackage
does not re-export. The build must be free of warnings (-W)."""

from __future__ import annotations

import importlib
import inspect
import pathlib
import pkgutil
import re
import sys

from docutils import nodes
from docutils.parsers.rst import directives
from docutils.statemachine import StringList
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

DOCS = pathlib.Path(__file__).resolve().parent
ROOT = DOCS.parent

try:  # the installed package, or the in-tree one on PYTHONPATH (scripts/docs.sh decides)
    import flexgait
except ImportError:  # the checkout's own, when its extension is built in place
    if list((ROOT / "python" / "flexgait").glob("_core*")):
        sys.path.insert(0, str(ROOT / "python"))
    import flexgait

project = "flexgait"
author = "the flexgait authors"
copyright = "the flexgait authors"  # noqa: A001 - Sphinx's name
release = version = flexgait.__version__

extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon", "myst_parser"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build"]
templates_path: list = []

# -- MyST: the pages are GitHub Markdown; links like floquet.md#below-the-edge resolve to the heading
myst_heading_anchors = 4
myst_enable_extensions = ["colon_fence"]

# -- autodoc: docstrings are prose in the project's voice, signatures from the code (the pybind11
# extension's from the first line of its docstrings)
autodoc_default_options = {"member-order": "bysource", "undoc-members": True}
autodoc_typehints = "signature"
autodoc_docstring_signature = True
autodoc_mock_imports: list = []
# napoleon reads the few "Returns:" / "Args:" sections; the rest is plain prose
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_rtype = False
napoleon_custom_sections = None
add_module_names = False
python_use_unqualified_type_names = True
# unresolved type names (numpy, the C++ core's classes in signatures) are not errors
nitpicky = False

html_theme = "alabaster"
html_title = f"flexgait {release}"
html_static_path: list = []
html_theme_options = {
    "description": "a seven-link biped, Floquet stability and intermittent control (Fu et al. 2014)",
    "fixed_sidebar": False,
    "page_width": "1180px",
    "sidebar_width": "250px",
    "body_max_width": "none",
}
html_sidebars = {"**": ["about.html", "navigation.html", "relations.html", "searchbox.html"]}
html_show_sourcelink = False
html_copy_source = False

# -- The docstrings are plain prose (``literals`` and ``::`` blocks aside), not reST: |x - x_r|
# would be a substitution, results/*.nc the start of an emphasis, "name: text" with its
# continuation indented a definition list cut short. This reads them as prose.
_LITERAL = re.compile(r"``.+?``")
_EMPHASIS = re.compile(r"(?<![\w\\*])(\*\*?)(?=\S)[^*]*?(?<=\S)\1(?![\w*])")
_BULLET = re.compile(r"^([-*+] |\d+[.)] |:)")


def _escape(text: str) -> str:
    out, pos = [], 0
    for m in _LITERAL.finditer(text):
        out.append(_escape_plain(text[pos:m.start()]))
        out.append(m.group(0))
        pos = m.end()
    out.append(_escape_plain(text[pos:]))
    return "".join(out)


def _escape_plain(text: str) -> str:
    text = text.replace("|", "\\|")
    keep = [m.span() for m in _EMPHASIS.finditer(text)]
    return "".join("\\*" if c == "*" and not any(a <= i < b for a, b in keep) else c for i, c in enumerate(text))


def _indent(line: str) -> int:
    return len(line) - len(line.lstrip())


def prose_to_rest(lines: list) -> list:
    """A prose docstring's lines as reST: ``|`` and stray ``*`` escaped, a paragraph of
    "name: text" lines with hanging continuations made a bullet list; literal blocks (after
    ``::``) and ``literals`` untouched."""
    out: list = []
    i, literal_indent = 0, None
    while i < len(lines):
        line = lines[i]
        if literal_indent is not None:
            if line.strip() and _indent(line) <= literal_indent:
                literal_indent = None
            else:
                out.append(line)
                i += 1
                continue
        if not line.strip():
            out.append(line)
            i += 1
            continue
        j = i
        while j < len(lines) and lines[j].strip() and not (j > i and lines[j - 1].rstrip().endswith("::")):
            j += 1
        para = lines[i:j]
        base = _indent(para[0])
        hanging = any(_indent(x) > base for x in para[1:])
        marked = False  # the item began with its own list marker: its continuation stays as written
        for x in para:
            text = _escape(x)
            if hanging and _indent(x) <= base:
                marked = bool(_BULLET.match(x.strip()))
                text = text if marked else " " * base + "- " + text.strip()
            elif hanging and not marked:
                text = " " * (base + 2) + text.strip()
            out.append(text)
        if para[-1].rstrip().endswith("::"):
            literal_indent = base
        i = j
    return out


_ATTRIBUTE_LINES: dict = {}


def _prose(app, what, name, obj, options, lines):
    type_doc = (inspect.getdoc(type(obj)) or "").strip().splitlines() if what == "data" else []
    if type_doc and lines and (lines[0].strip() == type_doc[0].strip() or lines[0].startswith(type(obj).__name__ + "(")):
        lines[:] = []  # a constant (an array, a tuple) has no docstring of its own: not its type's
    lines[:] = prose_to_rest(lines)
    if what in ("attribute", "data", "property"):
        _ATTRIBUTE_LINES[name] = list(lines)


def _attribute_prose(app, what, name, obj, options, lines):
    """After napoleon: it reads an attribute's first line as "type: description", and ours are
    prose ("gait period T for ... (0: the law's own period) [s]"), so attributes keep theirs."""
    if what in ("attribute", "data", "property") and name in _ATTRIBUTE_LINES:
        lines[:] = _ATTRIBUTE_LINES[name]


# pybind11 writes the extension's signatures with typing's protocols; the reader wants the types
_SIGNATURE_TYPES = [
    (re.compile(r"(typing\.)?Annotated\[numpy\.typing\.ArrayLike, numpy\.float64\]"), "array_like"),
    (re.compile(r'(typing\.)?Annotated\[numpy\.typing\.NDArray\[numpy\.float64\](?:, "\[([^\]]*)\]")?\]'),
     lambda m: f"ndarray[{m.group(2)}]" if m.group(2) else "ndarray"),
    (re.compile(r"(typing\.)?SupportsFloat \| (typing\.)?SupportsIndex"), "float"),
    (re.compile(r"(typing\.)?SupportsInt \| (typing\.)?SupportsIndex"), "int"),
    (re.compile(r"\bflexgait(\._core\.|::)"), ""),
    (re.compile(r"\btyping\."), ""),
]


def _signature(app, what, name, obj, options, signature, return_annotation):
    def clean(text):
        if text:
            for pattern, repl in _SIGNATURE_TYPES:
                text = pattern.sub(repl, text)
        return text

    return clean(signature), clean(return_annotation)


# -- One place for each name: a name is documented in the lowest layer that exports it (the layer
# that owns it, docs/architecture.md), and a module's member that its subpackage re-exports on the
# subpackage (where users import it), not again under the module.
LAYERS = ["flexgait." + n for n in ("core", "gait", "protocol", "floquet", "intermittent", "experiments", "design",
                                    "results", "plots", "report", "cli")]
_current_module: list = [""]


def _remember_module(app, what, name, obj, options, lines):
    if what == "module":
        _current_module[0] = name


def _exports(package: str, name: str, obj) -> bool:
    try:
        pkg = importlib.import_module(package)
    except ImportError:
        return False
    return name in getattr(pkg, "__all__", ()) and getattr(pkg, name, None) is obj


def _skip_reexported(app, what, name, obj, skip, options):
    module = _current_module[0]
    if what != "module" or not module.startswith("flexgait."):
        return None
    layer = ".".join(module.split(".")[:2])
    lower = LAYERS[:LAYERS.index(layer)] if layer in LAYERS else []
    if any(_exports(p, name, obj) for p in lower):
        return True
    if module != layer and _exports(module.rpartition(".")[0], name, obj):
        return True
    return None


def _is_data(obj) -> bool:
    return not (inspect.ismodule(obj) or inspect.isclass(obj) or callable(obj))


class PackageDirective(SphinxDirective):
    """``.. flexgait-package:: flexgait.gait``: the subpackage's docstring and public names, then
    every module under it (found on import, so a new module is documented without editing a page)."""

    required_arguments = 1
    option_spec = {"exclude": directives.unchanged, "members": directives.unchanged}

    def run(self):
        name = self.arguments[0]
        pkg = importlib.import_module(name)
        exclude = set(self.options.get("exclude", "").split())
        lines = [f".. automodule:: {name}", f"   :members: {self.options.get('members', '')}".rstrip(), ""]
        # automodule documents a package's imported constants only where they are assigned; the
        # subpackage's own (its __all__, those of a lower layer aside) are listed here
        lower = LAYERS[:LAYERS.index(name)] if name in LAYERS else []
        constants = [n for n in getattr(pkg, "__all__", ()) if _is_data(getattr(pkg, n, None))
                     and not any(_exports(p, n, getattr(pkg, n)) for p in lower)]
        if constants:
            lines += [".. rubric:: Constants", ""]
        for n in constants:
            lines.append(f".. autodata:: {name}.{n}")
            if len(repr(getattr(pkg, n))) > 160:
                lines.append("   :no-value:")
            lines.append("")
        subs = [m.name for m in pkgutil.walk_packages(pkg.__path__, prefix=name + ".")
                if m.name.rpartition(".")[2] not in exclude and not m.name.rpartition(".")[2].startswith("_")]
        for sub in subs:
            title = sub[len("flexgait."):]
            lines += [title, "-" * len(title), "", f".. automodule:: {sub}", "   :members:"]
            if sub.rpartition(".")[2] in getattr(importlib.import_module(sub.rpartition(".")[0]), "__all__", ()):
                lines.append("   :no-index:")  # a module named as a function it exports (core.simulate)
            lines.append("")
        node = nodes.section()  # a container: the generated sections become the page's own
        node.document = self.state.document
        nested_parse_with_titles(self.state, StringList(lines, source=f"<flexgait-package {name}>"), node)
        return node.children


def setup(app):
    app.add_directive("flexgait-package", PackageDirective)
    app.connect("autodoc-process-docstring", _prose, priority=400)  # before napoleon (500)
    app.connect("autodoc-process-docstring", _attribute_prose, priority=600)
    app.connect("autodoc-process-signature", _signature)
    app.connect("autodoc-process-docstring", _remember_module)
    app.connect("autodoc-skip-member", _skip_reexported)
