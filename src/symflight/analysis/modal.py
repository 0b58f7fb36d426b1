"""Modal analysis as array code, for one matrix or a stack of N: the one implementation.

Every step works on stacks (loops run over the few eigenvalues, families and
candidates, never over points):

* the eigenvalues and participation factors come from :mod:`symflight.analysis.spectrum`
  (:func:`~symflight.analysis.spectrum.eigen_participation` for a stack);
* :func:`label` — root groups (a real root, or a complex pair) and their mode family:
  a group goes to the family whose states dominate it (mean participation; a family
  with :attr:`~symflight.physics.eom.spec.ModeFamily.axes` reads the body rates turned into
  stability axes, and one with ``about`` is scored by its share of rotation about the
  velocity vector or the vertical), oscillatory pairs and the real roots a family's
  states dominate (:data:`DOMINANT`) before the other real roots, within each family's
  capacity and never below :data:`MIN_SCORE` (see :mod:`symflight.modes`); plain spectra
  take a few array operations (:func:`_label_plain`), the others the step-by-step greedy
  assignment (:func:`_label_greedy`); both give the same labels;
* :func:`mode_figures` — ω_n, ζ, period, settling time, time to half or double, stable,
  oscillatory of one- or two-root modes;
* :func:`batch_modes` — all of it for a study: columns per family.

:func:`symflight.analysis.modes.modes` (one point:
:class:`~symflight.analysis.modes.Mode` objects with
participation and shape from the eigenvectors) is the N = 1 case of :func:`label` and
:func:`mode_figures`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from symflight.analysis.kernels import zero_d
from symflight.analysis.spectrum import Turn, eigen_participation, eigenvector_ratio, modulus

if TYPE_CHECKING:
    from symflight.physics.eom.spec import ModeFamily

__all__ = [
    "IMAG_TOL",
    "MIN_SCORE",
    "DOMINANT",
    "FIGURES",
    "SETTLING",
    "Labels",
    "label",
    "family_turn",
    "family_ratios",
    "mode_figures",
    "batch_modes",
]

#: imaginary-part tolerance: a root with |Im λ| ≤ IMAG_TOL·max(1, |λ|) is real when roots
#: are paired, and a mode is oscillatory (has a period) when |Im λ| > IMAG_TOL
IMAG_TOL = 1e-9

#: the least score (participation of a family's states, × its share of rotation) with
#: which a root group is given to a family: a root in which the family's states hold less
#: than this is not that mode, and stays unlabelled (``mode_1`` …) if no family fits it
#: (the A310 with C_mq = +50: the pitch divergence λ = 4.78, 87 % q, 0.03 % V and γ, is
#: not the phugoid)
MIN_SCORE = 0.05
#: a real root almost wholly made of a family's states (this share or more of its
#: participation) competes with the oscillatory pairs for that family, by score; other
#: real roots come after the pairs (so that a pair is not crowded out of its family by a
#: real root that only leans to it).  The A310 with C_mq = +50: the pitch divergence
#: λ = 4.78 (q 87 %, α 13 %) is the short period's, with the slow root 0.111, and the
#: 55 s α–γ–V oscillation is the phugoid
DOMINANT = 0.8

#: the second-order figures of a mode, in output order
FIGURES = (
    "wn",
    "zeta",
    "period",
    "settling_time",
    "settling_time_5pct",
    "settling_time_2pct",
    "time_to_half",
    "time_to_double",
)
#: ln(1/band): the settling-time factors of the 1 % (the course's 4.6), 5 % and 2 % envelopes
SETTLING = {
    "settling_time": 4.6,
    "settling_time_5pct": math.log(20.0),
    "settling_time_2pct": math.log(50.0),
}

_LN2 = math.log(2.0)
#: the figures that are factor/σ of a stable mode's slowest root σ, and −(their factors)
#: (−f/x is f/(−x) exactly: the slowest root's Re λ divides them)
_STABLE_NAMES = (*SETTLING, "time_to_half")
_NEG_STABLE_FACTORS = -np.array([*SETTLING.values(), _LN2])[:, None]
_TINY = np.finfo(float).tiny

# ---- speed kernel (symflight.analysis.kernels.zero_d): the constants of the small-array
# code as 0-d arrays, ~0.3 µs an operation (~8 µs of mode_figures' 46), same numbers
_F0, _F1, _HALF, _NAN, _TOL = zero_d(0.0, 1.0, 0.5, np.nan, IMAG_TOL)
_TWO_PI, _LN2_A, _MIN_SCORE_A = zero_d(2.0 * math.pi, _LN2, MIN_SCORE)
_I0, _I1, _I2, _NONE = zero_d(0, 1, 2, -1, dtype=np.intp)


# ------------------------------------------------------------------ figures
def mode_figures(e0: np.ndarray, e1: np.ndarray, count: np.ndarray) -> dict[str, np.ndarray]:
    """Second-order figures of M modes of one or two roots each.

    Parameters
    ----------
    e0, e1 : numpy.ndarray
        ``(M,)`` complex: the roots (for a pair, positive imaginary part first); ``e1``
        is ignored where ``count`` is 1, both where it is 0.
    count : numpy.ndarray
        ``(M,)`` int, 0, 1 or 2: how many roots the mode has.

    Returns
    -------
    dict
        ``wn``, ``zeta``: for two roots, the first with |Im λ| > :data:`IMAG_TOL` (a pair),
        |λ| and −Re λ/|λ|; for two real roots of product > 0, √(λ₁λ₂) and
        −(λ₁ + λ₂)/(2ω_n); for one non-zero root, |Re λ| and ∓1.  ``period`` 2π/|Im λ| of
        a pair.  ``settling_time`` 4.6/|σ| (the course's figure: the 1 % envelope,
        ln 100 ≈ 4.6), ``settling_time_5pct`` ln 20/|σ| and ``settling_time_2pct``
        ln 50/|σ| (the 5 % and 2 % envelopes), and ``time_to_half`` ln 2/|σ|, of the
        slowest root σ (smallest |Re λ|) if all are stable, ``time_to_double``
        ln 2/max Re λ if one grows.  NaN where a figure does not apply.  ``stable`` (all
        Re λ < 0) and ``oscillatory`` (an |Im λ| > IMAG_TOL) are boolean, False where
        ``count`` is 0.  The numbers are those of :func:`symflight.analysis.modes.second_order`
        (its one-mode case), bit for bit.
    """
    re0, re1, im0 = e0.real, e1.real, e0.imag
    two, has = count == _I2, count > _I0
    size0 = np.abs(re0)
    size_im = np.abs(im0)
    big = size_im > _TOL
    with np.errstate(all="ignore"):
        osc = two & big
        product = re0 * re1
        real2 = (two > big) & (product > _F0)  # (two and not big: two and not osc)
        wn = np.where((count == _I1) & (size0 > _F0), size0, _NAN)
        np.hypot(re0, im0, out=wn, where=osc)  # (hypot: modulus)
        np.sqrt(product, out=wn, where=real2)
        # Re λ of the slowest root (−σ), and the largest Re λ
        top = np.where(two, np.maximum(re0, re1), re0)
        stable = has & (top < _F0)
        # the settling times and the time to half at once: factor/σ, one row each
        slow = np.where(two & (np.abs(re1) < size0), re1, re0)
        timed = np.where(stable, _NEG_STABLE_FACTORS / slow, _NAN)
        return {
            "wn": wn,
            # −(λ₁ + λ₂)/(2ω_n) as −((λ₁ + λ₂)·½)/ω_n (the same rounding), else −Re λ/|Re λ|
            "zeta": -np.where(real2, (re0 + re1) * _HALF, re0) / wn,
            "period": np.where(osc, _TWO_PI / size_im, _NAN),
            **dict(zip(_STABLE_NAMES, timed, strict=True)),
            # (where the slowest root grows, the largest Re λ is > 0 too)
            "time_to_double": np.where(has & (top > _F0), _LN2_A / top, _NAN),
            "stable": stable,
            "oscillatory": has & (big | (two & (np.abs(e1.imag) > _TOL))),
        }


# ------------------------------------------------------------------ labelling
class Labels(NamedTuple):
    """Root groups of N spectra and the mode family each was given (see :func:`label`).

    A *position* is a place in the roots sorted by (−|λ|, −Im λ); a root group (a real
    root, or a complex pair with the positive imaginary part first) sits at the position
    of its first root.  Indices are into the eigenvalues as given to :func:`label`; −1
    means none.  F is the number of families.

    Attributes
    ----------
    order : numpy.ndarray
        ``(N, n)`` eigenvalue indices sorted by (−|λ|, −Im λ).
    lead : numpy.ndarray
        ``(N, n)`` first root of the group at each position (−1 where none starts).
    partner : numpy.ndarray
        ``(N, n)`` second root of the pair at each position (−1: a real root, or none).
    family : numpy.ndarray
        ``(N, n)`` family index of the group at each position (−1: unlabelled, or none).
    roots : numpy.ndarray
        ``(N, F, 2)`` each family's roots (positive imaginary part first).
    count : numpy.ndarray
        ``(N, F)`` how many roots each family holds.
    head : numpy.ndarray
        ``(N, F)`` position of the group each family was given first (−1 where none) …
    score : numpy.ndarray
        ``(N, F)`` … and that group's score: families were given their first group in
        the order of (real group, −score, head, family index).
    """

    order: np.ndarray
    lead: np.ndarray
    partner: np.ndarray
    family: np.ndarray
    roots: np.ndarray
    count: np.ndarray
    head: np.ndarray
    score: np.ndarray

    @property
    def unlabelled(self) -> np.ndarray:
        """``(N,)`` how many root groups no family took."""
        return ((self.lead >= 0) & (self.family < 0)).sum(axis=1)


class _Specs(NamedTuple):
    """The families as index arrays (see :func:`_build_specs`)."""

    capacity: np.ndarray  # (F,) int
    index: np.ndarray  # (F, 1): 0 … F − 1
    takes: np.ndarray | None  # (2, F): may a family take a real root (row 0), a pair (row 1)
    slots: tuple[tuple[int, int], ...]  # per j: (families with a j-th state, where in states)
    states: np.ndarray  # (R,) the families' states: of slot j, states[start : start + width]
    inverse: np.ndarray | None  # back from that family order to the given one (None: same)
    single: np.ndarray  # (F,) bool: capacity 1 (a pair does not fit)
    turn: tuple[str, int, int] | None  # the families' axes: (angle, x row, z row) of the states
    turned: np.ndarray  # (T,) the rows of the turned participation the families read
    about: np.ndarray | None  # (F,) 0, or 1 / 2: the family's share about x' / z' (3: none)


def _specs(state_names: tuple[str, ...], families: tuple[ModeFamily, ...]) -> _Specs:
    """The families' states as indices among ``state_names`` (in the family's order)."""
    names, given, specs = _last_specs[0]
    if state_names is names and families is given:  # (point after point: the same tuples)
        return specs
    try:
        specs = _cached_specs(state_names, families)
    except TypeError:  # an unhashable family (states given as a list)
        return _build_specs(state_names, families)
    _last_specs[0] = (state_names, families, specs)
    return specs


def _build_specs(state_names: tuple[str, ...], families: tuple[ModeFamily, ...]) -> _Specs:
    """Index arrays of the families, for :func:`_scores`.

    The families are taken in order of decreasing number of states (stable), so that the
    j-th states of all families that have one are the first ``width`` of them:
    ``slots[j] = (width, start)``, and those states are ``states[start : start + width]``.
    Rows are of the participation factors P (``0 … n − 1``) followed by the rows
    ``turned`` of the participation in the families' axes (``n …``); a family with
    :attr:`~ModeFamily.axes` reads the latter, and with :attr:`~ModeFamily.about` the
    shares are read from the two rows after the slots' (x', then z').
    """
    names = list(state_names)
    for f in families:
        if f.capacity not in (1, 2):
            raise ValueError(f"mode family {f.name!r}: capacity {f.capacity}, expected 1 or 2")
        if f.kind not in _KINDS:
            raise ValueError(f"mode family {f.name!r}: kind {f.kind!r}, expected one of {_KINDS}")
    turn, turned = _family_axes(names, families)
    where = {k: len(names) + t for t, k in enumerate(turned)}  # turned row of state k
    states = []
    for f in families:
        rows = [names.index(s) for s in f.states if s in names]
        states.append([where[k] for k in rows] if f.axes and turn else rows)
    order = sorted(range(len(families)), key=lambda f: -len(states[f]))
    width = max((len(k) for k in states), default=0)
    slots, rows = [], []
    for j in range(width):
        these = [states[f][j] for f in order if len(states[f]) > j]
        slots.append((len(these), len(rows)))
        rows += these
    about = None
    if any(f.about for f in families):
        about = np.array([_about(f) for f in families], dtype=np.intp)
        if turn:
            rows += [where[turn[1]], where[turn[2]]]
        else:
            rows += _one_rate(names, families, about)
    rows = np.array(rows, dtype=np.intp)
    capacity = np.array([f.capacity for f in families], dtype=int)
    index = np.arange(len(families))[:, None]
    inverse = np.argsort(order) if order != sorted(order) else None
    kinds = [f.kind for f in families]
    takes = None
    if any(k != "any" for k in kinds):
        takes = np.array([[k != "oscillatory" for k in kinds], [k != "real" for k in kinds]])
    single = capacity < 2
    turned = np.array(turned, dtype=np.intp)
    for a in (capacity, index, inverse, takes, single, rows, turned, about):
        if a is not None:
            a.flags.writeable = False  # (shared by the cache)
    return _Specs(capacity, index, takes, tuple(slots), rows, inverse, single, turn, turned, about)


def _family_axes(names: list[str], families: tuple[ModeFamily, ...]):
    """``(angle, x row, z row)`` of the families' :attr:`~ModeFamily.axes` (None where no
    family has axes or a rate is not among the states) and the states whose turned
    participation the families read."""
    axes = {f.axes for f in families if f.axes}
    if len(axes) > 1:
        raise ValueError(f"mode families in different axes {sorted(axes)}: one set expected")
    if not axes:
        return None, []
    (angle, x, z), *_ = axes
    if x not in names or z not in names:
        return None, []
    turn = (angle, names.index(x), names.index(z))
    used = {names.index(s) for f in families if f.axes for s in f.states if s in names}
    return turn, sorted(used | {turn[1], turn[2]})


def _one_rate(names: list[str], families: tuple[ModeFamily, ...], about: np.ndarray) -> list[int]:
    """Share rows where one rate of the axes is not among the states (``p, phi``: the roll
    model): a family about the rate that is there scores half where that rate takes part
    (its share with the other counted 0), one about the missing rate is not known (3)."""
    present = [r for f in families for r in f.axes[1:] if r in names]
    row = names.index(present[0]) if present else 0
    for k, f in enumerate(families):
        if f.about and f.about not in names:
            about[k] = 3
    return [row, row]


def _about(family: ModeFamily) -> int:
    """0, or 1 / 2: the family's score is shared about the turned x / z rate."""
    if not family.about:
        return 0
    if len(family.axes) != 3 or family.about not in family.axes[1:]:
        raise ValueError(
            f"mode family {family.name!r}: about {family.about!r}, expected one of the "
            f"rates of its axes {family.axes}"
        )
    return 1 + family.axes[1:].index(family.about)


