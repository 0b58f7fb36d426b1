#!/usr/bin/env python3
"""Run ``symflight report`` over the grid points of shipped studies and count the outcomes.

Issue 17's check that a report completes wherever the trim exists: every point ends in exit
0 (report written, cut responses noted) or exit 1 (no trim, one line); anything else
(exit 2, a traceback, CVODES or IPOPT text, a timeout) is listed.  A report takes seconds,
so ``--every K`` takes every K-th speed of each study's grid (all altitudes).

Run: ``python scripts/sweep_reports.py [--every 4] [--jobs 2] [STUDY.yaml ...]`` (default:
every study in ``aircraft/studies/``).  Prints one line per study and ``sweep: N reports,
F problems`` last; exit status 1 if F > 0.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
CHATTER = re.compile(r"CVODES|Internal t =|mxstep|This is Ipopt|EXIT:|Traceback")


def _values(spec: object) -> list[str]:
    """The grid axis's values as condition strings (``"100 m/s"`` …)."""
    if isinstance(spec, list):
        return [str(v).replace(" ", "") for v in spec]
    assert isinstance(spec, dict), spec
    start, unit = _number(spec["from"])
    stop, _ = _number(spec["to"])
    if "num" in spec:
        values = np.linspace(start, stop, int(spec["num"]))
    else:
        step, _ = _number(spec["step"])
        values = np.arange(start, stop + 0.5 * step, step)
    return [f"{v:.6g}{unit}" for v in values]


def _number(text: object) -> tuple[float, str]:
    value, _, unit = str(text).partition(" ")
    return float(value), unit.replace(" ", "")


def points(study: Path, every: int) -> tuple[Path, list[list[str]]]:
    """The study's deck and the ``-c``/``--set`` arguments of its sampled grid points."""
    tree = yaml.safe_load(study.read_text(encoding="utf-8"))
    deck = (study.parent / tree["aircraft"]).resolve()
    common = [a for k, v in (tree.get("set") or {}).items() for a in ("--set", f"{k}={v}")]
    if tree.get("model"):
        common += ["--model", str(tree["model"])]
    grid = tree["grid"]
    speeds = _values(grid["V"])[::every]
    others = [(name, _values(spec)) for name, spec in grid.items() if name != "V"]
    runs = [[f"V={v}"] for v in speeds]
    for name, values in others:
        runs = [[*r, f"{name}={x}"] for r in runs for x in values]
    return deck, [[*common, *(a for c in r for a in ("-c", c))] for r in runs]


def run(deck: Path, args: list[str], timeout: float) -> tuple[list[str], int | None, str]:
    """One report in its own folder: (args, exit status or None on timeout, stderr)."""
    with tempfile.TemporaryDirectory(prefix="sweep-") as out:
        argv = ["symflight", "report", str(deck), *args, "--format", "json", "--out", out]
        try:
            done = subprocess.run(argv, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return args, None, "timeout"
        return args, done.returncode, done.stdout[-400:] + done.stderr


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("studies", nargs="*", type=Path)
    parser.add_argument("--every", type=int, default=4, help="every K-th speed of the grid")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--timeout", type=float, default=180.0)
    args = parser.parse_args()
    studies = args.studies or sorted((ROOT / "aircraft" / "studies").glob("*.yaml"))
    total = bad = 0
    for study in studies:
        deck, runs = points(study, args.every)
        with ThreadPoolExecutor(args.jobs) as pool:
            outcomes = list(pool.map(run, [deck] * len(runs), runs, [args.timeout] * len(runs)))
        codes = [code for _, code, _ in outcomes]
        wrong = [o for o in outcomes if o[1] not in (0, 1) or CHATTER.search(o[2])]
        wrong += [o for o in outcomes if o[1] == 1 and o[2].count("\n") > 1]
        total, bad = total + len(outcomes), bad + len(wrong)
        print(
            f"{study.name}: {len(outcomes)} reports, {codes.count(0)} written, "
            f"{codes.count(1)} no trim, {len(wrong)} problems"
        )
        for a, code, err in wrong:
            print(f"  exit {code}: {' '.join(a)}: {err.strip().splitlines()[-1:]}")
    print(f"sweep: {total} reports, {bad} problems")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
