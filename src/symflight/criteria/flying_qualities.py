"""MIL-F-8785C flying-quality limits, criteria and Levels.

Two tables hold the specification and everything else reads them:

* :data:`LIMITS` -- the numbers of MIL-F-8785C (5 November 1980), one :class:`Limit`
  a row: the criterion, the quantity, the Level, the allowed range, the paragraph and
  figure/table it comes from, and the flight-phase categories and airplane classes it
  applies to.
* :data:`CRITERIA` -- one :class:`Criterion` per criterion, in order: its paragraph,
  title and the mode family it judges; the values it is evaluated on and where they
  come from (a mode figure such as ``"short_period.zeta"`` or a model output such as
  ``"n_alpha"``); the quantities its rows limit, with units; the vectorised function
  that computes them; which points are assessable; which derived quantities become
  study columns; whether it depends on the category and the class.

:func:`evaluate` is the one evaluator: for arrays of points it gives the Level, the
deciding limit (row, side, value, margin) and the failed limit.  The single-point
:class:`Verdict` functions (:func:`short_period_damping`, :func:`short_period_frequency`,
:func:`phugoid_damping`, :func:`assess_longitudinal`) are its N = 1 case;
:func:`assess` gives a study its Level columns without naming criteria;
:func:`point_verdicts` and :func:`limits_table` give a report its verdicts and its
limit table; :func:`short_period_chart` and :func:`dutch_roll_chart` draw the rows.  A
criterion is its rows in :data:`LIMITS` and one :class:`Criterion` with its function; a
limit that rises with another quantity (the Dutch-roll ζ_dω_nd minimum with
ω_nd²|φ/β|_d) is a row with an ``offset`` that the function computes, and a minimum
that need not exceed a multiple of another quantity (Class III: ζ_d = 0.7 is the most
required) a row with a ``ceiling``.

Longitudinal criteria covered:

* ``short_period_damping`` -- 3.2.2.1.2, Table IV, on ``zeta_sp``.
* ``short_period_frequency`` -- 3.2.2.1.1, Figures 1-3, on ``CAP`` =
  omega_sp**2 / (n/alpha) [g^-1 s^-2] with floors on ``omega_sp`` [rad/s] and
  ``n_alpha`` [g/rad].
* ``phugoid_damping`` -- 3.2.1.2, on ``zeta_p`` (Levels 1 and 2) and on the time
  to double amplitude ``T2`` [s] (Level 3).

Lateral-directional criteria covered (mode families ``dutch_roll``, ``roll``, ``spiral``,
``roll_spiral``):

* ``dutch_roll`` -- 3.3.1.1, Table VI, on ``zeta_d``, ``zeta_omega_d`` =
  zeta_d * omega_nd [rad/s] and ``omega_d`` [rad/s], from ``dutch_roll.zeta``,
  ``dutch_roll.wn`` and ``dutch_roll.phi_beta`` (|φ/β|_d [rad/rad]).  Each Level's
  ζ_dω_nd minimum rises by ``zeta_omega_rise_N`` = 0.014, 0.009, 0.005 × (ω_nd²|φ/β|_d
  − 20) where ω_nd²|φ/β|_d (``omega_d2_phi_beta``) exceeds 20 (rad/s)²; for Class III it
  is at most 0.7 ω_nd.  :func:`dutch_roll_damping_required` gives the governing ζ_d.
* ``roll_mode`` -- 3.3.1.2, Table VII, on ``tau_R`` [s] = 1/|λ| of the roll root, from
  ``roll.wn`` (|λ| of one real root, = ln 2 / ``time_to_half``) and ``roll.zeta``
  (+1 convergent, -1 divergent: then ``tau_R`` is infinite, worse than Level 3).
* ``spiral_stability`` -- 3.3.1.3, Table VIII, on the time to double amplitude ``T2_s``
  [s] = ln 2 / λ of a divergent spiral root (``spiral.wn``, ``spiral.zeta`` = -1), infinite
  for a convergent one (``spiral.zeta`` = +1), which meets every Level.
* ``roll_spiral`` -- 3.3.1.4, on ``zeta_omega_RS`` = ζ_RS ω_nRS [rad/s] in Categories B
  and C; in Category A a coupled roll-spiral mode is not permitted
  (``coupled_roll_spiral`` = 1 fails every Level).

A Level is an int: 1, 2, 3, or 4 meaning "worse than Level 3" (0 in arrays where a
point cannot be assessed).  All limits are inclusive ("at least", "at most"); a value
within a relative 1e-9 of a limit is taken as on it, so that points computed exactly
on a boundary (e.g. from ``omega = sqrt(CAP * n_alpha)``) are not lost to round-off.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from itertools import pairwise
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "AIRPLANE_CLASSES",
    "CRITERIA",
    "FLIGHT_PHASE_CATEGORIES",
    "LEVEL_NAMES",
    "LIMITS",
    "NOT_ASSESSED",
    "QUANTITY_UNITS",
    "WORSE_THAN_LEVEL_3",
    "ChartLine",
    "Check",
    "ChartRegion",
    "Criterion",
    "DutchRollChart",
    "DutchRollChartLine",
    "Evaluation",
    "Limit",
    "LimitChoice",
    "ShortPeriodChart",
    "Verdict",
    "assess",
    "assess_longitudinal",
    "criteria_for",
    "dutch_roll_chart",
    "dutch_roll_damping_required",
    "evaluate",
    "excused",
    "level_checks",
    "limits_for",
    "limits_table",
    "phugoid_damping",
    "point_values",
    "point_verdicts",
    "quantity_derivatives",
    "short_period_chart",
    "verdict_derivatives",
    "short_period_damping",
    "short_period_frequency",
    "study_columns",
    "time_to_double",
    "time_to_double_array",
    "worst_level",
]

AIRPLANE_CLASSES: tuple[str, ...] = ("I", "II-L", "II-C", "III", "IV")
"""Airplane classes of MIL-F-8785C 1.3 (II-L: land-based, II-C: carrier-based)."""

FLIGHT_PHASE_CATEGORIES: tuple[str, ...] = ("A", "B", "C")
"""Flight-phase categories of MIL-F-8785C 1.5."""

WORSE_THAN_LEVEL_3 = 4
"""The Level number used for "worse than Level 3"."""

NOT_ASSESSED = 0
"""The Level number of a point that cannot be assessed (in arrays only)."""

LEVEL_NAMES: Mapping[int, str] = {
    1: "Level 1",
    2: "Level 2",
    3: "Level 3",
    WORSE_THAN_LEVEL_3: "worse than Level 3",
}

_REL_TOL = 1e-9
_LEVELS = (1, 2, 3)
_LN2 = math.log(2.0)


@dataclass(frozen=True)
class Limit:
    """One MIL-F-8785C limit: the range a quantity must lie in for one Level.

    Parameters
    ----------
    criterion : str
        Criterion the limit belongs to, a key of :data:`CRITERIA`, e.g.
        ``"short_period_damping"``.
    quantity : str
        Name of the limited quantity, one of the criterion's ``quantities``.
    level : int
        The Level (1, 2 or 3) this limit is a requirement of.
    minimum, maximum : float or None
        Inclusive bounds; ``None`` means unbounded on that side.
    paragraph : str
        MIL-F-8785C paragraph number, e.g. ``"3.2.2.1.2"``.
    source : str
        Table or figure in the specification the numbers come from.
    categories : tuple of str
        Flight-phase categories the limit applies to.
    classes : tuple of str
        Airplane classes the limit applies to.
    offset : str or None
        A quantity of the criterion added to both bounds at each point (a limit that
        rises with another quantity, e.g. the Dutch-roll ζ_dω_nd minimum with
        ω_nd²|φ/β|_d); ``None`` for fixed bounds.
    ceiling, ceiling_scale : float and str, or None
        For a minimum only: the bound (after its offset) is at most ``ceiling`` times
        the criterion's quantity ``ceiling_scale`` at each point (Table VI's "ζ_d of 0.7
        is the maximum required for Class III" is ``ceiling=0.7, ceiling_scale="omega_d"``
        on the ζ_dω_nd rows); ``None`` for no ceiling.
    """

    criterion: str
    quantity: str
    level: int
    minimum: float | None
    maximum: float | None
    paragraph: str
    source: str
    categories: tuple[str, ...] = FLIGHT_PHASE_CATEGORIES
    classes: tuple[str, ...] = AIRPLANE_CLASSES
    offset: str | None = None
    ceiling: float | None = None
    ceiling_scale: str | None = None

    def applies_to(self, category: str | None, airplane_class: str | None) -> bool:
        """Whether the limit applies; ``None`` for either argument matches any."""
        return (category is None or category in self.categories) and (
            airplane_class is None or airplane_class in self.classes
        )

    @property
    def unit(self) -> str:
        """Unit of the limited quantity, from its criterion ("" if dimensionless)."""
        crit = CRITERIA.get(self.criterion)
        units = crit.quantities if crit is not None else QUANTITY_UNITS
        return units.get(self.quantity, "")

    def describe(
        self, bound: str, category: str | None = None, airplane_class: str | None = None
    ) -> str:
        """Human text of one side of the limit.

        Parameters
        ----------
        bound : {"min", "max"}
            Which side of the limit to describe.
        category, airplane_class : str or None
            Context to print when the limit is restricted to some categories or classes.

        Returns
        -------
        str
            E.g. ``"Level 1 requires zeta_sp >= 0.35 (3.2.2.1.2, Cat A)"``.
        """
        value = self.minimum if bound == "min" else self.maximum
        if value is None:
            raise ValueError(f"limit has no {bound} bound")
        op = ">=" if bound == "min" else "<="
        unit = self.unit
        where = [self.paragraph]
        if category is not None and self.categories != FLIGHT_PHASE_CATEGORIES:
            where.append(f"Cat {category}")
        if airplane_class is not None and self.classes != AIRPLANE_CLASSES:
            where.append(f"Class {airplane_class}")
        unit_text = f" {unit}" if unit else ""
        rise = f" + {self.offset}" if self.offset else ""
        cap = ""
        if self.ceiling is not None and bound == "min":
            cap = f", at most {self.ceiling:g} {self.ceiling_scale}"
        return (
            f"Level {self.level} requires {self.quantity} {op} {value:g}{rise}{unit_text}"
            f"{cap} ({', '.join(where)})"
        )


# --------------------------------------------------------------------------- data
_AC = ("A", "C")
_CLASSES_C1 = ("I", "II-C", "IV")  # Cat C floors, Classes I, II-C and IV
_CLASSES_C2 = ("II-L", "III")  # Cat C floors, Classes II-L and III

_SPD = {
    "criterion": "short_period_damping",
    "quantity": "zeta_sp",
    "paragraph": "3.2.2.1.2",
    "source": "Table IV",
}
_SPF = {"criterion": "short_period_frequency", "paragraph": "3.2.2.1.1"}
_SPF_A = {**_SPF, "source": "Figure 1", "categories": ("A",)}
_SPF_B = {**_SPF, "source": "Figure 2", "categories": ("B",)}
_SPF_C = {**_SPF, "source": "Figure 3", "categories": ("C",)}
_PH = {"criterion": "phugoid_damping", "paragraph": "3.2.1.2", "source": "3.2.1.2"}
# Lateral-directional (3.3.1).  Class groups of Tables VI and VII ("Class II" in a Cat A
# row is both II-L and II-C); Class III has rows of its own in Table VI for its ceiling.
_CLASSES_I_IV = ("I", "IV")
_CLASSES_II_III = ("II-L", "II-C", "III")
_NOT_III = ("I", "II-L", "II-C", "IV")
_DR = {"criterion": "dutch_roll", "paragraph": "3.3.1.1", "source": "Table VI"}
_DR_Z = {**_DR, "quantity": "zeta_d", "maximum": None}
_DR_W = {**_DR, "quantity": "omega_d", "maximum": None}
_DR_ZW = {**_DR, "quantity": "zeta_omega_d", "maximum": None}
_DR_ZW_III = {**_DR_ZW, "classes": ("III",), "ceiling": 0.7, "ceiling_scale": "omega_d"}
_RM = {"criterion": "roll_mode", "paragraph": "3.3.1.2", "source": "Table VII"}
_RM = {**_RM, "quantity": "tau_R", "minimum": None}
_SP = {"criterion": "spiral_stability", "paragraph": "3.3.1.3", "source": "Table VIII"}
_SP = {**_SP, "quantity": "T2_s", "maximum": None}
_RS = {"criterion": "roll_spiral", "paragraph": "3.3.1.4", "source": "3.3.1.4"}
_RS_BC = {**_RS, "quantity": "zeta_omega_RS", "maximum": None, "categories": ("B", "C")}
_RS_A = {**_RS, "quantity": "coupled_roll_spiral", "minimum": None, "categories": ("A",)}

LIMITS: tuple[Limit, ...] = (
    # 3.2.2.1.2 Short-period damping, Table IV.  Level 3 is zeta_sp >= 0.15 in every
    # category, with no maximum; Table IV's note that lets the procuring activity accept
    # less above 20 000 ft is not modelled (reviewed for issue 9).
    Limit(**_SPD, level=1, minimum=0.35, maximum=1.30, categories=_AC),
    Limit(**_SPD, level=2, minimum=0.25, maximum=2.00, categories=_AC),
    Limit(**_SPD, level=3, minimum=0.15, maximum=None, categories=_AC),
    Limit(**_SPD, level=1, minimum=0.30, maximum=2.00, categories=("B",)),
    Limit(**_SPD, level=2, minimum=0.20, maximum=2.00, categories=("B",)),
    Limit(**_SPD, level=3, minimum=0.15, maximum=None, categories=("B",)),
    # 3.2.2.1.1 Short-period frequency and acceleration sensitivity (Figures 1-3).  The
    # Level 3 rows, reviewed for issue 9 ("the Level 3 floors look inconsistent between
    # categories"): in every category the Level 3 CAP minimum is the Level 2 one (0.16,
    # 0.038, 0.096; the lower CAP boundary of each figure taken for both Levels), with no
    # maximum; only Cat C, Classes I, II-C and IV has a Level 3 omega_sp floor (0.6, its
    # Level 2 value), while Cat A (Level 2 omega_sp >= 0.6) and Cat C, Classes II-L and III
    # (Level 2 omega_sp >= 0.4) have none, and no category has a Level 3 n_alpha floor.
    # That one row could not be confirmed against the text of Figure 3 here, so it is kept
    # as it was.
    # Cat A (Figure 1).
    Limit(**_SPF_A, quantity="CAP", level=1, minimum=0.28, maximum=3.6),
    Limit(**_SPF_A, quantity="CAP", level=2, minimum=0.16, maximum=10.0),
    Limit(**_SPF_A, quantity="CAP", level=3, minimum=0.16, maximum=None),
    Limit(**_SPF_A, quantity="omega_sp", level=1, minimum=1.0, maximum=None),
    Limit(**_SPF_A, quantity="omega_sp", level=2, minimum=0.6, maximum=None),
    # Cat B (Figure 2).
    Limit(**_SPF_B, quantity="CAP", level=1, minimum=0.085, maximum=3.6),
    Limit(**_SPF_B, quantity="CAP", level=2, minimum=0.038, maximum=10.0),
    Limit(**_SPF_B, quantity="CAP", level=3, minimum=0.038, maximum=None),
    # Cat C (Figure 3).
    Limit(**_SPF_C, quantity="CAP", level=1, minimum=0.16, maximum=3.6),
    Limit(**_SPF_C, quantity="CAP", level=2, minimum=0.096, maximum=10.0),
    Limit(**_SPF_C, quantity="CAP", level=3, minimum=0.096, maximum=None),
    Limit(**_SPF_C, quantity="omega_sp", level=1, minimum=0.87, maximum=None, classes=_CLASSES_C1),
    Limit(**_SPF_C, quantity="n_alpha", level=1, minimum=2.7, maximum=None, classes=_CLASSES_C1),
    Limit(**_SPF_C, quantity="omega_sp", level=2, minimum=0.6, maximum=None, classes=_CLASSES_C1),
    Limit(**_SPF_C, quantity="n_alpha", level=2, minimum=1.7, maximum=None, classes=_CLASSES_C1),
    Limit(**_SPF_C, quantity="omega_sp", level=3, minimum=0.6, maximum=None, classes=_CLASSES_C1),
    Limit(**_SPF_C, quantity="omega_sp", level=1, minimum=0.7, maximum=None, classes=_CLASSES_C2),
    Limit(**_SPF_C, quantity="n_alpha", level=1, minimum=2.0, maximum=None, classes=_CLASSES_C2),
    Limit(**_SPF_C, quantity="omega_sp", level=2, minimum=0.4, maximum=None, classes=_CLASSES_C2),
    Limit(**_SPF_C, quantity="n_alpha", level=2, minimum=1.0, maximum=None, classes=_CLASSES_C2),
    # 3.2.1.2 Phugoid stability (all categories and classes).
    Limit(**_PH, quantity="zeta_p", level=1, minimum=0.04, maximum=None),
    Limit(**_PH, quantity="zeta_p", level=2, minimum=0.0, maximum=None),
    Limit(**_PH, quantity="T2", level=3, minimum=55.0, maximum=None),
    # 3.3.1.1 Lateral-directional oscillations (Dutch roll), Table VI: minimum zeta_d,
    # zeta_d*omega_nd [rad/s] and omega_nd [rad/s].  Both damping minima are checked, which
    # is "the governing damping requirement is that yielding the larger value of zeta_d";
    # for Class III the zeta_d*omega_nd minimum is capped at 0.7 omega_nd ("a zeta_d of 0.7
    # is the maximum required for Class III").  Where omega_nd^2 |phi/beta|_d > 20 (rad/s)^2
    # the zeta_d*omega_nd minimum rises by zeta_omega_rise_N (see _DUTCH_ROLL_RISE).  Level 3
    # has no zeta_d*omega_nd minimum ("-") but its rise applies: minimum 0 + rise.
    # Cat C, Classes II-L and III, Level 1: zeta_d*omega_nd >= 0.10, as Table VI reads in
    # two public transcriptions that cite its page (22) -- not the 0.15 first proposed,
    # which is the Cat C, Classes I, II-C and IV number.  Not modelled: the Class IV row
    # for Flight Phases CO and GA (zeta_d >= 0.4, omega_nd >= 1.0: the categories here do
    # not name phases) and note **, which may except Class III from the omega_nd minimum
    # subject to approval.
    # Level 1, Cat A.
    Limit(**_DR_Z, level=1, minimum=0.19, categories=("A",)),
    Limit(
        **_DR_ZW,
        level=1,
        minimum=0.35,
        categories=("A",),
        classes=_NOT_III,
        offset="zeta_omega_rise_1",
    ),
    Limit(**_DR_ZW_III, level=1, minimum=0.35, categories=("A",), offset="zeta_omega_rise_1"),
    Limit(**_DR_W, level=1, minimum=1.0, categories=("A",), classes=_CLASSES_I_IV),
    Limit(**_DR_W, level=1, minimum=0.4, categories=("A",), classes=_CLASSES_II_III),
    # Level 1, Cat B.
    Limit(**_DR_Z, level=1, minimum=0.08, categories=("B",)),
    Limit(
        **_DR_ZW,
        level=1,
        minimum=0.15,
        categories=("B",),
        classes=_NOT_III,
        offset="zeta_omega_rise_1",
    ),
    Limit(**_DR_ZW_III, level=1, minimum=0.15, categories=("B",), offset="zeta_omega_rise_1"),
    Limit(**_DR_W, level=1, minimum=0.4, categories=("B",)),
    # Level 1, Cat C.
    Limit(**_DR_Z, level=1, minimum=0.08, categories=("C",)),
    Limit(
        **_DR_ZW,
        level=1,
        minimum=0.15,
        categories=("C",),
        classes=_CLASSES_C1,
        offset="zeta_omega_rise_1",
    ),
    Limit(
        **_DR_ZW,
        level=1,
        minimum=0.10,
        categories=("C",),
        classes=("II-L",),
        offset="zeta_omega_rise_1",
    ),
    Limit(**_DR_ZW_III, level=1, minimum=0.10, categories=("C",), offset="zeta_omega_rise_1"),
    Limit(**_DR_W, level=1, minimum=1.0, categories=("C",), classes=_CLASSES_C1),
    Limit(**_DR_W, level=1, minimum=0.4, categories=("C",), classes=_CLASSES_C2),
    # Levels 2 and 3, every category and class.
    Limit(**_DR_Z, level=2, minimum=0.02),
    Limit(**_DR_ZW, level=2, minimum=0.05, classes=_NOT_III, offset="zeta_omega_rise_2"),
    Limit(**_DR_ZW_III, level=2, minimum=0.05, offset="zeta_omega_rise_2"),
    Limit(**_DR_W, level=2, minimum=0.4),
    Limit(**_DR_Z, level=3, minimum=0.0),
    Limit(**_DR_ZW, level=3, minimum=0.0, classes=_NOT_III, offset="zeta_omega_rise_3"),
    Limit(**_DR_ZW_III, level=3, minimum=0.0, offset="zeta_omega_rise_3"),
    Limit(**_DR_W, level=3, minimum=0.4),
    # 3.3.1.2 Roll mode, Table VII: maximum roll-mode time constant tau_R [s] (the Level 3
    # 10 s spans every row).
    Limit(**_RM, level=1, maximum=1.0, categories=("A",), classes=_CLASSES_I_IV),
    Limit(**_RM, level=2, maximum=1.4, categories=("A",), classes=_CLASSES_I_IV),
    Limit(**_RM, level=1, maximum=1.4, categories=("A",), classes=_CLASSES_II_III),
    Limit(**_RM, level=2, maximum=3.0, categories=("A",), classes=_CLASSES_II_III),
    Limit(**_RM, level=1, maximum=1.4, categories=("B",)),
    Limit(**_RM, level=2, maximum=3.0, categories=("B",)),
    Limit(**_RM, level=1, maximum=1.0, categories=("C",), classes=_CLASSES_C1),
    Limit(**_RM, level=2, maximum=1.4, categories=("C",), classes=_CLASSES_C1),
    Limit(**_RM, level=1, maximum=1.4, categories=("C",), classes=_CLASSES_C2),
    Limit(**_RM, level=2, maximum=3.0, categories=("C",), classes=_CLASSES_C2),
    Limit(**_RM, level=3, maximum=10.0),
    # 3.3.1.3 Spiral stability, Table VIII: minimum time to double amplitude of the bank
    # angle T2_s [s]; a stable (or neutral) spiral has T2_s infinite and meets every Level.
    Limit(**_SP, level=1, minimum=12.0, categories=_AC),
    Limit(**_SP, level=2, minimum=8.0, categories=_AC),
    Limit(**_SP, level=3, minimum=4.0, categories=_AC),
    Limit(**_SP, level=1, minimum=20.0, categories=("B",)),
    Limit(**_SP, level=2, minimum=8.0, categories=("B",)),
    Limit(**_SP, level=3, minimum=4.0, categories=("B",)),
    # 3.3.1.4 Coupled roll-spiral oscillation: permitted for Cat B and C Flight Phases
    # provided zeta_RS*omega_nRS [rad/s] exceeds 0.5, 0.3, 0.15 (Levels 1, 2, 3).  Not
    # permitted "for Flight Phases involving more than gentle maneuvering, such as CO and
    # GA": read as every Cat A phase (the categories here do not name phases), so in Cat A
    # the mode's presence (coupled_roll_spiral = 1) fails every Level.
    Limit(**_RS_BC, level=1, minimum=0.5),
    Limit(**_RS_BC, level=2, minimum=0.3),
    Limit(**_RS_BC, level=3, minimum=0.15),
    Limit(**_RS_A, level=1, maximum=0.0),
    Limit(**_RS_A, level=2, maximum=0.0),
    Limit(**_RS_A, level=3, maximum=0.0),
)
"""Every MIL-F-8785C limit used by this module, one :class:`Limit` a row.