def family_turn(
    state_names: Sequence[str],
    families: Sequence[ModeFamily],
    trim: Mapping[str, np.ndarray | float] | None,
    N: int,
) -> Turn | None:
    """The turn of the families' :attr:`~ModeFamily.axes` for N points (None: none).

    The angle is the points' trim value ``trim[angle]`` (``(N,)`` or one value); 0 (body
    axes) where ``trim`` does not hold it.
    """
    specs = _specs(tuple(state_names), tuple(families))
    if specs.turn is None:
        return None
    angle, i, j = specs.turn
    value = 0.0 if trim is None or angle not in trim else trim[angle]
    return i, j, np.broadcast_to(np.asarray(value, dtype=float), (N,))


_cached_specs = functools.lru_cache(maxsize=64)(_build_specs)
#: the last hashable (state_names, families) asked for and their specs (held here, so
#: that identity means the same immutable tuples)
_last_specs: list[tuple] = [(None, None, None)]
#: the kinds of root a family may take (:attr:`ModeFamily.kind`)
_KINDS = ("any", "real", "oscillatory")


def label(
    lam: np.ndarray,
    P: np.ndarray,
    state_names: Sequence[str],
    families: Sequence[ModeFamily],
    turned: np.ndarray | None = None,
) -> Labels:
    """Group the roots of N spectra and give the groups to mode families.

    Complex roots are paired with their conjugates; each group scores, per family, the
    mean participation of the family's states in its roots.  Oscillatory pairs are
    placed first (best score first), then the real roots fill the capacity left; a
    group goes to a family only with a score of at least :data:`MIN_SCORE` and room for
    all its roots (a root the family's states barely touch is not that mode).  Points
    with a plain spectrum (finite, exact conjugate pairs, distinct roots, each family's
    best group alone in it and within its capacity: the usual case) take
    :func:`_label_plain`, a few array operations; the others :func:`_label_greedy`, the
    assignment step by step.  The labels are the same.

    Parameters
    ----------
    lam : numpy.ndarray
        ``(N, n)`` eigenvalues.
    P : numpy.ndarray
        ``(N, n, n)`` participation factors (states × eigenvalues, as ``lam``).
    state_names : sequence of str
        The states of the rows of ``P``.
    families : sequence of ModeFamily
        Capacity 1 or 2 each.
    turned : numpy.ndarray, optional
        ``(N, n, n)`` the participation factors in the families' axes
        (:func:`eigen_participation` with the turn of :func:`family_turn`); P where not
        given (body axes).

    Returns
    -------
    Labels
    """
    specs = _specs(tuple(state_names), tuple(families))
    if len(specs.turned):
        extra = (P if turned is None else turned)[:, specs.turned]
        P = np.concatenate((P, extra), axis=1)
    N, n = lam.shape
    if N == 0:
        order = np.zeros((0, n), dtype=np.intp)
    else:
        order = np.lexsort((-lam.imag, -modulus(lam)), axis=-1)
    rows = np.arange(N)[:, None]
    ls = lam[rows, order]
    a = P[rows[:, :, None], specs.states[:, None], order[:, None, :]]  # (the families' states)
    finite = np.logical_and.reduce(np.isfinite(P), axis=(1, 2))
    plain, found = _label_plain(ls, a, finite, order, specs)
    if not np.logical_and.reduce(plain):
        rest = np.flatnonzero(~plain)
        for whole, part in zip(
            found, _label_greedy(lam[rest], P[rest], order[rest], specs), strict=True
        ):
            whole[rest] = part
    return Labels(order, *found)


