#!/usr/bin/env bash
# The documentation site: the pages of docs/ (the README as the front page) and an API reference
# page per subpackage from the docstrings, built by Sphinx into build/docs/ (open
# build/docs/index.html). Warnings are errors. Imports the in-tree package when its extension is
# built in python/flexgait/, else the installed one. Always a fresh build (-E): an incremental one
# would not repeat the warnings of pages it skips. Extra arguments go to sphinx-build.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -c "import sphinx, myst_parser" 2>/dev/null ||
  python3 -m pip install -q --disable-pip-version-check -r requirements-docs.txt
if compgen -G "python/flexgait/_core*" >/dev/null; then
  export PYTHONPATH="$PWD/python${PYTHONPATH:+:$PYTHONPATH}"
fi
# MPLBACKEND: the plots modules import matplotlib, and no display is needed to read docstrings
MPLBACKEND=Agg python3 -m sphinx -b html -E -W --keep-going -q -d build/docs-doctrees docs build/docs "$@"
echo "docs: build/docs/index.html"