Within one criterion, category and class the Levels are nested: a value meeting
the Level N rows of a quantity also meets its Level N+1 rows.
"""


# ---------------------------------------------------------------------- criteria
QuantityFunction = Callable[[Mapping[str, Any]], Mapping[str, Any]]
"""``f(inputs) -> quantities``: the limited quantities from the criterion's inputs."""


@dataclass(frozen=True, eq=False)
class Criterion:
    """One flying-quality criterion: what it judges, on what, and how.

    Attributes
    ----------
    name : str
        Key in :data:`CRITERIA` and in :attr:`Limit.criterion`, e.g.
        ``"short_period_damping"``.
    paragraph : str
        MIL-F-8785C paragraph, e.g. ``"3.2.2.1.2"`` (the paragraph of all its rows).
    title : str
        Words for people, e.g. ``"Short-period damping"``.
    family : str
        The mode family it judges (``"short_period"``, ``"phugoid"``).
    inputs : mapping of str to str
        Its input names (in order; the names its single-point errors use) and where
        each comes from: a mode figure ``"<family>.<figure>"`` (``"short_period.zeta"``,
        ``"phugoid.wn"``) or a model output name (``"n_alpha"``).
    quantities : mapping of str to str
        The quantities ``compute`` returns, in order, with their units ("" for
        dimensionless); its rows limit some of them, the others are shown beside.
    compute : callable
        ``compute(inputs) -> {quantity: value}``, written with NumPy operations so that
        it takes arrays (from :func:`assess`) and floats (from the single-point
        functions) alike.
    positive : tuple of str
        Inputs that must be > 0 for a point to be assessable (all must be finite).
    columns : mapping of str to str
        Derived quantities that become study columns (``fq.<quantity>``), with the
        column unit.
    excused_by : tuple of str
        Sources whose presence means this criterion's mode is absent by design (the
        roll and spiral roots of a coupled roll-spiral): there the overall Level of
        :func:`assess` does not wait for it.
    by_category, by_class : bool
        Whether its rows (and so its Levels) depend on the flight-phase category and
        on the airplane class.
    """

    name: str
    paragraph: str
    title: str
    family: str
    inputs: Mapping[str, str]
    quantities: Mapping[str, str]
    compute: QuantityFunction
    positive: tuple[str, ...] = ()
    columns: Mapping[str, str] = field(default_factory=dict)
    by_category: bool = False
    by_class: bool = False
    excused_by: tuple[str, ...] = ()


