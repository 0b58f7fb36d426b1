"""Self-checks of the JSBSim reference harness (``tests/jsbsim_reference.py``).

The harness is the independent reference the imported decks are compared with, so it is
checked against equations written here: on the reference planet JSBSim's body accelerations
are the flat-Earth rigid-body equations with g = ``accelerations/gravity-ft_sec2``; the
harness's kinematics agree with JSBSim's own α̇, β̇ and ḣ; α̇ and ``cl-squared`` settle; the
trims converge to rounding; the Richardson estimate of A agrees with central differences
where the model is smooth and exposes the |β| breakpoint where it is not.
"""

from __future__ import annotations

import math
import random
import time

import numpy as np
import pytest

pytest.importorskip("jsbsim")

import jsbsim_reference as ref  # noqa: E402

FT = 0.3048
KT = 1852.0 / 3600.0 / FT  # ft/s per knot


def _random_states(n: int, seed: int) -> list[dict]:
    """States over a wide envelope (ft, ft/s, rad, rad/s), with random surfaces and throttle."""
    rng = random.Random(seed)
    u = rng.uniform
    return [
        {
            "V": u(300.0, 900.0),
            "h": u(1000.0, 40000.0),
            "alpha": u(-0.2, 0.3),
            "beta": u(-0.2, 0.2),
            "phi": u(-1.0, 1.0),
            "theta": u(-0.5, 0.5),
            "psi": u(-3.0, 3.0),
            "p": u(-0.5, 0.5),
            "q": u(-0.5, 0.5),
            "r": u(-0.5, 0.5),
            "controls": {
                "throttle": u(0.0, 1.0),
                "fcs/elevator-pos-rad": u(-0.3, 0.3),
                "fcs/rudder-pos-rad": u(-0.3, 0.3),
            },
        }
        for _ in range(n)
    ]


def flat_earth(a: dict) -> np.ndarray:
    """u̇, v̇, ẇ, ṗ, q̇, ṙ of the flat-Earth rigid-body equations at JSBSim's state and loads.

    u̇ = rv − qw − g sin θ + X/m, v̇ = pw − ru + g sin φ cos θ + Y/m,
    ẇ = qu − pv + g cos φ cos θ + Z/m, J ω̇ = M − ω × Jω with J's off-diagonal elements the
    ``inertia/i**`` properties themselves (JSBSim's J(1,3) = ``inertia/ixz-slugs_ft2``).
    """
    u, v, w = (a[f"velocities/{k}-fps"] for k in "uvw")
    p, q, r = (a[f"velocities/{k}-rad_sec"] for k in "pqr")
    X, Y, Z = (a[f"forces/fb{k}-total-lbs"] for k in "xyz")
    M = np.array([a[f"moments/{k}-total-lbsft"] for k in "lmn"])
    phi, theta = a["attitude/phi-rad"], a["attitude/theta-rad"]
    g, m = a["accelerations/gravity-ft_sec2"], a["inertia/mass-slugs"]
    i = {k: a[f"inertia/i{k}-slugs_ft2"] for k in ("xx", "yy", "zz", "xy", "xz", "yz")}
    J = np.array(
        [[i["xx"], i["xy"], i["xz"]], [i["xy"], i["yy"], i["yz"]], [i["xz"], i["yz"], i["zz"]]]
    )
    omega = np.array([p, q, r])
    return np.concatenate(
        [
            [
                r * v - q * w - g * math.sin(theta) + X / m,
                p * w - r * u + g * math.sin(phi) * math.cos(theta) + Y / m,
                q * u - p * v + g * math.cos(phi) * math.cos(theta) + Z / m,
            ],
            np.linalg.solve(J, M - np.cross(omega, J @ omega)),
        ]
    )


def _term_size(a: dict) -> float:
    """The size of the largest terms of u̇, v̇, ẇ (|ω||V|, g, |F|/m): their rounding sets the
    floor of any comparison."""
    omega = math.sqrt(sum(a[f"velocities/{k}-rad_sec"] ** 2 for k in "pqr"))
    force = math.sqrt(sum(a[f"forces/fb{k}-total-lbs"] ** 2 for k in "xyz"))
    g = a["accelerations/gravity-ft_sec2"]
    return omega * a["velocities/vt-fps"] + g + force / a["inertia/mass-slugs"]


