"""Tests of the MIL-F-8785C flying-quality limits and Levels (longitudinal, lateral)."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest

from symflight.criteria import (
    AIRPLANE_CLASSES,
    CRITERIA,
    FLIGHT_PHASE_CATEGORIES,
    LEVEL_NAMES,
    LIMITS,
    QUANTITY_UNITS,
    Limit,
    Verdict,
    assess,
    assess_longitudinal,
    criteria_for,
    evaluate,
    limits_for,
    limits_table,
    phugoid_damping,
    point_values,
    point_verdicts,
    short_period_chart,
    short_period_damping,
    short_period_frequency,
    study_columns,
    time_to_double,
    time_to_double_array,
    worst_level,
)

REL = 1e-6
LONGITUDINAL = ("short_period_damping", "short_period_frequency", "phugoid_damping")
LATERAL = ("dutch_roll", "roll_mode", "spiral_stability", "roll_spiral")
LN2 = math.log(2.0)
CLASSES_C1 = ("I", "II-C", "IV")
CLASSES_C2 = ("II-L", "III")


def inside(boundary: float, bound: str) -> float:
    """A value 1e-6 (relative) on the allowed side of a boundary."""
    return boundary * (1 + REL) if bound == "min" else boundary * (1 - REL)


def outside(boundary: float, bound: str) -> float:
    """A value 1e-6 (relative) on the forbidden side of a boundary."""
    return boundary * (1 - REL) if bound == "min" else boundary * (1 + REL)


# ----------------------------------------------------------------- the table
def test_every_level_has_limits_and_levels_are_nested():
    """For every criterion, category and class: a row per Level, nested ranges, no duplicates."""
    criteria = sorted({row.criterion for row in LIMITS})
    assert criteria == sorted(CRITERIA)
    for criterion, cat, cls in itertools.product(
        criteria, FLIGHT_PHASE_CATEGORIES, AIRPLANE_CLASSES
    ):
        rows = limits_for(criterion, category=cat, airplane_class=cls)
        assert {row.level for row in rows} == {1, 2, 3}
        keys = [(row.quantity, row.level) for row in rows]
        assert len(keys) == len(set(keys))
        for quantity in {row.quantity for row in rows}:
            lo, hi = -math.inf, math.inf
            for level in (1, 2, 3):
                row = next((r for r in rows if r.quantity == quantity and r.level == level), None)
                new_lo = -math.inf if row is None or row.minimum is None else row.minimum
                new_hi = math.inf if row is None or row.maximum is None else row.maximum
                # T2 >= 55 s first appears at Level 3; it is implied by zeta_p >= 0 (T2 infinite).
                if level > 1 and quantity != "T2":
                    assert new_lo <= lo and new_hi >= hi, (criterion, cat, cls, quantity, level)
                lo, hi = new_lo, new_hi


def test_table_rows_are_well_formed():
    for row in LIMITS:
        assert row.quantity in QUANTITY_UNITS
        assert row.level in (1, 2, 3)
        assert row.minimum is not None or row.maximum is not None
        assert set(row.categories) <= set(FLIGHT_PHASE_CATEGORIES)
        assert set(row.classes) <= set(AIRPLANE_CLASSES)
        assert row.paragraph.startswith(("3.2.", "3.3.1."))
        assert row.source


def test_limits_for_filters_by_level_and_rejects_unknown():
    rows = limits_for("short_period_damping", category="B", level=2)
    assert [(r.minimum, r.maximum) for r in rows] == [(0.20, 2.00)]
    with pytest.raises(ValueError, match="unknown criterion 'roll_performance'"):
        limits_for("roll_performance")


# ------------------------------------------------------- short-period damping
# (category, boundary, bound, Level just inside, Level just outside), 3.2.2.1.2 Table IV.
DAMPING_BOUNDARIES = [
    ("A", 0.35, "min", 1, 2),
    ("A", 1.30, "max", 1, 2),
    ("A", 0.25, "min", 2, 3),
    ("A", 2.00, "max", 2, 3),
    ("A", 0.15, "min", 3, 4),
    ("C", 0.35, "min", 1, 2),
    ("C", 1.30, "max", 1, 2),
    ("C", 0.25, "min", 2, 3),
    ("C", 2.00, "max", 2, 3),
    ("C", 0.15, "min", 3, 4),
    ("B", 0.30, "min", 1, 2),
    ("B", 2.00, "max", 1, 3),  # Level 1 and Level 2 share the upper limit
    ("B", 0.20, "min", 2, 3),
    ("B", 0.15, "min", 3, 4),
]


@pytest.mark.parametrize(
    ("category", "boundary", "bound", "level_in", "level_out"), DAMPING_BOUNDARIES
)
def test_short_period_damping_boundaries(category, boundary, bound, level_in, level_out):
    verdict_in = short_period_damping(inside(boundary, bound), category)
    verdict_out = short_period_damping(outside(boundary, bound), category)
    assert (verdict_in.level, verdict_out.level) == (level_in, level_out)
    assert verdict_in.criterion == "short_period_damping"
    assert verdict_in.paragraph == "3.2.2.1.2"
    assert verdict_in.quantity == "zeta_sp"
    # Just inside: the deciding limit is this boundary, a hair inside it.
    assert verdict_in.limit_value == boundary
    assert verdict_in.margin == pytest.approx(REL * boundary, rel=1e-6)
    # Just outside: the violated limit is this boundary.
    violated = verdict_out.failed_limit_value
    assert violated == boundary
    assert verdict_out.failed_margin == pytest.approx(-REL * boundary, rel=1e-6)


def test_short_period_damping_exactly_on_boundary_is_inside():
    assert short_period_damping(0.35, "A").level == 1
    assert short_period_damping(1.30, "C").level == 1
    assert short_period_damping(0.15, "B").level == 3
    assert short_period_damping(0.35, "A").margin == 0.0


# ----------------------------------------------------- short-period frequency
# CAP boundaries (category, CAP, bound, Level in, Level out); n/alpha = 20 g/rad keeps the
# omega_sp and n/alpha floors of every class at Level 1.
CAP_BOUNDARIES = [
    ("A", 0.28, "min", 1, 2),
    ("A", 3.6, "max", 1, 2),
    ("A", 0.16, "min", 2, 4),  # Level 2 and Level 3 share the lower limit
    ("A", 10.0, "max", 2, 3),
    ("B", 0.085, "min", 1, 2),
    ("B", 3.6, "max", 1, 2),
    ("B", 0.038, "min", 2, 4),
    ("B", 10.0, "max", 2, 3),
    ("C", 0.16, "min", 1, 2),
    ("C", 3.6, "max", 1, 2),
    ("C", 0.096, "min", 2, 4),
    ("C", 10.0, "max", 2, 3),
]


@pytest.mark.parametrize("airplane_class", AIRPLANE_CLASSES)
@pytest.mark.parametrize(("category", "cap", "bound", "level_in", "level_out"), CAP_BOUNDARIES)
def test_cap_boundaries(category, cap, bound, level_in, level_out, airplane_class):
    n_alpha = 20.0

    def verdict(cap_value):
        omega = math.sqrt(cap_value * n_alpha)
        return short_period_frequency(omega, n_alpha, category, airplane_class)

    v_in, v_out = verdict(inside(cap, bound)), verdict(outside(cap, bound))
    assert (v_in.level, v_out.level) == (level_in, level_out)
    assert (v_in.quantity, v_in.limit_value) == ("CAP", cap)
    assert v_in.margin == pytest.approx(REL * cap, rel=1e-4)
    assert (v_out.failed_quantity, v_out.failed_limit_value) == ("CAP", cap)
    assert v_out.failed_margin == pytest.approx(-REL * cap, rel=1e-4)


# Floors (category, classes, quantity, boundary, other input, Level in, Level out); the other
# input (n/alpha for an omega_sp floor, omega_sp for an n/alpha floor) is chosen so that
# nothing else is worse than the stated Level.
FLOOR_BOUNDARIES = [
    # Cat A, every class: omega_sp >= 1.0 (L1), >= 0.6 (L2), no Level 3 floor.
    ("A", AIRPLANE_CLASSES, "omega_sp", 1.0, 2.0, 1, 2),
    ("A", AIRPLANE_CLASSES, "omega_sp", 0.6, 1.0, 2, 3),
    # Cat C, Classes I, II-C, IV.
    ("C", CLASSES_C1, "omega_sp", 0.87, 3.0, 1, 2),
    ("C", CLASSES_C1, "omega_sp", 0.6, 2.0, 2, 4),  # Level 3 also needs omega_sp >= 0.6
    ("C", CLASSES_C1, "n_alpha", 2.7, 2.0, 1, 2),
    ("C", CLASSES_C1, "n_alpha", 1.7, 1.5, 2, 3),
    # Cat C, Classes II-L, III.
    ("C", CLASSES_C2, "omega_sp", 0.7, 2.5, 1, 2),
    ("C", CLASSES_C2, "omega_sp", 0.4, 1.2, 2, 3),
    ("C", CLASSES_C2, "n_alpha", 2.0, 1.5, 1, 2),
    ("C", CLASSES_C2, "n_alpha", 1.0, 1.2, 2, 3),
]
FLOOR_CASES = [
    (cat, cls, quantity, boundary, other, lvl_in, lvl_out)
    for cat, classes, quantity, boundary, other, lvl_in, lvl_out in FLOOR_BOUNDARIES
    for cls in classes
]


@pytest.mark.parametrize(
    ("category", "airplane_class", "quantity", "boundary", "other", "level_in", "level_out"),
    FLOOR_CASES,
)
def test_frequency_floors(category, airplane_class, quantity, boundary, other, level_in, level_out):
    def verdict(value):
        if quantity == "omega_sp":
            return short_period_frequency(value, other, category, airplane_class)
        return short_period_frequency(other, value, category, airplane_class)

    v_in, v_out = verdict(inside(boundary, "min")), verdict(outside(boundary, "min"))
    assert (v_in.level, v_out.level) == (level_in, level_out)
    assert (v_out.failed_quantity, v_out.failed_limit_value) == (quantity, boundary)
    assert v_out.failed_margin == pytest.approx(-REL * boundary, rel=1e-4)
    assert v_out.paragraph == "3.2.2.1.1"


@pytest.mark.parametrize(
    ("airplane_class", "level"),
    [("I", 2), ("II-C", 2), ("IV", 2), ("II-L", 1), ("III", 1)],
)
def test_cat_c_floors_depend_on_class(airplane_class, level):
    # omega_sp = 0.8 is below the 0.87 floor of Classes I, II-C, IV but above 0.7 (II-L, III).
    assert short_period_frequency(0.8, 3.0, "C", airplane_class).level == level


@pytest.mark.parametrize("category", ["A", "B"])
@pytest.mark.parametrize("airplane_class", AIRPLANE_CLASSES)
def test_no_n_alpha_floor_outside_cat_c(category, airplane_class):
    # n/alpha = 1.2 with CAP = 1: a Cat C Class I Level 2 point, Level 1 in Cat A and B.
    assert short_period_frequency(math.sqrt(1.2), 1.2, category, airplane_class).level == 1
    assert short_period_frequency(math.sqrt(1.2), 1.2, "C", "I").level == 3


def test_frequency_level_is_worst_quantity_and_deciding_limit():
    # Cat C Class I: CAP = 0.2133 (L1), n/alpha = 3 (L1), omega_sp = 0.8 (L2).
    v = short_period_frequency(0.8, 3.0, "C", "I")
    assert v.level == 2 and v.level_name == "Level 2"
    assert v.quantity == "omega_sp" and v.value == 0.8
    assert v.limit == "Level 2 requires omega_sp >= 0.6 rad/s (3.2.2.1.1, Cat C, Class I)"
    assert v.limit_value == 0.6
    assert v.margin == pytest.approx(0.2)
    assert v.failed_limit == "Level 1 requires omega_sp >= 0.87 rad/s (3.2.2.1.1, Cat C, Class I)"
    assert v.failed_quantity == "omega_sp"
    assert v.failed_margin == pytest.approx(-0.07)
    assert dict(v.inputs) == pytest.approx({"CAP": 0.64 / 3.0, "omega_sp": 0.8, "n_alpha": 3.0})
    assert (v.category, v.airplane_class) == ("C", "I")


def test_frequency_nearest_level_boundary_may_differ_from_failed_quantity():
    # n/alpha = 1 fails the Level 2 floor (1.7); omega_sp = 0.61 is 0.01 above the Level 3 floor.
    v = short_period_frequency(0.61, 1.0, "C", "I")
    assert v.level == 3
    assert v.limit == "Level 3 requires omega_sp >= 0.6 rad/s (3.2.2.1.1, Cat C, Class I)"
    assert v.margin == pytest.approx(0.01)
    assert v.failed_limit == "Level 2 requires n_alpha >= 1.7 g/rad (3.2.2.1.1, Cat C, Class I)"
    assert (v.failed_quantity, v.failed_value) == ("n_alpha", 1.0)
    assert v.failed_margin == pytest.approx(-0.7)


def test_frequency_cap_limit_text_and_worse_than_level_3():
    v = short_period_frequency(0.5, 2.0, "A", "IV")  # CAP = 0.125 < 0.16
    assert v.level == 4 and v.level_name == "worse than Level 3"
    assert v.limit == "Level 3 requires CAP >= 0.16 g^-1 s^-2 (3.2.2.1.1, Cat A)"
    assert v.margin == pytest.approx(0.125 - 0.16)
    assert v.failed_limit == v.limit and v.failed_margin == v.margin


# --------------------------------------------------- deciding limit and margin
# fmt: off
DAMPING_DECIDING = [
    (0.5, "A", 1, "Level 1 requires zeta_sp >= 0.35 (3.2.2.1.2, Cat A)", 0.15, None, None),
    (1.0, "A", 1, "Level 1 requires zeta_sp <= 1.3 (3.2.2.1.2, Cat A)", 0.3, None, None),
    (0.3, "C", 2, "Level 2 requires zeta_sp >= 0.25 (3.2.2.1.2, Cat C)", 0.05,
     "Level 1 requires zeta_sp >= 0.35 (3.2.2.1.2, Cat C)", -0.05),
    (1.5, "C", 2, "Level 2 requires zeta_sp <= 2 (3.2.2.1.2, Cat C)", 0.5,
     "Level 1 requires zeta_sp <= 1.3 (3.2.2.1.2, Cat C)", -0.2),
    (2.5, "B", 3, "Level 3 requires zeta_sp >= 0.15 (3.2.2.1.2, Cat B)", 2.35,
     "Level 2 requires zeta_sp <= 2 (3.2.2.1.2, Cat B)", -0.5),
    (0.1, "A", 4, "Level 3 requires zeta_sp >= 0.15 (3.2.2.1.2, Cat A)", -0.05,
     "Level 3 requires zeta_sp >= 0.15 (3.2.2.1.2, Cat A)", -0.05),
    (-0.2, "B", 4, "Level 3 requires zeta_sp >= 0.15 (3.2.2.1.2, Cat B)", -0.35,
     "Level 3 requires zeta_sp >= 0.15 (3.2.2.1.2, Cat B)", -0.35),
]
# fmt: on


@pytest.mark.parametrize(
    ("zeta", "category", "level", "limit", "margin", "failed_limit", "failed_margin"),
    DAMPING_DECIDING,
)
def test_damping_deciding_limit(zeta, category, level, limit, margin, failed_limit, failed_margin):
    v = short_period_damping(zeta, category)
    assert v.level == level
    assert v.level_name == LEVEL_NAMES[level]
    assert v.value == zeta
    assert v.limit == limit
    assert v.margin == pytest.approx(margin)
    assert v.failed_limit == failed_limit
    if failed_margin is None:
        assert v.failed_margin is None and v.failed_quantity is None
    else:
        assert v.failed_margin == pytest.approx(failed_margin)
        assert v.failed_value == zeta


# ------------------------------------------------------------------ phugoid
def zeta_for_t2(t2: float, omega_n: float) -> float:
    """Damping ratio of an unstable oscillation with time to double t2."""
    return -LN2 / (t2 * omega_n)


@pytest.mark.parametrize(
    ("zeta", "omega_n", "level"),
    [
        (inside(0.04, "min"), 0.1, 1),
        (outside(0.04, "min"), 0.1, 2),
        (1e-6, 0.1, 2),
        (0.0, 0.1, 2),
        (-1e-6, 0.1, 3),  # T2 ~ 6.9e6 s
        (zeta_for_t2(inside(55.0, "min"), 0.1), 0.1, 3),
        (zeta_for_t2(outside(55.0, "min"), 0.1), 0.1, 4),
        (zeta_for_t2(inside(55.0, "min"), 0.05), 0.05, 3),
        (zeta_for_t2(outside(55.0, "min"), 0.05), 0.05, 4),
    ],
)
def test_phugoid_boundaries(zeta, omega_n, level):
    assert phugoid_damping(zeta, omega_n).level == level


@pytest.mark.parametrize(
    ("zeta", "omega_n", "t2"),
    [
        (-0.05, 0.2, LN2 / 0.01),
        (-0.1, 0.2, LN2 / 0.02),
        (-0.5, 0.04, LN2 / 0.02),
        (-1.0, 0.1, LN2 / 0.1),
        (-2.0, 0.01, LN2 / (0.01 * (2.0 + math.sqrt(3.0)))),  # aperiodic: faster root
    ],
)
def test_time_to_double(zeta, omega_n, t2):
    assert time_to_double(zeta, omega_n) == pytest.approx(t2, rel=1e-12)


def test_time_to_double_matches_0693_rule_and_is_infinite_when_stable():
    assert time_to_double(-0.05, 0.2) == pytest.approx(0.693 / 0.01, rel=3e-4)
    assert time_to_double(0.0, 0.1) == math.inf
    assert time_to_double(0.3, 0.1) == math.inf


# fmt: off
PHUGOID_VERDICTS = [
    (0.1, 0.1, 1, "zeta_p", "Level 1 requires zeta_p >= 0.04 (3.2.1.2)", None),
    (0.02, 0.1, 2, "zeta_p", "Level 2 requires zeta_p >= 0 (3.2.1.2)",
     "Level 1 requires zeta_p >= 0.04 (3.2.1.2)"),
    (-0.05, 0.2, 3, "T2", "Level 3 requires T2 >= 55 s (3.2.1.2)",
     "Level 2 requires zeta_p >= 0 (3.2.1.2)"),
    (-0.1, 0.2, 4, "T2", "Level 3 requires T2 >= 55 s (3.2.1.2)",
     "Level 3 requires T2 >= 55 s (3.2.1.2)"),
    (-2.0, 0.01, 4, "T2", "Level 3 requires T2 >= 55 s (3.2.1.2)",
     "Level 3 requires T2 >= 55 s (3.2.1.2)"),
]
# fmt: on


@pytest.mark.parametrize(
    ("zeta", "omega_n", "level", "quantity", "limit", "failed_limit"), PHUGOID_VERDICTS
)
def test_phugoid_verdicts(zeta, omega_n, level, quantity, limit, failed_limit):
    v = phugoid_damping(zeta, omega_n)
    assert (v.criterion, v.paragraph) == ("phugoid_damping", "3.2.1.2")
    assert (v.level, v.quantity, v.limit, v.failed_limit) == (level, quantity, limit, failed_limit)
    if quantity == "T2":
        t2 = time_to_double(zeta, omega_n)
        assert v.value == pytest.approx(t2)
        assert v.margin == pytest.approx(t2 - 55.0)
        assert dict(v.inputs)["T2"] == pytest.approx(t2)
    else:
        assert "T2" not in dict(v.inputs)
    if level == 3:
        assert (v.failed_quantity, v.failed_value, v.failed_margin) == ("zeta_p", zeta, zeta)


# ------------------------------------------------------------------ errors
CATEGORY_MSG = "invalid flight-phase category 'D'; valid categories are: A, B, C"
CLASS_MSG = "invalid airplane class 'V'; valid classes are: I, II-L, II-C, III, IV"


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: short_period_damping(0.5, "D"), CATEGORY_MSG),
        (lambda: short_period_frequency(3.0, 10.0, "D", "I"), CATEGORY_MSG),
        (lambda: short_period_frequency(3.0, 10.0, "A", "V"), CLASS_MSG),
        (lambda: short_period_chart("D", "I"), CATEGORY_MSG),
        (lambda: short_period_chart("A", "V"), CLASS_MSG),
        (lambda: limits_for("short_period_damping", category="D"), CATEGORY_MSG),
        (
            lambda: assess_longitudinal(
                zeta_sp=0.5,
                omega_sp=3.0,
                n_alpha=10.0,
                zeta_p=0.1,
                omega_p=0.1,
                airplane_class="V",
                category="A",
            ),
            CLASS_MSG,
        ),
        (
            lambda: assess_longitudinal(
                zeta_sp=0.5,
                omega_sp=3.0,
                n_alpha=10.0,
                zeta_p=0.1,
                omega_p=0.1,
                airplane_class="I",
                category="D",
            ),
            CATEGORY_MSG,
        ),
    ],
)
def test_invalid_category_and_class_messages(call, message):
    with pytest.raises(ValueError) as info:
        call()
    assert str(info.value) == message


def test_invalid_messages_for_other_spellings():
    with pytest.raises(ValueError) as info:
        short_period_frequency(3.0, 10.0, "a", 2)
    assert str(info.value) == "invalid flight-phase category 'a'; valid categories are: A, B, C"
    with pytest.raises(ValueError) as info:
        short_period_frequency(3.0, 10.0, "A", "II")
    assert (
        str(info.value) == "invalid airplane class 'II'; valid classes are: I, II-L, II-C, III, IV"
    )


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: short_period_damping(math.nan, "A"), "zeta must be a finite number, got nan"),
        (
            lambda: short_period_frequency(0.0, 10.0, "A", "I"),
            "omega_sp must be a positive finite number, got 0.0",
        ),
        (
            lambda: short_period_frequency(3.0, -1.0, "A", "I"),
            "n_alpha must be a positive finite number, got -1.0",
        ),
        (lambda: phugoid_damping(0.1, 0.0), "omega_n must be a positive finite number, got 0.0"),
        (lambda: phugoid_damping(math.inf, 0.1), "zeta must be a finite number, got inf"),
    ],
)
def test_invalid_numbers(call, message):
    with pytest.raises(ValueError) as info:
        call()
    assert str(info.value) == message


# ------------------------------------------------------- assessment and dicts
def test_assess_longitudinal_and_worst_level():
    verdicts = assess_longitudinal(
        zeta_sp=0.7,
        omega_sp=3.0,
        n_alpha=20.0,
        zeta_p=-0.05,
        omega_p=0.2,
        airplane_class="IV",
        category="A",
    )
    assert [v.criterion for v in verdicts] == [
        "short_period_damping",
        "short_period_frequency",
        "phugoid_damping",
    ]
    assert [v.level for v in verdicts] == [1, 1, 3]
    assert all(isinstance(v, Verdict) for v in verdicts)
    assert worst_level(verdicts) == 3
    assert worst_level(verdicts[:2]) == 1
    with pytest.raises(ValueError, match="at least one verdict"):
        worst_level([])


def test_to_dict_is_json_ready():
    verdicts = assess_longitudinal(
        zeta_sp=0.2,
        omega_sp=0.8,
        n_alpha=3.0,
        zeta_p=-0.1,
        omega_p=0.2,
        airplane_class="I",
        category="C",
    )
    verdicts.append(short_period_damping(0.5, "A"))
    for v in verdicts:
        d = v.to_dict()
        assert json.loads(json.dumps(d, allow_nan=False)) == d
        assert set(d) == set(Verdict.__dataclass_fields__)
        assert isinstance(d["level"], int) and isinstance(d["inputs"], dict)
        assert d["level_name"] == LEVEL_NAMES[d["level"]]


def test_verdict_is_frozen_and_hashable():
    v = short_period_damping(0.5, "A")
    with pytest.raises(AttributeError):
        v.level = 2  # type: ignore[misc]
    assert hash(v) == hash(short_period_damping(0.5, "A"))


# ------------------------------------------------------------------- chart
CHARTS = list(itertools.product(FLIGHT_PHASE_CATEGORIES, AIRPLANE_CLASSES))


def _nudge_out(line, x, w, factor=REL):
    """Move a point on a line 1e-6 (relative) to the forbidden side of its limit."""
    if line.quantity == "n_alpha":
        return (x * (1 - factor) if line.bound == "min" else x * (1 + factor)), w
    return x, (w * (1 - factor) if line.bound == "min" else w * (1 + factor))


@pytest.mark.parametrize(("category", "airplane_class"), CHARTS)
def test_chart_boundaries_separate_levels(category, airplane_class):
    """On a Level N line a point is Level N or better; just outside it is worse than N."""
    chart = short_period_chart(category, airplane_class)
    assert chart.paragraph == "3.2.2.1.1"
    assert chart.source == {"A": "Figure 1", "B": "Figure 2", "C": "Figure 3"}[category]
    assert {line.level for line in chart.lines} == {1, 2, 3}
    for line in chart.lines:
        assert len(line.n_alpha) == len(line.omega_sp) >= 2
        for x, w in zip(line.n_alpha, line.omega_sp, strict=True):
            assert 1.0 <= x <= 100.0
            assert short_period_frequency(w, x, category, airplane_class).level <= line.level
            xo, wo = _nudge_out(line, x, w)
            assert short_period_frequency(wo, xo, category, airplane_class).level > line.level


@pytest.mark.parametrize(("category", "airplane_class"), CHARTS)
def test_chart_lines_lie_on_their_limits(category, airplane_class):
    chart = short_period_chart(category, airplane_class)
    for line in chart.lines:
        assert line.label == next(
            row
            for row in limits_for(
                "short_period_frequency",
                category=category,
                airplane_class=airplane_class,
                level=line.level,
            )
            if row.quantity == line.quantity
        ).describe(line.bound, category, airplane_class)
        for x, w in zip(line.n_alpha, line.omega_sp, strict=True):
            value = {"CAP": w * w / x, "omega_sp": w, "n_alpha": x}[line.quantity]
            assert value == pytest.approx(line.limit_value, rel=1e-12)


@pytest.mark.parametrize(("category", "airplane_class"), CHARTS)
def test_chart_region_vertices_are_in_their_level(category, airplane_class):
    chart = short_period_chart(category, airplane_class)
    assert [r.level for r in chart.regions] == [1, 2, 3]
    for region in chart.regions:
        assert len(region.n_alpha) >= 3
        for x, w in zip(region.n_alpha, region.omega_sp, strict=True):
            assert short_period_frequency(w, x, category, airplane_class).level <= region.level
    assert json.loads(json.dumps(chart.to_dict(), allow_nan=False)) == chart.to_dict()


def test_chart_cat_c_class_i_geometry():
    chart = short_period_chart("C", "I")
    level1 = {(line.quantity, line.bound): line for line in chart.lines_for(1)}
    assert set(level1) == {("omega_sp", "min"), ("CAP", "min"), ("CAP", "max"), ("n_alpha", "min")}
    floor = level1[("omega_sp", "min")]
    # The omega floor runs from the n/alpha floor to where it meets the CAP = 0.16 line.
    assert floor.n_alpha[0] == 2.7 and floor.n_alpha[-1] == pytest.approx(0.87**2 / 0.16)
    assert level1[("CAP", "min")].n_alpha[0] == pytest.approx(0.87**2 / 0.16)
    assert level1[("CAP", "max")].n_alpha[-1] == 100.0
    assert level1[("n_alpha", "min")].omega_sp == pytest.approx((0.87, math.sqrt(3.6 * 2.7)))
    # Points on Level 1 and Level 2 lines (not shared with a better Level) are exactly that Level.
    for level in (1, 2):
        for line in chart.lines_for(level):
            x, w = line.n_alpha[len(line.n_alpha) // 2], line.omega_sp[len(line.omega_sp) // 2]
            assert short_period_frequency(w, x, "C", "I").level == level
    # Level 3 has only the omega_sp >= 0.6 floor and CAP >= 0.096, no n/alpha floor.
    assert {(ln.quantity, ln.bound) for ln in chart.lines_for(3)} == {
        ("omega_sp", "min"),
        ("CAP", "min"),
    }


def test_chart_frame_and_points_arguments():
    chart = short_period_chart(
        "B", "III", n_alpha_range=(2.0, 50.0), omega_range=(0.5, 20.0), points=5
    )
    assert chart.n_alpha_range == (2.0, 50.0)
    for line in chart.lines:
        assert all(2.0 <= x <= 50.0 for x in line.n_alpha)
        assert all(0.5 <= w <= 20.0 for w in line.omega_sp)
    with pytest.raises(ValueError, match="increasing positive"):
        short_period_chart("B", "III", n_alpha_range=(10.0, 1.0))


# ------------------------------------------------- the registry and the evaluator
def _random_points(seed: int, n: int = 150) -> dict[str, np.ndarray]:
    """Random inputs with every boundary, exact CAP lines, T2 = 55 s and invalid points."""
    rng = np.random.default_rng(seed)
    bounds = sorted({b for row in LIMITS for b in (row.minimum, row.maximum) if b is not None})
    zeta = np.concatenate([rng.uniform(-2.5, 3.0, n), bounds, [0.0, -1.0, math.nan]])
    m = len(zeta)
    omega = rng.lognormal(0.0, 1.2, m)
    omega[:40] = rng.choice([0.4, 0.6, 0.7, 0.87, 1.0], 40)
    n_alpha = rng.lognormal(1.5, 1.2, m)
    n_alpha[40:100] = rng.choice([1.0, 1.7, 2.0, 2.7], 60)
    k = rng.integers(100, m, 80)
    caps = [b for row in LIMITS if row.quantity == "CAP" for b in (row.minimum, row.maximum)]
    omega[k] = np.sqrt(rng.choice([c for c in caps if c is not None], 80) * n_alpha[k])
    omega[-5:] = [0.0, -1.0, math.inf, 1.0, 1.0]
    n_alpha[-3:] = [math.nan, 0.0, 3.0]
    zeta_p = rng.uniform(-0.5, 0.3, m)
    zeta_p[:6] = [0.0, 0.04, -0.01, -1.0, -2.0, -1.0000001]
    omega_p = rng.lognormal(-3.0, 0.8, m)
    kt = rng.integers(6, m - 4, 40)
    zeta_p[kt] = -LN2 / (55.0 * omega_p[kt])  # T2 on the Level 3 limit
    omega_p[-4:] = [0.0, math.nan, 0.1, 0.1]
    zeta_p[-2:] = [math.inf, 0.1]
    return {
        "short_period.zeta": zeta,
        "short_period.wn": omega,
        "n_alpha": n_alpha,
        "phugoid.zeta": zeta_p,
        "phugoid.wn": omega_p,
    }


SINGLE = {
    "short_period_damping": lambda x, cat, cls: short_period_damping(x["zeta"], cat),
    "short_period_frequency": lambda x, cat, cls: short_period_frequency(
        x["omega_sp"], x["n_alpha"], cat, cls
    ),
    "phugoid_damping": lambda x, cat, cls: phugoid_damping(x["zeta"], x["omega_n"]),
}


def _same_number(a: float, b: float, quantity: str, scale: float | None = None) -> bool:
    """Equal; for CAP within 2 ulp of ``scale`` (default: of the numbers), as a float's
    x**2 is C pow and an array's a multiplication."""
    if quantity != "CAP":
        return a == b
    return abs(a - b) <= 2 * math.ulp(max(abs(a), abs(b), abs(scale or 0.0), 1e-300))