def _scores(a: np.ndarray, b: np.ndarray, pair: np.ndarray, specs: _Specs) -> np.ndarray:
    """``(N, G, F)`` mean participation of each family's states in each of G root groups.

    ``a`` and ``b`` ``(N, R, G)`` are the participation factors of the families' states
    (``specs.states``) in each group's first root and second root (zero for a real root);
    ``pair`` ``(N, G)`` says which groups are pairs.  The sums run state by state, first
    root then partner (as ``modes()`` always did).
    """
    N, _, G = a.shape
    acc = np.zeros((N, len(specs.capacity), G))
    for width, start in specs.slots:
        part = acc[:, :width]
        part += a[:, start : start + width]
        part += b[:, start : start + width]
    if specs.inverse is not None:
        acc = acc[:, specs.inverse]
    # (a mean of two: × 0.5, exactly / 2)
    S = (acc * np.where(pair, _HALF, _F1)[:, None, :]).transpose(0, 2, 1)
    if specs.about is not None:  # × the share of rotation about x' or z'
        px, pz = a[:, -2] + b[:, -2], a[:, -1] + b[:, -1]
        with np.errstate(all="ignore"):
            scale = 1.0 / np.maximum(px + pz, _TINY)
            for f in np.flatnonzero(specs.about).tolist():
                k = specs.about[f]
                S[:, :, f] *= 0.0 if k == 3 else (px if k == 1 else pz) * scale
    if specs.takes is not None:  # a family of real roots scores 0 for a pair, and so on
        S = S * specs.takes[pair.astype(np.intp)]
    return S