def _accelerations(a: dict) -> np.ndarray:
    return np.array(
        [a[f"accelerations/{k}dot-ft_sec2"] for k in "uvw"]
        + [a[f"accelerations/{k}dot-rad_sec2"] for k in "pqr"]
    )


@pytest.mark.parametrize("aircraft", ["737", "f16"])
def test_flat_earth_equations(aircraft):
    """On the non-rotating sphere without J2, JSBSim's accelerations are the flat-Earth
    equations with JSBSim's local g (to 1e-15 of the terms' size, ≤ 2e-13 ft/s² at rates up
    to 0.5 rad/s; ~2e-14 near trim), ω̇ to 1e-13 relative, g = GM/r² with
    r = R + h, and the state read back is the state set."""
    states = _random_states(200, seed=19)
    t0 = time.perf_counter()
    answers = ref.evaluate(aircraft, states)
    wall = time.perf_counter() - t0
    worst_uvw = worst_ulp = worst_pqr = worst_state = worst_g = worst_h = 0.0
    for s, a in zip(states, answers, strict=True):
        diff = _accelerations(a) - flat_earth(a)
        worst_uvw = max(worst_uvw, float(np.max(np.abs(diff[:3]))))
        worst_ulp = max(worst_ulp, float(np.max(np.abs(diff[:3]))) / _term_size(a))
        scale = max(1.0, float(np.max(np.abs(_accelerations(a)[3:]))))
        worst_pqr = max(worst_pqr, float(np.max(np.abs(diff[3:]))) / scale)
        r = ref.RADIUS_FT + s["h"]
        worst_g = max(
            worst_g, abs(a["accelerations/gravity-ft_sec2"] * r * r / 14.0764417572e15 - 1)
        )
        back = [a["velocities/vt-fps"] / s["V"] - 1, a["aero/alpha-rad"] - s["alpha"]]
        back += [a["aero/beta-rad"] - s["beta"], a["attitude/phi-rad"] - s["phi"]]
        back += [a["attitude/theta-rad"] - s["theta"]]
        back += [a[f"velocities/{k}-rad_sec"] - s[k] for k in "pqr"]
        worst_state = max(worst_state, max(abs(x) for x in back))
        worst_h = max(worst_h, abs(a["position/h-sl-ft"] - s["h"]))
    print(
        f"\n{aircraft}: 200 states in {wall:.3f} s; flat Earth |Δu̇,v̇,ẇ| ≤ {worst_uvw:.2e} ft/s² "
        f"({worst_ulp:.1e} of the terms' size), |Δω̇|/max(1,|ω̇|) ≤ {worst_pqr:.2e}; g = GM/r² "
        f"to {worst_g:.1e}; state read back to {worst_state:.1e} (h to {worst_h:.1e} ft)"
    )
    assert worst_uvw <= 2e-13
    assert worst_ulp <= 1e-15
    assert worst_pqr <= 1e-13
    assert worst_g <= 4e-16
    assert worst_state <= 2e-14
    assert worst_h <= 1e-8  # the ECEF radius's rounding: ulp(2.1e7 ft) = 3.7e-9 ft