def _check_choice(choice, i, limit_text, quantity, value, limit_value, margin, cat, cls):
    row = choice.limit(i)
    assert row.describe(str(choice.bound[i]), cat, cls) == limit_text
    assert row.quantity == quantity
    assert _same_number(float(choice.value[i]), value, quantity)
    assert float(choice.limit_value[i]) == limit_value
    assert _same_number(float(choice.margin[i]), margin, quantity, scale=value)


@pytest.mark.parametrize(("category", "airplane_class"), CHARTS)
def test_array_evaluator_equals_single_point_verdicts(category, airplane_class):
    """Levels, deciding and failed limits, values and margins: point by point."""
    values = _random_points(CHARTS.index((category, airplane_class)))
    for name, single in SINGLE.items():
        crit = CRITERIA[name]
        inputs = {k: values[s] for k, s in crit.inputs.items()}
        ev = evaluate(name, inputs, category, airplane_class)
        cat = category if crit.by_category else None
        cls = airplane_class if crit.by_class else None
        for i in range(len(ev.level)):
            point = {k: float(v[i]) for k, v in inputs.items()}
            try:
                v = single(point, category, airplane_class)
            except ValueError:
                assert ev.level[i] == 0 and not ev.assessable[i]
                assert ev.deciding.row[i] == -1 and ev.failed.row[i] == -1
                continue
            assert ev.level[i] == v.level, (name, i)
            _check_choice(
                ev.deciding, i, v.limit, v.quantity, v.value, v.limit_value, v.margin, cat, cls
            )
            if v.level == 1:
                assert ev.failed.row[i] == -1 and ev.failed.bound[i] == ""
                assert math.isnan(ev.failed.margin[i])
            else:
                _check_choice(
                    ev.failed,
                    i,
                    v.failed_limit,
                    v.failed_quantity,
                    v.failed_value,
                    v.failed_limit_value,
                    v.failed_margin,
                    cat,
                    cls,
                )
            w = ev.verdict(i)
            assert (w.level, w.limit, w.failed_limit, w.paragraph) == (
                v.level,
                v.limit,
                v.failed_limit,
                v.paragraph,
            )
            assert [k for k, _ in w.inputs] == [k for k, _ in v.inputs]


