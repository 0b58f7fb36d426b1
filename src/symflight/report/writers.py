"""Writing a report: HTML, Markdown, JSON, the figure PNGs and the response CSVs."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from symflight.errors import UsageError
from symflight.report.data import Report
from symflight.report.figures import render_all
from symflight.report.html import render_html
from symflight.report.markdown import render_markdown

__all__ = ["FORMATS", "parse_formats", "jsonable", "write_report", "REPORT_FILES"]

FORMATS = ("html", "md", "json")
#: format -> file name inside the output directory
REPORT_FILES = {"html": "report.html", "md": "report.md", "json": "report.json"}


def parse_formats(value: str | Iterable[str]) -> tuple[str, ...]:
    """``"html,md"`` -> ``("html", "md")``; UsageError for an unknown or empty format."""
    items = value.split(",") if isinstance(value, str) else list(value)
    names = [str(i).strip().lower() for i in items]
    if not names or any(not n for n in names):
        raise UsageError(
            "--format", f"expected a comma-separated list of {', '.join(FORMATS)}, found {value!r}"
        )
    for n in names:
        if n not in FORMATS:
            raise UsageError(
                "--format", f"unknown format {n!r}; expected one or more of: " + ", ".join(FORMATS)
            )
    return tuple(dict.fromkeys(names))


def jsonable(value: Any) -> Any:
    """Plain JSON types: numpy scalars to Python, tuples to lists, NaN/inf to None."""
    if isinstance(value, bool | str) or value is None:
        return value
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        x = float(value)
        return x if math.isfinite(x) else None
    if isinstance(value, complex):
        return [jsonable(value.real), jsonable(value.imag)]
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        return [jsonable(v) for v in value]
    return value


def write_report(
    report: Report, out_dir: str | os.PathLike[str], formats: Iterable[str] = FORMATS
) -> dict[str, Path]:
    """Write the report files into ``out_dir`` (created if needed).

    HTML and Markdown come with the figures (``<name>.png``) and the time responses
    (``response_<name>.csv``); the HTML embeds the PNGs, the Markdown links them.
    ``report.json`` is the :func:`~symflight.report.stability_report` dict with the
    ``figures`` list filled in.

    Returns
    -------
    dict
        ``{"html": path, "md": path, "json": path, "<figure>": path, ...}`` as written.
    """
    formats = parse_formats(list(formats))
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(
            "--out", f"cannot create directory {os.fspath(out_dir)!r}: {exc.strerror or exc}"
        ) from None
    data = dict(report.data)
    written: dict[str, Path] = {}
    images: dict[str, bytes] = {}
    if "html" in formats or "md" in formats:
        figures = []
        for spec in render_all(report):
            path = out / f"{spec['name']}.png"
            path.write_bytes(spec["png"])
            images[spec["name"]] = spec["png"]
            written[spec["name"]] = path
            figures.append(
                {
                    "name": spec["name"],
                    "file": path.name,
                    "title": spec["title"],
                    "caption": spec["caption"],
                }
            )
        data["figures"] = figures
        for name, sim in report.simulations.items():
            path = out / f"response_{name}.csv"
            sim.to_csv(path)
            written[f"response_{name}.csv"] = path
    data = jsonable(data)
    if "json" in formats:
        path = out / REPORT_FILES["json"]
        path.write_text(
            json.dumps(data, indent=2, ensure_ascii=False, allow_nan=False) + "\n", encoding="utf-8"
        )
        written["json"] = path
    if "md" in formats:
        path = out / REPORT_FILES["md"]
        path.write_text(render_markdown(data), encoding="utf-8")
        written["md"] = path
    if "html" in formats:
        path = out / REPORT_FILES["html"]
        path.write_text(render_html(data, images), encoding="utf-8")
        written["html"] = path
    return written
