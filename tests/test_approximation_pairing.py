"""Each approximate root beside the exact root of the same mode; divergent exact roots named.

Issue 17: on the F-16 at 502 ft/s, sea level (short period split into −1.911 and +0.103)
the report compared the 2×2 model's −0.185 with −1.911 ("+90.3 %"), said the deck met the
2×2 model's assumptions and never said that the exact +0.103 root diverges.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from symflight.physics.eom.approximations import divergence_note, pair_roots
from symflight.report import build_report
from symflight.report.content import document

ROOT = Path(__file__).resolve().parent.parent
F16 = ROOT / "aircraft" / "f16.yaml"


def test_pair_roots_takes_the_one_to_one_pairing_of_least_distance():
    # the F-16's split short period: −0.185 stands for +0.103, −1.911 for −1.911
    assert pair_roots([-0.185, -1.911], [-1.9114, 0.1026]).tolist() == [1, 0]
    assert pair_roots([-1.911, -0.185], [-1.9114, 0.1026]).tolist() == [0, 1]
    # a pair: positive imaginary part with positive
    got = pair_roots([-1 + 2j, -1 - 2j], [-1.2 - 2.1j, -1.2 + 2.1j])
    assert got.tolist() == [1, 0]
    # vectorised over points; one exact root (a single approximate root's nearest)
    many = pair_roots(np.array([[-0.2, -1.9], [-1.9, -0.2]]), np.array([[-1.9, 0.1]] * 2))
    assert many.tolist() == [[1, 0], [0, 1]]
    assert pair_roots([-0.5, -3.0], [-2.5]).tolist() == [0, 0]
    # no exact root there (NaN): −1
    assert pair_roots([-0.5], [np.nan + 0j]).tolist() == [-1]


def test_divergence_note_names_the_exact_root_and_what_the_approximation_says():
    note = divergence_note("short period", [-0.185, -1.911], [-1.9114, 0.10262], "2×2 (q, α)")
    assert note == (
        "Short period: the exact root λ = +0.1026 1/s diverges (t₂ = 6.75 s), where the "
        "2×2 (q, α) model's -0.185 1/s is stable: the approximation misses the instability."
    )
    shown = divergence_note("spiral", [0.012], [0.0155], "quartic −E/D")
    assert shown == (
        "Spiral: the exact root λ = +0.0155 1/s diverges (t₂ = 44.7 s), as the quartic −E/D "
        "model's +0.012 1/s does."
    )
    # a divergent oscillation is named once, by its upper root
    osc = divergence_note("phugoid", [0.01 + 0.1j, 0.01 - 0.1j], [0.02 - 0.2j, 0.02 + 0.2j], "3×3")
    assert osc.count("diverges") == 1 and "+0.02 ± 0.2j" in osc
    assert divergence_note("roll", [-3.6], [-3.7], "λ_R = L_p") is None


@pytest.fixture(scope="module")
def f16_report():
    return build_report(F16, {"V": "502 ft/s", "H": "0 ft"}, responses=False).data


def test_f16_split_short_period_rows_pair_by_mode(f16_report):
    ap = f16_report["approximations"]
    rows = [r for r in ap["rows"] if r["mode"] == "short_period" and r["quantity"] == "lambda"]
    assert len(rows) == 2
    by_approx = {round(r["approximation"], 3): r for r in rows}
    slow, fast = by_approx[-0.185], by_approx[-1.911]
    assert slow["exact"] == pytest.approx(0.102568, abs=5e-6)  # the divergent root
    assert fast["exact"] == pytest.approx(-1.9114, abs=5e-5)
    assert abs(fast["difference_percent"]) < 0.1  # (was +90.3 % against −0.185)
    assert slow["difference_percent"] == pytest.approx(
        100 * (-0.18496 - 0.102568) / 0.102568, rel=1e-3
    )


def test_f16_report_names_the_divergent_short_period_root(f16_report):
    ap = f16_report["approximations"]
    (note,) = [n for n in ap["divergent"] if n.startswith("Short period")]
    assert "+0.1026 1/s diverges (t₂ = 6.76 s)" in note and "misses the instability" in note
    reasons = " ".join(ap["short_period"]["reasons"])
    assert "meets the 2×2 model's assumptions" not in reasons
    assert "divergent root" in reasons
    text = " ".join(
        " ".join(getattr(b, "items", ())) + getattr(b, "text", "") for b in document(f16_report)
    )
    assert "+0.1026 1/s diverges" in text


def test_a_stable_deck_has_no_divergence_note():
    data = build_report(ROOT / "aircraft" / "a310.yaml", {"V": 250, "H": 4000}, responses=False)
    ap = data.data["approximations"]
    assert ap["divergent"] == []
    sp = [r for r in ap["rows"] if r["mode"] == "short_period"]
    assert [r["quantity"] for r in sp] == ["omega_n", "zeta", "Re lambda", "Im lambda"]
    assert sp[3]["approximation"] > 0 and sp[3]["exact"] > 0
