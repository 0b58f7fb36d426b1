"""The imported decks match JSBSim (issue 19, "How 'matches JSBSim' is checked", checks 1–4).

On one side JSBSim's own model evaluated exactly (``tests/jsbsim_reference.py``: the FCS
replaced by plain summers, a non-rotating spherical planet, Newton trims to rounding,
Richardson Jacobians), one harness subprocess per aircraft; on the other the deck that
``symflight import-jsbsim`` writes (imported into a temporary folder by the command line's
own function), loaded and built as ``six_dof``, evaluated by symflight
(``symflight.analysis.aero_values``, ``Model.f``, ``sf.trim``, ``sf.linearize``); the
helpers are in ``tests/jsbsim_match_support.py``.

1. mass, CG (the model's aero reference point relative to it) and inertia against
   ``inertia/*``: 1e-12 relative (the CG's to the largest coordinate of CG and AERORP);
2. at 200 random states per aircraft (α, β, φ, θ, p, q, r, every surface and held control
   inside its limits, Mach and altitude inside the tables), with the deck's gravity set to
   JSBSim's local value at each: every JSBSim function of an axis against the sum of the
   terms imported from it × q̄S (·b, ·c̄), every ``aero.functions.<name>`` against
   ``aero/function/<name>``, the aerodynamic and propulsive force and moment about the CG
   (body axes) and V̇, α̇, β̇, ṗ, q̇, ṙ against the harness's ``rates``: 1e-10 relative.
   **The norm**: a difference over the largest term of the sum it belongs to — a function
   over the largest function of its axis; a force or moment (∞-norm) over the largest of
   its axes' functions (and r × F); V̇, Vα̇, Vβ̇ over the largest specific force (g, the
   aero functions/m, T/m, V|ω|); I ṗ, I q̇, I ṙ over the largest moment (the axes'
   functions, r × F, the thrust's, |ω × Jω|);
3. trims, ``steady`` and ``bank`` at φ = 30° (ball centred), ``environment.gravity`` =
   JSBSim's local value: α, θ, φ, β, throttle and the surfaces within 1e-5 relative or
   1e-7 rad absolute;
4. the eigenvalues of A over (V, α, θ, q, β, φ, p, r): 1e-6 relative.  The β column is
   one-sided (β = 0 sits on the drag's |β| breakpoint): symflight's ``abs`` takes the
   slope +1 at 0, the cell above, so the harness's side is the sign of symflight's trimmed
   β (≥ 0: +1, the ``plus`` column; < 0: −1), the other columns ``plus``.

The acceptance aircraft at two conditions each (airliners FL300 M0.78 and 10 000 ft
250 KCAS; f16 and F4N 10 000 ft 400 KCAS and 1 000 ft 502 ft/s), the true airspeed from
the harness (JSBSim's atmosphere); checks 1–2 for all 22 aircraft that import.  ``-s``
prints the table of the worst relative differences.
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np
import pytest

pytest.importorskip("jsbsim")
pytest.importorskip("defusedxml")

sys.path.insert(0, os.path.dirname(__file__))
import jsbsim_match_support as ms  # noqa: E402
import jsbsim_reference as jr  # noqa: E402
from scipy.optimize import linear_sum_assignment  # noqa: E402

import symflight as sf  # noqa: E402

#: every aircraft of JSBSim 1.3.3 that ``symflight import-jsbsim`` takes (the f22 is
#: refused: its aero reads aero/betadot-rad_sec)
IMPORTED = [
    "737", "787-8", "A320", "A4", "B747", "F4N", "F80C", "MD11", "OV10", "T37", "XB-70",
    "ball", "f15", "f16", "global5000", "t6texan2", "SGS", "minisgs", "sgs126", "sgs233",
    "Shuttle", "mk82",
]  # fmt: skip
AIRLINER = [("FL300 M0.78", 30000.0, {"mach": 0.78}), ("10000ft 250KCAS", 10000.0, {"kcas": 250.0})]
FIGHTER = [("10000ft 400KCAS", 10000.0, {"kcas": 400.0}), ("1000ft 502ft/s", 1000.0, None)]
ACCEPTANCE = {
    "737": AIRLINER, "A320": AIRLINER, "B747": AIRLINER, "MD11": AIRLINER, "787-8": AIRLINER,
    "global5000": AIRLINER, "f16": FIGHTER, "F4N": FIGHTER,
}  # fmt: skip
TRIMS = [("steady", 0.0), ("bank", math.radians(30.0))]
CASES = [
    (ac, label, kind)
    for ac, conds in ACCEPTANCE.items()
    for label, *_ in conds
    for kind, _ in TRIMS
]
N_STATES = 200
TOL = 1e-10
#: genuine modelling differences, measured (xfail strict: a change shows)
DIFFERENCES = {
    ("787-8", "rates"): "the 787-8's I_xy = 0.015 slug ft^2 is dropped (issue 19), JSBSim "
    "keeps it: ṗ, q̇, ṙ differ by up to 1.3e-8 rad/s², 6.5e-9 of the largest moment term "
    "(measured); JSBSim's moments through its J without I_xy give symflight's to 2.2e-13",
}

RESULTS: dict[str, dict[str, float]] = {}
COLUMNS = ("mass", "terms", "functions", "aero_force", "aero_moment", "prop_force",
           "prop_moment", "rates", "trim", "eig")  # fmt: skip


def _record(ac: str, column: str, value: float) -> None:
    row = RESULTS.setdefault(ac, {})
    row[column] = max(row.get(column, 0.0), value)


@pytest.fixture(scope="module", autouse=True)
def _table():
    yield
    if not RESULTS:
        return
    lines = ["", "worst relative differences, symflight against JSBSim (checks 1-4):"]
    lines.append(f"{'aircraft':<11}" + "".join(f"{c:>12}" for c in COLUMNS))
    for ac in IMPORTED:
        row = RESULTS.get(ac)
        if row:
            cells = (f"{row[c]:12.1e}" if c in row else f"{'-':>12}" for c in COLUMNS)
            lines.append(f"{ac:<11}" + "".join(cells))
    print("\n".join(lines))


_CASES: dict[str, ms.Case] = {}


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("imported")


def _case(ac: str, folder) -> ms.Case:
    if ac not in _CASES:
        _CASES[ac] = ms.load_case(ac, folder)
    return _CASES[ac]


# ------------------------------------------------------------------ check 1
@pytest.mark.parametrize("ac", IMPORTED)
def test_mass_cg_inertia(ac, folder):
    """The model's m, I_xx, I_yy, I_zz, I_xz (= −``inertia/ixz``: J(1,3) itself) and the CG
    (as the model reads it: AERORP − CG in body axes, ``aero.reference``) against JSBSim's
    ``inertia/*`` (and ``metrics/aero-rp-*``): 1e-12 relative; JSBSim's I_xy, I_yz are 0
    except where the import drops them with a note."""
    case = _case(ac, folder)
    a = case.ref.evaluate([{"V": 300.0, "h": 5000.0}])[0]
    pairs = [
        (case.param("mass.m"), a["inertia/mass-slugs"] * ms.SLUG),
        *((case.param(f"mass.I{k}"), a[f"inertia/i{k}-slugs_ft2"] * ms.SLUGFT2) for k in ("xx", "yy", "zz")),
    ]  # fmt: skip
    worst = max(abs(x - y) / abs(y) for x, y in pairs)
    big = max(a[f"inertia/i{k}-slugs_ft2"] for k in ("xx", "yy", "zz")) * ms.SLUGFT2
    worst = max(worst, abs(case.param("mass.Ixz") + a["inertia/ixz-slugs_ft2"] * ms.SLUGFT2) / big)
    cg = np.array([a[f"inertia/cg-{k}-in"] for k in "xyz"])
    rp = np.array([a[f"metrics/aero-rp-{k}-in"] for k in "xyz"])
    expected = (rp - cg) * np.array([-1.0, 1.0, -1.0]) * ms.INCH  # structural -> body
    mine = np.array([case.param(f"aero.reference.{k}") for k in "xyz"])
    scale = max(np.abs(cg).max(), np.abs(rp).max()) * ms.INCH
    worst = max(worst, float(np.abs(mine - expected).max()) / max(scale, ms.INCH))
    _record(ac, "mass", worst)
    assert worst < 1e-12
    products = max(abs(a["inertia/ixy-slugs_ft2"]), abs(a["inertia/iyz-slugs_ft2"]))
    text = case.path.read_text(encoding="utf-8")
    assert products == 0.0 or ("I_xy" in text or "Ixy" in text), products


# ------------------------------------------------------------------ check 2
_POINTS: dict[str, list[dict[str, float]]] = {}


def _points(ac: str, folder) -> list[dict[str, float]]:
    if ac not in _POINTS:
        case = _case(ac, folder)
        states = ms.random_states(case, N_STATES)
        answers = case.ref.evaluate(
            [{k: v for k, v in s.items() if k != "symflight"} for s in states]
        )
        _POINTS[ac] = [ms.compare_point(case, s, a) for s, a in zip(states, answers, strict=True)]
    return _POINTS[ac]


def _worst(ac: str, folder, columns: tuple[str, ...]) -> dict[str, float]:
    points = _points(ac, folder)
    out = {c: max(p[c] for p in points) for c in columns}
    for c, v in out.items():
        _record(ac, c, v)
    return out


@pytest.mark.parametrize("ac", IMPORTED)
def test_terms_functions_and_loads(ac, folder):
    """Every imported term × q̄S (·b, ·c̄) summed per JSBSim function, every named function,
    the aero and propulsive force and moment about the CG, at 200 random states: 1e-10
    (the module's norm)."""
    worst = _worst(
        ac, folder, ("terms", "functions", "aero_force", "aero_moment", "prop_force", "prop_moment")
    )
    assert max(worst.values()) < TOL, worst
    case = _case(ac, folder)
    every = set(case.ref.info["functions"]) | set(case.ref.info["aero_properties"])
    header = case.path.read_text(encoding="utf-8").split("\nname:")[0]
    left_out = {f for f in every - set(case.sources) - set(case.functions) if f not in header}
    assert left_out == set()  # (every function compared, or named as left out in the deck)


def _marks(ac: str, check: str) -> list:
    reason = DIFFERENCES.get((ac, check))
    return [pytest.mark.xfail(strict=True, reason=reason)] if reason else []


@pytest.mark.parametrize("ac", [pytest.param(ac, marks=_marks(ac, "rates")) for ac in IMPORTED])
def test_state_derivatives(ac, folder):
    """V̇, α̇, β̇, ṗ, q̇, ṙ of ``Model.f`` (gravity = JSBSim's local value at each state)
    against the harness's ``rates`` at the 200 states: 1e-10 (the module's norm)."""
    worst = _worst(ac, folder, ("rates",))
    assert worst["rates"] < TOL, worst


# ------------------------------------------------------------------ checks 3 and 4
_TRIMS: dict[tuple, tuple] = {}


def _trim(ac: str, label: str, kind: str, folder) -> tuple[dict, object]:
    key = (ac, label, kind)
    if key not in _TRIMS:
        case = _case(ac, folder)
        _, h, speed = next(c for c in ACCEPTANCE[ac] if c[0] == label)
        V = jr.true_airspeed(ac, h, **speed) if speed else 502.0
        phi = dict(TRIMS)[kind]
        ref = jr.trim(ac, kind, V, h, phi=phi)
        assert ref["converged"], ref["max_residual"]
        deck = case.deck.with_overrides({"environment.gravity": ref["gravity"] * ms.FT})
        model = sf.build_model(deck, "six_dof")
        bank = {"phi": phi} if kind == "bank" else {}
        op = sf.trim(model, V=V * ms.FT, H=h * ms.FT, spec=kind, **bank)
        _TRIMS[key] = (ref, op)
    return _TRIMS[key]


@pytest.mark.parametrize(("ac", "label", "kind"), CASES)
def test_trim(ac, label, kind, folder):
    """α, θ, φ, β, throttle, elevator, aileron, rudder of symflight's trim against the
    harness's Newton trim on JSBSim: within 1e-5 relative or 1e-7 rad absolute."""
    ref, op = _trim(ac, label, kind, folder)
    z = ref["unknowns"]
    pairs = {k: (op.states[k], z[k]) for k in ("alpha", "beta", "theta")}
    pairs["phi"] = (op.states["phi"], ref["state"]["phi"])
    pairs.update({k: (op.controls[k], z[k]) for k in ("throttle", "elevator", "aileron", "rudder")})
    excess = {k: abs(a - b) / max(1e-5 * abs(b), 1e-7) for k, (a, b) in pairs.items()}
    _record(ac, "trim", max(abs(a - b) / max(abs(b), 1e-2) for a, b in pairs.values()))
    assert max(excess.values()) <= 1.0, (excess, pairs)


def _matched(mine: np.ndarray, theirs: np.ndarray) -> float:
    """The largest |λ − λ_ref|/|λ_ref| over the closest pairing of two spectra."""
    cost = np.abs(mine[:, None] - theirs[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(max(cost[i, j] / abs(theirs[j]) for i, j in zip(rows, cols, strict=True)))


@pytest.mark.parametrize(("ac", "label", "kind"), CASES)
def test_eigenvalues(ac, label, kind, folder):
    """The eigenvalues of symflight's exact A over (V, α, θ, q, β, φ, p, r) against the
    harness's Richardson A at its trim: 1e-6 relative.  The β column on the side
    symflight's ``abs`` takes at its trimmed β (≥ 0: +1), the others the ``plus`` side."""
    ref, op = _trim(ac, label, kind, folder)
    jac = jr.jacobian(ac, ref["state"], jr.DEFAULT_STATES)
    side = +1 if op.states["beta"] >= 0.0 else -1
    A = jac["plus"].copy()
    j = jac["states"].index("beta")
    A[:, j] = jac["plus" if side > 0 else "minus"][:, j]
    lin = sf.linearize(op, states=",".join(jac["states"]))
    worst = _matched(np.linalg.eigvals(lin.A), np.linalg.eigvals(A))
    _record(ac, "eig", worst)
    assert worst < 1e-6


# ------------------------------------------------------------------ fixes found here
def test_afterburner_throttle_stops_at_099(folder):
    """An ``augmethod`` 1 engine lights its afterburner above a throttle of 0.99 in JSBSim
    (FGTurbine): the imported F4N's throttle stops there (it was written as 1, and JSBSim's
    thrust at 0.995 is the afterburner's: 1.8e4 against symflight's 8.3e3 lbf measured)."""
    case = _case("F4N", folder)
    assert case.param("controls.throttle.max") == 0.99
    a, b = case.ref.evaluate(
        [{"V": 600.0, "h": 10000.0, "controls": {"throttle": t}} for t in (0.99, 0.995)]
    )
    assert b["forces/fbx-prop-lbs"] > 1.5 * a["forces/fbx-prop-lbs"]


@pytest.mark.xfail(
    strict=True,
    reason="the OV10's aero reads fcs/throttle-pos-norm (dCDprop), which is engine 0's "
    "throttle in JSBSim (0.6 at a throttle of 0.6, measured): the deck holds it at 0 "
    "(fcs_throttle_pos_norm, with a warning), since the throttle is not a variable of an "
    "aerodynamic table in the deck schema (deckspec.AERO_TABLE_VARIABLES); check 2 sets "
    "the held control to JSBSim's value",
)
def test_ov10_drag_reads_the_throttle(folder):
    case = _case("OV10", folder)
    a = case.ref.evaluate([{"V": 300.0, "h": 5000.0, "controls": {"throttle": 0.6}}])[0]
    assert a["fcs/throttle-pos-norm"] == 0.6
    assert "fcs_throttle_pos_norm" not in case.model.control_names


def test_ov10_warns_that_its_drag_reads_the_throttle(folder):
    """What the OV10's deck says of its held fcs_throttle_pos_norm is what JSBSim does: the
    property is engine 0's throttle there (it said "no FCS or system component writes"
    it, "0.0 in JSBSim")."""
    case = _case("OV10", folder)
    a = case.ref.evaluate([{"V": 300.0, "h": 5000.0, "controls": {"throttle": 0.6}}])[0]
    assert a["fcs/throttle-pos-norm"] == 0.6
    text = case.path.read_text(encoding="utf-8")
    assert (
        "the aero reads fcs/throttle-pos-norm, engine 0's throttle position (FGFCS) in "
        "JSBSim: held control fcs_throttle_pos_norm at 0, not the throttle "
        "(set -c fcs_throttle_pos_norm=…)"
    ) in text
    assert "no FCS or system component writes (0.0 in JSBSim): held control fcs_thr" not in text
