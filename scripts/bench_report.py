#!/usr/bin/env python
"""Time ``symflight report`` from a cold shell (a new process per run) against the 3 s target.

    python scripts/bench_report.py [--runs 5] [--deck aircraft/a310.yaml] [-c V=250 -c H=4000]

Each run is a fresh ``python -m symflight report ...`` subprocess writing all formats
(HTML, Markdown, JSON, 8 figures, 3 CSVs) into a temporary directory; the median
wall time is printed beside the target.  A benchmark, not a test: exit status 0
either way (1 only if a run fails).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

TARGET_S = 3.0
ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--deck", default=str(ROOT / "aircraft" / "a310.yaml"))
    parser.add_argument("-c", dest="condition", action="append", default=None)
    parser.add_argument("--format", default="html,md,json")
    args = parser.parse_args()
    condition = args.condition or ["V=250", "H=4000"]
    env = {**os.environ, "MPLBACKEND": "Agg"}
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.runs):
            cmd = [
                sys.executable,
                "-m",
                "symflight",
                "report",
                args.deck,
                *[a for c in condition for a in ("-c", c)],
                "--format",
                args.format,
                "--out",
                os.path.join(tmp, f"run{i}"),
            ]
            start = time.perf_counter()
            proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
            elapsed = time.perf_counter() - start
            if proc.returncode != 0:
                print(f"run {i + 1} failed (exit {proc.returncode}): {proc.stderr.strip()}")
                return 1
            times.append(elapsed)
            print(f"run {i + 1}: {elapsed:.2f} s")
    median = statistics.median(times)
    verdict = "within" if median <= TARGET_S else "OVER"
    print(
        f"symflight report {Path(args.deck).name} {' '.join(condition)} ({args.format}): "
        f"median {median:.2f} s over {len(times)} cold runs, min {min(times):.2f} s — "
        f"{verdict} the {TARGET_S:.0f} s target"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
