#!/usr/bin/env python
"""Time cold ``symflight report`` beside a plain matplotlib floor drawing the same figures.

    python scripts/bench_report.py [--runs 5] [--case a310 --case f16 ...] [--baseline TREE]

For each case (the A310, its 6-DOF model, the VANT, the Mirage and the F-16) every run
is a fresh ``python -m symflight report ...`` process writing HTML, Markdown, JSON, the
PNGs and the CSVs into a temporary folder, timed from the shell's side.  Beside it, in
turns (so that the machine's noise hits both alike), the **floor**: a fresh process of
a plain matplotlib script (no symflight, no CasADi) that draws the same figures from
arrays saved beforehand — the same number of PNGs, the same sizes and dpi, the same
axes at the same places with the same lines (their data, colours, widths, styles and
markers), scatter points, filled areas, texts, titles, labels, limits, scales and
legends — and writes them with the same ``savefig`` settings.  The inventory is taken
from the report's own Figure objects (built once, in this process, before timing).

One warm-up run of each comes first and is not counted (it fills the caches a second
run of the same deck finds: byte-code, native libraries, sensitivity Functions).  The
median of each and their ratio are printed beside the target (≤ 2 s for the course
decks, ≤ 3 s for the F-16).  ``--baseline TREE`` also times another checkout's report
(``TREE/src`` on ``PYTHONPATH``, e.g. ``git archive main | tar -x -C TREE``) in the same
turns.  A benchmark, not a test: exit status 0 (1 if a run fails).
"""

from __future__ import annotations

import argparse
import os
import pickle
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
AIRCRAFT = ROOT / "aircraft"

#: name: (deck, report arguments, target in s)
CASES: dict[str, tuple[str, list[str], float]] = {
    "a310": ("a310.yaml", ["-c", "V=250", "-c", "H=4000"], 2.0),
    "a310_six_dof": ("a310.yaml", ["-c", "V=250", "-c", "H=4000", "--model", "six_dof"], 2.0),
    "vant": ("vant.yaml", ["-c", "V=33", "-c", "H=30"], 2.0),
    "mirage": ("mirage.yaml", ["-c", "V=250", "-c", "H=4000"], 2.0),
    "f16": ("f16.yaml", ["-c", "V=502ft/s", "-c", "H=0"], 3.0),
}

# ------------------------------------------------------------------ the inventory
_STYLE_KEYS = ("color", "linewidth", "linestyle", "marker", "markersize", "alpha", "zorder")


def _line(line: Any) -> dict[str, Any]:
    return {
        "xy": line.get_xydata(),
        **{k: getattr(line, f"get_{k}")() for k in _STYLE_KEYS},
        "label": line.get_label(),
    }


def _collection(coll: Any) -> dict[str, Any]:
    """A scatter (its offsets) or a filled area / regions (its paths' vertices)."""
    import numpy as np

    offsets = np.asarray(coll.get_offsets())
    face = coll.get_facecolor()
    color = tuple(face[0]) if len(face) else (0, 0, 0, 1)
    if len(coll.get_paths()) and offsets.shape[0] > 1:
        return {"kind": "scatter", "xy": offsets, "color": color, "sizes": coll.get_sizes()}
    paths = [p.vertices for p in coll.get_paths()]
    return {"kind": "fill", "paths": paths, "color": color}


def _text(text: Any, ax: Any) -> dict[str, Any]:
    x, y = text.get_position()
    in_data = text.get_transform() == ax.transData
    return {
        "s": text.get_text(),
        "xy": (x, y),
        "data": in_data,
        "size": text.get_fontsize(),
        "ha": text.get_ha(),
        "va": text.get_va(),
        "color": text.get_color(),
    }


def _axes(ax: Any) -> dict[str, Any]:
    from matplotlib.patches import Polygon, Rectangle

    patches = []
    for p in ax.patches:
        if isinstance(p, Rectangle | Polygon):
            verts = p.get_patch_transform().transform(p.get_path().vertices)
            if isinstance(p, Polygon):
                verts = p.get_xy()
            patches.append({"xy": verts, "color": tuple(p.get_facecolor())})
    legend = ax.get_legend()
    return {
        "bounds": ax.get_position().bounds,
        "xlim": ax.get_xlim(),
        "ylim": ax.get_ylim(),
        "xscale": ax.get_xscale(),
        "yscale": ax.get_yscale(),
        "title": ax.get_title(),
        "xlabel": ax.get_xlabel(),
        "ylabel": ax.get_ylabel(),
        "lines": [_line(line) for line in ax.lines],
        "collections": [_collection(c) for c in ax.collections],
        "patches": patches,
        "texts": [_text(t, ax) for t in ax.texts],
        "legend": None if legend is None else legend._loc,
    }


def inventory(deck: Path, args: list[str]) -> list[dict[str, Any]]:
    """The report's figures as plain data (sizes, axes, artists), from its Figure objects."""
    from symflight.report import build_report
    from symflight.report import figures as F

    pairs = list(zip(args[::2], args[1::2], strict=True))
    condition = dict(a.split("=", 1) for flag, a in pairs if flag == "-c")
    model = dict(pairs).get("--model")
    report = build_report(str(deck), condition, model=model)
    out = []
    with F._style():  # (a benchmark may use the module's private helpers)
        for _, _, _, make in F._jobs(report):
            fig = make()
            out.append(
                {
                    "size": tuple(fig.get_size_inches()),
                    "dpi": fig.dpi,
                    "axes": [_axes(ax) for ax in fig.axes],
                    "texts": [{"s": t.get_text(), "xy": t.get_position()} for t in fig.texts],
                    "rc": dict(F._RC),
                }
            )
    return out