def time_to_double_array(zeta: ArrayLike, omega_n: ArrayLike) -> np.ndarray:
    """Time to double amplitude of second-order modes [s], for arrays (no checks).

    Parameters
    ----------
    zeta : array_like
        Damping ratios.
    omega_n : array_like
        Undamped natural frequencies [rad/s].

    Returns
    -------
    numpy.ndarray
        ``ln 2 / |zeta * omega_n|`` where -1 < zeta < 0; ``ln 2 / lambda`` with
        ``lambda = omega_n * (|zeta| + sqrt(zeta**2 - 1))``, the faster divergent root,
        where zeta <= -1; ``inf`` where zeta >= 0 (NaN from NaN inputs).
    """
    zeta, omega_n = _real_or_complex(zeta), _real_or_complex(omega_n)
    with np.errstate(all="ignore"):
        osc = -zeta * omega_n
        fast = omega_n * (-zeta + np.sqrt(zeta * zeta - 1.0))
        rate = np.where(zeta > -1.0, osc, fast)
        return np.where(zeta >= 0.0, np.inf, _LN2 / rate)


def _real_or_complex(a: ArrayLike) -> np.ndarray:
    """A float array, or a complex one as given (the complex step of :func:`level_checks`)."""
    return np.asarray(a) if np.iscomplexobj(a) else np.asarray(a, float)


def _magnitude(a: Any) -> Any:
    """|a| of a real number; analytic (the sign of the real part) for a complex step."""
    return np.where(np.real(a) < 0.0, -a, a) if np.iscomplexobj(a) else np.abs(a)


def _short_period_damping(x: Mapping[str, Any]) -> dict[str, Any]:
    return {"zeta_sp": x["zeta"]}


def _short_period_frequency(x: Mapping[str, Any]) -> dict[str, Any]:
    omega, n_alpha = x["omega_sp"], x["n_alpha"]
    return {"CAP": omega**2 / n_alpha, "omega_sp": omega, "n_alpha": n_alpha}


def _phugoid_damping(x: Mapping[str, Any]) -> dict[str, Any]:
    zeta, omega = x["zeta"], x["omega_n"]
    return {"zeta_p": zeta, "omega_p": omega, "T2": time_to_double_array(zeta, omega)}


_DUTCH_ROLL_RISE = (0.014, 0.009, 0.005)
"""3.3.1.1: the rise of the minimum ζ_dω_nd of Levels 1, 2, 3 per (rad/s)² of
ω_nd²|φ/β|_d above :data:`_DUTCH_ROLL_THRESHOLD`."""
_DUTCH_ROLL_THRESHOLD = 20.0  # (rad/s)^2, 3.3.1.1


def _dutch_roll(x: Mapping[str, Any]) -> dict[str, Any]:
    zeta, omega = x["zeta"], x["omega_n"]
    phi_beta = _magnitude(x["phi_beta"])
    product = omega**2 * phi_beta
    excess = np.maximum(product - _DUTCH_ROLL_THRESHOLD, 0.0)
    rises = {f"zeta_omega_rise_{n}": k * excess for n, k in enumerate(_DUTCH_ROLL_RISE, 1)}
    return {
        "zeta_d": zeta,
        "omega_d": omega,
        "zeta_omega_d": zeta * omega,
        "phi_beta": phi_beta,
        "omega_d2_phi_beta": product,
        **rises,
    }


def _roll_mode(x: Mapping[str, Any]) -> dict[str, Any]:
    # one real root: omega_n = |lambda|, zeta = -sign(lambda) (+1 stable, -1 unstable);
    # tau_R = 1/|lambda| (= time_to_half / ln 2) of a convergent root, infinite otherwise
    zeta, omega = x["zeta"], x["omega_n"]
    return {"tau_R": np.where(zeta > 0.0, 1.0 / omega, np.inf), "lambda_R": -zeta * omega}


def _spiral_stability(x: Mapping[str, Any]) -> dict[str, Any]:
    # one real root: T2_s = ln 2 / lambda (= time_to_double) if it diverges, inf if not
    zeta, omega = x["zeta"], x["omega_n"]
    return {"T2_s": time_to_double_array(zeta, omega), "lambda_s": -zeta * omega}


def _roll_spiral(x: Mapping[str, Any]) -> dict[str, Any]:
    zeta, omega = x["zeta"], x["omega_n"]
    return {
        "zeta_omega_RS": zeta * omega,
        "zeta_RS": zeta,
        "omega_RS": omega,
        "coupled_roll_spiral": 1.0,
    }


CRITERIA: dict[str, Criterion] = {
    c.name: c
    for c in (
        Criterion(
            name="short_period_damping",
            paragraph="3.2.2.1.2",
            title="Short-period damping",
            family="short_period",
            inputs={"zeta": "short_period.zeta"},
            quantities={"zeta_sp": ""},
            compute=_short_period_damping,
            by_category=True,
        ),
        Criterion(
            name="short_period_frequency",
            paragraph="3.2.2.1.1",
            title="Short-period frequency",
            family="short_period",
            inputs={"omega_sp": "short_period.wn", "n_alpha": "n_alpha"},
            quantities={"CAP": "g^-1 s^-2", "omega_sp": "rad/s", "n_alpha": "g/rad"},
            compute=_short_period_frequency,
            positive=("omega_sp", "n_alpha"),
            columns={"CAP": "1/(g s^2)"},
            by_category=True,
            by_class=True,
        ),
        Criterion(
            name="phugoid_damping",
            paragraph="3.2.1.2",
            title="Phugoid damping",
            family="phugoid",
            inputs={"zeta": "phugoid.zeta", "omega_n": "phugoid.wn"},
            quantities={"zeta_p": "", "omega_p": "rad/s", "T2": "s"},
            compute=_phugoid_damping,
            positive=("omega_n",),
        ),
        Criterion(
            name="dutch_roll",
            paragraph="3.3.1.1",
            title="Dutch roll",
            family="dutch_roll",
            inputs={
                "zeta": "dutch_roll.zeta",
                "omega_n": "dutch_roll.wn",
                "phi_beta": "dutch_roll.phi_beta",
            },
            quantities={
                "zeta_d": "",
                "omega_d": "rad/s",
                "zeta_omega_d": "rad/s",
                "phi_beta": "rad/rad",
                "omega_d2_phi_beta": "rad^2/s^2",
                "zeta_omega_rise_1": "rad/s",
                "zeta_omega_rise_2": "rad/s",
                "zeta_omega_rise_3": "rad/s",
            },
            compute=_dutch_roll,
            positive=("omega_n",),
            columns={"zeta_omega_d": "rad/s", "omega_d2_phi_beta": "rad^2/s^2"},
            by_category=True,
            by_class=True,
        ),
        Criterion(
            name="roll_mode",
            paragraph="3.3.1.2",
            title="Roll mode",
            family="roll",
            inputs={"zeta": "roll.zeta", "omega_n": "roll.wn"},
            quantities={"tau_R": "s", "lambda_R": "1/s"},
            compute=_roll_mode,
            positive=("omega_n",),
            columns={"tau_R": "s"},
            by_category=True,
            by_class=True,
            excused_by=("roll_spiral.wn",),
        ),
        Criterion(
            name="spiral_stability",
            paragraph="3.3.1.3",
            title="Spiral stability",
            family="spiral",
            inputs={"zeta": "spiral.zeta", "omega_n": "spiral.wn"},
            quantities={"T2_s": "s", "lambda_s": "1/s"},
            compute=_spiral_stability,
            positive=("omega_n",),
            columns={"T2_s": "s"},
            by_category=True,
            excused_by=("roll_spiral.wn",),
        ),
        Criterion(
            name="roll_spiral",
            paragraph="3.3.1.4",
            title="Coupled roll-spiral oscillation",
            family="roll_spiral",
            inputs={"zeta": "roll_spiral.zeta", "omega_n": "roll_spiral.wn"},
            quantities={
                "zeta_omega_RS": "rad/s",
                "zeta_RS": "",
                "omega_RS": "rad/s",
                "coupled_roll_spiral": "",
            },
            compute=_roll_spiral,
            positive=("omega_n",),
            columns={"zeta_omega_RS": "rad/s"},
            by_category=True,
            excused_by=("roll.wn", "spiral.wn"),
        ),
    )
}
"""Every criterion, in order; :data:`LIMITS` holds their rows."""

QUANTITY_UNITS: Mapping[str, str] = {
    q: unit for crit in CRITERIA.values() for q, unit in crit.quantities.items()
}
"""Units of every quantity of :data:`CRITERIA` ("" for dimensionless)."""


# ------------------------------------------------------------------ validation
def _check_category(category: Any) -> str:
    if category not in FLIGHT_PHASE_CATEGORIES:
        raise ValueError(
            f"invalid flight-phase category {category!r}; valid categories are: "
            + ", ".join(FLIGHT_PHASE_CATEGORIES)
        )
    return category


def _check_class(airplane_class: Any) -> str:
    if airplane_class not in AIRPLANE_CLASSES:
        raise ValueError(
            f"invalid airplane class {airplane_class!r}; valid classes are: "
            + ", ".join(AIRPLANE_CLASSES)
        )
    return airplane_class


def _finite(name: str, value: Any, *, positive: bool = False) -> float:
    x = float(value)
    if not math.isfinite(x) or (positive and x <= 0.0):
        kind = "a positive finite" if positive else "a finite"
        raise ValueError(f"{name} must be {kind} number, got {value!r}")
    return x


def _criterion(name: str) -> Criterion:
    try:
        return CRITERIA[name]
    except KeyError:
        known = ", ".join(CRITERIA)
        raise ValueError(f"unknown criterion {name!r}; known criteria are: {known}") from None


def _context(
    crit: Criterion, category: str | None, airplane_class: str | None
) -> tuple[str | None, str | None]:
    """The category and class a criterion is judged in (None where it does not depend)."""
    category = _check_category(category) if crit.by_category else None
    airplane_class = _check_class(airplane_class) if crit.by_class else None
    return category, airplane_class


def _row_indices(
    criterion: str, category: str | None, airplane_class: str | None, level: int | None = None
) -> tuple[int, ...]:
    rows = [i for i, row in enumerate(LIMITS) if row.criterion == criterion]
    if not rows:
        names = sorted({row.criterion for row in LIMITS})
        raise ValueError(f"unknown criterion {criterion!r}; known criteria are: {', '.join(names)}")
    return tuple(
        i
        for i in rows
        if LIMITS[i].applies_to(category, airplane_class) and level in (None, LIMITS[i].level)
    )


