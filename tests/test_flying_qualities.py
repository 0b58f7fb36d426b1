"""Tests of the MIL-F-8785C longitudinal flying-quality limits and Levels."""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
import pytest

from symflight.flying_qualities import (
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
    assert criteria == ["phugoid_damping", "short_period_damping", "short_period_frequency"]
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
        assert row.paragraph.startswith("3.2.")
        assert row.source


def test_limits_for_filters_by_level_and_rejects_unknown():
    rows = limits_for("short_period_damping", category="B", level=2)
    assert [(r.minimum, r.maximum) for r in rows] == [(0.20, 2.00)]
    with pytest.raises(ValueError, match="unknown criterion 'dutch_roll'"):
        limits_for("dutch_roll")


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
    criteria = tuple(CRITERIA)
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
    with pytest.raises(ValueError, match="unknown criterion 'dutch_roll'"):
        assess(("dutch_roll",), {"short_period.zeta": [0.5]}, "A", "I")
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
    assert list(CRITERIA) == ["short_period_damping", "short_period_frequency", "phugoid_damping"]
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
    }
    assert study_columns(tuple(CRITERIA))[-2:] == (
        ("level", "Level", "MIL-F-8785C Level"),
        ("CAP", "1/(g s^2)", "CAP"),
    )
    assert criteria_for(["phugoid"]) == ("phugoid_damping",)
    assert criteria_for(["short_period", "phugoid"]) == tuple(CRITERIA)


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
    with pytest.raises(TypeError) as info:
        float(None)
    assert got[2] == {
        "criterion": "phugoid_damping",
        "paragraph": "3.2.1.2",
        "level": None,
        "level_name": "not assessed",
        "reason": str(info.value),
    }
    values = point_values([_Mode("short_period", 0.0, 0.7)], {"n_alpha": 20.0})
    got = point_verdicts(("short_period_frequency",), values, "A", "IV")
    assert got[0]["reason"] == "omega_sp must be a positive finite number, got 0.0"


def test_registry_drives_everything(monkeypatch):
    """A criterion added as rows and one function works through every entry point."""
    import symflight.flying_qualities as fq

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
    monkeypatch.setattr(fq, "LIMITS", fq.LIMITS + rows)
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
    from symflight.flying_qualities import LIMITS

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
