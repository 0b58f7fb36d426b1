"""The roll subsidence and the spiral are labelled by the motion they describe, at every α.

An independent labelling, written here from numpy's right eigenvectors in stability axes,
is compared with the package's (participation factors in stability axes, the one
vectorised labeller of single points and studies) over the shipped F-16 envelope study's
grid and trims of the three course decks (6-DOF) from α ≈ −5° (push-overs) to α ≈ 35°
(slow flight, with the decks' α limit and throttle opened for it).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

import symflight as sf
from symflight.analysis.modal import batch_modes
from symflight.study import load_study

ROOT = Path(__file__).resolve().parent.parent
DEG = math.pi / 180.0
#: opened so that slow flight trims at high α (the course decks stop at 20–25°)
WIDE = {"limits.alpha.max": "40 deg", "limits.alpha.min": "-15 deg", "controls.throttle.max": 3.0}
#: (deck, [(V m/s, H m, extra condition)]): level flight, push-overs, slow flight, turns
COURSE = {
    "a310": [(v, 1000.0, {}) for v in (60.0, 80.0, 120.0, 180.0, 250.0)]
    + [(v, 1000.0, {"pitch_rate": -0.2}) for v in (150.0, 220.0)]
    + [(150.0, 1000.0, {"n": 2.0})],
    "vant": [(v, 1000.0, {}) for v in (12.0, 14.0, 18.0, 25.0)]
    + [(v, 1000.0, {"pitch_rate": -0.4}) for v in (22.0, 26.0)]
    + [(25.0, 1000.0, {"n": 1.5})],
    "mirage": [(v, 1000.0, {}) for v in (45.0, 50.0, 70.0, 120.0, 240.0, 330.0)]
    + [(v, 1000.0, {"pitch_rate": -0.2}) for v in (160.0, 240.0)]
    + [(240.0, 1000.0, {"n": 3.0})],
    "f16": [(v, 1000.0, {}) for v in (50.0, 55.0, 60.0, 90.0)]
    + [(v, 1000.0, {"pitch_rate": -0.3}) for v in (80.0, 130.0)]
    + [(130.0, 1000.0, {"n": 3.0})],
}


def stability_axes_labels(lin: sf.LinearModel) -> tuple[complex, complex] | None:
    """(roll, spiral) roots by the eigenvectors alone, or None if not two real lateral roots.

    A root is lateral when its right eigenvector's lateral angles (|β| + |φ|) outweigh the
    longitudinal ones (|α| + |θ|), all in rad; of the two real lateral roots (λ ≠ 0), the
    roll subsidence is the one whose rotation is most about the velocity vector:
    |p_s| / (|p_s| + |r_s|) with p_s = p cos α + r sin α, r_s = −p sin α + r cos α.
    """
    names = list(lin.state_names)
    alpha = lin.operating_point.states["alpha"]
    lam, V = np.linalg.eig(lin.A)
    at = {s: names.index(s) for s in ("alpha", "beta", "p", "r", "phi", "theta")}
    lateral = np.abs(V[at["beta"]]) + np.abs(V[at["phi"]])
    longitudinal = np.abs(V[at["alpha"]]) + np.abs(V[at["theta"]])
    real = np.abs(lam.imag) <= 1e-9 * np.maximum(1.0, np.abs(lam))
    keep = np.flatnonzero(real & (lateral > longitudinal) & (np.abs(lam) > 1e-6))
    if len(keep) != 2:
        return None
    p, r = V[at["p"], keep], V[at["r"], keep]
    ps = p * math.cos(alpha) + r * math.sin(alpha)
    rs = -p * math.sin(alpha) + r * math.cos(alpha)
    roll_share = np.abs(ps) / (np.abs(ps) + np.abs(rs))
    roll, spiral = keep[np.argsort(-roll_share)]
    return complex(lam[roll]), complex(lam[spiral])


def oscillation_labels(lin: sf.LinearModel) -> tuple[complex, complex] | None:
    """(Dutch roll, roll-spiral) roots by the eigenvectors alone, or None if there are not
    two lateral oscillations: the Dutch roll is the one with the most sideslip for its
    bank, |β/φ| (the coupled roll-spiral oscillation banks with little sideslip)."""
    names = list(lin.state_names)
    lam, V = np.linalg.eig(lin.A)
    at = {s: names.index(s) for s in ("alpha", "beta", "phi", "theta")}
    lateral = np.abs(V[at["beta"]]) + np.abs(V[at["phi"]])
    longitudinal = np.abs(V[at["alpha"]]) + np.abs(V[at["theta"]])
    keep = np.flatnonzero((lam.imag > 1e-9 * np.abs(lam)) & (lateral > longitudinal))
    if len(keep) != 2:
        return None
    sideslip = np.abs(V[at["beta"], keep]) / np.abs(V[at["phi"], keep])
    dutch, roll_spiral = keep[np.argsort(-sideslip)]
    return complex(lam[dutch]), complex(lam[roll_spiral])


def _trims(deck: sf.Deck, points) -> list[sf.LinearModel]:
    model = sf.build_model(deck, model="six_dof")
    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for V, H, extra in points:
            try:
                out.append(sf.linearize(sf.trim(model, V=V, H=H, **extra)))
            except sf.TrimError:
                pass
    return out


@pytest.fixture(scope="module")
def cases() -> dict[str, list[sf.LinearModel]]:
    plan = load_study(ROOT / "aircraft" / "studies" / "f16_envelope.yaml")
    V, H = (axis.values for axis in plan.axes)
    grid = [(v, h, {}) for v in V for h in H]
    out = {"f16_envelope": _trims(sf.load_deck(ROOT / "aircraft" / "f16.yaml"), grid)}
    for name, points in COURSE.items():
        out[name] = _trims(sf.load_deck(ROOT / "aircraft" / f"{name}.yaml", WIDE), points)
    return out


def _root(mode_list, name: str) -> complex | None:
    found = [m.eigenvalues[0] for m in mode_list if m.name == name]
    return found[0] if found else None


def test_the_points_span_alpha_from_minus_5_to_35_deg(cases):
    alphas = [lin.operating_point.states["alpha"] / DEG for c in cases.values() for lin in c]
    assert min(alphas) <= -5.0 and max(alphas) >= 35.0, (min(alphas), max(alphas))
    assert len(cases["f16_envelope"]) >= 115  # (125 grid points, a few cannot trim)
    for name in COURSE:
        assert len(cases[name]) >= 6, name


def test_roll_and_spiral_follow_the_motion_at_every_alpha(cases):
    checked = 0
    for name, lins in cases.items():
        for lin in lins:
            alpha = lin.operating_point.states["alpha"] / DEG
            expected = stability_axes_labels(lin)
            mode_list = sf.modes(lin)
            roll, spiral = _root(mode_list, "roll"), _root(mode_list, "spiral")
            if expected is None:  # (coalesced into the roll-spiral oscillation, or split)
                continue
            where = f"{name} at V = {lin.operating_point.states['V']:.1f} m/s, α = {alpha:.1f}°"
            assert roll is not None and spiral is not None, where
            assert abs(roll - expected[0]) <= 1e-9 * abs(expected[0]), where
            assert abs(spiral - expected[1]) <= 1e-9 * max(abs(expected[1]), 1e-12), where
            checked += 1
    assert checked >= 140  # (of 150 points: turns, and coalesced roots, are not two real)


def test_dutch_roll_and_roll_spiral_oscillations_follow_the_motion(cases):
    """Where roll and spiral coalesce (the F-16 slower than 60 m/s, α > 25°), the Dutch roll
    is the sideslipping oscillation, whichever is faster (body-axis p, large in both at
    high α, took the Dutch roll for the roll-spiral at α = 31.8°)."""
    checked = 0
    for name, lins in cases.items():
        for lin in lins:
            expected = oscillation_labels(lin)
            if expected is None:
                continue
            mode_list = sf.modes(lin)
            got = _root(mode_list, "dutch_roll"), _root(mode_list, "roll_spiral")
            where = f"{name} at α = {lin.operating_point.states['alpha'] / DEG:.1f}°"
            assert None not in got, where
            for one, want in zip(got, expected, strict=True):
                assert abs(one - want) <= 1e-9 * abs(want), where
            checked += 1
    assert checked >= 2


def test_a_study_labels_as_the_single_points(cases):
    """batch_modes (the study's labeller, given the trims' α) gives each point's roots."""
    for name, lins in cases.items():
        names = lins[0].state_names
        families = lins[0].operating_point.model.spec.mode_families
        A = np.stack([lin.A for lin in lins])
        alpha = np.array([lin.operating_point.states["alpha"] for lin in lins])
        got = batch_modes(A, names, families, {"alpha": alpha})
        for k, lin in enumerate(lins):
            mode_list = sf.modes(lin)
            for fam in ("roll", "spiral", "dutch_roll", "roll_spiral"):
                one = _root(mode_list, fam)
                many = got[f"{fam}.e1"][k]
                if one is None:
                    assert np.isnan(many), (name, k, fam)
                else:
                    assert abs(many - one) <= 1e-9 * abs(one), (name, k, fam, many, one)