def limits_for(
    criterion: str,
    *,
    category: str | None = None,
    airplane_class: str | None = None,
    level: int | None = None,
) -> tuple[Limit, ...]:
    """Rows of :data:`LIMITS` for a criterion, optionally filtered.

    Parameters
    ----------
    criterion : str
        Criterion name, e.g. ``"short_period_frequency"``.
    category : str, optional
        Flight-phase category; ``None`` keeps rows of every category.
    airplane_class : str, optional
        Airplane class; ``None`` keeps rows of every class.
    level : int, optional
        Keep only rows of this Level.

    Returns
    -------
    tuple of Limit
        The matching rows, in table order.

    Raises
    ------
    ValueError
        If the criterion, category or class is unknown.
    """
    if category is not None:
        _check_category(category)
    if airplane_class is not None:
        _check_class(airplane_class)
    return tuple(LIMITS[i] for i in _row_indices(criterion, category, airplane_class, level))


# --------------------------------------------------------------------- verdicts
@dataclass(frozen=True)
class Verdict:
    """The Level a criterion gives at one point, and the limits that decide it.

    Attributes
    ----------
    criterion : str
        A key of :data:`CRITERIA` (``"short_period_damping"``, ``"dutch_roll"`` ...).
    paragraph : str
        MIL-F-8785C paragraph of the criterion.
    quantity : str
        Quantity of the deciding limit (``"zeta_sp"``, ``"CAP"``, ``"omega_sp"``,
        ``"n_alpha"``, ``"zeta_p"``, ``"T2"``, ``"zeta_d"``, ``"tau_R"`` ...).
    value : float
        Value of that quantity.
    level : int
        1, 2, 3, or 4 (:data:`WORSE_THAN_LEVEL_3`).
    level_name : str
        ``"Level 1"`` ... ``"Level 3"`` or ``"worse than Level 3"``.
    limit : str
        Text of the deciding limit, e.g.
        ``"Level 1 requires zeta_sp >= 0.35 (3.2.2.1.2, Cat A)"``.
        For Level N <= 3 it is the Level N boundary nearest to the value, i.e. the one
        that would be crossed first on the way to Level N+1 (margin >= 0).  For
        Level 4 it is the Level 3 limit most violated (margin < 0).
    limit_value : float
        The number in ``limit``.
    margin : float
        Signed distance from the value to ``limit_value`` in the quantity's units,
        positive on the allowed side.
    failed_limit : str or None
        For Level N >= 2, the Level N-1 limit the values violate (the reason the
        Level is not N-1); the most violated one if several are.  ``None`` for
        Level 1.  For Level 4 it is the same limit as ``limit``.
    failed_quantity, failed_value, failed_limit_value : str, float, float or None
        Quantity, its value and the limit number of ``failed_limit``.
    failed_margin : float or None
        Signed distance to ``failed_limit_value`` in that quantity's units (< 0).
    category, airplane_class : str or None
        The category and class assessed; ``None`` where the criterion does not
        depend on them.
    inputs : tuple of (str, float)
        Every quantity value the criterion was evaluated on (the finite ones: not an
        infinite ``T2``, ``T2_s`` or ``tau_R``).

    Notes
    -----
    "Nearest" and "most violated" compare limits by margin relative to the value,
    ``margin / |value|``, so limits on different quantities (CAP, omega_sp,
    n_alpha) can be ranked; within one quantity this is the same as comparing the
    margins themselves.  Ties go to the earlier row of :data:`LIMITS`.
    """

    criterion: str
    paragraph: str
    quantity: str
    value: float
    level: int
    level_name: str
    limit: str
    limit_value: float
    margin: float
    failed_limit: str | None = None
    failed_quantity: str | None = None
    failed_value: float | None = None
    failed_limit_value: float | None = None
    failed_margin: float | None = None
    category: str | None = None
    airplane_class: str | None = None
    inputs: tuple[tuple[str, float], ...] = ()

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary of the verdict (``inputs`` as a dict)."""
        return {
            "criterion": self.criterion,
            "paragraph": self.paragraph,
            "quantity": self.quantity,
            "value": float(self.value),
            "level": int(self.level),
            "level_name": self.level_name,
            "limit": self.limit,
            "limit_value": float(self.limit_value),
            "margin": float(self.margin),
            "failed_limit": self.failed_limit,
            "failed_quantity": self.failed_quantity,
            "failed_value": None if self.failed_value is None else float(self.failed_value),
            "failed_limit_value": (
                None if self.failed_limit_value is None else float(self.failed_limit_value)
            ),
            "failed_margin": None if self.failed_margin is None else float(self.failed_margin),
            "category": self.category,
            "airplane_class": self.airplane_class,
            "inputs": {name: float(value) for name, value in self.inputs},
        }


# -------------------------------------------------------------------- evaluator
_BOUNDS = np.array(["min", "max", ""])


@dataclass(frozen=True, eq=False)
class LimitChoice:
    """One side of one limit chosen at each point (the deciding or the failed limit).

    Attributes
    ----------
    row : numpy.ndarray of int
        Index into :data:`LIMITS`; -1 where there is none (not assessable, or Level 1
        for the failed limit).
    bound : numpy.ndarray of str
        ``"min"`` or ``"max"``; ``""`` where there is none.
    value : numpy.ndarray
        Value of the limited quantity (NaN where none).
    limit_value : numpy.ndarray
        The bound at that point (NaN where none).
    margin : numpy.ndarray
        Signed distance from ``value`` to ``limit_value``, positive on the allowed side
        (0 for a value inside by less than the 1e-9 tolerance); NaN where none.
    """

    row: np.ndarray
    bound: np.ndarray
    value: np.ndarray
    limit_value: np.ndarray
    margin: np.ndarray

    def limit(self, i: int) -> Limit | None:
        """The :class:`Limit` chosen at point ``i`` (None where there is none)."""
        k = int(self.row[i])
        return None if k < 0 else LIMITS[k]


@dataclass(frozen=True, eq=False)
class _Table:
    """The bounds of one criterion in one category and class, one check a bound.

    ``K`` checks sorted by Level (stably: within a Level, :data:`LIMITS` order, ``min``
    before ``max``), so that each Level is a slice and ties go to the earlier row.
    """

    row: np.ndarray  # (K,) index into LIMITS
    upper: np.ndarray  # (K,) 1 for a max bound, 0 for a min
    # (quantity, bound, upper, offset, (ceiling, ceiling_scale) or None)
    checks: tuple[tuple[str, float, bool, str | None, tuple[float, str] | None], ...]
    levels: tuple[slice, ...]  # the checks of Level 1, 2, 3


_TABLES: dict[tuple[str, str | None, str | None], tuple[tuple[Limit, ...], _Table]] = {}


def _table(criterion: str, category: str | None, airplane_class: str | None) -> _Table:
    """The checks of a criterion, built once per :data:`LIMITS` table."""
    key = (criterion, category, airplane_class)
    cached = _TABLES.get(key)
    if cached is not None and cached[0] is LIMITS:
        return cached[1]
    checks = []
    for i in _row_indices(criterion, category, airplane_class):
        row = LIMITS[i]
        cap = None
        if row.ceiling is not None and row.ceiling_scale is not None:
            cap = (float(row.ceiling), row.ceiling_scale)
        for side, bound in enumerate((row.minimum, row.maximum)):
            if bound is not None:
                ceiling = cap if side == 0 else None
                checks.append((row.level, i, side, float(bound), row.quantity, row.offset, ceiling))
    checks.sort(key=lambda c: c[0])
    levels = []
    for lvl in _LEVELS:
        mine = [k for k, c in enumerate(checks) if c[0] == lvl]
        if not mine:
            where = f"{criterion}, Cat {category}, Class {airplane_class}"
            raise LookupError(f"no Level {lvl} limits for {where}")
        levels.append(slice(mine[0], mine[-1] + 1))
    table = _Table(
        row=np.array([c[1] for c in checks], dtype=int),
        upper=np.array([c[2] for c in checks], dtype=int),
        checks=tuple((c[4], c[3], bool(c[2]), c[5], c[6]) for c in checks),
        levels=tuple(levels),
    )
    _TABLES[key] = (LIMITS, table)
    return table


@dataclass(frozen=True, eq=False)
class _Checks:
    """Every check of a :class:`_Table` at every point: ``(K, N)`` arrays.

    ``value``, ``limit`` and ``margin`` (positive on the allowed side; < 0 where met
    within the tolerance) are kept only for choosing the deciding and failed limits.
    """

    table: _Table
    met: np.ndarray
    value: np.ndarray | None = None
    limit: np.ndarray | None = None
    margin: np.ndarray | None = None


def _bound_at(
    bound: float,
    offset: str | None,
    ceiling: tuple[float, str] | None,
    quantities: Mapping[str, np.ndarray],
) -> Any:
    """A bound at every point: plus its offset, at most its ceiling."""
    limit = bound if offset is None else bound + quantities[offset]
    if ceiling is not None:
        limit = np.minimum(limit, ceiling[0] * quantities[ceiling[1]])
    return limit


def _checks(table: _Table, quantities: Mapping[str, np.ndarray], n: int, keep: bool) -> _Checks:
    """Check every bound at every point, one bound at a time (N-long temporaries)."""
    shape = (len(table.checks), n)
    met = np.empty(shape, dtype=bool)
    if keep:
        values, limits, margins = np.empty(shape), np.empty(shape), np.empty(shape)
    with np.errstate(invalid="ignore"):
        for k, (name, bound, upper, offset, ceiling) in enumerate(table.checks):
            value = quantities[name]
            limit = _bound_at(bound, offset, ceiling, quantities)
            margin = limit - value if upper else value - limit
            # (an infinitely violated bound, e.g. an infinite tau_R, is not met within the
            # tolerance of an infinite value)
            met[k] = (margin >= -_REL_TOL * np.maximum(abs(limit), np.abs(value))) & (
                margin > -np.inf
            )
            if keep:
                values[k], limits[k], margins[k] = value, limit, margin
    if not keep:
        return _Checks(table, met)
    return _Checks(table, met, values, limits, margins)


def _levels(checks: _Checks, n: int) -> np.ndarray:
    """The smallest Level N whose checks are all met (4 if none), at every point."""
    level = np.full(n, WORSE_THAN_LEVEL_3)
    met = checks.met
    for lvl, rows in zip(reversed(_LEVELS), reversed(checks.table.levels), strict=True):
        level = np.where(met[rows].all(axis=0), lvl, level)
    return level


def _closeness(value: np.ndarray, margin: np.ndarray, met: np.ndarray) -> np.ndarray:
    """``margin / |value|``: how near each check is to failing (negative: failed)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        close = margin / np.abs(value)
    on_zero = np.where(margin == 0.0, 0.0, np.copysign(np.inf, margin))
    close = np.where(value == 0.0, on_zero, close)
    return np.where(np.isinf(value), np.where(met, np.inf, -np.inf), close)


def _choose(checks: _Checks, margin: np.ndarray, k: np.ndarray) -> list[LimitChoice]:
    """The checks ``k[j]`` (one per point, -1 for none) as :class:`LimitChoice` s."""
    none = k < 0
    kk = np.maximum(k, 0)
    cols = np.arange(k.shape[1])
    table = checks.table
    assert checks.value is not None and checks.limit is not None
    row, bound = table.row[kk], _BOUNDS[table.upper[kk]]
    value, limit, margin = checks.value[kk, cols], checks.limit[kk, cols], margin[kk, cols]
    if none.any():
        row[none], bound[none] = -1, ""
        for a in (value, limit, margin):
            a[none] = np.nan
    return [LimitChoice(*parts) for parts in zip(row, bound, value, limit, margin, strict=True)]