# ------------------------------------------------------------------ the floor
FLOOR = r"""
import io, pickle, sys
import matplotlib
from matplotlib.figure import Figure

def draw(spec):
    fig = Figure(figsize=spec["size"], dpi=spec["dpi"])
    for a in spec["axes"]:
        ax = fig.add_axes(a["bounds"])
        for ln in a["lines"]:
            ax.plot(ln["xy"][:, 0], ln["xy"][:, 1], color=ln["color"], lw=ln["linewidth"],
                    ls=ln["linestyle"], marker=ln["marker"], ms=ln["markersize"],
                    alpha=ln["alpha"], zorder=ln["zorder"], label=ln["label"])
        for c in a["collections"]:
            if c["kind"] == "scatter":
                ax.scatter(c["xy"][:, 0], c["xy"][:, 1], s=c["sizes"], color=[c["color"]])
            else:
                for v in c["paths"]:
                    ax.fill(v[:, 0], v[:, 1], color=c["color"], lw=0)
        for p in a["patches"]:
            ax.fill(p["xy"][:, 0], p["xy"][:, 1], color=p["color"], lw=0)
        for t in a["texts"]:
            ax.text(*t["xy"], t["s"], fontsize=t["size"], ha=t["ha"], va=t["va"],
                    color=t["color"], transform=ax.transData if t["data"] else ax.transAxes)
        ax.set_xscale(a["xscale"]); ax.set_yscale(a["yscale"])
        ax.set_xlim(a["xlim"]); ax.set_ylim(a["ylim"])
        ax.set_title(a["title"]); ax.set_xlabel(a["xlabel"]); ax.set_ylabel(a["ylabel"])
        if a["legend"] is not None:
            ax.legend(loc=a["legend"])
    for t in spec["texts"]:
        fig.text(*t["xy"], t["s"])
    return fig

specs = pickle.load(open(sys.argv[1], "rb"))
with matplotlib.rc_context(specs[0]["rc"] if specs else {}):
    for i, spec in enumerate(specs):
        buf = io.BytesIO()
        draw(spec).savefig(buf, format="png", dpi=spec["dpi"], metadata={"Software": None})
        with open(f"{sys.argv[2]}/figure{i}.png", "wb") as fh:
            fh.write(buf.getvalue())
"""


# ------------------------------------------------------------------ timing
def _timed(cmd: list[str], env: dict[str, str]) -> float:
    start = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    elapsed = time.perf_counter() - start
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd[:5])} … exit {proc.returncode}: {proc.stderr[-400:]}")
    return elapsed


def bench(
    name: str, runs: int, tmp: Path, envs: dict[str, dict[str, str]]
) -> tuple[dict[str, float], float, int]:
    """({label: median report}, median floor, number of PNGs) of one case; the reports of
    every source tree in ``envs`` and the floor are run in turns."""
    deck_name, args, _ = CASES[name]
    deck = AIRCRAFT / deck_name
    specs = inventory(deck, args)
    blob, script = tmp / f"{name}.pkl", tmp / "floor.py"
    blob.write_bytes(pickle.dumps(specs))
    script.write_text(FLOOR)
    out = tmp / f"{name}-out"
    out.mkdir(exist_ok=True)
    report = [sys.executable, "-m", "symflight", "report", str(deck), *args, "--out"]
    floor = [sys.executable, str(script), str(blob), str(out)]
    for label, env in envs.items():  # warm-up: not counted
        _timed([*report, str(out / f"warm-{label}")], env)
    first = next(iter(envs.values()))
    _timed(floor, first)
    times: dict[str, list[float]] = {label: [] for label in (*envs, "floor")}
    for i in range(runs):
        for label, env in envs.items():
            times[label].append(_timed([*report, str(out / f"run{i}-{label}")], env))
        times["floor"].append(_timed(floor, first))
    pngs = len(list((out / f"warm-{next(iter(envs))}").glob("*.png")))
    assert pngs == len(specs), (pngs, len(specs))  # the floor draws as many
    medians = {label: statistics.median(t) for label, t in times.items()}
    return {k: v for k, v in medians.items() if k != "floor"}, medians["floor"], pngs


def _environments(baseline: str | None) -> dict[str, dict[str, str]]:
    """``{label: environment}``: this tree, and ``--baseline``'s ``src`` on PYTHONPATH."""
    env = {**os.environ, "MPLBACKEND": "Agg"}
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # byte-code written, as a user's
    envs = {"this": env}
    if baseline:
        base = Path(baseline).resolve()
        envs = {"baseline": {**env, "PYTHONPATH": str(base / "src")}, **envs}
    return envs


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--case", action="append", choices=list(CASES), default=None)
    parser.add_argument(
        "--baseline",
        metavar="TREE",
        help="also time the report of another checkout (its src/), in the same turns",
    )
    args = parser.parse_args()
    envs = _environments(args.baseline)
    print(f"load average at start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.case or list(CASES):
            try:
                reports, flo, n = bench(name, args.runs, Path(tmp), envs)
            except RuntimeError as exc:
                print(f"{name}: failed: {exc}")
                return 1
            target = CASES[name][2]
            cells = " | ".join(
                f"{label} {t:5.2f} s = {t / flo:4.2f}× floor" for label, t in reports.items()
            )
            verdict = "within" if reports["this"] <= target else "OVER"
            print(
                f"{name:13s} floor ({n} PNGs) {flo:5.2f} s | {cells} | {verdict} the "
                f"{target:.0f} s target (medians of {args.runs}; load "
                f"{os.getloadavg()[0]:.2f})",
                flush=True,
            )
    print(f"load average at end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
