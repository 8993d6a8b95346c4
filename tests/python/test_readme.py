"""Every Python block of the README runs as written (in one namespace, in order), its command-line
tour runs in full, and every ``flexgait`` command line of README.md and docs/**/*.md is valid."""

import pathlib
import re

import pytest

README = pathlib.Path(__file__).resolve().parents[2] / "README.md"


def test_readme_python_blocks_run():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert len(blocks) >= 2
    namespace = {}
    for block in blocks:
        exec(compile(block, str(README), "exec"), namespace)
    assert namespace["res"].status == "success"
    ns = namespace
    assert ns["fl"].stable and ns["smc"].base.P[3] == ns["protocol"].p_analogue() == 190.0
    # the values the README's comments state
    assert ns["it"].linear_monodromy(ns["model"], ns["cycle"], ns["smc"]).max_multiplier == pytest.approx(0.279, abs=1e-3)


def test_readme_command_line_tour_runs(tmp_path):
    """Each line of the README's tour, as written, in a fresh folder (``flexgait`` is the
    installed console script or, from the source tree, python -m flexgait)."""
    import shlex
    import shutil
    import subprocess
    import sys

    block = re.search(r"<!-- tour -->\n```bash\n(.*?)```", README.read_text(), flags=re.S).group(1)
    lines = [ln.strip() for ln in block.splitlines() if ln.strip()]
    assert len(lines) >= 5
    exe = shutil.which("flexgait", path=str(pathlib.Path(sys.executable).parent))
    for line in lines:
        argv = shlex.split(line, comments=True)
        if argv[0] == "flexgait":
            argv = ([exe] if exe else [sys.executable, "-m", "flexgait"]) + argv[1:]
        elif argv[0] == "python3":
            argv[0] = sys.executable
        r = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert r.returncode == 0, (line, r.stderr)
    assert (tmp_path / "tour" / "walk.gif").is_file()
    assert (tmp_path / "tour" / "redrawn" / "fig3_stability_map.png").is_file()


# --- every command line of the docs -------------------------------------------------------------

ROOT = README.parent
DOC_PAGES = [README] + sorted((ROOT / "docs").rglob("*.md"))
SHELL_FENCES = ("bash", "sh", "shell", "")
# a synopsis's optional group, "[--flag VALUE ...]": a bracket that opens a word with a flag
# (a TOML list such as below_edge.P=[900,800] follows "=", never a space)
_OPTIONAL = re.compile(r"(?<!\S)\[(-[^\[\]]*)\]")


def _doc_commands(page):
    """(line, text) of every command line starting with ``flexgait `` inside a ```bash, ```sh or
    plain fenced block of ``page``. A line ending in a backslash continues on the next; so does a
    line indented deeper than the command (a synopsis spread over lines)."""
    found, lang, cmd = [], None, None
    for n, raw in enumerate(page.read_text().splitlines(), 1):
        fence = re.match(r"\s*(```+|~~~+)\s*([\w+-]*)", raw)
        if fence:
            if cmd:
                found.append(cmd[:2])
                cmd = None
            lang = None if lang is not None else fence.group(2).lower()
            continue
        if lang not in SHELL_FENCES:
            continue
        indent = len(raw) - len(raw.lstrip())
        if cmd and raw.strip() and (cmd[2] or indent > cmd[3]):
            cmd[1] += " " + raw.strip().rstrip("\\")
            cmd[2] = raw.rstrip().endswith("\\")
            continue
        if cmd:
            found.append(cmd[:2])
            cmd = None
        if raw.strip().startswith("flexgait "):
            cmd = [n, raw.strip().rstrip("\\"), raw.rstrip().endswith("\\"), indent]
    if cmd:
        found.append(cmd[:2])
    return [tuple(c) for c in found]


def shlex_split(text):
    import shlex

    return shlex.split(text, comments=True)


def _doc_command_lines():
    return [(page, n, text) for page in DOC_PAGES for n, text in _doc_commands(page)]


def test_doc_command_lines_are_found():
    """The collector sees the command lines of every page that has them: each registered command
    is shown somewhere, and the README's tour among them."""
    from flexgait.cli.commands import COMMANDS

    lines = _doc_command_lines()
    assert len(lines) >= 40
    shown = {shlex_split(text)[1] for _, _, text in lines}
    assert set(COMMANDS) <= shown, set(COMMANDS) - shown
    assert any(page == README and "--out tour" in text for page, _, text in lines)


def _file_ok(value, written) -> bool:
    """A file a doc names: a path with a folder in it is a file of the repository (relative to
    its root) or one an earlier line of the same page writes; a bare name (``my_gait.json``,
    ``samples.csv``) is the reader's own file, or an earlier line's output."""
    if "/" not in value:
        return True
    path = pathlib.Path(value)
    target = (path if path.is_absolute() else ROOT / path).resolve()
    return target.exists() or any(target == w or w in target.parents for w in written)


