"""``symflight freq DECK -c ... --input elevator --output q,alpha [--omega 0.01:100[:N]]
[--open-loop] [--json] [--out DIR]``: Bode data, poles, zeros and gains of the linear
model's transfer functions from one input, and a Bode plot."""

from __future__ import annotations

import argparse
import inspect
import math
import os

import numpy as np

from symflight.analysis.frequency import FrequencyResponse, frequency_response, parse_omega
from symflight.analysis.linear import linearize
from symflight.cli.common import load_and_trim, print_json
from symflight.cli.simulate_cmd import output_folder, plot_heading
from symflight.errors import UsageError
from symflight.io.names import slugify
from symflight.io.records import record_head
from symflight.io.yamlio import suggest
from symflight.report.figures import png
from symflight.report.figures_frequency import bode_figure

__all__ = ["run", "response_text", "summary_frequencies"]


def run(args: argparse.Namespace) -> int:
    omega = parse_omega(args.omega)
    outputs = _names(args.output)
    op, overrides = load_and_trim(args)
    lin = _linear_model(op, args.states, outputs)
    response = frequency_response(lin, args.input, outputs, omega)
    path = _write_plot(args, op, response)
    if args.json:
        record = {
            **record_head(op, args.deck, overrides),
            # (the bare airframe: --open-loop, or a deck without control laws and actuators)
            "open_loop": bool(args.open_loop) or not op.model.deck.laws,
            "states": list(lin.state_names),
            **response.to_dict(),
            "plot": path,
            "warnings": op.warnings,
        }
        print_json(record)
    else:
        print(response_text(response))
        print(f"\nwrote {path}")
    return 0


def _names(text: str | None) -> list[str] | None:
    if text is None:
        return None
    names = [n.strip() for n in text.split(",")]
    if not all(names):
        raise UsageError(f"--output {text}", "expected a comma-separated list of outputs")
    return names


def _linear_model(op, states: str | None, outputs: list[str] | None):
    """The linear model; where ``outputs`` name more than its states, with those as declared
    outputs (``linearize(op, outputs=...)``, exact C and D), each name checked first."""
    lin = linearize(op, states)
    if not outputs:
        return lin
    spec = op.model.spec
    declarable = [s.name for s in getattr(spec, "linear_output_choices", ())]
    known = [*lin.state_names, *(n for n in declarable if n not in lin.state_names)]
    for name in outputs:
        if name not in known:
            raise UsageError(f"--output {name}", f"unknown output {name!r}; {suggest(name, known)}")
    missing = [o for o in dict.fromkeys(outputs) if o not in lin.state_names]
    if missing and "outputs" in inspect.signature(linearize).parameters:
        return linearize(op, states, outputs=missing)
    return lin


def _write_plot(args: argparse.Namespace, op, response: FrequencyResponse) -> str:
    out = output_folder(args.out, "freq", op)
    title = f"{plot_heading(op)}: from {response.input}"
    path = os.path.join(out, f"bode_{slugify(response.input)}.png")
    with open(path, "wb") as fh:
        fh.write(png(bode_figure(response, title)))
    return path


def summary_frequencies(omega: np.ndarray) -> list[float]:
    """The decades 10^k within the grid, with its two ends."""
    low, high = float(omega[0]), float(omega[-1])
    decades = [10.0**k for k in range(math.ceil(math.log10(low)), math.floor(math.log10(high)) + 1)]
    return sorted({low, high, *decades})


def _roots(roots: np.ndarray) -> str:
    shown, done = [], set()
    for k, z in enumerate(roots):
        if k in done:
            continue
        if z.imag > 0:
            shown.append(f"{z.real:.5g} ± {z.imag:.5g}j")
            pair = [j for j in range(len(roots)) if j not in done and roots[j] == z.conjugate()]
            done.update(pair[:1])
        elif z.imag < 0:
            continue
        else:
            shown.append(f"{z.real:.5g}")
    return ", ".join(shown) or "none"


def response_text(response: FrequencyResponse) -> str:
    """Per output: gain, DC gain, poles, zeros and the Bode values at the decades."""
    marks = summary_frequencies(response.omega)
    mag, phase = response.at(marks)
    lines = [f"frequency responses from {response.input} [{response.input_unit}] (SI units)"]
    for k, tf in enumerate(response.transfer_functions):
        unit = f"{response.output_units[k]}/{response.input_unit}"
        lines += [
            "",
            f"{tf.output}/{tf.input} [{unit}]: gain k = {tf.gain:.6g}, DC gain {tf.dc_gain:.6g}, "
            f"relative degree {tf.relative_degree}, order {len(tf.poles)} "
            f"({tf.removed} states not reached or not seen)",
            f"  poles: {_roots(tf.poles)}",
            f"  zeros: {_roots(tf.zeros)}",
            f"  {'ω [rad/s]':>10}{'|G| [dB]':>12}{'phase [deg]':>14}",
        ]
        for j, w in enumerate(marks):
            lines.append(f"  {w:>10.4g}{mag[k, j]:>12.4f}{phase[k, j]:>14.2f}")
    return "\n".join(lines)
