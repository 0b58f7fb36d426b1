"""``environment.gravity``: the deck's g in every weight, scaling and estimate of the models.

The default is g_n = 9.80665 m/s² (the goldens hold the shipped decks' numbers); a deck
with the book's 32.17 ft/s² trims with that weight, its Jacobians agree with finite
differences, and a wrong unit or a non-positive value is one line naming file, line and
key.
"""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pyarrow.parquet as pq
import pytest
from conftest import AIRCRAFT, ROOT

import symflight as sf
from symflight.analysis.checks import fd_check
from symflight.cli import main
from symflight.errors import DeckError
from symflight.io.units import STANDARD_GRAVITY
from symflight.physics.eom.approximations import approximations, lateral_terms, phugoid_terms

#: the book's gravity, 32.17 ft/s² in m/s² (0.3048 m per ft, exact)
BOOK_G = 32.17 * 0.3048
BASE = (AIRCRAFT / "a310.yaml").read_text()
SIX_DOF = (AIRCRAFT / "mirage.yaml").read_text().replace("model: longitudinal", "model: six_dof")


def _deck(tmp_path, text: str, gravity: str = "32.17 ft/s^2", name: str = "g.yaml"):
    path = tmp_path / name
    path.write_text(text + f"\nenvironment:\n  gravity: {gravity}\n", encoding="utf-8")
    return path


def test_default_is_standard_gravity_and_the_unit_converts(tmp_path):
    assert sf.load_deck(AIRCRAFT / "a310.yaml")["environment.gravity"] == 9.80665
    assert sf.build_model(sf.load_deck(AIRCRAFT / "a310.yaml")).param("environment.gravity") == (
        STANDARD_GRAVITY
    )
    assert sf.load_deck(_deck(tmp_path, BASE))["environment.gravity"] == BOOK_G
    deck = sf.load_deck(AIRCRAFT / "vant.yaml", {"environment.gravity": "9.81 m/s²"})
    assert deck["environment.gravity"] == 9.81 and deck.warnings == []


def test_level_trim_balances_the_weight_of_the_decks_gravity(tmp_path):
    """V̇ = 0 and L + T sin(α + α_F) = m g (γ = 0) with g = 32.17 ft/s², to 1e-9."""
    model = sf.build_model(sf.load_deck(_deck(tmp_path, BASE)))
    op = sf.trim(model, V=250, H=4000)
    xdot = dict(zip(model.state_names, model.xdot(op.x, op.u), strict=True))
    assert abs(xdot["V"]) / BOOK_G < 1e-12
    assert abs(xdot["gamma"]) * 250 / BOOK_G < 1e-12
    out, m = op.outputs, model.param("mass.m")
    lift = out["L"] + out["T"] * math.sin(op.states["alpha"] + out["alpha_F"])
    assert lift == pytest.approx(m * BOOK_G, rel=1e-9)
    assert abs(lift / (m * STANDARD_GRAVITY) - 1) > 1e-4  # not the standard weight
    qS_CLa = out["qbar"] * model.param("geometry.S") * out["CL_alpha"]
    assert out["n_alpha"] == pytest.approx(qS_CLa / (m * BOOK_G), rel=1e-12)
    # climbing at γ = 3°, the thrust along the path balances drag plus m g sin γ
    climb = sf.trim(model, V=200, H=0, gamma=math.radians(3))
    o, a = climb.outputs, climb.states["alpha"] + climb.outputs["alpha_F"]
    assert o["T"] * math.cos(a) - o["D"] == pytest.approx(
        m * BOOK_G * math.sin(math.radians(3)), rel=1e-9
    )


def test_the_jacobians_carry_the_decks_gravity_and_agree_with_fd(tmp_path):
    model = sf.build_model(sf.load_deck(_deck(tmp_path, BASE)))
    lin = sf.linearize(sf.trim(model, V=250, H=4000), states="V,gamma,q,alpha,H")
    i, j = lin.state_names.index("V"), lin.state_names.index("gamma")
    assert lin.A[i, j] == pytest.approx(-BOOK_G, rel=1e-12)  # ∂V̇/∂γ = −g cos γ
    diffs, worst = fd_check(lin)
    assert diffs == [] and worst < 1e-7


