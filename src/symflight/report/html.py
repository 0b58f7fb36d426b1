"""The report as one self-contained HTML page (figures embedded as base64 PNG)."""

from __future__ import annotations

import base64
from collections.abc import Mapping
from html import escape
from typing import Any

from symflight.report.content import Bullets, FigureRef, Heading, Paragraph, Table, document

__all__ = ["render_html", "CSS"]

CSS = """
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; color: #1b1b1b;
       max-width: 1120px; margin: 2em auto; padding: 0 1.2em; line-height: 1.45; }
h1 { font-size: 1.7em; border-bottom: 2px solid #1f5fa8; padding-bottom: .2em; }
h2 { font-size: 1.3em; margin-top: 1.8em; border-bottom: 1px solid #c8d3e0; }
h3 { font-size: 1.08em; margin-top: 1.3em; }
table { border-collapse: collapse; margin: .6em 0 1em; font-size: .9em; }
th, td { border: 1px solid #d4d9e0; padding: .25em .6em; vertical-align: top; }
th { background: #eef2f7; text-align: left; }
td.r { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.matrix td, table.matrix th { font-family: "DejaVu Sans Mono", monospace;
                                   font-size: .95em; }
table.matrix td:first-child { background: #eef2f7; font-weight: bold; }
caption { caption-side: bottom; font-size: .85em; color: #555; text-align: left;
          padding-top: .3em; }
tr.level1 td { background: #e3f3dc; } tr.level2 td { background: #fdf6d3; }
tr.level3 td { background: #fde3c8; } tr.level4 td, tr.bad td { background: #f9d6d6; }
p.summary { font-size: 1.05em; background: #f3f6fa; border-left: 4px solid #1f5fa8;
            padding: .4em .8em; margin: .5em 0; }
p.summary.level1 { border-left-color: #3c9a3c; } p.summary.level2 { border-left-color: #d4a800; }
p.summary.level3 { border-left-color: #e67e22; } p.summary.level4 { border-left-color: #c0392b; }
p.note { background: #fafafa; border-left: 3px solid #bbb; padding: .3em .8em; }
p.small, figcaption { font-size: .85em; color: #555; }
ul.warning { color: #8a1c1c; }
figure { margin: 1em 0 1.6em; } figure img { max-width: 100%; border: 1px solid #e3e3e3; }
figure.small { display: inline-block; width: 48%; vertical-align: top; margin-right: 1%; }
"""


def _table(block: Table) -> str:
    align = block.align or ("l" + "r" * (len(block.header) - 1))
    cls = f' class="{block.kind}"' if block.kind else ""
    parts = [f"<table{cls}>"]
    if block.caption:
        parts.append(f"<caption>{escape(block.caption)}</caption>")
    parts.append(
        "<thead><tr>"
        + "".join(f"<th>{escape(h)}</th>" for h in block.header)
        + "</tr></thead><tbody>"
    )
    for i, row in enumerate(block.rows):
        kind = block.row_kinds[i] if i < len(block.row_kinds) and block.row_kinds[i] else ""
        tr = f'<tr class="{kind}">' if kind else "<tr>"
        cells = []
        for j, cell in enumerate(row):
            a = align[j] if j < len(align) else "r"
            text = escape(cell).replace("Level ", "Level\u00a0")  # keep "Level 1" on one line
            cells.append(f'<td class="r">{text}</td>' if a == "r" else f"<td>{text}</td>")
        parts.append(tr + "".join(cells) + "</tr>")
    parts.append("</tbody></table>")
    return "\n".join(parts)


def render_html(data: dict[str, Any], images: Mapping[str, bytes]) -> str:
    """HTML of the report dict; ``images`` maps figure names to PNG bytes (embedded)."""
    body: list[str] = []
    for block in document(data):
        if isinstance(block, Heading):
            anchor = f' id="{escape(block.anchor)}"' if block.anchor else ""
            body.append(f"<h{block.level}{anchor}>{escape(block.text)}</h{block.level}>")
        elif isinstance(block, Paragraph):
            cls = f' class="{escape(block.kind)}"' if block.kind else ""
            body.append(f"<p{cls}>{escape(block.text)}</p>")
        elif isinstance(block, Bullets):
            if block.items:
                cls = f' class="{escape(block.kind)}"' if block.kind else ""
                body.append(
                    f"<ul{cls}>" + "".join(f"<li>{escape(i)}</li>" for i in block.items) + "</ul>"
                )
        elif isinstance(block, Table):
            body.append(_table(block))
        elif isinstance(block, FigureRef):
            png = images.get(block.name)
            if png is None:
                src = escape(block.file)
            else:
                src = "data:image/png;base64," + base64.b64encode(png).decode("ascii")
            cls = ' class="small"' if block.name.startswith("phasor_") else ""
            body.append(
                f'<figure{cls} id="fig-{escape(block.name)}"><img src="{src}" '
                f'alt="{escape(block.title)}"><figcaption>{escape(block.caption)}</figcaption>'
                "</figure>"
            )
    title = escape(f"Dynamic stability report — {data['aircraft']}")
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f'<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{title}</title>\n<style>{CSS}</style>\n</head>\n<body>\n"
        + "\n".join(body)
        + "\n</body>\n</html>\n"
    )