def _decide(checks: _Checks, level: np.ndarray) -> list[LimitChoice]:
    """Deciding and failed checks (nearest, most violated; ties to the earlier row)."""
    assert checks.value is not None and checks.margin is not None
    met = checks.met
    margin = np.where(met, np.maximum(checks.margin, 0.0), checks.margin)  # 0 within tolerance
    close = _closeness(checks.value, margin, met)
    nearest = np.zeros((WORSE_THAN_LEVEL_3 + 1, level.size), dtype=int)
    violated = np.zeros_like(nearest)
    for lvl, rows in zip(_LEVELS, checks.table.levels, strict=True):
        nearest[lvl] = rows.start + np.argmin(close[rows], axis=0)
        violated[lvl] = rows.start + np.argmin(np.where(met[rows], np.inf, close[rows]), axis=0)
    nearest[WORSE_THAN_LEVEL_3] = violated[3]
    cols = np.arange(level.size)
    deciding = np.where(level > 0, nearest[level, cols], -1)
    failed = np.where(level >= 2, violated[np.maximum(level - 1, 0), cols], -1)
    return _choose(checks, margin, np.stack([deciding, failed]))


def _column(value: Any, n: int | None) -> np.ndarray:
    """A scalar or 1-d array as a float array of length n (n None: its own length)."""
    a = np.asarray(value, dtype=float)
    if a.ndim > 1:
        raise ValueError(f"inputs must be scalars or 1-d arrays, found shape {a.shape}")
    if a.ndim == 0 or (a.size == 1 and n is not None and n != 1):
        return np.full(1 if n is None else n, a.reshape(-1)[0])
    if n is not None and a.size != n:
        raise ValueError(f"inputs must have one length, found {a.size} and {n}")
    return a


def _arrays(inputs: Mapping[str, Any], names: Iterable[str]) -> dict[str, np.ndarray]:
    raw = {name: np.asarray(inputs[name], dtype=float) for name in names}
    n = max(a.size if a.ndim else 1 for a in raw.values())
    return {name: _column(a, n) for name, a in raw.items()}


def _assessable(crit: Criterion, arrays: Mapping[str, np.ndarray]) -> np.ndarray:
    """Points whose inputs are all finite, and > 0 where the criterion says so."""
    ok = np.ones(len(next(iter(arrays.values()))), dtype=bool)
    for name, a in arrays.items():
        ok &= np.isfinite(a)
        if name in crit.positive:
            ok &= a > 0.0
    return ok


def _quantities(
    crit: Criterion, inputs: Mapping[str, Any], arrays: Mapping[str, np.ndarray], scalar: bool
) -> dict[str, np.ndarray]:
    """The criterion's quantities as length-N arrays.

    A single point with valid inputs is computed on Python floats, so that it gets
    exactly the numbers of scalar arithmetic (``x**2`` of a float is C ``pow``, of an
    array a multiplication: they differ in the last bit for about 0.1 % of values).
    """
    n = len(next(iter(arrays.values())))
    args = {k: float(inputs[k]) for k in crit.inputs} if scalar else arrays
    with np.errstate(all="ignore"):
        raw = crit.compute(args)
    return {q: _column(v, n) for q, v in raw.items()}


@dataclass(frozen=True, eq=False)
class Evaluation:
    """One criterion judged at N points.

    Attributes
    ----------
    criterion : str
        Key of :data:`CRITERIA`.
    category, airplane_class : str or None
        Context judged in (None where the criterion does not depend on it).
    quantities : mapping of str to numpy.ndarray
        The criterion's quantities at every point (meaningless where not assessable).
    assessable : numpy.ndarray of bool
        Points whose inputs are finite (and > 0 where the criterion requires it).
    level : numpy.ndarray of int
        1, 2, 3 or 4; 0 (:data:`NOT_ASSESSED`) where not assessable.
    deciding, failed : LimitChoice or None
        The deciding and the failed limit at every point; None unless evaluated with
        ``detail=True``.
    """

    criterion: str
    category: str | None
    airplane_class: str | None
    quantities: Mapping[str, np.ndarray]
    assessable: np.ndarray
    level: np.ndarray
    deciding: LimitChoice | None = None
    failed: LimitChoice | None = None

    def verdict(self, i: int = 0) -> Verdict:
        """The :class:`Verdict` at point ``i``.

        Raises
        ------
        ValueError
            If the point is not assessable or the evaluation has no detail.
        """
        if self.deciding is None or self.failed is None:
            raise ValueError("verdict() needs an evaluation with detail=True")
        if not self.assessable[i]:
            raise ValueError(f"point {i} of {self.criterion} is not assessable")
        level = int(self.level[i])
        deciding, failed = self.deciding.limit(i), self.failed.limit(i)
        assert deciding is not None

        def text(limit: Limit, choice: LimitChoice) -> str:
            return limit.describe(str(choice.bound[i]), self.category, self.airplane_class)

        def number(choice: LimitChoice, name: str) -> float | None:
            return None if failed is None else float(getattr(choice, name)[i])

        return Verdict(
            criterion=self.criterion,
            paragraph=CRITERIA[self.criterion].paragraph,
            quantity=deciding.quantity,
            value=float(self.deciding.value[i]),
            level=level,
            level_name=LEVEL_NAMES[level],
            limit=text(deciding, self.deciding),
            limit_value=float(self.deciding.limit_value[i]),
            margin=float(self.deciding.margin[i]),
            failed_limit=None if failed is None else text(failed, self.failed),
            failed_quantity=None if failed is None else failed.quantity,
            failed_value=number(self.failed, "value"),
            failed_limit_value=number(self.failed, "limit_value"),
            failed_margin=number(self.failed, "margin"),
            category=self.category,
            airplane_class=self.airplane_class,
            inputs=tuple(
                (q, float(v[i])) for q, v in self.quantities.items() if math.isfinite(v[i])
            ),
        )


def evaluate(
    criterion: str,
    inputs: Mapping[str, ArrayLike],
    category: str | None = None,
    airplane_class: str | None = None,
    *,
    detail: bool = True,
) -> Evaluation:
    """Judge one criterion at N points against its :data:`LIMITS` rows.

    The Level is the smallest N whose rows are all met (each row checked against its
    quantity, both bounds inclusive with a 1e-9 relative tolerance), 4 if Level 3 is
    not met, 0 where the point is not assessable.  With ``detail``, the deciding
    limit is, for Level N <= 3, the Level N bound nearest to the value; for Level 4
    the Level 3 bound most violated; the failed limit (Level >= 2) is the most
    violated Level N-1 bound.  Nearness is ``margin / |value|``; ties go to the
    earlier row (and ``min`` before ``max``).

    Parameters
    ----------
    criterion : str
        Key of :data:`CRITERIA`.
    inputs : mapping of str to array_like
        The criterion's inputs by its own input names (``Criterion.inputs`` keys):
        scalars or 1-d arrays of one length.
    category, airplane_class : str or None
        Required where the criterion depends on them, ignored otherwise.
    detail : bool
        Also choose the deciding and failed limits (the Levels alone are faster).

    Returns
    -------
    Evaluation

    Raises
    ------
    ValueError
        If the criterion, a needed category or class is unknown, or inputs are not
        scalars or 1-d arrays of one length.
    LookupError
        If a Level has no rows in this category and class.
    """
    crit = _criterion(criterion)
    category, airplane_class = _context(crit, category, airplane_class)
    table = _table(crit.name, category, airplane_class)
    arrays = _arrays(inputs, crit.inputs)
    ok = _assessable(crit, arrays)
    scalar = all(np.ndim(inputs[k]) == 0 for k in crit.inputs) and bool(ok.all())
    quantities = _quantities(crit, inputs, arrays, scalar)
    n = len(ok)
    checks = _checks(table, quantities, n, detail)
    level = np.where(ok, _levels(checks, n), NOT_ASSESSED)
    deciding, failed = _decide(checks, level) if detail else (None, None)
    return Evaluation(crit.name, category, airplane_class, quantities, ok, level, deciding, failed)


# ------------------------------------------------------------ single points
def _point(
    criterion: str, inputs: Mapping[str, Any], category: Any, airplane_class: Any
) -> Verdict:
    """The Verdict of one point: the category, the class, then each input is checked."""
    crit = _criterion(criterion)
    category, airplane_class = _context(crit, category, airplane_class)
    x = {name: _finite(name, inputs[name], positive=name in crit.positive) for name in crit.inputs}
    return evaluate(crit.name, x, category, airplane_class).verdict(0)


# ------------------------------------------------------------ derivatives
_STEP = 1e-30  # the complex step: f(x + i h dx) = f(x) + i h f'(x) dx to rounding


@dataclass(frozen=True, eq=False)
class Check:
    """One side of one limit at one point, and its margin's derivatives.

    Attributes
    ----------
    criterion, row, bound, level, quantity :
        The criterion, the index into :data:`LIMITS`, ``"min"`` or ``"max"``, the
        Level the limit is a requirement of, the limited quantity.
    text : str
        :meth:`Limit.describe` of that side.
    value, limit_value, margin : float
        The quantity, the bound at the point (offset and ceiling applied) and the
        signed distance between them, positive on the allowed side.
    d_value, d_margin : numpy.ndarray
        Their derivatives along each tangent (``(m,)``).
    """

    criterion: str
    row: int
    bound: str
    level: int
    quantity: str
    text: str
    value: float
    limit_value: float
    margin: float
    d_value: np.ndarray
    d_margin: np.ndarray


def _complex_quantities(
    crit: Criterion, inputs: Mapping[str, ArrayLike], tangents: Mapping[str, ArrayLike]
) -> dict[str, np.ndarray]:
    """The criterion's quantities at inputs + i·h·tangent, complex each: ``(m,)`` at one
    point, ``(N, m)`` for inputs ``(N,)`` of N points with tangents ``(N, m)``."""
    lead = np.broadcast_shapes(*(np.shape(inputs[k]) for k in crit.inputs))
    m = _directions(tangents)
    shape = (*lead, max(m, 1))  # (no directions at all: one of zeros, for the values)
    x = {
        k: np.asarray(inputs[k], dtype=float)[..., None]
        + 1j * _STEP * np.broadcast_to(tangents.get(k, 0.0) if m else 0.0, shape)
        for k in crit.inputs
    }
    with np.errstate(all="ignore"):
        raw = crit.compute(x)
    return {q: np.broadcast_to(np.asarray(v, complex), shape) for q, v in raw.items()}


def _directions(tangents: Mapping[str, ArrayLike]) -> int:
    """How many directions the tangents hold (their last axis)."""
    return max((np.shape(t)[-1] if np.ndim(t) else 1 for t in tangents.values()), default=1)


def level_checks(
    criterion: str,
    inputs: Mapping[str, float],
    tangents: Mapping[str, ArrayLike],
    category: str | None = None,
    airplane_class: str | None = None,
) -> list[Check]:
    """Every bound of a criterion at one point, with exact derivatives of its margin.

    The derivatives are complex steps through the criterion's own ``compute`` and the
    bound's offset and ceiling (both analytic on the side of every branch the point is
    on), so CAP's n/α, the Dutch-roll limit's rise with ω_nd²|φ/β|_d and a ceiling all
    move the margin as they move the Level.

    Parameters
    ----------
    criterion : str
        Key of :data:`CRITERIA`.
    inputs : mapping of str to float
        The criterion's inputs by its own names (as for :func:`evaluate`).
    tangents : mapping of str to array_like
        ``d(input)/dp`` along ``m`` directions (missing: 0).
    category, airplane_class : str or None
        As for :func:`evaluate`.

    Returns
    -------
    list of Check
        In the table's order: by Level, then :data:`LIMITS` order, ``min`` before ``max``.
    """
    crit = _criterion(criterion)
    category, airplane_class = _context(crit, category, airplane_class)
    table = _table(crit.name, category, airplane_class)
    q = _complex_quantities(crit, inputs, tangents)
    m = _directions(tangents)
    out = []
    with np.errstate(all="ignore"):
        for k, (name, bound, upper, offset, ceiling) in enumerate(table.checks):
            row = LIMITS[int(table.row[k])]
            value = q[name]
            limit = np.broadcast_to(_bound_at(bound, offset, ceiling, q), value.shape)
            margin = limit - value if upper else value - limit
            side = "max" if upper else "min"
            out.append(
                Check(
                    crit.name,
                    int(table.row[k]),
                    side,
                    row.level,
                    name,
                    row.describe(side, category, airplane_class),
                    float(value[0].real),
                    float(limit[0].real),
                    float(margin[0].real),
                    value.imag[:m] / _STEP,
                    margin.imag[:m] / _STEP,
                )
            )
    return out


