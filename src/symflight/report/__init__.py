"""The dynamic-stability report: one flight condition, the whole answer.

* :mod:`.data` -- :func:`stability_report` (every number, as a JSON-ready dict)
  and :func:`build_report` (the same plus the core objects and time responses);
* :mod:`.approximations`, :mod:`.compliance`, :mod:`.shapes` -- its sections' numbers
  (the model's approximations, the MIL-F-8785C verdicts on the criteria the model
  declares and feeds, the rescaled mode shapes and the declared roles); :mod:`.laws`
  (the "Control laws" section's numbers, for decks with control laws);
* :mod:`.figures` -- which figures a report has, drawn by :mod:`.figures_modes`,
  :mod:`.charts` and :mod:`.figures_responses` on the style of :mod:`.plotting`
  (matplotlib, Agg, PNG; imported only when a figure is drawn);
* :mod:`.content` -- the document (headings, tables, notes) built from the dict
  (:mod:`.content_levels`, :mod:`.content_laws`: its Levels and control-law sections);
* :mod:`.html`, :mod:`.markdown` -- its two renderings;
* :mod:`.writers` -- :func:`write_report` writes HTML, Markdown, JSON, PNG, CSV.

>>> from symflight.report import stability_report
>>> data = stability_report("aircraft/a310.yaml", {"V": 250, "H": 4000})
>>> [v["level"] for v in data["flying_qualities"]["verdicts"]]
[1, 1, 1]
"""

from __future__ import annotations

from symflight.report.data import Report, build_report, stability_report
from symflight.report.writers import FORMATS, write_report

__all__ = ["Report", "build_report", "stability_report", "write_report", "FORMATS"]
