"""Marked sections of a generated Markdown file: one writer's part of a page that another writer rewrites.

A section is the text between ``<!-- NAME: begin -->`` and ``<!-- NAME: end -->``. Its writer replaces it in
place (`write_marked`); a writer that regenerates the whole page (``socialmdp evaluate --docs``) first takes
every marked section of the old page (`marked_sections`) and puts them back, so that neither loses the
other's work.
"""

from __future__ import annotations

import re
from pathlib import Path

from socialmdp.atomic import write_text_atomic

_SECTION = re.compile(r"<!-- (?P<name>[\w.-]+): begin -->\n.*?<!-- (?P=name): end -->\n?", re.S)


def markers(name: str) -> tuple[str, str]:
    """The begin and end markers of section ``name``; ValueError for a name the markers cannot hold."""
    if not re.fullmatch(r"[\w.-]+", name):
        raise ValueError(f"section name must be letters, digits, '_', '.' or '-', got {name!r}")
    return f"<!-- {name}: begin -->", f"<!-- {name}: end -->"


def marked(name: str, text: str) -> str:
    """``text`` between the markers of section ``name``, ending in a newline."""
    begin, end = markers(name)
    return f"{begin}\n{text.rstrip()}\n{end}\n"


def marked_sections(page: str) -> list[str]:
    """Every marked section of ``page``, markers included, in page order."""
    return [m.group(0) if m.group(0).endswith("\n") else m.group(0) + "\n" for m in _SECTION.finditer(page)]


def write_marked(path: Path, name: str, text: str) -> Path:
    """Writes ``text`` as section ``name`` of the page at ``path``: in place of its last version, else
    appended (the page created if missing)."""
    path = Path(path)
    old = path.read_text(encoding="utf-8") if path.is_file() else ""
    begin, end = markers(name)
    block = marked(name, text)
    if begin in old and end in old:
        head, _, rest = old.partition(begin)
        new = head + block + rest.partition(end)[2].lstrip("\n")
    else:
        new = old + ("\n" if old and not old.endswith("\n\n") else "") + block
    return write_text_atomic(path, new)
