r"""The Markdown the viewer shows, parsed into blocks and inline runs (no imgui here).

What it reads is what the lesson files and `app.ui.formulas` write, not all of CommonMark:

- blocks, separated by blank lines: headings (`#`, `##`, `###`), displayed equations
  (`$$...$$`, over one or more lines), notes (`> `), list items (`- ` or `1. `, continued by
  the lines under them), tables (`| a | b |` rows, the `|---|` row under the header) and
  paragraphs (their lines joined);
- inline, in a paragraph, an item, a heading or a cell: `$...$` (LaTeX), `` `code` ``,
  `**bold**`, `*italic*` and backslash escapes (`\*`, `\$`, ...).

Anything else is shown as the text it is.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import lru_cache


@dataclass(frozen=True)
class Run:
    """A piece of inline text: text (bold and/or italic), code, or LaTeX."""

    kind: str  # "text", "code" or "math"
    text: str
    bold: bool = False
    italic: bool = False


@dataclass(frozen=True)
class Block:
    """kind: "h" (level 1-3), "eq" (text: the LaTeX), "note", "p", "li" (marker: "•" or
    "3."), or "table" (rows: the cells' Markdown, the header first)."""

    kind: str
    text: str = ""
    level: int = 0
    marker: str = ""
    rows: tuple[tuple[str, ...], ...] = field(default_factory=tuple)


_HEADING = re.compile(r"^(#{1,6})\s+(.*)$")
_ITEM = re.compile(r"^\s*([-*+]|\d+[.)])\s+(.*)$")
_RULE = re.compile(r"^\s*\|?\s*:?-{2,}:?\s*(\|\s*:?-{2,}:?\s*)*\|?\s*$")


def _cells(line: str) -> tuple[str, ...]:
    s = line.strip()
    if s.startswith("|"):
        s = s[1:]
    if s.endswith("|") and not s.endswith("\\|"):
        s = s[:-1]
    return tuple(c.strip() for c in re.split(r"(?<!\\)\|", s))


@lru_cache(maxsize=256)  # a frame draws the same texts again: parse each once
def blocks(markdown: str) -> tuple[Block, ...]:
    return tuple(_blocks(markdown))


def _blocks(markdown: str) -> list[Block]:
    out: list[Block] = []
    lines = markdown.strip("\n").splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        s = line.strip()
        if not s:
            i += 1
            continue
        m = _HEADING.match(s)
        if m:
            out.append(Block("h", m.group(2).strip(), level=min(len(m.group(1)), 3)))
            i += 1
            continue
        if s.startswith("$$"):
            tex = s
            while not (len(tex) >= 4 and tex.endswith("$$")) and i + 1 < len(lines) \
                    and lines[i + 1].strip():
                i += 1
                tex += " " + lines[i].strip()
            out.append(Block("eq", tex[2:-2].strip() if tex.endswith("$$") else tex[2:]))
            i += 1
            continue
        if s.startswith("|"):
            rows = []
            while i < len(lines) and lines[i].strip().startswith("|"):
                if not _RULE.match(lines[i]):
                    rows.append(_cells(lines[i]))
                i += 1
            out.append(Block("table", rows=tuple(rows)))
            continue
        m = _ITEM.match(line)
        if m:
            marker = "•" if m.group(1) in "-*+" else m.group(1)
            text = [m.group(2).strip()]
            i += 1
            while i < len(lines) and lines[i].strip() and not _ITEM.match(lines[i]) \
                    and not _HEADING.match(lines[i].strip()):
                text.append(lines[i].strip())
                i += 1
            out.append(Block("li", " ".join(text), marker=marker))
            continue
        kind = "note" if s.startswith(">") else "p"
        text = []
        while i < len(lines) and lines[i].strip():
            t = lines[i].strip()
            if text and (_HEADING.match(t) or _ITEM.match(lines[i]) or t.startswith("|")
                         or t.startswith("$$")):
                break
            text.append(t[1:].strip() if kind == "note" and t.startswith(">") else t)
            i += 1
        out.append(Block(kind, " ".join(text)))
    return out


@lru_cache(maxsize=4096)
def runs(text: str) -> tuple[Run, ...]:
    """The inline pieces of a paragraph's Markdown."""
    return tuple(_runs(text))


def _runs(text: str) -> list[Run]:
    out: list[Run] = []
    buf: list[str] = []
    bold = italic = False
    i, n = 0, len(text)

    def flush() -> None:
        if buf:
            out.append(Run("text", "".join(buf), bold, italic))
            buf.clear()

    while i < n:
        ch = text[i]
        if ch == "\\" and i + 1 < n and not text[i + 1].isalnum():
            buf.append(text[i + 1])
            i += 2
        elif ch in "$`":
            mark = "$$" if text.startswith("$$", i) else ch
            end = text.find(mark, i + len(mark))
            if end < 0:
                buf.append(ch)
                i += 1
                continue
            flush()
            body = text[i + len(mark):end]
            out.append(Run("math" if ch == "$" else "code", body.strip() if ch == "$" else body,
                           bold, italic))
            i = end + len(mark)
        elif text.startswith("**", i):
            flush()
            bold = not bold
            i += 2
        elif ch == "*" and (italic or (i + 1 < n and not text[i + 1].isspace())):
            flush()
            italic = not italic
            i += 1
        else:
            buf.append(ch)
            i += 1
    flush()
    return out


__all__ = ["Block", "Run", "blocks", "runs"]
