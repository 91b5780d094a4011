"""The documents' template environment: Markdown tables, escaping only in HTML, no silent blanks."""

import jinja2
import pytest

from gearlib.core import templates


def test_markdown_table_has_a_rule_per_column():
    assert templates.markdown_table(["a", "b"], [(1, "x"), (2.5, "y")]) == "| a | b |\n|---|---|\n| 1 | x |\n| 2.5 | y |"


def test_html_templates_escape_and_markdown_ones_do_not():
    env = templates._ENV
    assert env.autoescape("page.html.j2") and not env.autoescape("card.md.j2")
    assert env.from_string("{{ v }}").render(v="<b>") == "<b>"  # a string template is Markdown


def test_an_undefined_name_is_an_error():
    with pytest.raises(jinja2.UndefinedError):
        templates._ENV.from_string("{{ missing }}").render()
