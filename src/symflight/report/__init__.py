"""The dynamic-stability report: one flight condition, the whole answer.

* :mod:`.data` -- :func:`stability_report` (every number, as a JSON-ready dict)
  and :func:`build_report` (the same plus the core objects and time responses);
* :mod:`.figures` -- the matplotlib figures (Agg, PNG);
* :mod:`.content` -- the document (headings, tables, notes) built from the dict;
* :mod:`.html`, :mod:`.markdown` -- its two renderings;
* :mod:`.writers` -- :func:`write_report` writes HTML, Markdown, JSON, PNG, CSV.

>>> from symflight.report import stability_report
>>> data = stability_report("aircraft/a310.yaml", {"V": 250, "H": 4000})
>>> [v["level"] for v in data["flying_qualities"]["verdicts"]]
[1, 1, 1]
"""

from __future__ import annotations

from typing import Any

__all__ = ["Report", "build_report", "stability_report", "write_report", "FORMATS"]

FORMATS = ("html", "md", "json")  # also in .writers


def __getattr__(name: str) -> Any:  # lazy: matplotlib only when figures are drawn
    if name in ("Report", "build_report", "stability_report"):
        from symflight.report import data

        return getattr(data, name)
    if name == "write_report":
        from symflight.report.writers import write_report

        return write_report
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
