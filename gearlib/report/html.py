"""The HTML page: :class:`HtmlReport` collects headings, paragraphs, figures and tables, and
renders them into the page skeleton ``gearlib/templates/page.html.j2`` (its stylesheet included).

A report is one HTML file with its figures embedded as base64 PNG and its tables as HTML, and
no reference to anything outside the file (no CDN, no stylesheet, no script), so it opens
offline. ``write`` saves it atomically, optionally with each figure as a PNG beside it (for
Snakemake's own report).
"""

from __future__ import annotations

import base64
import html
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from gearlib import __version__
from gearlib.core.io import atomic_path
from gearlib.core import templates
from gearlib.report.figures.common import figure_png


def plain_text(markdown: str) -> str:
    """The words of a Markdown paragraph or list as one line of plain text: list items run on,
    code marks and ``*emphasis*`` marks dropped (a ``*`` inside a name such as NA4* stays)."""
    text = markdown.replace("\n- ", " ").replace("\n", " ").replace("`", "")
    return re.sub(r"(?<![\w*])\*(\w[^*]*?)\*(?![\w*])", r"\1", text)


def format_cell(value: Any, digits: int = 4) -> str:
    """A table cell: floats to ``digits`` significant digits, anything else as ``str``."""
    if isinstance(value, (float, np.floating)):
        return f"{value:.{digits}g}" if math.isfinite(value) else str(value)
    return str(value)


@dataclass
class HtmlReport:
    """An HTML page assembled from headings, paragraphs, figures and tables.

    Attributes
    ----------
    title : str
        Page title.
    parts : list of str
        The page's body, one HTML fragment per heading, paragraph, figure or table (each
        escaped when it is added).
    figures : dict of str to bytes
        PNG bytes of each figure by name, in insertion order.
    tables : dict of str to DataFrame
        Each table by name.
    """

    title: str
    parts: list[str] = field(default_factory=list)
    figures: dict[str, bytes] = field(default_factory=dict)
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)

    def heading(self, text: str, level: int = 2) -> None:
        """Add a section heading."""
        self.parts.append(f"<h{level}>{html.escape(text)}</h{level}>")

    def paragraph(self, text: str, note: bool = False) -> None:
        """Add a paragraph of plain text (escaped); ``note`` highlights it."""
        cls = ' class="note"' if note else ""
        self.parts.append(f"<p{cls}>{html.escape(text)}</p>")

    def figure(self, name: str, fig: Figure, caption: str) -> None:
        """Embed ``fig`` as a base64 PNG under ``id="fig-<name>"``."""
        if name in self.figures:
            raise ValueError(f"figure {name!r} is already in the report")
        png = figure_png(fig)
        self.figures[name] = png
        data = base64.b64encode(png).decode("ascii")
        self.parts.append(
            f'<figure id="fig-{name}"><img alt="{html.escape(name)}" '
            f'src="data:image/png;base64,{data}"><figcaption><b>{html.escape(name)}.</b> '
            f"{html.escape(caption)}</figcaption></figure>"
        )

    def table(self, name: str, df: pd.DataFrame, caption: str, index: bool = False,
              collapsed: bool = False) -> None:
        """Add ``df`` as an HTML table under ``id="table-<name>"`` (folded if ``collapsed``), in a box
        that scrolls sideways if the table is wider than the page."""
        if name in self.tables:
            raise ValueError(f"table {name!r} is already in the report")
        self.tables[name] = df
        body = df.to_html(index=index, border=0, float_format=format_cell,
                          na_rep="—", escape=True)
        body = body.replace("<table", f'<table id="table-{name}"', 1)
        body = body.replace(">", f"><caption>{html.escape(caption)}</caption>", 1)
        # a table wider than the page scrolls inside its box instead of running off the page
        body = f'<div class="table-scroll">{body}</div>'
        if collapsed:
            body = (f"<details><summary>{html.escape(caption)} ({len(df)} rows)</summary>{body}"
                    "</details>")
        self.parts.append(body)

    def render(self) -> str:
        """The whole page as one string (``gearlib/templates/page.html.j2``)."""
        return templates.render("page.html.j2", title=self.title, body="\n".join(self.parts),
                                version=__version__)

    def write(self, path: str | Path, figure_dir: str | Path | None = None) -> Path:
        """Write the page atomically; with ``figure_dir``, also each figure as ``<name>.png``."""
        path = Path(path)
        if figure_dir is not None:
            for name, png in self.figures.items():
                target = Path(figure_dir) / f"{name}.png"
                with atomic_path(target) as tmp:
                    tmp.write_bytes(png)
        with atomic_path(path) as tmp:
            tmp.write_text(self.render(), encoding="utf-8")
        return path
