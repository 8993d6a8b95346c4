"""What a finished study says, read from its result files alone: the figures of each result
(``figures``), the paper's seven claims with the rules that decide them (``claims``), and the
reproduction report in Markdown and HTML (``document``)."""

from __future__ import annotations

from .claims import CLAIM_TITLES, claim_rows, intermittent_claims
from .claims_page import CLAIMS_PAGE, claim_titles, claims_text
from .document import energetics_rows, load_folder, write_report
from .figures import FIGURES, animate_result, figures_of, model_of, save_figures

__all__ = ["CLAIM_TITLES", "CLAIMS_PAGE", "claim_titles", "claims_text", "claim_rows", "intermittent_claims",
           "energetics_rows", "load_folder", "write_report",
           "FIGURES", "figures_of", "model_of", "save_figures", "animate_result"]