def test_check_fd_command_with_gravity_in_feet(tmp_path, capsys):
    deck = str(_deck(tmp_path, BASE))
    assert main(["check", deck, "-c", "V=486kt", "-c", "H=13000ft", "--fd"]) == 0
    argv = ["check", str(AIRCRAFT / "vant.yaml"), "-c", "V=108ft/s", "-c", "H=100ft", "--fd"]
    assert main([*argv, "--set", "environment.gravity=32.17ft/s^2"]) == 0
    capsys.readouterr()


def test_six_dof_trims_use_the_decks_gravity(tmp_path):
    model = sf.build_model(sf.load_deck(_deck(tmp_path, SIX_DOF)))
    m = model.param("mass.m")
    op = sf.trim(model, V=200, H=3000)
    xdot = dict(zip(model.state_names, model.xdot(op.x, op.u), strict=True))
    assert max(abs(xdot[k]) for k in ("V", "alpha", "beta", "p", "q", "r")) < 1e-12
    # wings level, steady: the body-z force balances g cos θ, so n = −Z/(m g) = cos θ
    assert op.outputs["n"] == pytest.approx(math.cos(op.states["theta"]), rel=1e-9)
    qS_CLa = op.outputs["qbar"] * model.param("geometry.S") * op.outputs["CL_alpha"]
    assert op.outputs["n_alpha"] == pytest.approx(qS_CLa / (m * BOOK_G), rel=1e-12)
    # a 2 g level turn: the load factor is −Z/(m g) of that g; tan φ ≈ VΩ/g
    turn = sf.trim(model, V=200, H=3000, n=2.0)
    assert turn.outputs["n"] == pytest.approx(2.0, rel=1e-9)
    phi, omega = turn.states["phi"], turn.outputs["turn_rate"]
    assert 200 * omega / BOOK_G == pytest.approx(math.tan(phi), rel=2e-2)
    diffs, worst = fd_check(sf.linearize(turn))
    assert diffs == [] and worst < 1e-6


def test_approximations_take_g():
    kw = dict(V=250.0, E=15.0, rho_H=-9.6e-5, alpha=0.04, alpha_F=0.0, n_V=0.0, n_rho=0.7)
    default, book = phugoid_terms(**kw), phugoid_terms(**kw, g=BOOK_G)
    assert default["wn"] == phugoid_terms(**kw, g=STANDARD_GRAVITY)["wn"]
    assert book["wn"] == pytest.approx(math.sqrt(BOOK_G * (2 * BOOK_G / 250**2 + 9.6e-5)))
    assert book["U_gamma"] == -BOOK_G / 250
    g = np.array([STANDARD_GRAVITY, BOOK_G])  # vectorised over g like the other inputs
    both = phugoid_terms(**{**kw, "V": np.array([250.0, 250.0])}, g=g)
    np.testing.assert_array_equal(both["wn"], [default["wn"], book["wn"]])
    derivatives = dict(
        CY_beta=-0.6, CY_r=0.3, Cl_beta=-0.1, Cl_p=-0.4, Cl_r=0.1, Cn_beta=0.1, Cn_p=-0.03
    )
    derivatives["Cn_r"] = -0.15
    lat = dict(V=200.0, qbar=2e4, m=9000.0, Ixx=1e4, Izz=6e4, S=41.0, b=9.1, rate_scale=0.02)
    spiral = lateral_terms(**lat, derivatives=derivatives)["spiral"]
    assert spiral == lateral_terms(**lat, derivatives=derivatives, g=STANDARD_GRAVITY)["spiral"]
    assert lateral_terms(**lat, derivatives=derivatives, g=BOOK_G)["spiral"] != spiral