def test_settling_and_kinematics():
    """α̇ and cl-squared (JSBSim's previous-frame inputs) have settled: 30 more frames move no
    acceleration by more than 1e-15 of its terms' size (a last-bit limit cycle); the harness's α̇, β̇, ḣ equal JSBSim's own, and
    cl-squared is the square of the total lift coefficient; φ̇, θ̇, ψ̇ are JSBSim's
    ``velocities/*dot-rad_sec`` (the same flat-Earth Euler-rate formulas)."""
    states = _random_states(100, seed=7)
    first = ref.evaluate("737", states)
    more = ref.evaluate("737", [{**s, "frames": 30} for s in states])
    frames = [a["settle_frames"] for a in first]
    drift = max(
        float(np.max(np.abs(_accelerations(a) - _accelerations(b)))) / _term_size(a)
        for a, b in zip(first, more, strict=True)
    )
    worst = {"alpha": 0.0, "beta": 0.0, "h": 0.0, "cl2": 0.0, "euler": 0.0}
    for a in first:
        d = ref.rates(a)
        euler = [d[k] - a[f"velocities/{k}dot-rad_sec"] for k in ("phi", "theta", "psi")]
        worst["euler"] = max(worst["euler"], *(abs(x) for x in euler))
        worst["alpha"] = max(worst["alpha"], abs(d["alpha"] - a["aero/alphadot-rad_sec"]))
        worst["beta"] = max(worst["beta"], abs(d["beta"] - a["aero/betadot-rad_sec"]))
        worst["h"] = max(
            worst["h"], abs(d["h"] - a["velocities/h-dot-fps"]) / a["velocities/vt-fps"]
        )
        cl = a["forces/fwz-aero-lbs"] / (a["aero/qbar-psf"] * a["metrics/Sw-sqft"])
        worst["cl2"] = max(worst["cl2"], abs(cl * cl - a["aero/cl-squared"]) / max(cl * cl, 1e-3))
    print(f"\n737: frames after run_ic {min(frames)}..{max(frames)}, drift {drift:.1e}, {worst}")
    assert max(frames) < 10
    assert drift <= 1e-15
    assert worst["alpha"] <= 1e-15 and worst["beta"] <= 1e-15
    assert worst["h"] <= 1e-15
    assert worst["cl2"] <= 1e-14
    assert worst["euler"] <= 1e-14  # JSBSim's Euler rates from its ECEF-relative p, q, r


def test_reference_model_controls():
    """The FCS is replaced: the summed properties are what the aero reads, set as given (the
    f16's aileron is fcs/aileron-pos-rad), gear up, and the throttle is the engine's (the f16's
    FCS doubled it); the 787-8 keeps its static map elevator-pos-norm = f(elevator-pos-rad)."""
    f16 = ref.session("f16")
    assert f16.aileron == "fcs/aileron-pos-rad"
    assert {"fcs/lef-pos-rad", "fcs/flaperon-mix-rad", "gear/gear-pos-norm"} <= set(
        f16.info["summed"]
    )
    a = f16.evaluate(
        [{"V": 600.0, "h": 10000.0, "controls": {"throttle": 0.3, "fcs/aileron-pos-rad": 0.01}}]
    )[0]
    assert a["fcs/aileron-pos-rad"] == 0.01 and a["gear/gear-pos-norm"] == 0.0
    assert a["fcs/throttle-pos-norm[0]"] == 0.3
    b787 = ref.session("787-8")
    assert any("aerosurface_scale" in k for k in b787.info["kept_maps"])
    a = b787.evaluate([{"V": 700.0, "h": 30000.0, "controls": {"fcs/elevator-pos-rad": 0.1}}])[0]
    assert a["fcs/elevator-pos-rad"] == 0.1


@pytest.mark.parametrize("aircraft", ["737", "f16"])
def test_aero_moments_are_about_the_cg(aircraft):
    """``moments/*-aero-lbsft`` are about the CG: each axis's functions (about AERORP) plus
    r × F_aero with r = AERORP − CG in body axes (structural x aft, z up, inches → x fwd, z down,
    ft), to 1e-12 of the largest term; ``forces/fwx-aero-lbs`` and ``fwz`` are the DRAG and LIFT
    axes' sums (drag aft, lift up: both positive)."""
    s = ref.session(aircraft)
    axes = s.info["axes"]
    worst = 0.0
    for a in s.evaluate(_random_states(50, seed=3)):
        r = np.array([a[f"metrics/aero-rp-{k}-in"] - a[f"inertia/cg-{k}-in"] for k in "xyz"])
        r = r / 12.0 * np.array([-1.0, 1.0, -1.0])
        F = np.array([a[f"forces/fb{k}-aero-lbs"] for k in "xyz"])
        about_rp = np.array([sum(a[f] for f in axes[n]) for n in ("ROLL", "PITCH", "YAW")])
        M = np.array([a[f"moments/{k}-aero-lbsft"] for k in "lmn"])
        size = max(float(np.max(np.abs(about_rp))), float(np.max(np.abs(np.cross(r, F)))), 1.0)
        worst = max(worst, float(np.max(np.abs(M - about_rp - np.cross(r, F)))) / size)
        lift = sum(a[f] for f in axes["LIFT"])
        drag = sum(a[f] for f in axes["DRAG"])
        # JSBSim reports the wind-axis forces as lift up and drag aft, both positive
        assert a["forces/fwz-aero-lbs"] == pytest.approx(lift, rel=1e-12, abs=1e-9)
        assert a["forces/fwx-aero-lbs"] == pytest.approx(drag, rel=1e-12, abs=1e-9)
    print(f"\n{aircraft}: aero moments about the CG to {worst:.1e}")
    assert worst <= 1e-12