@pytest.mark.parametrize(("category", "airplane_class"), CHARTS)
def test_assess_levels_equal_single_points_and_columns(category, airplane_class):
    values = _random_points(7)
    criteria = LONGITUDINAL
    got = assess(criteria, values, category, airplane_class)
    assert list(got) == [*criteria, "level", "CAP"]
    assert [key for key, _, _ in study_columns(criteria)] == list(got)
    n = len(values["n_alpha"])
    for i in range(n):
        point = {s: float(v[i]) for s, v in values.items()}
        dicts = point_verdicts(criteria, point, category, airplane_class)
        levels = [d["level"] or 0 for d in dicts]
        assert [got[c][i] for c in criteria] == levels
        assert got["level"][i] == (max(levels) if all(levels) else 0)
        freq = dicts[1]
        if freq["level"] is None:
            assert math.isnan(got["CAP"][i])
        else:
            assert _same_number(got["CAP"][i], freq["inputs"]["CAP"], "CAP")
    assert all(got[c].dtype == np.int64 for c in (*criteria, "level"))


def test_assess_missing_sources_size_and_errors():
    crits = ("short_period_damping", "phugoid_damping")
    got = assess(crits, {"short_period.zeta": [0.5, 0.1]}, "A", "I")
    assert got["short_period_damping"].tolist() == [1, 4]
    assert got["phugoid_damping"].tolist() == [0, 0] and got["level"].tolist() == [0, 0]
    assert assess(crits, {"phugoid.zeta": None}, "A", "I", size=3)["level"].tolist() == [0] * 3
    with pytest.raises(ValueError, match="pass size="):
        assess(crits, {}, "A", "I")
    with pytest.raises(ValueError, match=CATEGORY_MSG):
        assess(crits, {"short_period.zeta": [0.5]}, "D", "I")
    with pytest.raises(ValueError, match="unknown criterion 'roll_performance'"):
        assess(("roll_performance",), {"short_period.zeta": [0.5]}, "A", "I")
    with pytest.raises(ValueError, match="1-d"):
        evaluate("short_period_damping", {"zeta": np.ones((2, 2))}, "A")
    with pytest.raises(ValueError, match="one length"):
        evaluate("phugoid_damping", {"zeta": [0.1, 0.2], "omega_n": [0.1, 0.2, 0.3]})