def test_operating_points_approximations_use_the_decks_gravity(tmp_path):
    op = sf.trim(sf.build_model(sf.load_deck(_deck(tmp_path, BASE))), V=250, H=4000)
    ph = approximations(op)["phugoid_height"]
    V, rho_H = op.states["V"], op.outputs["rho_H"]
    assert ph["wn"] == pytest.approx(math.sqrt(BOOK_G * (2 * BOOK_G / V**2 - rho_H)), rel=1e-12)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (
            "3 m",
            "expected an acceleration (a number in m/s^2 or e.g. '32.17 ft/s^2'), "
            "found '3 m' (a length)",
        ),
        ("0", "expected a positive acceleration, found 0"),
        ("-32.17 ft/s^2", "expected a positive acceleration, found '-32.17 ft/s^2'"),
        ("abc", "expected an acceleration (a number in m/s^2 or e.g. '32.17 ft/s^2'), found 'abc'"),
        (".nan", "expected a finite number, found nan"),
    ],
)
def test_bad_gravity_is_one_line_with_file_line_and_key(tmp_path, value, message):
    path = _deck(tmp_path, BASE, value)
    line = len(BASE.splitlines()) + 3  # the blank line, "environment:", then gravity
    with pytest.raises(DeckError) as info:
        sf.load_deck(path)
    assert str(info.value) == f"{path}:{line} environment.gravity: {message}"
    assert "\n" not in str(info.value)


def test_bad_gravity_from_set_and_the_command_line(capsys):
    with pytest.raises(DeckError) as info:
        sf.load_deck(AIRCRAFT / "a310.yaml", {"environment.gravity": "3 m"})
    assert str(info.value) == (
        "--set environment.gravity: expected an acceleration (a number in m/s^2 or e.g. "
        "'32.17 ft/s^2'), found '3 m' (a length)"
    )
    argv = ["trim", "aircraft/a310.yaml", "-c", "V=250", "-c", "H=4000"]
    assert main([*argv, "--set", "environment.gravity=-1"]) == 2
    err = capsys.readouterr().err.strip()
    assert err == (
        "symflight: error: --set environment.gravity: expected a positive acceleration, found '-1'"
    )


def test_implausible_gravity_is_a_one_line_warning(tmp_path):
    path = _deck(tmp_path, BASE, "32.17")  # ft/s² written without the unit: m/s²
    line = len(BASE.splitlines()) + 3
    assert sf.load_deck(path).warnings == [
        f"{path}:{line} environment.gravity: g = 32.17 m/s^2 is outside 1 to 30 m/s^2 "
        "(standard 9.80665; a bare number is m/s^2, so 32.17 ft/s^2 needs its unit)"
    ]
    assert sf.load_deck(_deck(tmp_path, BASE, "1.62 m/s^2", "moon.yaml")).warnings == []
    assert sf.load_deck(AIRCRAFT / "a310.yaml", {"environment.gravity": 0.5}).warnings == [
        "--set environment.gravity: g = 0.5 m/s^2 is outside 1 to 30 m/s^2 (standard "
        "9.80665; a bare number is m/s^2, so 32.17 ft/s^2 needs its unit)"
    ]


def test_a_study_varies_gravity_with_units_like_the_single_point(tmp_path, capsys):
    study = tmp_path / "s.yaml"
    study.write_text(
        f"aircraft: {ROOT / 'aircraft' / 'a310.yaml'}\n"
        + textwrap.dedent(
            """
            set: {mass.m: 8222.6 slug}
            grid:
              environment.gravity: [9.80665 m/s^2, 32.17 ft/s^2]
              V: [486 kt]
              H: [13000 ft]
            table: parquet
            """
        ).lstrip(),
        encoding="utf-8",
    )
    out = tmp_path / "out"
    assert main(["study", str(study), "--out", str(out), "--workers", "1"]) == 0
    capsys.readouterr()
    table = pq.read_table(out / "results.parquet")
    assert table.schema.field("environment.gravity").metadata[b"unit"] == b"m/s^2"
    rows = table.to_pylist()
    assert [r["environment.gravity"] for r in rows] == [9.80665, BOOK_G]
    for row in rows:
        deck = sf.load_deck(
            AIRCRAFT / "a310.yaml",
            {"mass.m": "8222.6 slug", "environment.gravity": row["environment.gravity"]},
        )
        op = sf.trim(sf.build_model(deck), V=486 * 1852 / 3600, H=13000 * 0.3048)
        assert row["status"] == "ok"
        assert row["alpha"] == pytest.approx(op.states["alpha"], rel=1e-9)
        assert row["n_alpha"] == pytest.approx(op.outputs["n_alpha"], rel=1e-9)
        ph = approximations(op)["phugoid_height"]
        assert row["approx.phugoid.wn"] == pytest.approx(ph["wn"], rel=1e-9)
    assert rows[0]["alpha"] != pytest.approx(rows[1]["alpha"], rel=1e-6)