def test_every_docs_command_line_is_valid(monkeypatch, capsys):
    """Every ``flexgait ...`` line in a shell block of README.md and docs/**/*.md (docs/cli/ and
    docs/optimize.md included) is a valid command: the study it names resolves, so every key,
    value and study file in the docs exists and passes its rule.

    How: a study command (one with SECTIONS) runs in this process through flexgait.cli.main with
    ``--print-config`` appended: that resolves the study file and every ``--set`` (unknown key,
    bad value: exit 2) and prints the configuration, then exits before the command computes or
    writes anything. So it runs from the repository root — the docs' relative paths
    (examples/studies/*.toml, python/flexgait/data/...) are written against it — with nothing to
    redirect: no ``--out`` folder or ``-o`` file is created (the test checks the root's listing is
    unchanged). On top of what the command checks, each ``--set`` key must be one the command
    reads (resolve accepts any known key; a key of another section would be silently ignored),
    and every file a resolved key names (the keys with a file layout: body.parameters, gait.name,
    compare.*) must be a shipped gait's name or exist (_file_ok). A command that takes files
    instead of a study (report, animate, fit-gait) has its arguments parsed by its own parser
    (flags, their values, the required ones), and fit-gait's samples file is checked as above;
    report and animate read results that other lines produce, which the README's tour (above)
    runs in full. A synopsis's optional groups, ``[--flag VALUE]``, are left out of the parsed
    line and each flag in them must be one the command has. Milliseconds per line."""
    import argparse

    from flexgait import cli
    from flexgait.cli import study
    from flexgait.cli.commands import COMMANDS
    from flexgait.core import toml
    from flexgait.gait.registry import NAMED_GAITS

    monkeypatch.chdir(ROOT)
    before = sorted(p.name for p in ROOT.iterdir())
    subparsers = next(a for a in cli.parser()._actions if isinstance(a, argparse._SubParsersAction)).choices
    files = {s.key for s in study.settings() if s.layout}
    failures, written, page_of_written = [], set(), None
    for page, n, text in _doc_command_lines():
        where = f"{page.relative_to(ROOT)}:{n}: {text}"
        if page != page_of_written:
            written, page_of_written = set(), page
        groups = _OPTIONAL.findall(text)
        argv = shlex_split(_OPTIONAL.sub(" ", text))[1:]
        name = argv[0] if argv else ""
        if name not in COMMANDS:
            failures.append(f"{where}\n    no command {name!r}")
            continue
        options = subparsers[name]._option_string_actions
        for g in groups:
            for flag in re.findall(r"(?<!\S)(--?[A-Za-z][\w-]*)", g):
                if flag not in options:
                    failures.append(f"{where}\n    {flag} (in [{g}]) is not a flag of flexgait {name}")
        sections = COMMANDS[name].SECTIONS
        capsys.readouterr()
        if sections:
            try:
                code = cli.main(argv + ["--print-config"])
            except SystemExit as err:  # argparse: an unknown flag or a bad flag value
                code = err.code
            out, err = capsys.readouterr()
            if code != 0:
                failures.append(f"{where}\n    exit {code}: {err.strip()}")
                continue
            keys = {s.key for s in study.of(sections)}
            for i, a in enumerate(argv):
                item = argv[i + 1] if a == "--set" and i + 1 < len(argv) else a[6:] if a.startswith("--set=") else None
                if item is not None and item.partition("=")[0].strip() not in keys:
                    failures.append(f"{where}\n    flexgait {name} does not read {item.partition('=')[0]!r}")
            config = toml.loads(out)
            for key in sorted(files & keys):
                sec, k = key.split(".")
                values = config[sec][k]
                for v in values if isinstance(values, list) else [values]:
                    if v and not (key in ("gait.name", "compare.gaits") and v in NAMED_GAITS) and not _file_ok(v, written):
                        failures.append(f"{where}\n    {key} = {v!r}: no such file in the repository")
        else:
            try:
                args = cli.parser().parse_args(argv)
            except SystemExit as err:
                failures.append(f"{where}\n    exit {err.code}: {capsys.readouterr().err.strip()}")
                continue
            samples = getattr(args, "samples", None) if name == "fit-gait" else None
            if samples and not _file_ok(samples, written):
                failures.append(f"{where}\n    {samples!r}: no such file in the repository")
        for i, a in enumerate(argv[:-1]):  # what this line writes, for the lines after it
            if a in ("--out", "-o", "--output"):
                written.add((ROOT / argv[i + 1]).resolve())
    assert sorted(p.name for p in ROOT.iterdir()) == before
    assert not failures, "\n".join(failures)