def _label_plain(
    ls: np.ndarray, a: np.ndarray, finite: np.ndarray, order: np.ndarray, specs: _Specs
):
    """Labels of the points with a plain spectrum, and which points those are.

    ``ls`` (N, n) are the eigenvalues sorted by ``order``, ``a`` (N, R, n) the
    participation factors of the families' states (``specs.states``) with their columns
    in the same order, ``finite`` (N,) where all participation factors are finite.  On a
    plain point the
    greedy assignment reduces to "every group to its best family", and the groups are
    the positions: a real root, or a pair at t, t + 1 (positive imaginary part first).
    Returns (plain, fields): ``fields`` are :class:`Labels`' after ``order`` (arrays,
    meaningful where ``plain``).
    """
    N, n = ls.shape
    im = ls.imag
    cplx = np.abs(im) > _TOL * np.maximum(_F1, modulus(ls))
    first = cplx & (im > _F0)
    second = cplx ^ first
    # plain: finite; each pair at t, t + 1, exact conjugates; all roots distinct.  Not
    # plain where bad: a second root not right after a first (bad[t] = second[t] ^
    # first[t − 1]), equal neighbours, a pair not exact conjugates, a non-finite root
    bad = np.zeros((N, n + 1), dtype=bool)
    bad[:, :n] = second
    bad[:, 1:] ^= first
    pl, nl = ls[:, :-1], ls[:, 1:]
    bad[:, 1:n] |= (nl == pl) | (first[:, :-1] & (nl != np.conj(pl)))
    np.less_equal(np.isfinite(ls), bad[:, :n], out=bad[:, :n])  # (bad |= not finite)
    # plain: all participation finite and nothing bad (for booleans, x > y is x and not y)
    plain = finite > np.logical_or.reduce(bad, axis=1)
    b = np.zeros(a.shape)  # the partner's participation at a pair's position
    np.copyto(b[:, :, :-1], a[:, :, 1:], where=first[:, None, :-1])
    S = _scores(a, b, first, specs)
    if len(specs.capacity):
        best, top = S.argmax(axis=2), np.maximum.reduce(S, axis=2)
    else:
        best, top = np.zeros((N, n), int), np.zeros((N, n))
    start = ~second
    family = np.where(start & (top >= _MIN_SCORE_A), best, _NONE)
    # (lead, partner) at each position, and at position n (−1, −1): no group
    groups = np.full((N, n + 1, 2), _NONE, dtype=order.dtype)
    np.copyto(groups[:, :n, 0], order, where=start)
    np.copyto(groups[:, : n - 1, 1], order[:, 1:], where=first[:, :-1])
    found = _plain_members(family, groups, top, specs)
    plain &= found[0]
    return plain, (groups[:, :n, 0], groups[:, :n, 1], family, *found[1:])


