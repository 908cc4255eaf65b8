"""Text taken from docstrings, for the reports: reStructuredText inline markup made readable.

``literal`` becomes code (HTML) or plain text, *emphasis* italics (HTML) or plain text, a role
such as :func:`name` or :class:`~pkg.Name` its name, and line breaks single spaces.
"""

from __future__ import annotations

import math
import re

from markupsafe import Markup, escape

_ROLE = re.compile(r":[a-z]+:`~?([^`]+)`")
_LITERAL = re.compile(r"``(.+?)``")
_EMPHASIS = re.compile(r"(?<![\w*])\*(?=\S)([^*]+?)(?<=\S)\*(?![\w*])")


def _roles(text: str) -> str:
    return _ROLE.sub(lambda m: "``" + m.group(1).rsplit(".", 1)[-1] + "``", text)


def doc_text(text: str) -> str:
    """Plain text: literals, emphasis and roles without their markup."""
    return "".join(_EMPHASIS.sub(r"\1", p) if k % 2 == 0 else p
                   for k, p in enumerate(_LITERAL.split(_roles(" ".join(text.split())))))


def doc_markdown(text: str) -> str:
    """Markdown for a table cell: literals in backticks, ``|`` escaped."""
    return _LITERAL.sub(r"`\1`", _roles(" ".join(text.split()))).replace("|", "\\|")


def doc_html(text: str) -> Markup:
    """HTML: literals as ``<code>``, everything else escaped."""
    parts = _LITERAL.split(_roles(" ".join(text.split())))
    return Markup("".join(f"<code>{escape(p)}</code>" if k % 2 else _EMPHASIS.sub(r"<em>\1</em>", str(escape(p)))
                          for k, p in enumerate(parts)))


def number_text(x: float | None, digits: int = 4) -> str:
    """A number for a table cell: ``digits`` significant digits, ``inf`` / ``-inf``, empty for
    None or NaN."""
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    if isinstance(x, float) and math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.{digits}g}"
