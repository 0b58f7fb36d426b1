"""MATLAB ``.mat`` output of a linear model (scipy.io)."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # (types only: io stays below the analyses)
    from symflight.analysis.linear import LinearModel


__all__ = ["write_mat", "read_mat", "mat_path"]


def mat_path(path: str | os.PathLike[str]) -> str:
    """The file :func:`write_mat` writes for ``path``: ``.mat`` appended if it lacks it
    (as MATLAB's ``save`` and scipy do: ``--mat out`` writes ``out.mat``)."""
    name = os.fspath(path)
    return name if name.endswith(".mat") else name + ".mat"


def write_mat(path: str | os.PathLike[str], lin: LinearModel) -> str:
    """Write A, B, x0, u0 and the state/input names and units (cell arrays of char); with
    declared outputs also C, D, y0, output_names and output_units.

    In MATLAB: ``s = load('out.mat'); sys = ss(s.A, s.B, eye(size(s.A)), 0,
    'StateName', s.state_names, 'InputName', s.input_names)``; with outputs
    ``ss(s.A, s.B, s.C, s.D, 'StateName', s.state_names, 'InputName', s.input_names,
    'OutputName', s.output_names)``.

    Parameters
    ----------
    path : path-like
        The file; ``.mat`` is appended if it does not end so (:func:`mat_path`).
    lin : LinearModel

    Returns
    -------
    str
        The file written.

    Raises
    ------
    OSError
        The file cannot be written (its folder does not exist, no permission ...); a
        ``path`` that names a folder (``out/``) is ``IsADirectoryError``.
    """

    from scipy import io  # here, not at import: every cold command would pay 0.1 s

    def cell(names: tuple[str, ...]) -> np.ndarray:
        out = np.empty((len(names),), dtype=object)
        out[:] = list(names)
        return out

    target = mat_path(path)
    if os.fspath(path).endswith(("/", os.sep)) or os.path.isdir(target):
        raise IsADirectoryError(f"{os.fspath(path)!r} names a folder")
    content = {
        "A": lin.A,
        "B": lin.B,
        "x0": lin.x0,
        "u0": lin.u0,
        "state_names": cell(lin.state_names),
        "input_names": cell(lin.input_names),
        "state_units": cell(lin.state_units),
        "input_units": cell(lin.input_units),
    }
    if lin.output_names:
        content.update(
            C=lin.C,
            D=lin.D,
            y0=lin.y0,
            output_names=cell(lin.output_names),
            output_units=cell(lin.output_units),
        )
    io.savemat(target, content, oned_as="column", appendmat=False)
    return target


def read_mat(path: str | os.PathLike[str]) -> dict[str, object]:
    """Read back what :func:`write_mat` wrote: arrays and lists of names (C, D, y0 and the
    outputs' names and units only if it wrote them)."""
    from scipy import io

    raw = io.loadmat(os.fspath(path))
    outputs = "output_names" in raw
    out: dict[str, object] = {k: raw[k] for k in ("A", "B", *(("C", "D") if outputs else ()))}
    for key in ("x0", "u0", *(("y0",) if outputs else ())):
        out[key] = raw[key].ravel()
    names = ("state_names", "input_names", "state_units", "input_units")
    for key in (*names, *(("output_names", "output_units") if outputs else ())):
        out[key] = [str(np.asarray(v).ravel()[0]) for v in raw[key].ravel()]
    return out
