"""The linear model: exact Jacobians A = ∂f/∂x, B = ∂f/∂u at an operating point.

A and B come from CasADi's symbolic differentiation of the compiled dynamics —
exact to rounding, never finite differences.  The linear model carries its state
and input names and units everywhere.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from symflight.analysis.trim import OperatingPoint
from symflight.errors import UsageError
from symflight.io.yamlio import suggest

__all__ = ["LinearModel", "linearize", "select_names"]


@dataclass(frozen=True, eq=False)
class LinearModel:
    """δẋ = A δx + B δu around an operating point.

    Attributes
    ----------
    A, B : numpy.ndarray
        State and input matrices (SI units, radians).
    state_names, input_names : tuple of str
        Row/column names of A and B.
    state_units, input_units : tuple of str
        Their SI units.
    operating_point : OperatingPoint
        The trim it was taken at.
    """

    A: np.ndarray
    B: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    state_units: tuple[str, ...]
    input_units: tuple[str, ...]
    operating_point: OperatingPoint = field(repr=False)

    @property
    def x0(self) -> np.ndarray:
        """The operating point's values of the selected states."""
        s = self.operating_point.states
        return np.array([s[n] for n in self.state_names])

    @property
    def u0(self) -> np.ndarray:
        """The operating point's values of the selected inputs."""
        c = self.operating_point.controls
        return np.array([c[n] for n in self.input_names])

    @property
    def warnings(self) -> list[str]:
        """The operating point's validity warnings (:attr:`OperatingPoint.warnings`): a
        trim on a table's breakpoint has A and B of the cell above."""
        return self.operating_point.warnings

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of A."""
        return np.linalg.eigvals(self.A)

    def to_scipy(self) -> Any:
        """``scipy.signal.StateSpace`` with C = I, D = 0 (outputs are the states)."""
        from scipy import signal

        n, m = self.B.shape
        return signal.StateSpace(self.A, self.B, np.eye(n), np.zeros((n, m)))

    def to_control(self) -> Any:
        """``control.StateSpace`` (python-control, optional extra) with named signals."""
        try:
            import control
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError(
                "python-control is not installed; pip install 'symflight[control]'"
            ) from exc
        n, m = self.B.shape
        return control.ss(
            self.A,
            self.B,
            np.eye(n),
            np.zeros((n, m)),
            states=list(self.state_names),
            inputs=list(self.input_names),
            outputs=list(self.state_names),
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: names, units, A and B as lists of rows."""
        return {
            "states": list(self.state_names),
            "inputs": list(self.input_names),
            "state_units": list(self.state_units),
            "input_units": list(self.input_units),
            "A": self.A.tolist(),
            "B": self.B.tolist(),
        }

    def __repr__(self) -> str:
        return (
            f"LinearModel(states={list(self.state_names)}, inputs={list(self.input_names)}, "
            f"at {self.operating_point.condition})"
        )


def select_names(
    requested: Sequence[str] | str | None,
    available: Sequence[str],
    default: Sequence[str],
    what: str,
) -> tuple[str, ...]:
    """Validate a user's subset/order of names (``"V,gamma,q"`` or a list).

    Raises
    ------
    UsageError
        An unknown or repeated name, or an empty list.
    """
    if requested is None:
        return tuple(default)
    names = (
        [n.strip() for n in requested.split(",")] if isinstance(requested, str) else list(requested)
    )
    option = f"--{what}"
    if not names or any(not n for n in names):
        raise UsageError(option, f"expected a comma-separated list of names, found {requested!r}")
    for name in names:
        if name not in available:
            raise UsageError(
                option, f"unknown {what[:-1]} {name!r}; {suggest(name, list(available))}"
            )
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise UsageError(option, f"expected each name once, found {dupes[0]!r} twice")
    return tuple(names)


def linearize(
    op: OperatingPoint,
    states: Sequence[str] | str | None = None,
    inputs: Sequence[str] | str | None = None,
) -> LinearModel:
    """Exact linearization at a trim.

    Parameters
    ----------
    op : OperatingPoint
        From :func:`symflight.trim`.
    states : sequence of str or comma-separated str, optional
        The states to keep, in this order (default: the model's dynamic states,
        ``V, gamma, q, alpha, H`` for the longitudinal model).  Dropped states are
        held at their trim values.
    inputs : sequence of str or comma-separated str, optional
        The inputs to keep (default: all controls).

    Returns
    -------
    LinearModel
    """
    model = op.model
    spec = model.spec
    if isinstance(states, str) and states.strip() in spec.state_presets:
        states = spec.state_presets[states.strip()]
    state_sel = select_names(states, model.state_names, spec.default_states, "states")
    input_sel = select_names(inputs, model.control_names, model.control_names, "inputs")
    A_full, B_full = model.fast_jacobians(op.x, op.u, model.param_values)
    rows, si, ui, state_units, input_units = _selection(
        model.state_names, model.control_names, model.state_units, model.control_units,
        state_sel, input_sel,
    )  # fmt: skip
    return LinearModel(
        A=A_full[rows, si],
        B=B_full[rows, ui],
        state_names=state_sel,
        input_names=input_sel,
        state_units=state_units,
        input_units=input_units,
        operating_point=op,
    )


@functools.lru_cache(maxsize=256)
def _selection(
    states: tuple[str, ...],
    controls: tuple[str, ...],
    state_units: tuple[str, ...],
    control_units: tuple[str, ...],
    state_sel: tuple[str, ...],
    input_sel: tuple[str, ...],
) -> tuple[np.ndarray, np.ndarray, np.ndarray, tuple[str, ...], tuple[str, ...]]:
    """Index arrays of a selection of states and inputs (rows as a column: np.ix_'s
    arrays), and their units; found once per selection."""
    si = [states.index(n) for n in state_sel]
    ui = [controls.index(n) for n in input_sel]
    arrays = np.array(si)[:, None], np.array(si), np.array(ui, dtype=np.intp)
    for a in arrays:
        a.flags.writeable = False  # (shared by the cache)
    return (
        *arrays,
        tuple(state_units[i] for i in si),
        tuple(control_units[i] for i in ui),
    )
