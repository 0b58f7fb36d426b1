#!/usr/bin/env python3
"""Benchmark of exact sensitivities (issue 12).

One run prints, each figure beside its baseline from the same run:

* single point, in process: ``sensitivities(op, lin)`` — every figure of every mode, the
  trim, the outputs and the Levels w.r.t. every deck parameter (the default ``wrt``) — for
  each course deck (A310, Vant, Mirage) in the longitudinal and the 6-DOF model: ms per
  call (median; target < 20 ms), beside trim + linearize + modes of the same point;
* a 10 000-point study in process (no files; the A310 on a 100 × 100 V–H grid, outputs
  trim, modes, approximations, flying_qualities) with ``sensitivities`` of five quantities
  w.r.t. five deck parameters against the same study without them: best-of-N times,
  taken in turns, and their ratio (target ≤ 3×).

Run: ``python scripts/bench_sensitivity.py [--repeat 7]``.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DECKS = ("a310", "vant", "mirage")
MODELS = ("longitudinal", "six_dof")
CONDITION = {"a310": (230.0, 5000.0), "vant": (30.0, 500.0), "mirage": (250.0, 5000.0)}

STUDY = """\
aircraft: {deck}
grid:
  V: {{from: 100 m/s, to: 300 m/s, num: 100}}
  H: {{from: 0 m, to: 10000 m, num: 100}}
condition: {{gamma: 0 deg}}
outputs: [{outputs}]
states: [V, gamma, q, alpha, H]
flying_qualities: {{class: III, category: B}}
"""
SENSITIVITIES = """\
sensitivities:
  of: [short_period.wn, short_period.zeta, phugoid.zeta, trim.alpha, CAP]
  wrt: [aero.Cm.q, aero.Cm.alpha, mass.m, mass.Iyy, aero.CL.alpha]
"""
BASE = "trim, modes, approximations, flying_qualities"


def median_ms(fn, n: int) -> float:
    times = []
    for _ in range(n):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1e3 * statistics.median(times)


def single_points(n: int) -> None:
    """ms per ``sensitivities(op, lin)`` call, all parameters, every deck and model."""
    import symflight as sf
    from symflight.analysis.sensitivity import sensitivities

    print(f"single point, in process, median of {n} (target < 20 ms):")
    print(f"  {'deck':8s} {'model':13s} {'params':>6s} {'sensitivities':>14s} {'baseline':>10s}")
    for name in DECKS:
        deck = sf.load_deck(ROOT / "aircraft" / f"{name}.yaml")
        V, H = CONDITION[name]
        for model_name in MODELS:
            model = sf.build_model(deck, model_name)
            op = sf.trim(model, {"V": V, "H": H})
            lin = sf.linearize(op)
            sensitivities(op, lin)  # (builds and caches its Function)

            def baseline(model=model, V=V, H=H) -> None:  # trim + linearize + modes
                sf.modes(sf.linearize(sf.trim(model, {"V": V, "H": H})))

            t = median_ms(lambda op=op, lin=lin: sensitivities(op, lin), n)
            b = median_ms(baseline, n)
            print(
                f"  {name:8s} {model_name:13s} {len(model.param_names):6d} {t:11.2f} ms "
                f"{b:7.2f} ms (trim + linearize + modes)"
            )


def study(tmp: Path, repeat: int) -> None:
    """The 10 000-point study with and without ``sensitivities`` (in process, no files)."""
    from symflight.study import load_study
    from symflight.study.compute import compute_points, context

    def make(outputs: str, extra: str):
        path = tmp / f"s{abs(hash(outputs + extra))}.yaml"
        deck = ROOT / "aircraft" / "a310.yaml"
        path.write_text(STUDY.format(deck=deck, outputs=outputs) + extra)
        plan = load_study(path)
        ctx = context(plan)

        def run() -> None:
            for k in range(plan.n_chunks):
                compute_points(ctx, *plan.chunk_range(k))

        return plan, ctx, run

    plan, _, with_sens = make(BASE + ", sensitivities", SENSITIVITIES)
    _, _, without = make(BASE, "")
    with_sens(), without()  # (compiles and caches the native code once)
    best = [math.inf, math.inf]
    for _ in range(repeat):
        for k, fn in enumerate((with_sens, without)):
            t = time.perf_counter()
            fn()
            best[k] = min(best[k], time.perf_counter() - t)
    n_cols = len(plan.sensitivity_of) * len(plan.sensitivity_wrt)
    print(
        f"\n{plan.n_points}-point A310 study in process (outputs {BASE}), best of {repeat} "
        "in turns:"
    )
    print(f"  without sensitivities          {1e3 * best[1]:7.1f} ms")
    print(
        f"  with sensitivities ({n_cols} columns: 5 of × 5 wrt) {1e3 * best[0]:7.1f} ms   "
        f"ratio {best[0] / best[1]:4.2f}x (target <= 3x)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="study rounds (best of)")
    parser.add_argument("--calls", type=int, default=50, help="single-point calls (median)")
    args = parser.parse_args()
    print(f"cores: {os.cpu_count()}")
    single_points(args.calls)
    with tempfile.TemporaryDirectory() as tmp:
        study(Path(tmp), args.repeat)


if __name__ == "__main__":
    main()