def test_f16_at_325_fts_30000_ft_rolls_at_minus_0_369():
    """Issue 17: α = 19.9°, where body-axis p took the spiral for the roll subsidence."""
    ft = 0.3048
    deck = sf.load_deck(ROOT / "aircraft" / "f16.yaml")
    op = sf.trim(sf.build_model(deck), V=325 * ft, H=30000 * ft)
    assert op.states["alpha"] / DEG == pytest.approx(19.93, abs=0.01)
    for states in (None, ("beta", "p", "r", "phi")):
        lin = sf.linearize(op) if states is None else sf.linearize(op, states=states)
        by_name = {m.name: m for m in sf.modes(lin)}
        assert by_name["roll"].eigenvalues[0].real == pytest.approx(-0.36926, abs=5e-5)
        assert by_name["spiral"].eigenvalues[0].real == pytest.approx(-0.053237, abs=5e-6)
        assert by_name["roll"].time_to_half == pytest.approx(math.log(2) / 0.36926, rel=2e-4)


def test_partial_lateral_selections():
    """Without r (the one-degree roll model p, φ) the roll subsidence is still the root p
    takes part in, and the bank integrator no spiral; without p and φ no roll or spiral."""
    deck = sf.load_deck(ROOT / "aircraft" / "a310.yaml")
    op = sf.trim(sf.build_model(deck, model="six_dof"), V=250.0, H=4000.0)
    roll_only = {m.name: m for m in sf.modes(sf.linearize(op, states=["p", "phi"]))}
    assert sorted(roll_only) == ["mode_1", "roll"]
    A = sf.linearize(op, states=["p", "phi"]).A
    assert roll_only["roll"].eigenvalues[0].real == pytest.approx(A[0, 0], rel=1e-12)  # L_p
    assert roll_only["mode_1"].eigenvalues[0] == 0
    yaw = [m.name for m in sf.modes(sf.linearize(op, states=["beta", "r"]))]
    assert yaw == ["dutch_roll"]
