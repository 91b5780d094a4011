"""Documents from templates: one Jinja2 environment for the card, the summaries and the HTML pages.

A document is a template in ``gearlib/templates/`` plus a small function that builds its
context, so its prose is read in one place and the data it shows are tested apart. HTML
templates (``*.html.j2``) are autoescaped; Markdown templates (``*.md.j2``) are not, since
Markdown is not HTML. An undefined name in a template is an error, not an empty string.
"""

from __future__ import annotations

from typing import Any, Iterable, Sequence

import jinja2


def markdown_table(header: Sequence[Any], rows: Iterable[Sequence[Any]]) -> str:
    """A pipe table: the header, a ``---`` rule per column, one line per row (no trailing newline)."""
    lines = ["| " + " | ".join(str(c) for c in header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


_ENV = jinja2.Environment(
    loader=jinja2.PackageLoader("gearlib", "templates"),
    autoescape=jinja2.select_autoescape(enabled_extensions=("html.j2",), default_for_string=False),
    undefined=jinja2.StrictUndefined,
    keep_trailing_newline=True,
)
_ENV.filters["markdown_table"] = markdown_table


def render(name: str, **context: Any) -> str:
    """The template ``gearlib/templates/<name>`` rendered with ``context``."""
    return _ENV.get_template(name).render(**context)