def test_evaluation_without_detail_and_not_assessable_points():
    ev = evaluate(
        "short_period_frequency", {"omega_sp": [3.0, 0.0], "n_alpha": 10.0}, "A", "I", detail=False
    )
    assert ev.level.tolist() == [1, 0] and ev.deciding is None
    with pytest.raises(ValueError, match="detail=True"):
        ev.verdict(0)
    ev = evaluate("short_period_frequency", {"omega_sp": [3.0, 0.0], "n_alpha": 10.0}, "A", "I")
    assert ev.verdict(0) == short_period_frequency(3.0, 10.0, "A", "I")
    with pytest.raises(ValueError, match="not assessable"):
        ev.verdict(1)


def test_time_to_double_array_equals_scalar():
    zeta = np.array([-0.05, -0.5, -1.0, -2.0, -0.9999999, 0.0, 0.3])
    omega = np.array([0.2, 0.04, 0.1, 0.01, 0.3, 0.1, 0.1])
    got = time_to_double_array(zeta, omega)
    assert got.tolist() == [time_to_double(z, w) for z, w in zip(zeta, omega, strict=True)]


def test_registry_is_consistent_with_the_rows():
    assert list(CRITERIA) == [*LONGITUDINAL, *LATERAL]
    assert {row.criterion for row in LIMITS} == set(CRITERIA)
    for name, crit in CRITERIA.items():
        assert crit.name == name and crit.title and crit.family
        rows = limits_for(name)
        assert rows and all(row.paragraph == crit.paragraph for row in rows)
        assert {row.quantity for row in rows} <= set(crit.quantities)
        assert set(crit.positive) <= set(crit.inputs)
        assert set(crit.columns) <= set(crit.quantities)
        # a criterion that does not depend on the category (class) has rows for all of them
        if not crit.by_category:
            assert all(row.categories == FLIGHT_PHASE_CATEGORIES for row in rows)
        if not crit.by_class:
            assert all(row.classes == AIRPLANE_CLASSES for row in rows)
        for source in crit.inputs.values():
            family, dot, figure = source.partition(".")
            assert (family and figure) if dot else source
        point = {k: 0.5 for k in crit.inputs}
        assert list(crit.compute(point)) == list(crit.quantities)
        for quantity, unit in crit.quantities.items():
            assert QUANTITY_UNITS[quantity] == unit
    assert dict(QUANTITY_UNITS) == {
        "zeta_sp": "",
        "CAP": "g^-1 s^-2",
        "omega_sp": "rad/s",
        "n_alpha": "g/rad",
        "zeta_p": "",
        "omega_p": "rad/s",
        "T2": "s",
        "zeta_d": "",
        "omega_d": "rad/s",
        "zeta_omega_d": "rad/s",
        "phi_beta": "rad/rad",
        "omega_d2_phi_beta": "rad^2/s^2",
        "zeta_omega_rise_1": "rad/s",
        "zeta_omega_rise_2": "rad/s",
        "zeta_omega_rise_3": "rad/s",
        "tau_R": "s",
        "lambda_R": "1/s",
        "T2_s": "s",
        "lambda_s": "1/s",
        "zeta_omega_RS": "rad/s",
        "zeta_RS": "",
        "omega_RS": "rad/s",
        "coupled_roll_spiral": "",
    }
    assert study_columns(LONGITUDINAL)[-2:] == (
        ("level", "Level", "MIL-F-8785C Level"),
        ("CAP", "1/(g s^2)", "CAP"),
    )
    assert criteria_for(["phugoid"]) == ("phugoid_damping",)
    assert criteria_for(["short_period", "phugoid"]) == LONGITUDINAL
    assert criteria_for(["dutch_roll", "roll", "spiral", "roll_spiral"]) == LATERAL
    assert criteria_for(["roll_spiral", "dutch_roll"]) == ("dutch_roll", "roll_spiral")


def test_limits_table_lists_the_rows():
    crits = tuple(CRITERIA)
    table = limits_table(crits, "C", "I")
    rows = [row for c in crits for row in limits_for(c, category="C", airplane_class="I")]
    assert [
        (d["criterion"], d["quantity"], d["level"], d["minimum"], d["maximum"]) for d in table
    ] == [(r.criterion, r.quantity, r.level, r.minimum, r.maximum) for r in rows]
    assert table[0] == {
        "criterion": "short_period_damping",
        "quantity": "zeta_sp",
        "unit": "",
        "level": 1,
        "minimum": 0.35,
        "maximum": 1.3,
        "paragraph": "3.2.2.1.2",
        "source": "Table IV",
    }
    assert {d["unit"] for d in table if d["quantity"] == "CAP"} == {"g^-1 s^-2"}


class _Mode:
    def __init__(self, name, wn, zeta):
        self.name, self.wn, self.zeta = name, wn, zeta


def test_point_verdicts_and_not_assessed_reasons():
    values = point_values([_Mode("short_period", 3.0, 0.7), None], {"n_alpha": 20.0})
    assert values == {"n_alpha": 20.0, "short_period.wn": 3.0, "short_period.zeta": 0.7}
    got = point_verdicts(tuple(CRITERIA), values, "A", "IV")
    assert got[:2] == [
        short_period_damping(0.7, "A").to_dict(),
        short_period_frequency(3.0, 20.0, "A", "IV").to_dict(),
    ]
    assert got[2] == {
        "criterion": "phugoid_damping",
        "paragraph": "3.2.1.2",
        "level": None,
        "level_name": "not assessed",
        "reason": "no value of phugoid.zeta, phugoid.wn",  # (its mode is absent)
    }
    lateral = point_verdicts(("roll_spiral",), values, "B", "I")[0]["reason"]
    assert lateral == "no coupled roll-spiral oscillation: roll and spiral are separate real roots"
    values = point_values([_Mode("short_period", 0.0, 0.7)], {"n_alpha": 20.0})
    got = point_verdicts(("short_period_frequency",), values, "A", "IV")
    assert got[0]["reason"] == "omega_sp must be a positive finite number, got 0.0"