def test_held_property_through_a_kept_map():
    """A held property read through a kept static map: the MD11's aero reads
    fcs/flap-pos-norm, which its FCS's aerosurface_scale makes of fcs/flap-pos-deg (0…50 deg
    → 0…1 here); the harness sets fcs/flap-pos-deg and the map gives the norm."""
    md11 = ref.session("MD11")
    assert "fcs/flap-pos-deg" in md11.info["summed"]
    a, b = md11.evaluate(
        [{"V": 400.0, "h": 5000.0, "held": {"fcs/flap-pos-deg": x}} for x in (0.0, 25.0)]
    )
    assert a["fcs/flap-pos-norm"] == 0.0
    assert 0.0 < b["fcs/flap-pos-norm"] < 1.0
    assert b["forces/fwz-aero-lbs"] > a["forces/fwz-aero-lbs"]


def test_trim_at_a_given_gravity():
    """``gravity=`` sets the planet's GM so that the local g at h is the given value (here
    the standard g_n, for a deck at standard gravity): JSBSim's g then equals it to 1e-15."""
    V = ref.true_airspeed("737", 30000.0, mach=0.78)
    res = ref.trim("737", "steady", V=V, h=30000.0, gravity=ref.STANDARD_GRAVITY_FT)
    assert res["gravity"] == pytest.approx(ref.STANDARD_GRAVITY_FT, rel=1e-15)
    assert res["max_residual"] <= 1e-9
    mine = ref.trim("737", "steady", V=V, h=30000.0)
    assert res["unknowns"]["alpha"] > mine["unknowns"]["alpha"]  # more weight, more lift


def _trim_conditions():
    return [
        ("737", 30000.0, {"mach": 0.78}),
        ("f16", 10000.0, {"kcas": 400.0}),
    ]


@pytest.mark.parametrize(("aircraft", "h", "speed"), _trim_conditions())
def test_trims_converge(aircraft, h, speed):
    """Wings level and the 30° ball-centred turn converge to rounding on JSBSim's evaluation
    (scaled residual ≤ 1e-9 asserted; ~1e-16…1e-14 measured), and the solved state is what it
    claims: γ = 0, θ = α wings level, the ball centred, the turn rates of Ω about the vertical."""
    t0 = time.perf_counter()
    V = ref.true_airspeed(aircraft, h, **speed)
    key = "velocities/mach" if "mach" in speed else "velocities/vc-kts"
    out = {}
    for kind, phi in (("steady", 0.0), ("bank", math.radians(30.0))):
        res = ref.trim(aircraft, kind, V=V, h=h, phi=phi)
        out[kind] = res
        a = res["answer"]
        assert a[key] == pytest.approx(next(iter(speed.values())), rel=1e-12)
        assert res["max_residual"] <= 1e-9 and res["converged"]
        assert abs(ref.rates(a)["h"]) / V <= 1e-12
        z = res["unknowns"]
        if kind == "steady":
            assert z["theta"] == pytest.approx(z["alpha"], abs=1e-12)
        else:
            assert abs(a["forces/fby-total-lbs"] / a["inertia/mass-slugs"]) <= 1e-9
            assert ref.rates(a)["psi"] == pytest.approx(z["turn_rate"], rel=1e-12)
        assert 0.0 < z["throttle"] < 1.0
    wall = time.perf_counter() - t0
    print(
        f"\n{aircraft} at {h:.0f} ft {speed} (V = {V:.4f} ft/s), {wall:.2f} s: "
        + "; ".join(
            f"{k}: residual {r['max_residual']:.1e} in {r['iterations']} iterations, "
            + ", ".join(f"{n} {x:.6g}" for n, x in r["unknowns"].items())
            for k, r in out.items()
        )
    )


