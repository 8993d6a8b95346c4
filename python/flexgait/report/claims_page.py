"""The claims page: the paper's seven claims in our words, each with the paper's numbers, what
flexgait measures and the rule that decides it (docs/claims.md in the repository; the text is
``claims.md`` beside this module, so it ships in the wheel)."""

from __future__ import annotations

import re
from importlib import resources

__all__ = ["CLAIMS_PAGE", "claims_text", "claim_titles"]

CLAIMS_PAGE = "claims.md"  # beside this module, in the package

_HEADING = re.compile(r"^## (\d)\. (.+)$", re.MULTILINE)


def claims_text() -> str:
    """The claims page (Markdown), as shipped with the package."""
    return resources.files(__package__).joinpath(CLAIMS_PAGE).read_text(encoding="utf-8")


def claim_titles() -> dict[int, str]:
    """{1: title, ..., 7: title}: the headings of the claims page, one line per claim."""
    titles = {int(n): t.strip() for n, t in _HEADING.findall(claims_text())}
    if sorted(titles) != list(range(1, 8)):
        raise ValueError(f"the claims page must have headings '## 1.' to '## 7.', found {sorted(titles)}")
    return titles