def test_registry_drives_everything(monkeypatch):
    """A criterion added as rows and one function works through every entry point."""
    import symflight.criteria as fq
    from symflight.criteria import registry

    def test_mode(x):
        zeta, omega = x["zeta"], x["omega_n"]
        with np.errstate(invalid="ignore"):
            rise = 0.01 * np.maximum(omega**2 * x["ratio"] - 20.0, 0.0)
        return {"zeta_t": zeta, "zeta_omega_t": zeta * omega, "rise_t": rise}

    crit = fq.Criterion(
        name="test_mode_damping",
        paragraph="9.9.9",
        title="Test-mode damping",
        family="test_mode",
        inputs={"zeta": "test_mode.zeta", "omega_n": "test_mode.wn", "ratio": "ratio"},
        quantities={"zeta_t": "", "zeta_omega_t": "rad/s", "rise_t": "rad/s"},
        compute=test_mode,
        positive=("omega_n",),
        columns={"zeta_omega_t": "rad/s"},
        by_category=True,
    )
    common = {"criterion": crit.name, "paragraph": "9.9.9", "source": "Table T"}
    rows = (
        Limit(**common, quantity="zeta_t", level=1, minimum=0.2, maximum=None),
        Limit(
            **common,
            quantity="zeta_omega_t",
            level=1,
            minimum=0.3,
            maximum=None,
            offset="rise_t",
            categories=("A",),
        ),
        Limit(
            **common,
            quantity="zeta_omega_t",
            level=1,
            minimum=0.1,
            maximum=None,
            categories=("B", "C"),
        ),
        Limit(**common, quantity="zeta_t", level=2, minimum=0.05, maximum=None),
        Limit(**common, quantity="zeta_t", level=3, minimum=0.0, maximum=None),
    )
    monkeypatch.setattr(registry, "LIMITS", registry.LIMITS + rows)
    monkeypatch.setitem(fq.CRITERIA, crit.name, crit)

    values = {
        "test_mode.zeta": np.array([0.5, 0.5, 0.1, -0.1, 0.5]),
        "test_mode.wn": np.array([2.0, 10.0, 2.0, 2.0, 0.0]),
        "ratio": np.array([1.0, 1.0, 1.0, 1.0, 1.0]),
    }
    got = fq.assess(["test_mode_damping"], values, "A", "I")
    # point 2: rise = 0.01 * (100 - 20) = 0.8, zeta*omega = 5 >= 0.3 + 0.8
    assert got["test_mode_damping"].tolist() == [1, 1, 2, 4, 0]
    assert got["zeta_omega_t"][:4].tolist() == [1.0, 5.0, 0.2, -0.2]
    assert math.isnan(got["zeta_omega_t"][4])
    assert [k for k, _, _ in fq.study_columns(["test_mode_damping"])] == list(got)
    # the rise moves the bound: zeta*omega = 1.0 fails 0.3 + rise once omega^2 * ratio > 90
    got = fq.assess(["test_mode_damping"], {**values, "ratio": np.full(5, 100.0)}, "A", "I")
    assert got["test_mode_damping"].tolist() == [2, 2, 2, 4, 0]
    ev = fq.evaluate(crit.name, {"zeta": 0.5, "omega_n": 2.0, "ratio": 100.0}, "A")
    v = ev.verdict(0)
    assert v.failed_limit == "Level 1 requires zeta_omega_t >= 0.3 + rise_t rad/s (9.9.9, Cat A)"
    assert v.failed_limit_value == pytest.approx(0.3 + 0.01 * (400 - 20))
    assert v.failed_margin == pytest.approx(1.0 - 4.1)
    point = fq.point_values([_Mode("test_mode", 2.0, 0.5)], {"ratio": 100.0})
    assert fq.point_verdicts([crit.name], point, "A", "I") == [v.to_dict()]
    assert fq.point_verdicts([crit.name], {}, "A", "I")[0]["level"] is None
    table = fq.limits_table([crit.name], "A", "I")
    assert [d.get("offset") for d in table] == [None, "rise_t", None, None]
    assert table[1]["unit"] == "rad/s"
    assert fq.criteria_for(["test_mode"]) == (crit.name,)
    with pytest.raises(ValueError, match="invalid flight-phase category"):
        fq.evaluate(crit.name, {"zeta": 0.5, "omega_n": 2.0, "ratio": 1.0})
    # the longitudinal criteria are unaffected by the added rows
    assert fq.short_period_damping(0.5, "A").level == 1


def test_level_3_rows_as_reviewed_for_issue_9():
    """Every Level 3 row of the short-period criteria, pinned: a change must be deliberate.

    Reviewed (issue 9, "the Level 3 floors look inconsistent between categories"): the
    Level 3 CAP minimum equals the Level 2 one in every category; Table IV's Level 3 is
    zeta_sp >= 0.15 everywhere; the only Level 3 omega_sp floor is Cat C, Classes I, II-C
    and IV (0.6), kept as it was (see the comment in LIMITS); no Level 3 n_alpha floor.
    """
    from symflight.criteria import LIMITS

    rows = sorted(
        (r.criterion, r.quantity, r.categories, r.classes, r.minimum, r.maximum)
        for r in LIMITS
        if r.level == 3 and r.criterion.startswith("short_period")
    )
    everyone = tuple(AIRPLANE_CLASSES)
    assert rows == sorted(
        [
            ("short_period_damping", "zeta_sp", ("A", "C"), everyone, 0.15, None),
            ("short_period_damping", "zeta_sp", ("B",), everyone, 0.15, None),
            ("short_period_frequency", "CAP", ("A",), everyone, 0.16, None),
            ("short_period_frequency", "CAP", ("B",), everyone, 0.038, None),
            ("short_period_frequency", "CAP", ("C",), everyone, 0.096, None),
            ("short_period_frequency", "omega_sp", ("C",), ("I", "II-C", "IV"), 0.6, None),
        ]
    )


# ===================================================== lateral-directional (3.3.1)
from symflight.criteria import (  # noqa: E402
    DutchRollChart,
    dutch_roll_chart,
    dutch_roll_damping_required,
)

ALL = AIRPLANE_CLASSES
A_I_IV = ("I", "IV")
A_II_III = ("II-L", "II-C", "III")

# MIL-F-8785C Table VI (3.3.1.1), written out independently of LIMITS:
# (level, categories, classes, min zeta_d, min zeta_d*omega_nd [rad/s] or None, min omega_nd)
TABLE_VI = [
    (1, "A", A_I_IV, 0.19, 0.35, 1.0),
    (1, "A", A_II_III, 0.19, 0.35, 0.4),
    (1, "B", ALL, 0.08, 0.15, 0.4),
    (1, "C", CLASSES_C1, 0.08, 0.15, 1.0),
    (1, "C", CLASSES_C2, 0.08, 0.10, 0.4),
    (2, "ABC", ALL, 0.02, 0.05, 0.4),
    (3, "ABC", ALL, 0.0, None, 0.4),
]
DUTCH_ROLL_RISE = {1: 0.014, 2: 0.009, 3: 0.005}


def _table_vi(level, category, airplane_class):
    (row,) = [r for r in TABLE_VI if r[0] == level and category in r[1] and airplane_class in r[2]]
    return row[3:]


def _reference_dutch_roll_level(zeta, omega, phi_beta, category, airplane_class):
    """Table VI read directly: every minimum met, the zeta_d*omega_nd one raised above
    omega^2 |phi/beta| = 20 and, for Class III, at most the one giving zeta_d = 0.7."""
    excess = max(omega**2 * phi_beta - 20.0, 0.0)
    for level in (1, 2, 3):
        z_min, zw_min, w_min = _table_vi(level, category, airplane_class)
        zw_req = (zw_min or 0.0) + DUTCH_ROLL_RISE[level] * excess
        z_req = max(z_min, zw_req / omega if airplane_class != "III" else min(zw_req / omega, 0.7))
        if zeta >= z_req * (1 - 1e-12) and omega >= w_min * (1 - 1e-12):
            return level
    return 4


def _dutch_roll(zeta, omega, phi_beta, category, airplane_class):
    inputs = {"zeta": zeta, "omega_n": omega, "phi_beta": phi_beta}
    return evaluate("dutch_roll", inputs, category, airplane_class).verdict(0)


def _dutch_roll_cases():
    """(level, category, class, quantity, boundary, zeta, omega) for every Table VI boundary,
    each category and class it covers: zeta and omega put the point on the boundary, the
    other limits of the Level met."""
    cases = []
    for level, cats, classes, z_min, zw_min, w_min in TABLE_VI:
        for cat, cls in itertools.product(cats, classes):
            # zeta_d: omega high enough that zeta_d*omega_nd does not govern
            cases.append((level, cat, cls, "zeta_d", z_min, z_min, 5.0))
            if zw_min is not None:
                # zeta_d*omega_nd: omega low enough that it governs, above the floor
                omega = 1.2 if w_min <= 1.2 and zw_min / 1.2 > z_min else 1.0
                cases.append((level, cat, cls, "zeta_omega_d", zw_min, zw_min / omega, omega))
            cases.append((level, cat, cls, "omega_d", w_min, 0.9, w_min))
    return cases


DUTCH_ROLL_CASES = _dutch_roll_cases()


@pytest.mark.parametrize(
    ("level", "category", "airplane_class", "quantity", "boundary", "zeta", "omega"),
    DUTCH_ROLL_CASES,
)
def test_dutch_roll_boundaries(level, category, airplane_class, quantity, boundary, zeta, omega):
    """Just inside every Table VI minimum: the row's Level; just outside: worse."""
    ctx = (category, airplane_class)
    if quantity == "omega_d":
        points = [(zeta, inside(omega, "min")), (zeta, outside(omega, "min"))]
    elif boundary == 0.0:
        points = [(1e-9, omega), (-1e-9, omega)]
    else:
        points = [(inside(zeta, "min"), omega), (outside(zeta, "min"), omega)]
    (z_in, w_in), (z_out, w_out) = points
    got_in = _dutch_roll(z_in, w_in, 0.0, *ctx)
    got_out = _dutch_roll(z_out, w_out, 0.0, *ctx)
    assert got_in.level <= level, (quantity, got_in.limit)
    assert got_in.level == _reference_dutch_roll_level(z_in, w_in, 0.0, *ctx)
    assert got_out.level > level
    assert got_out.level == _reference_dutch_roll_level(z_out, w_out, 0.0, *ctx)
    assert got_out.failed_quantity == quantity
    assert got_out.failed_limit.startswith(f"Level {got_out.level - 1 if got_out.level < 4 else 3}")
    assert f"{boundary:g}" in got_out.failed_limit