def test_jacobian_richardson_against_central():
    """At the 737's trims (FL300 M0.78, level and a 30° turn) the one-sided Richardson columns
    agree with central differences to 1e-7 of each column's size where the model is smooth;
    the β column is one-sided (the drag's |β| table at β = 0), plus and minus differing."""
    V = ref.true_airspeed("737", 30000.0, mach=0.78)
    for kind, phi in (("steady", 0.0), ("bank", math.radians(30.0))):
        res = ref.trim("737", kind, V=V, h=30000.0, phi=phi)
        t0 = time.perf_counter()
        jac = ref.jacobian("737", res["state"])
        wall = time.perf_counter() - t0
        names = jac["states"]
        scale = np.abs(jac["central"]).max(axis=0)
        rel = np.abs(jac["plus"] - jac["central"]).max(axis=0) / scale
        smooth = [n != "beta" for n in names]
        print(
            f"\n737 {kind}: A in {wall:.3f} s; plus vs central per column "
            + ", ".join(f"{n} {x:.1e}" for n, x in zip(names, rel, strict=True))
            + f"; eigenvalues (side +1) {np.sort_complex(np.linalg.eigvals(jac['A']))}"
        )
        assert np.all(rel[smooth] <= 1e-7)
        assert jac["sides_differ"]["beta"] > 1e-3
        assert np.array_equal(jac["A"], jac["plus"])
        d = ref.rates(res["answer"])
        assert np.allclose(jac["rates"]["alpha"], d["alpha"], atol=0)
        # the kinematic rows, exact: θ̇ = q cos φ − r sin φ has ∂/∂q = cos φ, ∂/∂r = −sin φ
        row = names.index("theta")
        assert jac["plus"][row, names.index("q")] == pytest.approx(math.cos(phi), rel=1e-9)
        assert jac["plus"][row, names.index("r")] == pytest.approx(
            -math.sin(phi), rel=1e-9, abs=1e-12
        )


def test_richardson_on_known_functions():
    """The extrapolations on functions with known derivatives: a cubic is exact for the
    one-sided rule (error O(h³) leaves c₃h³ only), a quartic's central rule exact."""
    x0, h = 0.3, 1e-2
    f = lambda x: np.array([2.0 + 3.0 * x - x**2 + 0.5 * x**3, abs(x - x0)])  # noqa: E731
    fp = [f(x0 + h / 2**k) for k in range(3)]
    fm = [f(x0 - h / 2**k) for k in range(3)]
    exact = 3.0 - 2.0 * x0 + 1.5 * x0**2
    plus = ref.richardson(f(x0), fp, h, +1)
    minus = ref.richardson(f(x0), fm, h, -1)
    assert plus[0] == pytest.approx(exact, rel=1e-12) and minus[0] == pytest.approx(
        exact, rel=1e-12
    )
    assert plus[1] == pytest.approx(1.0, rel=1e-12) and minus[1] == pytest.approx(-1.0, rel=1e-12)
    assert ref.central(fp[:2], fm[:2], h)[0] == pytest.approx(exact, rel=1e-12)


def test_worker_failures_are_one_error():
    """An unknown aircraft and a worker that dies (as JSBSim can on some models) end in one
    JSBSimFailed naming the aircraft, not a hang or a broken pipe."""
    with pytest.raises(ref.JSBSimFailed, match="no-such-aircraft"):
        ref.Reference("no-such-aircraft")
    r = ref.Reference("mk82")
    r._proc.kill()
    r._proc.wait()
    with pytest.raises(ref.JSBSimFailed, match="mk82"):
        r.evaluate([{"V": 500.0, "h": 5000.0}])
    r.close()