def _plain_members(family: np.ndarray, groups: np.ndarray, top: np.ndarray, specs: _Specs):
    """Each family's group on plain points: (ok, roots, count, head, score).

    ``groups`` ``(N, n + 1, 2)`` holds the (lead, partner) roots of the group at each
    position, and (−1, −1) at position n.  ``ok`` is False where a family got more than
    one group, or a pair with room for one root.
    """
    member = family[:, None, :] == specs.index  # (N, F, n)
    k = np.add.reduce(member, axis=2)
    has = k == _I1
    t = member.argmax(axis=2)
    head = np.where(has, t, _NONE)
    rows = np.arange(len(family))[:, None]
    roots = groups[rows, head]  # (N, F, 2); (−1, −1) where none
    held = roots >= _I0
    # ok: no family with two groups, nor a pair in a family of one root
    ok = np.logical_and.reduce(k + (held[:, :, 1] & specs.single) <= _I1, axis=1)
    count = np.add.reduce(held, axis=2)
    score = np.where(has, top[rows, t], _NAN)
    return ok, roots, count, head, score


def _label_greedy(lam: np.ndarray, P: np.ndarray, order: np.ndarray, specs: _Specs):
    """The labelling step by step: :class:`Labels`' fields after ``order``.

    Groups are named by their position, as in :class:`Labels` (positions keep the order
    in which the groups were formed).
    """
    N = len(lam)
    rows = np.arange(N)[:, None]
    lead, partner = _greedy_groups(lam, order)
    pair, valid = partner >= 0, lead >= 0
    states = specs.states[:, None]  # (the families' states)
    a = P[rows[:, :, None], states, np.maximum(lead, 0)[:, None, :]]
    b = P[rows[:, :, None], states, np.maximum(partner, 0)[:, None, :]]
    b = np.where(pair[:, None, :], b, 0.0)
    S = np.where(valid[:, :, None], _scores(a, b, pair, specs), -np.inf)
    members, family, score = _greedy_assign(S, pair, specs)
    roots, count = _greedy_roots(lam, members, lead, partner)
    head = members[:, :, 0]
    return lead, partner, family, roots, count, head, score