def test_dutch_roll_cases_cover_every_row_and_context():
    rows = limits_for("dutch_roll")
    covered = {(lvl, cat, cls, q) for lvl, cat, cls, q, *_ in DUTCH_ROLL_CASES}
    for row in rows:
        if row.quantity == "zeta_omega_d" and row.level == 3:
            continue  # "-" in Table VI: 0 + rise, tested with the |phi/beta| rise
        for cat, cls in itertools.product(row.categories, row.classes):
            assert (row.level, cat, cls, row.quantity) in covered, row


@pytest.mark.parametrize("category", FLIGHT_PHASE_CATEGORIES)
@pytest.mark.parametrize("airplane_class", AIRPLANE_CLASSES)
def test_dutch_roll_rows_are_table_vi(category, airplane_class):
    for level in (1, 2, 3):
        rows = limits_for(
            "dutch_roll", category=category, airplane_class=airplane_class, level=level
        )
        got = {r.quantity: r for r in rows}
        assert set(got) == {"zeta_d", "zeta_omega_d", "omega_d"}
        z_min, zw_min, w_min = _table_vi(level, category, airplane_class)
        assert got["zeta_d"].minimum == z_min and got["omega_d"].minimum == w_min
        assert got["zeta_omega_d"].minimum == (zw_min or 0.0)
        assert got["zeta_omega_d"].offset == f"zeta_omega_rise_{level}"
        cap = (0.7, "omega_d") if airplane_class == "III" else (None, None)
        assert (got["zeta_omega_d"].ceiling, got["zeta_omega_d"].ceiling_scale) == cap
        assert all(r.maximum is None for r in rows)
        assert all((r.paragraph, r.source) == ("3.3.1.1", "Table VI") for r in rows)


# (omega, |phi/beta|, Level, required zeta_d): Cat B, Class I, omega^2 |phi/beta| = 40:
# the minimum zeta_d*omega_nd rises by 0.014, 0.009, 0.005 x 20 = 0.28, 0.18, 0.10 rad/s.
PHI_BETA_CASES = [
    (2.0, 10.0, 1, (0.15 + 0.28) / 2.0),
    (2.0, 10.0, 2, (0.05 + 0.18) / 2.0),
    (2.0, 10.0, 3, (0.0 + 0.10) / 2.0),
    (2.0, 5.0, 1, 0.08),  # omega^2 |phi/beta| = 20: no rise, zeta_d >= 0.08 governs
    (2.0, 5.0, 2, 0.025),  # 0.05 / 2
]


@pytest.mark.parametrize(("omega", "phi_beta", "level", "zeta_req"), PHI_BETA_CASES)
def test_dutch_roll_phi_beta_rise(omega, phi_beta, level, zeta_req):
    got_in = _dutch_roll(inside(zeta_req, "min"), omega, phi_beta, "B", "I")
    got_out = _dutch_roll(outside(zeta_req, "min"), omega, phi_beta, "B", "I")
    assert got_in.level == level
    assert got_out.level == level + 1
    req = dutch_roll_damping_required(omega, phi_beta, "B", "I")[level]
    assert req[0] == pytest.approx(zeta_req, rel=1e-12)


def test_dutch_roll_phi_beta_verdict_texts_and_quantities():
    v = _dutch_roll(0.2, 2.0, 10.0, "B", "I")
    assert v.level == 2
    # (the zeta_d*omega_nd rows name the class: Class III has rows of its own)
    assert v.failed_limit == (
        "Level 1 requires zeta_omega_d >= 0.15 + zeta_omega_rise_1 rad/s (3.3.1.1, Cat B, Class I)"
    )
    assert v.failed_limit_value == pytest.approx(0.43) and v.failed_value == pytest.approx(0.4)
    assert v.limit == (
        "Level 2 requires zeta_omega_d >= 0.05 + zeta_omega_rise_2 rad/s (3.3.1.1, Class I)"
    )
    inputs = dict(v.inputs)
    assert list(inputs) == [
        "zeta_d",
        "omega_d",
        "zeta_omega_d",
        "phi_beta",
        "omega_d2_phi_beta",
        "zeta_omega_rise_1",
        "zeta_omega_rise_2",
        "zeta_omega_rise_3",
    ]
    assert inputs["omega_d2_phi_beta"] == pytest.approx(40.0)
    assert [inputs[f"zeta_omega_rise_{n}"] for n in (1, 2, 3)] == pytest.approx([0.28, 0.18, 0.1])
    # below the threshold there is no rise; |phi/beta| is taken as a magnitude
    v = _dutch_roll(0.2, 2.0, -4.0, "B", "I")
    assert dict(v.inputs)["zeta_omega_rise_1"] == 0.0 and dict(v.inputs)["phi_beta"] == 4.0
    # Cat A and C texts name the class group
    v = _dutch_roll(0.5, 0.9, 0.0, "C", "II-C")
    assert v.level == 2
    assert v.failed_limit == "Level 1 requires omega_d >= 1 rad/s (3.3.1.1, Cat C, Class II-C)"


@pytest.mark.parametrize("category", FLIGHT_PHASE_CATEGORIES)
def test_dutch_roll_class_iii_needs_no_more_than_zeta_07(category):
    """A zeta_d of 0.7 is the maximum required for Class III (Table VI note *)."""
    # omega^2 |phi/beta| = 100: Level 1 needs zeta_d*omega_nd >= 0.35/0.15/0.10 + 1.12
    omega, phi_beta = 1.0, 100.0
    iii = _dutch_roll(0.7, omega, phi_beta, category, "III")
    assert iii.level == 1
    assert iii.limit.endswith(
        ", at most 0.7 omega_d (3.3.1.1" + (f", Cat {category}, Class III)" if True else "")
    )
    assert iii.limit_value == pytest.approx(0.7)
    # just under 0.7: Levels 1 and 2 (0.05 + 0.72 > 0.7) capped at 0.7 fail, Level 3 (0.40) holds
    assert _dutch_roll(outside(0.7, "min"), omega, phi_beta, category, "III").level == 3
    # the other classes need the full rise
    for cls in ("I", "II-L", "II-C", "IV"):
        assert _dutch_roll(0.7, omega, phi_beta, category, cls).level == 3
    # without |phi/beta|, low omega: 0.35/0.45 = 0.78 > 0.7 in Cat A
    if category == "A":
        assert _dutch_roll(0.7, 0.45, 0.0, "A", "III").level == 1
        assert _dutch_roll(0.7, 0.45, 0.0, "A", "II-L").level == 2
    req = dutch_roll_damping_required([0.45, 1.0], [0.0, 100.0], category, "III")
    assert req[1].max() == pytest.approx(0.7) and req[2][1] == pytest.approx(0.7)
    assert req[3][1] == pytest.approx(0.4)


# 3.3.1.2 Table VII, maximum tau_R [s]: (category, classes, Level 1, Level 2, Level 3)
TABLE_VII = [
    ("A", A_I_IV, 1.0, 1.4, 10.0),
    ("A", A_II_III, 1.4, 3.0, 10.0),
    ("B", ALL, 1.4, 3.0, 10.0),
    ("C", CLASSES_C1, 1.0, 1.4, 10.0),
    ("C", CLASSES_C2, 1.4, 3.0, 10.0),
]
ROLL_CASES = [
    (cat, cls, level, limits[level - 1])
    for cat, classes, *limits in TABLE_VII
    for cls in classes
    for level in (1, 2, 3)
]


def _roll(tau, category, airplane_class, zeta=1.0):
    return evaluate("roll_mode", {"zeta": zeta, "omega_n": 1.0 / tau}, category, airplane_class)


@pytest.mark.parametrize(("category", "airplane_class", "level", "tau_max"), ROLL_CASES)
def test_roll_mode_boundaries(category, airplane_class, level, tau_max):
    got_in = _roll(inside(tau_max, "max"), category, airplane_class).verdict(0)
    got_out = _roll(outside(tau_max, "max"), category, airplane_class).verdict(0)
    assert got_in.level == level and got_out.level == level + 1
    assert got_in.quantity == "tau_R" and got_in.value == pytest.approx(tau_max, rel=2e-6)
    assert f"requires tau_R <= {tau_max:g} s (3.3.1.2" in got_out.failed_limit


def test_roll_mode_texts_unstable_root_and_time_to_half():
    v = _roll(1.2, "A", "IV").verdict(0)
    assert (v.level, v.limit, v.failed_limit) == (
        2,
        "Level 2 requires tau_R <= 1.4 s (3.3.1.2, Cat A, Class IV)",
        "Level 1 requires tau_R <= 1 s (3.3.1.2, Cat A, Class IV)",
    )
    assert v.margin == pytest.approx(0.2)
    assert _roll(1.2, "A", "III").verdict(0).limit == (
        "Level 1 requires tau_R <= 1.4 s (3.3.1.2, Cat A, Class III)"
    )
    assert _roll(5.0, "B", "I").verdict(0).limit == "Level 3 requires tau_R <= 10 s (3.3.1.2)"
    # a divergent roll root (zeta = -1): tau_R infinite, worse than Level 3
    v = _roll(0.5, "B", "I", zeta=-1.0).verdict(0)
    assert v.level == 4 and v.failed_limit == "Level 3 requires tau_R <= 10 s (3.3.1.2)"
    assert dict(v.inputs) == {"lambda_R": 2.0}
    # tau_R = 1/|lambda| = time_to_half / ln 2 of the real root
    lam = -2.5
    t_half = LN2 / abs(lam)
    tau = evaluate("roll_mode", {"zeta": 1.0, "omega_n": abs(lam)}, "A", "I").quantities["tau_R"]
    assert tau[0] == pytest.approx(t_half / LN2, rel=1e-15) and tau[0] == 1 / 2.5


def test_roll_mode_rows_are_table_vii():
    for cat, classes, *limits in TABLE_VII:
        for cls in classes:
            rows = limits_for("roll_mode", category=cat, airplane_class=cls)
            assert [(r.level, r.quantity, r.minimum, r.maximum) for r in rows] == [
                (lvl, "tau_R", None, limits[lvl - 1]) for lvl in (1, 2, 3)
            ]
            assert {(r.paragraph, r.source) for r in rows} == {("3.3.1.2", "Table VII")}


# 3.3.1.3 Table VIII: minimum time to double amplitude [s]
TABLE_VIII = {"A": (12.0, 8.0, 4.0), "B": (20.0, 8.0, 4.0), "C": (12.0, 8.0, 4.0)}


