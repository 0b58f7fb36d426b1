"""The report as Markdown (GitHub-flavoured tables; figures linked as PNG files)."""

from __future__ import annotations

from typing import Any

from symflight.report.content import Bullets, FigureRef, Heading, Paragraph, Table, document

__all__ = ["render_markdown"]


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _table(block: Table) -> list[str]:
    align = block.align or ("l" + "r" * (len(block.header) - 1))
    sep = ["---:" if a == "r" else ":---" for a in align]
    lines = [
        "| " + " | ".join(_cell(h) for h in block.header) + " |",
        "| " + " | ".join(sep) + " |",
    ]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in block.rows]
    if block.caption:
        lines += ["", f"*{block.caption}*"]
    return lines


def render_markdown(data: dict[str, Any]) -> str:
    """Markdown of the report dict (figures linked by their ``file`` names)."""
    out: list[str] = []
    for block in document(data):
        if isinstance(block, Heading):
            out += ["#" * block.level + " " + block.text, ""]
        elif isinstance(block, Paragraph):
            text = block.text
            if block.kind.startswith("summary"):
                text = f"**{text}**"
            elif block.kind == "note":
                text = "> " + text
            elif block.kind == "small":
                text = f"*{text}*"
            out += [text, ""]
        elif isinstance(block, Bullets):
            if block.items:
                out += [f"- {item}" for item in block.items] + [""]
        elif isinstance(block, Table):
            out += _table(block) + [""]
        elif isinstance(block, FigureRef):
            out += [f"![{block.title}]({block.file})", "", f"*{block.caption}*", ""]
    return "\n".join(out).rstrip() + "\n"