def _greedy_groups(lam: np.ndarray, order: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Root groups in ``order``: a real root, or a complex root and its nearest conjugate.

    Returns (lead, partner) by position, as :class:`Labels`.
    """
    N, n = lam.shape
    rows = np.arange(N)
    ls = lam[rows[:, None], order]
    cplx_all = np.abs(ls.imag) > IMAG_TOL * np.maximum(1.0, modulus(ls))
    used = np.zeros((N, n), dtype=bool)
    lead = np.full((N, n), -1)
    partner = np.full((N, n), -1)
    for t in range(n):
        i = order[:, t]
        fresh = ~used[rows, i]
        if not np.logical_or.reduce(fresh):  # (the second root of pairs everywhere)
            continue
        used[rows, i] = True
        cplx = fresh & cplx_all[:, t]
        if not np.logical_or.reduce(cplx):
            lead[:, t] = np.where(fresh, i, -1)
            continue
        d = modulus(lam - np.conj(ls[:, t : t + 1]))
        d[used] = np.inf
        j = np.argmin(d, axis=1)
        cplx &= np.isfinite(d[rows, j])
        used[rows[cplx], j[cplx]] = True
        up = ls[:, t].imag > 0
        lead[:, t] = np.where(fresh, np.where(cplx & ~up, j, i), -1)
        partner[:, t] = np.where(cplx, np.where(up, j, i), -1)
    return lead, partner


def _greedy_assign(S: np.ndarray, pair: np.ndarray, specs: _Specs):
    """Candidates (group, family) in turn: oscillatory pairs and the real roots a family's
    states dominate (score ≥ :data:`DOMINANT`) first, best score first; then the others.

    A candidate is taken when its group is free, its score ≥ :data:`MIN_SCORE` (NaN never)
    and its family has room.  Returns the families' groups (N, F, 2) in the order they were
    taken (−1: none), each group's family (N, G) and the score of each family's first
    group (N, F).
    """
    N, G, F = S.shape
    rows = np.arange(N)[:, None]
    S = S.reshape(N, G * F)
    later = np.repeat(~pair, F, axis=1) & ~(S >= DOMINANT)  # (NaN: later)
    rank = np.lexsort((-S, later), axis=-1) if N else np.zeros((0, G * F), int)
    cand_score = S[rows, rank]
    positive = cand_score >= MIN_SCORE  # (NaN never)
    cand_group = rank // F
    cand_size = np.where(pair[rows, cand_group], 2, 1)
    at_group = rows * G + cand_group  # flat indices into (N, G) and (N, F)
    at_family = rows * F + rank % F
    capacity = np.tile(specs.capacity, (N, 1)).ravel()
    family = np.full(N * G, -1)
    members = np.full((N * F, 2), -1)
    n_members = np.zeros(N * F, dtype=int)
    score = np.full(N * F, np.nan)
    for k in np.flatnonzero(np.logical_or.reduce(positive, axis=0)).tolist():
        g, f, size = at_group[:, k], at_family[:, k], cand_size[:, k]
        take = positive[:, k] & (family[g] < 0) & (capacity[f] >= size)
        if not np.logical_or.reduce(take):
            continue
        g, f = g[take], f[take]
        capacity[f] -= size[take]
        family[g] = f % F
        slot = n_members[f]
        score[f] = np.where(slot == 0, cand_score[take, k], score[f])
        members[f, slot] = g % G
        n_members[f] = slot + 1
        if not np.logical_or.reduce(capacity):  # (every family full everywhere)
            break
    return members.reshape(N, F, 2), family.reshape(N, G), score.reshape(N, F)


def _greedy_roots(lam: np.ndarray, members: np.ndarray, lead: np.ndarray, partner: np.ndarray):
    """Each family's roots from its groups: (roots (N, F, 2), count (N, F)).

    The groups' roots in the order the groups were taken; a pair's positive imaginary part
    first, and of two real roots (two groups) the one of larger imaginary part first.
    """
    N, F = members.shape[:2]
    rows = np.arange(N)[:, None, None]
    at = np.maximum(members, 0)
    idx = np.stack([lead[rows, at], partner[rows, at]], axis=3)  # (N, F, slot, root)
    idx = np.where((members >= 0)[:, :, :, None], idx, -1).reshape(N, F, 4)
    # compact: drop the -1 holes keeping order (at most the capacity, 2, remain)
    keyed = np.where(idx >= 0, np.arange(4), 5)
    idx = np.take_along_axis(idx, np.argsort(keyed, axis=2, kind="stable"), axis=2)[:, :, :2]
    count = (idx >= 0).sum(axis=2)
    values = np.where(idx >= 0, lam[rows, np.maximum(idx, 0)], np.nan + 0j)
    swap = (count == 2) & (values[:, :, 0].imag < values[:, :, 1].imag)
    roots = np.where(swap[:, :, None], idx[:, :, ::-1], idx)
    return roots, count


def family_ratios(
    A: np.ndarray, lead: np.ndarray, state_names: Sequence[str], family: ModeFamily
) -> dict[str, np.ndarray]:
    """The declared :attr:`ModeFamily.ratios` of one family from its first roots ``lead`` (N,).

    NaN where a state of the ratio is not among ``state_names``.
    """
    names = list(state_names)
    out = {}
    for figure, a, b in family.ratios:
        if a in names and b in names:
            out[figure] = eigenvector_ratio(A, lead, names.index(a), names.index(b))
        else:
            out[figure] = np.full(len(lead), np.nan)
    return out


# ------------------------------------------------------------------ studies
def batch_modes(
    A: np.ndarray,
    state_names: Sequence[str],
    families: Sequence[ModeFamily],
    trim: Mapping[str, np.ndarray] | None = None,
) -> dict[str, np.ndarray]:
    """Eigenvalues and labelled modes of stacked matrices, as columns.

    Eigenvalues and participation factors by :func:`eigen_participation`, labels by
    :func:`label`, figures by :func:`mode_figures`: the numbers ``modes()`` gives one
    point at a time (the tests compare them).

    Parameters
    ----------
    A : numpy.ndarray
        ``(N, n, n)``.
    state_names : sequence of str
        The states of A's rows and columns.
    families : sequence of ModeFamily
        The families to label (capacity 1 or 2 each).
    trim : mapping, optional
        The points' trim values (``(N,)`` by state name): the angle of the families'
        :attr:`~symflight.physics.eom.spec.ModeFamily.axes` (α: stability axes) comes from it
        (0, body axes, where it is not given).

    Returns
    -------
    dict
        ``eigenvalues`` (N, n) complex, sorted by (−|λ|, −Im λ) as in the JSON record;
        for each family ``f``: ``f.count`` (roots it holds), ``f.e1``, ``f.e2``
        (complex, NaN where absent; positive imaginary part first), the figures
        ``f.wn`` … ``f.time_to_double``, ``f.stable``, ``f.oscillatory``, the family's
        eigenvector ratios (``dutch_roll.phi_beta``); and
        ``unlabelled`` (root groups no family took).
    """
    families = tuple(families)
    N, n = A.shape[0], A.shape[1]
    turn = family_turn(state_names, families, trim, N)
    turned = None
    if N == 0:
        lam, P = np.zeros((0, n), complex), np.zeros((0, n, n))
    elif turn is None:
        lam, P = eigen_participation(A)
    else:
        lam, P, turned = eigen_participation(A, turn)
    labels = label(lam, P, state_names, families, turned)
    rows = np.arange(N)[:, None]
    result: dict[str, np.ndarray] = {
        "eigenvalues": lam[rows, labels.order],
        "unlabelled": labels.unlabelled,
    }
    # every family's roots, NaN (+ 0j) where absent, and their figures in one call
    F = len(families)
    roots = labels.roots.reshape(N, 2 * F)
    roots = np.where(roots >= 0, lam[rows, np.maximum(roots, 0)], np.nan + 0j).reshape(N, F, 2)
    figures = mode_figures(roots[:, :, 0].ravel(), roots[:, :, 1].ravel(), labels.count.ravel())
    for fi, fam in enumerate(families):
        result[f"{fam.name}.count"] = labels.count[:, fi]
        result[f"{fam.name}.e1"] = roots[:, fi, 0]
        result[f"{fam.name}.e2"] = roots[:, fi, 1]
        for key, value in figures.items():
            result[f"{fam.name}.{key}"] = value.reshape(N, F)[:, fi]
        for key, value in family_ratios(A, roots[:, fi, 0], state_names, fam).items():
            result[f"{fam.name}.{key}"] = value
    return result