def _spiral(lam, category):
    """The spiral verdict of one real root lambda [1/s] (wn = |lambda|, zeta = -sign)."""
    zeta = -math.copysign(1.0, lam)
    return evaluate("spiral_stability", {"zeta": zeta, "omega_n": abs(lam)}, category).verdict(0)


@pytest.mark.parametrize("category", FLIGHT_PHASE_CATEGORIES)
@pytest.mark.parametrize("level", [1, 2, 3])
def test_spiral_boundaries(category, level):
    t2 = TABLE_VIII[category][level - 1]
    # T2 = ln 2 / lambda: a root slower by 1e-6 doubles later (inside)
    got_in = _spiral(LN2 / t2 * (1 - REL), category)
    got_out = _spiral(LN2 / t2 * (1 + REL), category)
    assert got_in.level == level and got_out.level == level + 1
    assert got_in.quantity == "T2_s" and got_in.value == pytest.approx(t2, rel=2e-6)
    assert got_out.failed_limit == (
        f"Level {min(level, 3)} requires T2_s >= {t2:g} s (3.3.1.3, Cat {category})"
    )


@pytest.mark.parametrize("category", FLIGHT_PHASE_CATEGORIES)
def test_stable_spiral_passes_every_level(category):
    for lam in (-1e-6, -0.01, -5.0):
        v = _spiral(lam, category)
        assert v.level == 1 and v.value == math.inf and v.margin == math.inf
        assert v.failed_limit is None and dict(v.inputs) == {"lambda_s": lam}
    # the same root unstable fails in proportion
    assert _spiral(0.01, category).level == 1  # T2 = 69 s
    assert _spiral(0.5, category).level == 4  # T2 = 1.4 s
    assert _spiral(LN2 / 15.0, category).level == (2 if category == "B" else 1)


def test_spiral_rows_are_table_viii():
    for cat, limits in TABLE_VIII.items():
        rows = limits_for("spiral_stability", category=cat)
        assert [(r.level, r.quantity, r.minimum, r.maximum) for r in rows] == [
            (lvl, "T2_s", limits[lvl - 1], None) for lvl in (1, 2, 3)
        ]
        assert all(r.classes == AIRPLANE_CLASSES for r in rows)


# 3.3.1.4: minimum zeta_RS * omega_nRS [rad/s] in Cat B and C; not permitted in Cat A
ROLL_SPIRAL_MIN = (0.5, 0.3, 0.15)


@pytest.mark.parametrize("category", ["B", "C"])
@pytest.mark.parametrize("level", [1, 2, 3])
def test_roll_spiral_boundaries(category, level):
    zw = ROLL_SPIRAL_MIN[level - 1]
    omega = 1.5
    ev = evaluate(
        "roll_spiral",
        {"zeta": [inside(zw, "min") / omega, outside(zw, "min") / omega], "omega_n": omega},
        category,
    )
    assert ev.level.tolist() == [level, level + 1]
    assert ev.verdict(1).failed_limit == (
        f"Level {level} requires zeta_omega_RS >= {zw:g} rad/s (3.3.1.4, Cat {category})"
    )


def test_roll_spiral_by_category():
    # any coupled roll-spiral mode, however well damped, fails every Level in Cat A
    for zeta, omega in ((0.7, 5.0), (0.1, 0.5), (-0.1, 0.5)):
        v = evaluate("roll_spiral", {"zeta": zeta, "omega_n": omega}, "A").verdict(0)
        assert v.level == 4
        assert v.limit == "Level 3 requires coupled_roll_spiral <= 0 (3.3.1.4, Cat A)"
        assert v.failed_limit == v.limit and v.margin == -1.0
        assert dict(v.inputs)["zeta_omega_RS"] == pytest.approx(zeta * omega)
    # Cat B and C judge its damping; an unstable one is worse than Level 3
    for cat in ("B", "C"):
        ev = evaluate("roll_spiral", {"zeta": [0.7, 0.08, -0.1], "omega_n": 5.0}, cat)
        assert ev.level.tolist() == [1, 2, 4]
    rows = limits_for("roll_spiral")
    assert [(r.categories, r.quantity, r.level, r.minimum, r.maximum) for r in rows] == [
        (("B", "C"), "zeta_omega_RS", 1, 0.5, None),
        (("B", "C"), "zeta_omega_RS", 2, 0.3, None),
        (("B", "C"), "zeta_omega_RS", 3, 0.15, None),
        (("A",), "coupled_roll_spiral", 1, None, 0.0),
        (("A",), "coupled_roll_spiral", 2, None, 0.0),
        (("A",), "coupled_roll_spiral", 3, None, 0.0),
    ]


def test_lateral_rise_coefficients_are_nested():
    """The |phi/beta| rise shrinks with the Level, so the Levels stay nested."""
    v = _dutch_roll(0.3, 3.0, 10.0, "A", "I")
    rises = [dict(v.inputs)[f"zeta_omega_rise_{n}"] for n in (1, 2, 3)]
    assert rises == pytest.approx([0.014 * 70, 0.009 * 70, 0.005 * 70])
    assert rises[0] > rises[1] > rises[2] > 0


# ------------------------------------------- lateral: evaluator, studies, reports
def _lateral_points(seed: int, n: int = 200) -> dict[str, np.ndarray]:
    """Random lateral sources with boundary values, exact limits and invalid points."""
    rng = np.random.default_rng(seed)
    zeta = rng.uniform(-0.3, 1.2, n)
    zeta[:8] = [0.0, 0.02, 0.08, 0.19, 0.7, -1e-9, math.nan, math.inf]
    omega = rng.lognormal(0.0, 0.8, n)
    omega[8:16] = [0.4, 1.0, 0.4, 1.0, 0.0, -1.0, math.nan, 2.0]
    k = rng.integers(16, n, 40)
    omega[k] = rng.choice([0.35, 0.15, 0.10, 0.05], 40) / np.maximum(np.abs(zeta[k]), 0.05)
    phi_beta = rng.lognormal(1.0, 1.5, n)
    phi_beta[16:20] = [0.0, 20.0, math.nan, 5.0]
    real = rng.choice([-1.0, 1.0], n)  # the sign of -lambda of a real root
    lam = rng.lognormal(-1.0, 1.5, n)
    tau = rng.choice([1.0, 1.4, 3.0, 10.0], n)
    lam[:40] = 1.0 / tau[:40]
    t2 = rng.choice([4.0, 8.0, 12.0, 20.0], n)
    lam_s = rng.lognormal(-3.0, 1.5, n)
    lam_s[40:80] = LN2 / t2[40:80]
    lam_s[-2:] = [0.0, math.nan]
    return {
        "dutch_roll.zeta": zeta,
        "dutch_roll.wn": omega,
        "dutch_roll.phi_beta": phi_beta,
        "roll.zeta": real,
        "roll.wn": lam,
        "spiral.zeta": real[::-1].copy(),
        "spiral.wn": lam_s,
        "roll_spiral.zeta": rng.uniform(-0.2, 1.0, n),
        "roll_spiral.wn": rng.lognormal(0.0, 1.0, n),
    }


@pytest.mark.parametrize(("category", "airplane_class"), CHARTS)
def test_lateral_array_evaluator_equals_single_points(category, airplane_class):
    values = _lateral_points(CHARTS.index((category, airplane_class)))
    for name in LATERAL:
        crit = CRITERIA[name]
        inputs = {k: values[s] for k, s in crit.inputs.items()}
        ev = evaluate(name, inputs, category, airplane_class)
        for i in range(len(ev.level)):
            point = {s: float(values[s][i]) for s in crit.inputs.values()}
            (single,) = point_verdicts((name,), point, category, airplane_class)
            if single["level"] is None:
                assert ev.level[i] == 0 and not ev.assessable[i]
                assert ev.deciding.row[i] == -1
                continue
            w = ev.verdict(i).to_dict()
            for key in ("level", "limit", "failed_limit", "quantity", "failed_quantity"):
                assert w[key] == single[key], (name, i, key)
            for key in ("value", "limit_value", "margin", "failed_value", "failed_margin"):
                a, b = w[key], single[key]
                assert (a is None and b is None) or a == pytest.approx(b, rel=1e-12, abs=1e-15)
            assert w["inputs"] == pytest.approx(single["inputs"], rel=1e-12, abs=1e-15)
            assert ev.level[i] == _reference_lateral_level(name, point, category, airplane_class)


def _reference_lateral_level(name, point, category, airplane_class):
    """The Level straight from Tables VI-VIII and 3.3.1.4 (independent of LIMITS)."""
    zeta, omega = point[f"{CRITERIA[name].family}.zeta"], point[f"{CRITERIA[name].family}.wn"]
    if name == "dutch_roll":
        ratio = abs(point["dutch_roll.phi_beta"])
        return _reference_dutch_roll_level(zeta, omega, ratio, category, airplane_class)
    if name == "roll_mode":
        (limits,) = [r[2:] for r in TABLE_VII if r[0] == category and airplane_class in r[1]]
        tau = 1.0 / omega if zeta > 0 else math.inf
        return next(
            (lvl for lvl, t in zip((1, 2, 3), limits, strict=True) if tau <= t * (1 + 1e-9)), 4
        )
    if name == "spiral_stability":
        t2 = LN2 / omega if zeta < 0 else math.inf
        limits = TABLE_VIII[category]
        return next(
            (lvl for lvl, t in zip((1, 2, 3), limits, strict=True) if t2 >= t * (1 - 1e-9)), 4
        )
    if category == "A":
        return 4
    zw = zeta * omega
    return next(
        (lvl for lvl, m in zip((1, 2, 3), ROLL_SPIRAL_MIN, strict=True) if zw >= m * (1 - 1e-9)), 4
    )


def test_lateral_assess_columns_and_missing_sources():
    values = _lateral_points(3)
    got = assess(LATERAL, values, "C", "II-L")
    assert list(got) == [
        *LATERAL,
        "level",
        "zeta_omega_d",
        "omega_d2_phi_beta",
        "tau_R",
        "T2_s",
        "zeta_omega_RS",
    ]
    assert [key for key, _, _ in study_columns(LATERAL)] == list(got)
    assert dict((k, u) for k, u, _ in study_columns(LATERAL))["tau_R"] == "s"
    for name in LATERAL:
        crit = CRITERIA[name]
        ev = evaluate(name, {k: values[s] for k, s in crit.inputs.items()}, "C", "II-L")
        assert got[name].tolist() == ev.level.tolist()

    # the overall Level waits for every criterion, except where its mode is absent because
    # another took its place (roll and spiral vs the coupled roll-spiral: excused_by)
    def present(source):
        return np.isfinite(np.asarray(values.get(source, np.nan), float))

    excused = {
        "roll_mode": present("roll_spiral.wn"),
        "spiral_stability": present("roll_spiral.wn"),
        "roll_spiral": present("roll.wn") & present("spiral.wn"),
    }
    ok = np.all([(got[c] > 0) | excused.get(c, False) for c in LATERAL], axis=0)
    assert got["level"].tolist() == np.where(ok, np.max([got[c] for c in LATERAL], 0), 0).tolist()
    # a model without |phi/beta| (or without a roll-spiral mode) is not assessed there
    partial = {k: v for k, v in values.items() if k != "dutch_roll.phi_beta"}
    got = assess(LATERAL, partial, "C", "II-L")
    assert not got["dutch_roll"].any() and not got["level"].any()
    assert got["roll_mode"].all()