def quantity_derivatives(
    criterion: str, inputs: Mapping[str, ArrayLike], tangents: Mapping[str, ArrayLike]
) -> dict[str, np.ndarray]:
    """``{quantity: d(quantity)}`` of a criterion (CAP, τ_R, T2 …) along the tangents.

    Parameters
    ----------
    criterion : str
        Key of :data:`CRITERIA`.
    inputs : mapping
        The criterion's inputs by its own names: floats (one point) or ``(N,)`` arrays.
    tangents : mapping
        ``d(input)/dp``: ``(m,)`` (one point) or ``(N, m)`` (missing: 0).

    Returns
    -------
    dict
        ``(m,)`` or ``(N, m)`` each (whatever the point's branch, assessable or not).
    """
    q = _complex_quantities(_criterion(criterion), inputs, tangents)
    m = _directions(tangents)
    return {name: v.imag[..., :m] / _STEP for name, v in q.items()}


def verdict_derivatives(
    criterion: str,
    inputs: Mapping[str, float],
    tangents: Mapping[str, ArrayLike],
    category: str | None = None,
    airplane_class: str | None = None,
    evaluation: Evaluation | None = None,
) -> dict[str, np.ndarray]:
    """d(margin) of a point's deciding limit, and of its failed limit if it has one.

    The limits are those :func:`evaluate` chooses at the point (held fixed: a margin
    is differentiable while the same limit decides); ``evaluation`` is that evaluation
    if the caller has it already.

    Returns
    -------
    dict
        ``{"margin": (m,)}``, plus ``"failed_margin"`` for Level 2 and worse.
    """
    ev = evaluation or evaluate(criterion, dict(inputs), category, airplane_class)
    if not ev.assessable[0]:
        raise ValueError(f"{criterion} cannot be assessed at this point")
    checks = {
        (c.row, c.bound): c
        for c in level_checks(criterion, inputs, tangents, category, airplane_class)
    }
    out = {}
    for key, choice in (("margin", ev.deciding), ("failed_margin", ev.failed)):
        assert choice is not None
        if choice.row[0] >= 0:
            out[key] = checks[(int(choice.row[0]), str(choice.bound[0]))].d_margin
    return out


def short_period_damping(zeta: float, category: str) -> Verdict:
    """Level of the short-period damping ratio (3.2.2.1.2, Table IV).

    Parameters
    ----------
    zeta : float
        Short-period damping ratio zeta_sp.
    category : {"A", "B", "C"}
        Flight-phase category.

    Returns
    -------
    Verdict
        Criterion ``"short_period_damping"`` on quantity ``"zeta_sp"``.

    Raises
    ------
    ValueError
        If the category is invalid or ``zeta`` is not finite.
    """
    return _point("short_period_damping", {"zeta": zeta}, category, None)


def short_period_frequency(
    omega_sp: float, n_alpha: float, category: str, airplane_class: str
) -> Verdict:
    """Level of the short-period frequency (3.2.2.1.1, Figures 1-3).

    The Level is the worst of the CAP = omega_sp**2 / (n/alpha) limits and the
    omega_sp and n/alpha floors of the category and class.

    Parameters
    ----------
    omega_sp : float
        Short-period undamped natural frequency [rad/s], > 0.
    n_alpha : float
        Load factor per angle of attack n/alpha [g/rad], > 0.
    category : {"A", "B", "C"}
        Flight-phase category.
    airplane_class : {"I", "II-L", "II-C", "III", "IV"}
        Airplane class.

    Returns
    -------
    Verdict
        Criterion ``"short_period_frequency"``; its quantity is whichever of
        ``"CAP"``, ``"omega_sp"``, ``"n_alpha"`` carries the deciding limit, and
        ``inputs`` holds all three.

    Raises
    ------
    ValueError
        If the category or class is invalid or an input is not a positive finite number.
    """
    inputs = {"omega_sp": omega_sp, "n_alpha": n_alpha}
    return _point("short_period_frequency", inputs, category, airplane_class)


def time_to_double(zeta: float, omega_n: float) -> float:
    """Time to double amplitude of a second-order mode [s].

    Parameters
    ----------
    zeta : float
        Damping ratio.
    omega_n : float
        Undamped natural frequency [rad/s], > 0.

    Returns
    -------
    float
        ``ln 2 / |zeta * omega_n|`` for an unstable oscillation (-1 < zeta < 0);
        ``ln 2 / lambda`` with ``lambda = omega_n * (|zeta| + sqrt(zeta**2 - 1))``,
        the faster divergent root, for zeta <= -1; ``inf`` when zeta >= 0.
        (ln 2 = 0.693...)  See :func:`time_to_double_array` for arrays.

    Raises
    ------
    ValueError
        If ``zeta`` is not finite or ``omega_n`` is not a positive finite number.
    """
    zeta = _finite("zeta", zeta)
    omega_n = _finite("omega_n", omega_n, positive=True)
    return float(time_to_double_array(zeta, omega_n))


def phugoid_damping(zeta: float, omega_n: float) -> Verdict:
    """Level of phugoid stability (3.2.1.2).

    A stable or neutral phugoid (zeta >= 0) is judged on zeta_p (Level 1:
    >= 0.04, Level 2: >= 0); an unstable one fails Level 2 and is judged on its
    time to double amplitude T2 (Level 3: >= 55 s), see :func:`time_to_double`.

    Parameters
    ----------
    zeta : float
        Phugoid damping ratio zeta_p.
    omega_n : float
        Phugoid undamped natural frequency [rad/s], > 0.

    Returns
    -------
    Verdict
        Criterion ``"phugoid_damping"``, quantity ``"zeta_p"`` or ``"T2"``.

    Raises
    ------
    ValueError
        If ``zeta`` is not finite or ``omega_n`` is not a positive finite number.
    """
    return _point("phugoid_damping", {"zeta": zeta, "omega_n": omega_n}, None, None)


def assess_longitudinal(
    *,
    zeta_sp: float,
    omega_sp: float,
    n_alpha: float,
    zeta_p: float,
    omega_p: float,
    airplane_class: str,
    category: str,
) -> list[Verdict]:
    """All longitudinal verdicts for one flight condition.

    Parameters
    ----------
    zeta_sp, omega_sp : float
        Short-period damping ratio and natural frequency [rad/s].
    n_alpha : float
        Load factor per angle of attack [g/rad].
    zeta_p, omega_p : float
        Phugoid damping ratio and natural frequency [rad/s].
    airplane_class : {"I", "II-L", "II-C", "III", "IV"}
        Airplane class.
    category : {"A", "B", "C"}
        Flight-phase category.

    Returns
    -------
    list of Verdict
        Short-period damping, short-period frequency and phugoid verdicts, in that order.

    Raises
    ------
    ValueError
        If the class or category is invalid (the class is checked first) or an input
        is not a valid number.
    """
    _check_class(airplane_class)
    _check_category(category)
    return [
        short_period_damping(zeta_sp, category),
        short_period_frequency(omega_sp, n_alpha, category, airplane_class),
        phugoid_damping(zeta_p, omega_p),
    ]


def worst_level(verdicts: Iterable[Verdict]) -> int:
    """Worst (largest) Level among verdicts.

    Raises
    ------
    ValueError
        If there are no verdicts.
    """
    levels = [v.level for v in verdicts]
    if not levels:
        raise ValueError("worst_level() needs at least one verdict")
    return max(levels)


# ----------------------------------------------- studies and reports (generic)
def _size(crits: Sequence[Criterion], values: Mapping[str, Any], size: int | None) -> int:
    if size is not None:
        return int(size)
    for crit in crits:
        for source in crit.inputs.values():
            if values.get(source) is not None:
                return int(np.size(values[source]))
    raise ValueError("assess() found none of the criteria's sources in values; pass size=")


def _source(values: Mapping[str, Any], source: str, n: int) -> np.ndarray:
    """A source as a length-n float array; all NaN where it is missing or None."""
    value = values.get(source)
    if value is None:
        return np.full(n, math.nan)
    return _column(value, n)


def assess(
    criteria: Sequence[str],
    values: Mapping[str, ArrayLike | None],
    category: str,
    airplane_class: str,
    *,
    size: int | None = None,
) -> dict[str, np.ndarray]:
    """Levels of several criteria at N points, and their study columns.

    Parameters
    ----------
    criteria : sequence of str
        Keys of :data:`CRITERIA` (e.g. a model's ``criteria``), in column order.
    values : mapping of str to array_like or None
        Sources by name (``"short_period.zeta"``, ``"short_period.wn"``,
        ``"phugoid.wn"``, ``"n_alpha"`` ...), each of length N; others are ignored.
        A missing (or None) source is not available: its criteria give Level 0.
    category : {"A", "B", "C"}
        Flight-phase category.
    airplane_class : {"I", "II-L", "II-C", "III", "IV"}
        Airplane class.
    size : int, optional
        N, needed only if ``values`` holds none of the sources.

    Returns
    -------
    dict of str to numpy.ndarray
        One int array per criterion (its name: Level 1-4, 0 where not assessable),
        ``"level"`` (the worst; 0 where any criterion is not assessable), then each
        criterion's derived ``columns`` (e.g. ``"CAP"``; NaN where not assessable), in
        the order of :func:`study_columns`.

    Raises
    ------
    ValueError
        If the category, class or a criterion is unknown.
    """
    _check_category(category)
    _check_class(airplane_class)
    crits = [_criterion(name) for name in criteria]
    n = _size(crits, values, size)
    out: dict[str, np.ndarray] = {}
    derived: dict[str, np.ndarray] = {}
    ok = np.ones(n, dtype=bool)
    worst = np.zeros(n, dtype=int)
    for crit in crits:
        inputs = {name: _source(values, source, n) for name, source in crit.inputs.items()}
        ev = evaluate(crit.name, inputs, category, airplane_class, detail=False)
        out[crit.name] = ev.level
        ok &= ev.assessable | _excused(crit, values, n)
        worst = np.maximum(worst, ev.level)
        for quantity in crit.columns:
            derived[quantity] = np.where(ev.assessable, ev.quantities[quantity], np.nan)
    out["level"] = np.where(ok, worst, NOT_ASSESSED)
    out.update(derived)
    return out


def _excused(crit: Criterion, values: Mapping[str, Any], n: int) -> np.ndarray:
    """Where a criterion's mode is absent because another took its place (N,) bool.

    The roll and spiral criteria where the two merged into a coupled roll-spiral
    oscillation, and 3.3.1.4 where they did not: their absence does not make the
    overall Level unassessable.
    """
    if not crit.excused_by:
        return np.zeros(n, dtype=bool)
    with np.errstate(invalid="ignore"):
        present = [np.isfinite(_source(values, s, n)) for s in crit.excused_by]
    return np.logical_and.reduce(present)


def excused(criterion: str, values: Mapping[str, Any]) -> bool:
    """Whether a criterion's mode is absent at one point because another took its place
    (:attr:`Criterion.excused_by`: roll and spiral merged into a coupled roll-spiral)."""
    return bool(_excused(_criterion(criterion), values, 1)[0])


def study_columns(criteria: Sequence[str]) -> tuple[tuple[str, str, str], ...]:
    """The columns :func:`assess` gives: ``(key, unit, words)``, in its order.

    A study names them ``fq.<key>``: one Level column per criterion, ``level`` (the
    worst), then the criteria's derived quantities (``CAP``).
    """
    crits = [_criterion(name) for name in criteria]
    out = [(c.name, "Level", f"MIL-F-8785C {c.name.replace('_', ' ')} Level") for c in crits]
    out.append(("level", "Level", "MIL-F-8785C Level"))
    out += [(q, unit, q) for c in crits for q, unit in c.columns.items()]
    return tuple(out)


def criteria_for(families: Iterable[str]) -> tuple[str, ...]:
    """Names of the criteria that judge these mode families, in :data:`CRITERIA` order."""
    wanted = set(families)
    return tuple(name for name, crit in CRITERIA.items() if crit.family in wanted)


