"""``symflight linearize DECK -c ... [--states ...] [--inputs ...] [--outputs ...] [--json]
[--mat out.mat]``."""

from __future__ import annotations

import argparse
import os
from typing import TYPE_CHECKING

from symflight.analysis.linear import linearize
from symflight.analysis.modes import modes
from symflight.cli.common import load_and_trim, print_json
from symflight.cli.trim_cmd import trim_table
from symflight.errors import UsageError
from symflight.io.matfile import mat_path, write_mat
from symflight.io.records import linearization_record

if TYPE_CHECKING:  # (loaded when the command runs, not to build --help)
    import numpy as np

    from symflight.analysis.linear import LinearModel
    from symflight.analysis.modes import Mode


def matrix_table(
    name: str, M: np.ndarray, rows: tuple[str, ...], cols: tuple[str, ...], label: int = 8
) -> str:
    """A matrix with row and column names (the row names ``label`` characters wide)."""
    width = max(12, *(len(c) + 2 for c in cols))
    head = f"{name:<{label}}" + "".join(f"{c:>{width}}" for c in cols)
    body = [
        f"{r:<{label}}" + "".join(f"{v:>{width}.5g}" for v in row)
        for r, row in zip(rows, M, strict=True)
    ]
    return "\n".join([head, *body])


def linear_text(lin: LinearModel, mode_list: list[Mode]) -> str:
    """A, B, eigenvalues and one line per mode."""
    units = ", ".join(f"{n} [{u}]" for n, u in zip(lin.state_names, lin.state_units, strict=True))
    inputs = ", ".join(f"{n} [{u}]" for n, u in zip(lin.input_names, lin.input_units, strict=True))
    lines = [
        f"states: {units}",
        f"inputs: {inputs}",
        "",
        matrix_table("A", lin.A, lin.state_names, lin.state_names),
        "",
        matrix_table("B", lin.B, lin.state_names, lin.input_names),
        "",
        "modes:",
    ]
    lines += ["  " + m.summary() for m in mode_list]
    return "\n".join(lines)


def output_text(lin: LinearModel) -> str:
    """The declared outputs: their units and trim values, C and D."""
    shown = zip(lin.output_names, lin.output_units, lin.y0, strict=True)
    values = ", ".join(f"{n} [{u}] = {y:.6g}" for n, u, y in shown)
    label = max(8, *(len(n) + 2 for n in lin.output_names))
    return "\n".join(
        [
            f"outputs: {values}",
            "",
            matrix_table("C", lin.C, lin.output_names, lin.state_names, label),
            "",
            matrix_table("D", lin.D, lin.output_names, lin.input_names, label),
        ]
    )


def run(args: argparse.Namespace) -> int:

    op, overrides = load_and_trim(args)
    lin = linearize(op, args.states, args.inputs, getattr(args, "outputs", None))
    mode_list = modes(lin)
    written = _write_mat(args.mat, lin) if args.mat else None
    if args.json:
        record = linearization_record(lin, mode_list, args.deck, overrides)
        record.setdefault("deck_resolved", os.path.abspath(args.deck))
        print_json(record)
    else:
        print(trim_table(op, args.deck))
        print()
        print(linear_text(lin, mode_list))
        if lin.output_names:
            print()
            print(output_text(lin))
        if written:
            print(f"\nwrote {written}")
    return 0


def _write_mat(path: str, lin: LinearModel) -> str:
    """``write_mat`` with a file that cannot be written as a one-line error."""

    try:
        return write_mat(path, lin)
    except OSError as exc:
        reason = exc.strerror or str(exc)
        if isinstance(exc, FileNotFoundError):
            folder = os.path.dirname(mat_path(path)) or "."
            reason = f"the folder {folder!r} does not exist"
        elif isinstance(exc, IsADirectoryError):
            reason = "expected a file name such as out/linear.mat, found a folder"
        raise UsageError(f"--mat {path}", f"cannot write the file: {reason}") from None