def test_separate_roll_and_spiral_excuse_the_coupled_criterion_and_vice_versa():
    """A point has roll and spiral roots or a coupled roll-spiral, never both: the one that
    is absent does not leave the overall Level unassessed."""
    separate = {
        "dutch_roll.zeta": [0.3],
        "dutch_roll.wn": [2.0],
        "dutch_roll.phi_beta": [1.0],
        "roll.zeta": [1.0],
        "roll.wn": [2.0],
        "spiral.zeta": [1.0],
        "spiral.wn": [0.01],
    }
    got = assess(LATERAL, separate, "B", "I")
    assert got["roll_spiral"].tolist() == [0] and got["level"].tolist() == [1]
    coupled = {k: v for k, v in separate.items() if not k.startswith(("roll.", "spiral."))}
    coupled.update({"roll_spiral.zeta": [0.6], "roll_spiral.wn": [1.0]})
    got = assess(LATERAL, coupled, "B", "I")
    assert got["roll_mode"].tolist() == [0] and got["roll_spiral"].tolist() == [1]
    assert got["level"].tolist() == [1]
    neither = {k: v for k, v in coupled.items() if not k.startswith("roll_spiral")}
    assert assess(LATERAL, neither, "B", "I")["level"].tolist() == [0]


class _LateralMode:
    def __init__(self, name, wn, zeta, phi_beta=None):
        self.name, self.wn, self.zeta, self.phi_beta = name, wn, zeta, phi_beta


def test_lateral_point_values_and_verdicts():
    modes = [
        _LateralMode("dutch_roll", 2.0, 0.2, 3.0),
        _LateralMode("roll", 4.0, 1.0),
        _LateralMode("spiral", 0.01, -1.0),
        None,
    ]
    values = point_values(modes)
    assert values == {
        "dutch_roll.wn": 2.0,
        "dutch_roll.zeta": 0.2,
        "dutch_roll.phi_beta": 3.0,
        "roll.wn": 4.0,
        "roll.zeta": 1.0,
        "spiral.wn": 0.01,
        "spiral.zeta": -1.0,
    }
    got = point_verdicts(LATERAL, values, "B", "III")
    assert [d["level"] for d in got] == [1, 1, 1, None]
    assert got[1]["inputs"] == {"tau_R": 0.25, "lambda_R": -4.0}
    assert got[2]["value"] == pytest.approx(LN2 / 0.01)
    assert got[3]["level_name"] == "not assessed" and got[3]["paragraph"] == "3.3.1.4"
    # no |phi/beta| on the mode: the Dutch roll is not assessed, with the reason
    values = point_values([_LateralMode("dutch_roll", 2.0, 0.2)])
    (dr,) = point_verdicts(("dutch_roll",), values, "B", "III")
    assert dr["level"] is None and dr["reason"]
    json.dumps(point_verdicts(LATERAL[:2], point_values(modes), "A", "I"), allow_nan=False)


def test_lateral_limits_table_and_texts():
    table = limits_table(("dutch_roll",), "A", "III")
    assert [(d["quantity"], d["level"], d["minimum"]) for d in table] == [
        ("zeta_d", 1, 0.19),
        ("zeta_omega_d", 1, 0.35),
        ("omega_d", 1, 0.4),
        ("zeta_d", 2, 0.02),
        ("zeta_omega_d", 2, 0.05),
        ("omega_d", 2, 0.4),
        ("zeta_d", 3, 0.0),
        ("zeta_omega_d", 3, 0.0),
        ("omega_d", 3, 0.4),
    ]
    assert table[1] == {
        "criterion": "dutch_roll",
        "quantity": "zeta_omega_d",
        "unit": "rad/s",
        "level": 1,
        "minimum": 0.35,
        "maximum": None,
        "paragraph": "3.3.1.1",
        "source": "Table VI",
        "offset": "zeta_omega_rise_1",
        "ceiling": 0.7,
        "ceiling_scale": "omega_d",
    }
    assert "ceiling" not in limits_table(("dutch_roll",), "A", "IV")[1]
    texts = [
        row.describe("min" if row.minimum is not None else "max", "C", "II-L")
        for name in LATERAL
        for row in limits_for(name, category="C", airplane_class="II-L", level=1)
    ]
    assert texts == [
        "Level 1 requires zeta_d >= 0.08 (3.3.1.1, Cat C)",
        "Level 1 requires zeta_omega_d >= 0.1 + zeta_omega_rise_1 rad/s (3.3.1.1, Cat C, "
        "Class II-L)",
        "Level 1 requires omega_d >= 0.4 rad/s (3.3.1.1, Cat C, Class II-L)",
        "Level 1 requires tau_R <= 1.4 s (3.3.1.2, Cat C, Class II-L)",
        "Level 1 requires T2_s >= 12 s (3.3.1.3, Cat C)",
        "Level 1 requires zeta_omega_RS >= 0.5 rad/s (3.3.1.4, Cat C)",
    ]
    for name, paragraph in zip(LATERAL, ("3.3.1.1", "3.3.1.2", "3.3.1.3", "3.3.1.4"), strict=True):
        assert CRITERIA[name].paragraph == paragraph
        assert all(r.paragraph == paragraph for r in limits_for(name))


@pytest.mark.parametrize(("category", "airplane_class"), CHARTS)
@pytest.mark.parametrize("phi_beta", [0.0, 8.0])
def test_dutch_roll_chart_lines_separate_levels(category, airplane_class, phi_beta):
    chart = dutch_roll_chart(category, airplane_class, phi_beta=phi_beta, points=41)
    assert isinstance(chart, DutchRollChart)
    assert (chart.paragraph, chart.source, chart.phi_beta) == ("3.3.1.1", "Table VI", phi_beta)
    json.dumps(chart.to_dict(), allow_nan=False)
    for level in (1, 2, 3):
        lines = chart.lines_for(level)
        assert lines and lines[-1].quantity == "omega_d"
        for line in lines:
            assert line.label.startswith(f"Level {level} requires {line.quantity} >= ")
            for w, z in zip(line.omega_n, line.zeta, strict=True):
                if line.quantity == "omega_d":
                    z = max(z, 1e-3)  # the floor: just right of it is Level <= N
                    assert (
                        _dutch_roll(
                            z + 0.3, w * (1 + 1e-6), phi_beta, category, airplane_class
                        ).level
                        <= level
                    )
                    assert (
                        _dutch_roll(
                            z + 0.3, w * (1 - 1e-6), phi_beta, category, airplane_class
                        ).level
                        > level
                    )
                    continue
                above = _dutch_roll(z + 1e-6, w, phi_beta, category, airplane_class)
                below = _dutch_roll(z - 1e-6, w, phi_beta, category, airplane_class)
                assert above.level <= level < below.level, (line.label, w, z)


def test_dutch_roll_chart_arguments():
    chart = dutch_roll_chart("A", "I", omega_range=(0.5, 3.0), points=5)
    assert chart.omega_range == (0.5, 3.0)
    assert all(0.5 <= w <= 3.0 for line in chart.lines for w in line.omega_n)
    # the Level 1 curve starts at the 1.0 rad/s floor, zeta = 0.35: both damping minima
    # then zeta_d >= 0.19 governs from omega = 0.35 / 0.19
    (curve, flat, floor) = chart.lines_for(1)
    assert curve.omega_n[0] == 1.0 and curve.zeta[0] == pytest.approx(0.35)
    assert curve.quantity == "zeta_omega_d" and flat.quantity == "zeta_d"
    assert curve.omega_n[-1] == flat.omega_n[0] and set(flat.zeta[1:]) == {0.19}
    assert flat.omega_n[-1] == 3.0
    assert floor.omega_n == (1.0, 1.0) and floor.zeta == (pytest.approx(0.35), 1.0)
    # a frame left of every floor has no lines
    assert dutch_roll_chart("A", "I", omega_range=(0.1, 0.3)).lines == ()
    with pytest.raises(ValueError, match="increasing positive"):
        dutch_roll_chart("A", "I", omega_range=(3.0, 1.0))
    with pytest.raises(ValueError, match="at least 2"):
        dutch_roll_chart("A", "I", points=1)
    with pytest.raises(ValueError, match=CATEGORY_MSG):
        dutch_roll_chart("D", "I")


def test_real_root_figures_of_modal_feed_roll_and_spiral():
    """``wn`` = |lambda| and ``zeta`` = -sign(lambda) of one real root (symflight.analysis.modal):
    tau_R = 1/wn = time_to_half / ln 2; T2_s = ln 2 / wn = time_to_double; the figure that
    does not apply is NaN there, so the criteria read wn and zeta."""
    from symflight.analysis.modal import mode_figures

    roots = np.array([-2.5 + 0j, 0.04 + 0j, -0.02 + 0j])
    f = mode_figures(roots, np.zeros_like(roots), np.ones(3, dtype=int))
    assert f["zeta"].tolist() == [1.0, -1.0, 1.0] and f["wn"].tolist() == [2.5, 0.04, 0.02]
    assert math.isnan(f["time_to_double"][0]) and math.isnan(f["time_to_half"][1])
    roll = evaluate("roll_mode", {"zeta": f["zeta"], "omega_n": f["wn"]}, "A", "I")
    assert roll.quantities["tau_R"][0] == pytest.approx(f["time_to_half"][0] / LN2, rel=1e-15)
    assert roll.level.tolist() == [1, 4, 4]  # tau_R 0.4 s; divergent; 50 s
    spiral = evaluate("spiral_stability", {"zeta": f["zeta"], "omega_n": f["wn"]}, "B")
    assert spiral.quantities["T2_s"][1] == f["time_to_double"][1]
    assert spiral.quantities["T2_s"][[0, 2]].tolist() == [math.inf, math.inf]
    assert spiral.level.tolist() == [1, 2, 1]  # T2 = 17.3 s: under 20 s, over 8 s (Cat B)