def point_values(modes: Iterable[Any], outputs: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The sources of one point by name, from its modes and its model outputs.

    Parameters
    ----------
    modes : iterable of Mode or None
        Labelled modes (anything with ``name`` and the figures, e.g. ``wn``, ``zeta``);
        None entries are skipped, so a missing mode leaves its sources out.
    outputs : mapping, optional
        Model outputs by name (``{"n_alpha": ...}``).

    Returns
    -------
    dict
        ``{"short_period.zeta": ..., "short_period.wn": ..., "n_alpha": ...}``: every
        ``"<family>.<figure>"`` source of :data:`CRITERIA` that a mode provides, and
        the outputs.
    """
    values = dict(outputs or {})
    sources = {s for crit in CRITERIA.values() for s in crit.inputs.values()}
    for mode in modes:
        if mode is None:
            continue
        for source in sources:
            family, _, figure = source.partition(".")
            if family == mode.name and figure:
                values[source] = getattr(mode, figure)
    return values


def point_verdicts(
    criteria: Sequence[str],
    values: Mapping[str, Any],
    category: str,
    airplane_class: str,
) -> list[dict[str, Any]]:
    """Verdict dictionaries of several criteria at one point, as a report lists them.

    Parameters
    ----------
    criteria : sequence of str
        Keys of :data:`CRITERIA`, in the order to list them.
    values : mapping of str to float or None
        Sources by name, as for :func:`assess` but scalars (a mode's ``wn`` and
        ``zeta``, the trim's ``n_alpha``); missing means None.
    category, airplane_class : str
        Flight-phase category and airplane class.

    Returns
    -------
    list of dict
        :meth:`Verdict.to_dict` for each criterion that can be assessed; otherwise
        ``{"criterion", "paragraph", "level": None, "level_name": "not assessed",
        "reason"}`` with the reason the single-point function gives (e.g. ``"omega_sp
        must be a positive finite number, got 0.0"``).
    """
    out: list[dict[str, Any]] = []
    for name in criteria:
        crit = _criterion(name)
        inputs = {k: values.get(source) for k, source in crit.inputs.items()}
        try:
            absent = [s for k, s in crit.inputs.items() if inputs[k] is None]
            if absent:
                raise ValueError(_ABSENT.get(crit.family, f"no value of {', '.join(absent)}"))
            verdict = _point(name, inputs, category, airplane_class)
        except (ValueError, TypeError) as exc:
            out.append(
                {
                    "criterion": name,
                    "paragraph": crit.paragraph,
                    "level": None,
                    "level_name": "not assessed",
                    "reason": str(exc),
                }
            )
            continue
        out.append(verdict.to_dict())
    return out


#: why a criterion is not assessed when its mode is absent (default: the missing sources)
_ABSENT = {
    "roll_spiral": "no coupled roll-spiral oscillation: roll and spiral are separate real roots",
}


def limits_table(
    criteria: Sequence[str], category: str | None, airplane_class: str | None
) -> list[dict[str, Any]]:
    """The rows of :data:`LIMITS` that judge these criteria, as plain dictionaries.

    Parameters
    ----------
    criteria : sequence of str
        Keys of :data:`CRITERIA`, in order.
    category, airplane_class : str or None
        Keep only the rows that apply (None keeps every category or class).

    Returns
    -------
    list of dict
        ``{"criterion", "quantity", "unit", "level", "minimum", "maximum",
        "paragraph", "source"}`` per row (and ``"offset"``, ``"ceiling"`` and
        ``"ceiling_scale"`` for a row that has them).
    """
    out = []
    for name in criteria:
        for row in limits_for(name, category=category, airplane_class=airplane_class):
            entry = {
                "criterion": row.criterion,
                "quantity": row.quantity,
                "unit": row.unit,
                "level": row.level,
                "minimum": row.minimum,
                "maximum": row.maximum,
                "paragraph": row.paragraph,
                "source": row.source,
            }
            if row.offset is not None:
                entry["offset"] = row.offset
            if row.ceiling is not None:
                entry["ceiling"] = row.ceiling
                entry["ceiling_scale"] = row.ceiling_scale
            out.append(entry)
    return out


# ----------------------------------------------------------------------- chart
@dataclass(frozen=True)
class ChartLine:
    """A stretch of a Level boundary on the short-period chart.

    Attributes
    ----------
    level : int
        Level whose region this line bounds (the region includes the line).
    quantity : str
        ``"CAP"``, ``"omega_sp"`` or ``"n_alpha"``.
    bound : {"min", "max"}
        Side of the limit; the Level N region is on the ``>=`` side of a min.
    limit_value : float
        The limit number.
    label : str
        Same text as :attr:`Verdict.limit` for this limit.
    n_alpha, omega_sp : tuple of float
        Points of the line [g/rad], [rad/s]; straight between points on log-log axes.
    """

    level: int
    quantity: str
    bound: str
    limit_value: float
    label: str
    n_alpha: tuple[float, ...]
    omega_sp: tuple[float, ...]

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary."""
        return {
            "level": self.level,
            "quantity": self.quantity,
            "bound": self.bound,
            "limit_value": self.limit_value,
            "label": self.label,
            "n_alpha": list(self.n_alpha),
            "omega_sp": list(self.omega_sp),
        }


@dataclass(frozen=True)
class ChartRegion:
    """The closed region of one Level, clipped to the chart frame.

    ``n_alpha`` and ``omega_sp`` are the polygon vertices in order (first
    vertex not repeated): the lower boundary left to right, then the upper one
    right to left.  Empty tuples if the Level has no area inside the frame.
    """

    level: int
    n_alpha: tuple[float, ...]
    omega_sp: tuple[float, ...]

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary."""
        return {"level": self.level, "n_alpha": list(self.n_alpha), "omega_sp": list(self.omega_sp)}


@dataclass(frozen=True)
class ShortPeriodChart:
    """Level boundaries of the MIL-F-8785C short-period chart (log-log omega_sp vs n/alpha).

    Attributes
    ----------
    category, airplane_class : str
        What the chart is for.
    paragraph, source : str
        ``"3.2.2.1.1"`` and ``"Figure 1"`` / ``"Figure 2"`` / ``"Figure 3"``.
    n_alpha_range, omega_range : tuple of float
        Chart frame [g/rad], [rad/s].
    lines : tuple of ChartLine
        Every limit-formed stretch of boundary of each Level region (frame edges
        excluded), Level 1 first.  Lines of different Levels may coincide.
    regions : tuple of ChartRegion
        Level 1, 2 and 3 regions; the Level N region contains the Level N-1 one.
    """

    category: str
    airplane_class: str
    paragraph: str
    source: str
    n_alpha_range: tuple[float, float]
    omega_range: tuple[float, float]
    lines: tuple[ChartLine, ...]
    regions: tuple[ChartRegion, ...]

    def lines_for(self, level: int) -> tuple[ChartLine, ...]:
        """Lines bounding the region of one Level."""
        return tuple(line for line in self.lines if line.level == level)

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary."""
        return {
            "category": self.category,
            "airplane_class": self.airplane_class,
            "paragraph": self.paragraph,
            "source": self.source,
            "n_alpha_range": list(self.n_alpha_range),
            "omega_range": list(self.omega_range),
            "lines": [line.to_dict() for line in self.lines],
            "regions": [region.to_dict() for region in self.regions],
        }


@dataclass(frozen=True)
class _Edge:
    """Candidate lower/upper boundary: omega = c (kind "const") or sqrt(c * n_alpha)."""

    kind: str
    c: float
    limit: Limit | None  # None for a chart-frame edge
    bound: str

    def omega(self, x: float) -> float:
        return math.sqrt(self.c * x) if self.kind == "cap" else self.c


_Piece = tuple[_Edge, list[tuple[float, float]]]


def _geom(a: float, b: float, n: int) -> list[float]:
    pts = [a * (b / a) ** (i / (n - 1)) for i in range(n)]
    pts[-1] = b
    return pts


def _edges(
    rows: tuple[Limit, ...], x_range: tuple[float, float], w_range: tuple[float, float]
) -> tuple[list[_Edge], list[_Edge], tuple[float, float], tuple[Limit | None, Limit | None]]:
    """Candidate lower and upper edges of one Level's region, and its n/alpha cuts.

    Returns the lower edges (omega_sp floors and CAP minima, limits before the frame),
    the upper edges (CAP maxima), the n/alpha interval cut by the n/alpha limits and
    the limits that cut it on the left and right (None where the frame does).
    """
    lowers = [_Edge("frame", w_range[0], None, "min")]
    uppers = [_Edge("frame", w_range[1], None, "max")]
    x_lo, x_hi = x_range
    x_lo_limit = x_hi_limit = None
    for row in rows:
        for bound, v in (("min", row.minimum), ("max", row.maximum)):
            if v is None:
                continue
            if row.quantity == "n_alpha":
                if bound == "min" and v >= x_lo:
                    x_lo, x_lo_limit = v, row
                elif bound == "max" and v <= x_hi:
                    x_hi, x_hi_limit = v, row
                continue
            edge = _Edge("const" if row.quantity == "omega_sp" else "cap", v, row, bound)
            (lowers if bound == "min" else uppers).insert(0, edge)
    return lowers, uppers, (x_lo, x_hi), (x_lo_limit, x_hi_limit)


def _region(
    rows: tuple[Limit, ...],
    x_range: tuple[float, float],
    w_range: tuple[float, float],
    points: int,
) -> tuple[list[_Piece], list[_Piece], Limit | None, Limit | None]:
    """Lower and upper boundary pieces of one Level's region, and its limit-formed sides.

    The lower boundary is the highest of the omega_sp floor, the CAP-min line and the
    frame; the upper one the lowest of the CAP-max line and the frame; the n/alpha
    limits cut the sides.  Both are monotonic in n/alpha, so the region is one piece.
    """
    lowers, uppers, (x_lo, x_hi), (x_lo_limit, x_hi_limit) = _edges(rows, x_range, w_range)
    if x_lo >= x_hi:
        return [], [], x_lo_limit, x_hi_limit
    cuts = {x_lo, x_hi}
    edges = lowers + uppers
    for e1 in edges:
        for e2 in edges:
            if e1.kind != "cap" and e2.kind == "cap":
                x = e1.c**2 / e2.c
                if x_lo < x < x_hi:
                    cuts.add(x)
    span = math.log(x_range[1] / x_range[0])
    lower_pieces: list[_Piece] = []
    upper_pieces: list[_Piece] = []
    first_x = None
    last_x = None
    for a, b in pairwise(sorted(cuts)):
        xm = math.sqrt(a * b)
        low = max(lowers, key=lambda e: e.omega(xm))  # first maximum: limits before frame
        up = min(uppers, key=lambda e: e.omega(xm))
        if low.omega(xm) >= up.omega(xm):
            continue
        first_x = a if first_x is None else first_x
        last_x = b
        n = max(2, math.ceil(points * math.log(b / a) / span) + 1)
        xs = _geom(a, b, n)
        for pieces, edge in ((lower_pieces, low), (upper_pieces, up)):
            pts = [(x, edge.omega(x)) for x in xs]
            if pieces and pieces[-1][0] == edge:
                pieces[-1][1].extend(pts[1:])
            else:
                pieces.append((edge, pts))
    if first_x is None:
        return [], [], None, None
    left = x_lo_limit if first_x == x_lo else None
    right = x_hi_limit if last_x == x_hi else None
    return lower_pieces, upper_pieces, left, right


def _chart_line(
    level: int,
    limit: Limit,
    bound: str,
    pts: list[tuple[float, float]],
    category: str,
    airplane_class: str,
) -> ChartLine:
    value = limit.minimum if bound == "min" else limit.maximum
    assert value is not None
    return ChartLine(
        level,
        limit.quantity,
        bound,
        value,
        limit.describe(bound, category, airplane_class),
        tuple(p[0] for p in pts),
        tuple(p[1] for p in pts),
    )


def _level_chart(
    level: int,
    rows: tuple[Limit, ...],
    frame: tuple[tuple[float, float], tuple[float, float]],
    points: int,
    context: tuple[str, str],
) -> tuple[list[ChartLine], ChartRegion]:
    """The lines and the region polygon of one Level of the short-period chart."""
    lower, upper, left, right = _region(rows, frame[0], frame[1], points)
    if not lower:
        return [], ChartRegion(level, (), ())
    lines = [
        _chart_line(level, edge.limit, edge.bound, pts, *context)
        for edge, pts in lower + upper
        if edge.limit is not None
    ]
    lower_pts = [p for _, pts in lower for p in pts]
    upper_pts = [p for _, pts in upper for p in pts]
    for side, bound, i in ((left, "min", 0), (right, "max", -1)):
        if side is not None:
            x = lower_pts[i][0]
            pts = [(x, lower_pts[i][1]), (x, upper_pts[i][1])]
            lines.append(_chart_line(level, side, bound, pts, *context))
    poly = lower_pts + upper_pts[::-1]
    poly = [p for i, p in enumerate(poly) if i == 0 or p != poly[i - 1]]
    return lines, ChartRegion(level, tuple(p[0] for p in poly), tuple(p[1] for p in poly))


def short_period_chart(
    category: str,
    airplane_class: str,
    *,
    n_alpha_range: tuple[float, float] = (1.0, 100.0),
    omega_range: tuple[float, float] = (0.1, 100.0),
    points: int = 41,
) -> ShortPeriodChart:
    """Level boundaries for drawing the MIL-F-8785C short-period chart.

    Built from the same :data:`LIMITS` rows as :func:`short_period_frequency`:
    for each Level, the CAP lines omega = sqrt(CAP * n/alpha), the omega_sp floor
    and the n/alpha floor, cut to where they actually bound the Level's region.

    Parameters
    ----------
    category : {"A", "B", "C"}
        Flight-phase category.
    airplane_class : {"I", "II-L", "II-C", "III", "IV"}
        Airplane class.
    n_alpha_range : tuple of float, optional
        Chart frame in n/alpha [g/rad], default 1 to 100.
    omega_range : tuple of float, optional
        Chart frame in omega_sp [rad/s], default 0.1 to 100.
    points : int, optional
        Points per CAP line across the full n/alpha range (lines are straight on
        log-log axes, so few are needed; more help linear axes).

    Returns
    -------
    ShortPeriodChart
        Lines and region polygons in (n/alpha, omega_sp) coordinates.

    Examples
    --------
    >>> chart = short_period_chart("A", "IV")
    >>> for line in chart.lines:  # doctest: +SKIP
    ...     plt.loglog(line.n_alpha, line.omega_sp, label=line.label)
    """
    category = _check_category(category)
    airplane_class = _check_class(airplane_class)
    x_range = (float(n_alpha_range[0]), float(n_alpha_range[1]))
    w_range = (float(omega_range[0]), float(omega_range[1]))
    if not (0 < x_range[0] < x_range[1] and 0 < w_range[0] < w_range[1]):
        raise ValueError("n_alpha_range and omega_range must be increasing positive pairs")
    if points < 2:
        raise ValueError("points must be at least 2")
    criterion = CRITERIA["short_period_frequency"]
    lines: list[ChartLine] = []
    regions: list[ChartRegion] = []
    source = ""
    for level in _LEVELS:
        rows = limits_for(
            criterion.name, category=category, airplane_class=airplane_class, level=level
        )
        source = rows[0].source
        context = (category, airplane_class)
        level_lines, region = _level_chart(level, rows, (x_range, w_range), points, context)
        lines += level_lines
        regions.append(region)
    return ShortPeriodChart(
        category,
        airplane_class,
        criterion.paragraph,
        source,
        x_range,
        w_range,
        tuple(lines),
        tuple(regions),
    )


# ------------------------------------------------------------- Dutch-roll chart
@dataclass(frozen=True)
class DutchRollChartLine:
    """A stretch of a Level boundary on the Dutch-roll (omega_nd, zeta_d) chart.

    Attributes
    ----------
    level : int
        Level whose region this line bounds (the region, above and to the right of
        its lines, includes them).
    quantity : str
        Quantity of the row that forms it: ``"zeta_d"`` (a horizontal line),
        ``"zeta_omega_d"`` (the curve zeta_d = minimum / omega_nd, raised by the
        |phi/beta| rise and capped at 0.7 for Class III) or ``"omega_d"`` (vertical).
    bound : str
        ``"min"`` (every Table VI row is a minimum).
    limit_value : float
        The row's number (before any rise or ceiling).
    label : str
        Same text as :attr:`Verdict.limit` for this row.
    omega_n, zeta : tuple of float
        Points of the line [rad/s], [-].
    """

    level: int
    quantity: str
    bound: str
    limit_value: float
    label: str
    omega_n: tuple[float, ...]
    zeta: tuple[float, ...]

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary."""
        return {
            "level": self.level,
            "quantity": self.quantity,
            "bound": self.bound,
            "limit_value": self.limit_value,
            "label": self.label,
            "omega_n": list(self.omega_n),
            "zeta": list(self.zeta),
        }


@dataclass(frozen=True)
class DutchRollChart:
    """Level boundaries of MIL-F-8785C Table VI in the (omega_nd, zeta_d) plane.

    Attributes
    ----------
    category, airplane_class : str
        What the chart is for.
    paragraph, source : str
        ``"3.3.1.1"`` and ``"Table VI"``.
    phi_beta : float
        The |phi/beta|_d the zeta_d*omega_nd minima are raised with (0: no rise).
    omega_range, zeta_range : tuple of float
        Chart frame [rad/s], [-].
    lines : tuple of DutchRollChartLine
        For each Level (1 first): the required minimum zeta_d against omega_nd, one line
        per governing row, from the omega_nd floor to the right edge, then the floor.
    """

    category: str
    airplane_class: str
    paragraph: str
    source: str
    phi_beta: float
    omega_range: tuple[float, float]
    zeta_range: tuple[float, float]
    lines: tuple[DutchRollChartLine, ...]

    def lines_for(self, level: int) -> tuple[DutchRollChartLine, ...]:
        """Lines bounding the region of one Level."""
        return tuple(line for line in self.lines if line.level == level)

    def to_dict(self) -> dict[str, Any]:
        """Plain, JSON-ready dictionary."""
        return {
            "category": self.category,
            "airplane_class": self.airplane_class,
            "paragraph": self.paragraph,
            "source": self.source,
            "phi_beta": self.phi_beta,
            "omega_range": list(self.omega_range),
            "zeta_range": list(self.zeta_range),
            "lines": [line.to_dict() for line in self.lines],
        }


def _zeta_required(rows: Sequence[Limit], omega: np.ndarray, phi_beta: np.ndarray) -> np.ndarray:
    """``(len(rows), N)``: the zeta_d each damping row requires at omega_nd (-inf for others)."""
    with np.errstate(all="ignore"):
        q = _dutch_roll({"zeta": np.zeros_like(omega), "omega_n": omega, "phi_beta": phi_beta})
        q = {k: _column(v, omega.size) for k, v in q.items()}
        out = np.full((len(rows), omega.size), -np.inf)
        for i, row in enumerate(rows):
            if row.minimum is None or row.quantity not in ("zeta_d", "zeta_omega_d"):
                continue
            cap = None if row.ceiling is None else (row.ceiling, str(row.ceiling_scale))
            limit = _bound_at(float(row.minimum), row.offset, cap, q)
            out[i] = limit if row.quantity == "zeta_d" else limit / omega
    return out


def dutch_roll_damping_required(
    omega_d: ArrayLike, phi_beta: ArrayLike, category: str, airplane_class: str
) -> dict[int, np.ndarray]:
    """The minimum zeta_d of each Level of Table VI (3.3.1.1) at given omega_nd, |phi/beta|_d.

    The larger of the zeta_d minimum and (zeta_d*omega_nd minimum + its |phi/beta| rise)
    / omega_nd, the latter at most 0.7 for Class III: the governing damping requirement,
    from the same :data:`LIMITS` rows as the ``dutch_roll`` criterion (the omega_nd floor
    is not part of it).

    Parameters
    ----------
    omega_d : array_like
        Dutch-roll undamped natural frequencies [rad/s], > 0 (scalar or 1-d).
    phi_beta : array_like
        |phi/beta|_d [rad/rad], one or one per frequency.
    category, airplane_class : str
        Flight-phase category and airplane class.

    Returns
    -------
    dict of int to numpy.ndarray
        ``{1: zeta_min, 2: ..., 3: ...}``, 1-d, one value per frequency.
    """
    category, airplane_class = _check_category(category), _check_class(airplane_class)
    omega = _column(omega_d, None)
    ratio = _column(phi_beta, omega.size)
    out = {}
    for level in _LEVELS:
        rows = limits_for(
            "dutch_roll", category=category, airplane_class=airplane_class, level=level
        )
        out[level] = _zeta_required(rows, omega, ratio).max(axis=0)
    return out


def _dutch_roll_level_lines(
    level: int,
    context: tuple[str, str],
    omega_range: tuple[float, float],
    phi_beta: float,
    zeta_top: float,
    points: int,
) -> list[DutchRollChartLine]:
    """The lines of one Level: the governing damping rows from the floor, then the floor."""
    rows = limits_for("dutch_roll", category=context[0], airplane_class=context[1], level=level)
    floors = [r for r in rows if r.quantity == "omega_d" and r.minimum is not None]
    floor = max(floors, key=lambda r: float(r.minimum or 0.0)) if floors else None
    w0 = max(omega_range[0], float(floor.minimum or 0.0) if floor else 0.0)
    if w0 >= omega_range[1]:
        return []
    omega = np.array(_geom(w0, omega_range[1], points))
    req = _zeta_required(rows, omega, np.full(omega.size, phi_beta))
    governing = np.argmax(req, axis=0)
    zeta = req[governing, np.arange(omega.size)]
    lines = []
    starts = [0, *(np.flatnonzero(np.diff(governing)) + 1).tolist()]
    for a, b in zip(starts, [*starts[1:], omega.size], strict=True):
        row = rows[int(governing[a])]
        end = min(b + 1, omega.size)  # share the next run's first point: no gaps
        lines.append(_dutch_roll_line(level, row, context, omega[a:end], zeta[a:end]))
    if floor is not None and w0 == floor.minimum:
        w = np.array([w0, w0])
        lines.append(_dutch_roll_line(level, floor, context, w, np.array([zeta[0], zeta_top])))
    return lines


def _dutch_roll_line(
    level: int, row: Limit, context: tuple[str, str], omega: np.ndarray, zeta: np.ndarray
) -> DutchRollChartLine:
    assert row.minimum is not None
    return DutchRollChartLine(
        level,
        row.quantity,
        "min",
        float(row.minimum),
        row.describe("min", *context),
        tuple(float(w) for w in omega),
        tuple(float(z) for z in zeta),
    )


def dutch_roll_chart(
    category: str,
    airplane_class: str,
    *,
    phi_beta: float = 0.0,
    omega_range: tuple[float, float] = (0.1, 10.0),
    zeta_range: tuple[float, float] = (0.0, 1.0),
    points: int = 81,
) -> DutchRollChart:
    """Level boundaries for drawing Table VI (3.3.1.1) in the (omega_nd, zeta_d) plane.

    Built from the same :data:`LIMITS` rows as the ``dutch_roll`` criterion: for each
    Level, the required minimum zeta_d (:func:`dutch_roll_damping_required`, at the
    given |phi/beta|_d) from the omega_nd floor to the right edge of the frame, and the
    floor itself as a vertical line up to the top of the frame.  The Level N region is
    above the curve and right of the floor.

    Parameters
    ----------
    category, airplane_class : str
        Flight-phase category and airplane class.
    phi_beta : float, optional
        |phi/beta|_d [rad/rad] of the airplane (default 0: no rise of the minima).
    omega_range, zeta_range : tuple of float, optional
        Chart frame [rad/s] (increasing, positive) and [-] (increasing).
    points : int, optional
        Points of the curves across the frame, geometrically spaced (>= 2).

    Returns
    -------
    DutchRollChart
    """
    context = (_check_category(category), _check_class(airplane_class))
    w_range = (float(omega_range[0]), float(omega_range[1]))
    z_range = (float(zeta_range[0]), float(zeta_range[1]))
    if not (0 < w_range[0] < w_range[1] and z_range[0] < z_range[1]):
        raise ValueError("omega_range must be an increasing positive pair, zeta_range increasing")
    if points < 2:
        raise ValueError("points must be at least 2")
    ratio = abs(_finite("phi_beta", phi_beta))
    lines = []
    for level in _LEVELS:
        lines += _dutch_roll_level_lines(level, context, w_range, ratio, z_range[1], points)
    crit = CRITERIA["dutch_roll"]
    return DutchRollChart(
        *context, crit.paragraph, "Table VI", ratio, w_range, z_range, tuple(lines)
    )
