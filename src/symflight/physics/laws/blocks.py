"""The linear blocks of a control law, each a small state space (A_b, B_b, C_b, D_b).

A block of kind ``washout``, ``gain`` … (:data:`symflight.io.lawspec.BLOCK_KINDS`) reads its
deck numbers (CasADi parameters, so ``--set`` and studies reach them) and gives its state
space as CasADi matrices; :func:`series` runs a signal through blocks in series, giving the
output expression and the derivatives of the blocks' states — exact expressions of the
model's states, differentiated like any other.

=============  ==========================  =================================
kind           transfer function           states
=============  ==========================  =================================
gain k         k                           none
lag            k/(τs + 1)                  one
lead_lag       (τ₁s + 1)/(τ₂s + 1)         one
washout τ      τs/(τs + 1)                 one
integrator k   k/s                         one
second_order   ω²/(s² + 2ζωs + ω²)         two (output, its rate)
actuator       1/(τs + 1)                  one
delay τ        Padé (n, n) of e^(−τs)      n (the declared order, default 2)
=============  ==========================  =================================
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import casadi as ca

__all__ = ["state_space", "state_suffixes", "series", "pade"]

SS = tuple[ca.SX, ca.SX, ca.SX, ca.SX]


def pade(tau: Any, order: int) -> SS:
    """The (order, order) Padé approximation of e^(−τs) in controllable canonical form.

    den(s) = Σ c_k (τs)^k, num(s) = Σ c_k (−τs)^k with
    c_k = (2n − k)! n! / ((2n)! k! (n − k)!).
    """
    n = order
    c = [
        math.factorial(2 * n - k)
        * math.factorial(n)
        / (math.factorial(2 * n) * math.factorial(k) * math.factorial(n - k))
        for k in range(n + 1)
    ]
    den = [c[k] * tau**k for k in range(n + 1)]  # coefficients of s^k
    lead = den[n]
    sign = (-1.0) ** n  # D: num's leading coefficient over den's
    A = ca.SX.zeros(n, n)
    for k in range(n - 1):
        A[k, k + 1] = 1.0
    for k in range(n):
        A[n - 1, k] = -den[k] / lead
    B = ca.SX.zeros(n, 1)
    B[n - 1] = 1.0
    C = ca.SX.zeros(1, n)
    for k in range(n):
        C[0, k] = ((-1.0) ** k - sign) * den[k] / lead
    return A, B, C, ca.SX(sign)


def _first(pole: Any, gain: Any, direct: Any = 0.0) -> SS:
    """1/τ-pole first-order block: ẋ = (v − x)/τ, y = gain·x + direct·v."""
    return ca.SX(-1.0 / pole), ca.SX(1.0 / pole), ca.SX(gain), ca.SX(direct)


def _second(wn: Any, zeta: Any) -> SS:
    A = ca.SX.zeros(2, 2)
    A[0, 1] = 1.0
    A[1, 0] = -(wn**2)
    A[1, 1] = -2.0 * zeta * wn
    B = ca.vertcat(0.0, wn**2)
    return A, B, ca.horzcat(1.0, 0.0), ca.SX(0.0)


_EMPTY = (ca.SX(0, 0), ca.SX(0, 1), ca.SX(1, 0))

#: kind -> (its numbers by name) -> state space
_MAKERS: dict[str, Callable[[Mapping[str, Any], int], SS]] = {
    "gain": lambda v, _: (*_EMPTY, ca.SX(v[""])),
    "lag": lambda v, _: _first(v["tau"], v["k"]),
    "lead_lag": lambda v, _: _first(v["lag"], 1.0 - v["lead"] / v["lag"], v["lead"] / v["lag"]),
    "washout": lambda v, _: _first(v[""], -1.0, 1.0),
    "integrator": lambda v, _: (ca.SX(0.0), ca.SX(1.0), ca.SX(v[""]), ca.SX(0.0)),
    "second_order": lambda v, _: _second(v["wn"], v["zeta"]),
    "actuator": lambda v, _: _first(v["tau"], 1.0),
    "delay": lambda v, order: pade(v[""], order),
}


def state_space(kind: str, values: Mapping[str, Any], order: int = 0) -> SS:
    """(A, B, C, D) of a block of ``kind`` with its numbers ``values`` (``{"": k}`` for a
    one-number block, ``{"tau": …, "k": …}`` for a mapping) and a delay's Padé ``order``."""
    return _MAKERS[kind](values, order)


def state_suffixes(kind: str, order: int = 0) -> tuple[str, ...]:
    """The names of a block's states after its law's name (``washout``; a second order's
    ``second_order`` and ``second_order.rate``; a delay's ``delay.1`` … ``delay.n``)."""
    if kind == "gain":
        return ()
    if kind == "second_order":
        return ("second_order", "second_order.rate")
    if kind == "delay":
        return tuple(f"delay.{k + 1}" for k in range(order))
    return (kind,)


def series(signal: Any, blocks: Sequence[tuple[SS, Sequence[Any]]]) -> tuple[Any, list[Any]]:
    """Run ``signal`` through ``blocks`` (each its state space and its states' expressions):
    the output and the derivatives of the states, in order."""
    v, derivatives = signal, []
    for (A, B, C, D), states in blocks:
        x = ca.vertcat(*states) if states else ca.SX(0, 1)
        if states:
            xdot = ca.mtimes(A, x) + B * v
            derivatives.extend(xdot[i] for i in range(len(states)))
            v = ca.mtimes(C, x) + D * v
        else:
            v = D * v
    return v, derivatives
