"""A small document model rendered twice: self-contained HTML (figures embedded as base64
PNG, inline CSS, no network) and a Markdown summary (figures as PNG files beside it).

A document is a list of blocks: :class:`Heading`, :class:`Text`, :class:`Table`,
:class:`Image`. Tables hold strings already formatted by the caller.
"""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass
from typing import Sequence, Union


@dataclass(frozen=True)
class Heading:
    level: int
    text: str
    anchor: str = ""


@dataclass(frozen=True)
class Text:
    text: str
    note: bool = False
    """Rendered smaller and grey (a reading aid)."""


@dataclass(frozen=True)
class Table:
    columns: Sequence[str]
    rows: Sequence[Sequence[str]]
    caption: str = ""
    collapsed: bool = False
    """HTML: folded under its caption (<details>), for long reference tables."""


@dataclass(frozen=True)
class Image:
    png: bytes
    filename: str
    """Name of the PNG file beside the Markdown (``figures/<filename>``)."""
    caption: str = ""


Block = Union[Heading, Text, Table, Image]

_CSS = """
body { font-family: -apple-system, "Segoe UI", Helvetica, Arial, sans-serif; font-size: 14px;
       line-height: 1.45; color: #222; max-width: 1180px; margin: 1.5em auto; padding: 0 1em; }
h1 { font-size: 1.6em; border-bottom: 2px solid #0072B2; padding-bottom: .2em; }
h2 { font-size: 1.3em; margin-top: 2em; border-bottom: 1px solid #ccc; }
h3 { font-size: 1.08em; margin-top: 1.4em; }
table { border-collapse: collapse; margin: .6em 0 1.2em; font-size: 12.5px; }
th, td { border: 1px solid #ccc; padding: 3px 7px; text-align: left; vertical-align: top; }
th { background: #eef3f8; }
tr:nth-child(even) td { background: #fafafa; }
caption { caption-side: top; text-align: left; font-weight: 600; padding-bottom: .3em; }
figure { margin: 1em 0; }
figure img { max-width: 100%; border: 1px solid #eee; }
figcaption { font-size: 12.5px; color: #444; margin-top: .3em; }
p.note { font-size: 12.5px; color: #555; }
nav ul { columns: 2; }
details { margin: .6em 0 1.2em; }
summary { font-weight: 600; cursor: pointer; }
"""


def to_html(title: str, blocks: Sequence[Block]) -> str:
    """The document as one self-contained HTML page."""
    parts = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
             f"<title>{html.escape(title)}</title>", f"<style>{_CSS}</style></head><body>",
             f"<h1>{html.escape(title)}</h1>"]
    toc = [b for b in blocks if isinstance(b, Heading) and b.level == 2 and b.anchor]
    if toc:
        parts.append("<nav><ul>" + "".join(f'<li><a href="#{b.anchor}">{html.escape(b.text)}</a></li>' for b in toc)
                     + "</ul></nav>")
    for block in blocks:
        if isinstance(block, Heading):
            anchor = f' id="{html.escape(block.anchor)}"' if block.anchor else ""
            parts.append(f"<h{block.level}{anchor}>{html.escape(block.text)}</h{block.level}>")
        elif isinstance(block, Text):
            cls = ' class="note"' if block.note else ""
            parts.append(f"<p{cls}>{html.escape(block.text)}</p>")
        elif isinstance(block, Table):
            head = "".join(f"<th>{html.escape(c)}</th>" for c in block.columns)
            body = "".join("<tr>" + "".join(f"<td>{html.escape(str(v))}</td>" for v in row) + "</tr>"
                           for row in block.rows)
            if block.collapsed:
                summary = html.escape(block.caption or "table")
                parts.append(f"<details><summary>{summary} ({len(block.rows)} rows)</summary><table><thead><tr>"
                             f"{head}</tr></thead><tbody>{body}</tbody></table></details>")
                continue
            caption = f"<caption>{html.escape(block.caption)}</caption>" if block.caption else ""
            parts.append(f"<table>{caption}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")
        elif isinstance(block, Image):
            data = base64.b64encode(block.png).decode("ascii")
            caption = f"<figcaption>{html.escape(block.caption)}</figcaption>" if block.caption else ""
            parts.append(f'<figure><img alt="{html.escape(block.caption or block.filename)}" '
                         f'src="data:image/png;base64,{data}">{caption}</figure>')
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def _md_cell(value: str) -> str:
    return str(value).replace("|", "\\|").replace("\n", " ")


def to_markdown(title: str, blocks: Sequence[Block], figure_dir: str = "figures") -> str:
    """The document as Markdown; images link to ``<figure_dir>/<filename>``."""
    lines = [f"# {title}", ""]
    for block in blocks:
        if isinstance(block, Heading):
            lines += ["#" * block.level + " " + block.text, ""]
        elif isinstance(block, Text):
            lines += [f"*{block.text}*" if block.note else block.text, ""]
        elif isinstance(block, Table):
            if block.caption:
                lines += [f"**{block.caption}**", ""]
            lines.append("| " + " | ".join(_md_cell(c) for c in block.columns) + " |")
            lines.append("|" + "|".join("---" for _ in block.columns) + "|")
            lines += ["| " + " | ".join(_md_cell(v) for v in row) + " |" for row in block.rows]
            lines.append("")
        elif isinstance(block, Image):
            lines += [f"![{block.caption or block.filename}]({figure_dir}/{block.filename})", ""]
            if block.caption:
                lines += [f"*{block.caption}*", ""]
    return "\n".join(lines).rstrip() + "\n"
