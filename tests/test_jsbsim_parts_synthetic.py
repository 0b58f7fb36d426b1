"""io/jsbsim's mass, engines and controls on small hand-written XML (no jsbsim needed).

Each expected value is worked out here from JSBSim's source (FGMassBalance, FGTank,
FGForce, FGTurbine, FGGain), independently of the modules under test.
"""

from __future__ import annotations

import math
from xml.etree.ElementTree import fromstring

import pytest

from symflight.errors import DeckError
from symflight.io.jsbsim.engines import engine_block
from symflight.io.jsbsim.fcs import control_map
from symflight.io.jsbsim.mass import mass_properties

LB_PER_SLUG = 32.174049


def _root(body: str):
    return fromstring(f"<fdm_config name='toy'>{body}</fdm_config>")


def test_mass_with_a_tube_point_mass_a_tank_and_positive_products():
    """Empty 1000 lb at (100, 0, 0) in, a tube pointmass, a half-full tank with a drain."""
    root = _root(
        """<mass_balance negated_crossproduct_inertia="false">
             <ixx unit="KG*M2">1355.94</ixx><iyy>2000</iyy><izz>2500</izz><ixz>30</ixz>
             <emptywt unit="KG">453.59237</emptywt>
             <location name="CG" unit="FT"><x>100</x><y>0</y><z>0</z></location>
             <pointmass name="pm"><weight unit="LBS">200</weight>
               <location unit="IN"><x>124</x><y>0</y><z>-12</z></location>
               <form shape="tube"><radius unit="FT">1</radius><length unit="FT">6</length></form>
             </pointmass>
           </mass_balance>
           <propulsion><tank type="FUEL">
             <location unit="IN"><x>1224</x><y>0</y><z>0</z></location>
             <drain_location unit="IN"><x>1200</x><y>0</y><z>0</z></drain_location>
             <radius unit="IN">12</radius><capacity unit="LBS">400</capacity>
             <contents unit="LBS">200</contents></tank></propulsion>"""
    )
    r = mass_properties(root)
    w_e, w_p, w_t = 1000.0, 200.0, 200.0
    x_e, x_p, x_t = 1200.0, 124.0, 1212.0  # the tank's contents halfway to its drain
    cg_x = (w_e * x_e + w_p * x_p + w_t * x_t) / (w_e + w_p + w_t)
    cg_z = (w_p * -12.0) / (w_e + w_p + w_t)
    assert r.cg == pytest.approx((cg_x, 0.0, cg_z), rel=1e-14)
    assert float(r.deck["m"].split()[0]) == pytest.approx(1400.0 / LB_PER_SLUG, rel=1e-15)

    def arm(x, z):  # body axes, ft, from the CG
        return (cg_x - x) / 12, (cg_z - z) / 12

    m_e, m_p, m_t = w_e / LB_PER_SLUG, w_p / LB_PER_SLUG, w_t / LB_PER_SLUG
    (ex, ez), (px, pz), (tx, tz) = arm(x_e, 0.0), arm(x_p, -12.0), arm(x_t, 0.0)
    tube_xx, tube_yy = m_p * 1.0, m_p * (6 + 36) / 12
    snowball = m_t * 0.4 * 12 * 12 / 144
    # 1355.94 kg m^2 = 1000 slug ft^2; each weight a point about the CG, plus its own inertia
    ixx = 1000.0 + m_e * ez**2 + m_p * pz**2 + tube_xx + m_t * tz**2 + snowball
    iyy = (
        2000
        + m_e * (ex**2 + ez**2)
        + m_p * (px**2 + pz**2)
        + tube_yy
        + m_t * (tx**2 + tz**2)
        + snowball
    )
    j13 = (
        -30.0 - m_e * ex * ez - m_p * px * pz - m_t * tx * tz
    )  # "false": the products as given, J(1,3) = -ixz
    assert r.inertia[0][0] == pytest.approx(ixx, rel=1e-13)
    assert r.inertia[1][1] == pytest.approx(iyy, rel=1e-13)
    assert r.inertia[0][2] == pytest.approx(j13, rel=1e-13)
    assert float(r.deck["Ixz"].split()[0]) == pytest.approx(-j13, rel=1e-13)


def test_a_large_ixy_is_refused_in_one_line():
    root = _root(
        "<mass_balance><ixx>1000</ixx><iyy>1000</iyy><izz>1000</izz><ixy>5</ixy>"
        "<emptywt>100</emptywt></mass_balance>"
    )
    with pytest.raises(DeckError) as err:
        mass_properties(root)
    assert str(err.value) == (
        "JSBSim aircraft 'toy' mass_balance: the total Ixy is 5.0 slug ft^2 (0.005 of the "
        "largest moment); symflight's six_dof has the xz product only"
    )


_TURBINE = """<turbine_engine name="t"><milthrust unit="LBS">10000</milthrust>
  <bleed>0.02</bleed><augmented>1</augmented><augmethod>1</augmethod>
  <function name="IdleThrust"><table>
    <independentVar lookup="column">atmosphere/density-altitude</independentVar>
    <independentVar lookup="row">velocities/mach</independentVar>
    <tableData>  0  10000
         0.0  0.1  0.2
         1.0  0.0  0.1 </tableData></table></function>
  <function name="MilThrust"><table>
    <independentVar lookup="row">velocities/mach</independentVar>
    <tableData> 0.0 1.0
                1.0 0.8 </tableData></table></function>
</turbine_engine>"""


def _engines(*thrusters: str):
    engines = "".join(
        f"<engine file='{f}'><thruster file='direct'>{t}</thruster></engine>" for f, t in thrusters
    )
    root = _root(f"<propulsion>{engines}</propulsion>")
    files = {"t": _TURBINE, "t2": _TURBINE, "direct": "<direct name='d'/>", "prop": "<propeller/>"}
    return engine_block(root, lambda name: fromstring(files[name]), (100.0, 0.0, 10.0))


def _at(x, y, z, roll=0.0, pitch=0.0, yaw=0.0):
    return (
        f"<location unit='IN'><x>{x}</x><y>{y}</y><z>{z}</z></location>"
        f"<orient unit='DEG'><roll>{roll}</roll><pitch>{pitch}</pitch><yaw>{yaw}</yaw></orient>"
    )


def test_a_pitched_and_yawed_pair_of_turbines():
    """FGForce's direction (cos p cos y, cos p sin y, −sin p) as α_F, β_F; the bleed
    written as the engine has it."""
    r = _engines(("t", _at(124, -24, 22, 5, 4, 3)), ("t", _at(124, 24, 22, 5, 4, 3)))
    d = r.deck
    p, y = math.radians(4), math.radians(3)
    a, b = float(d["alpha_F"].split()[0]), float(d["beta_F"].split()[0])
    ours = (math.cos(a) * math.cos(b), math.sin(b), -math.sin(a) * math.cos(b))
    jsbsim = (math.cos(p) * math.cos(y), math.cos(p) * math.sin(y), -math.sin(p))
    assert ours == pytest.approx(jsbsim, abs=1e-15)
    assert d["x_F"] == "-2.0 ft" and d["y_F"] == "0.0 ft" and d["z_F"] == "-1.0 ft"
    t = d["steady_turbine"]
    assert t["milthrust"] == "10000.0 lbf" and t["bleed"] == 0.02 and t["count"] == 2
    assert t["idle"] == {
        "breakpoints": {"Mach": [0.0, 1.0], "H": [0.0, 10000.0]},
        "data": [[0.1, 0.2], [0.0, 0.1]],
        "units": {"H": "ft"},
        "clamp": True,
    }
    assert t["military"] == {"breakpoints": {"Mach": [0.0, 1.0]}, "data": [1.0, 0.8], "clamp": True}
    assert r.throttle_max == 0.99  # augmethod 1 lights the afterburner above 0.99


def test_different_engines_and_propellers_are_refused():
    r = _engines(("t", _at(0, -1, 0)), ("t", _at(0, 1, 0, pitch=2)))
    assert r.deck is None and len(r.refusals) == 1
    assert r.refusals[0].startswith(
        "JSBSim aircraft 'toy': propulsion/engine[2]: engines differ ('t' at orient"
    )
    root = _root("<propulsion><engine file='t'><thruster file='prop'/></engine></propulsion>")
    files = {"t": _TURBINE, "prop": "<propeller name='p'/>"}
    r = engine_block(root, lambda n: fromstring(files[n]), (0.0, 0.0, 0.0))
    assert r.refusals == [
        "JSBSim aircraft 'toy': propulsion/engine[1]/thruster: a propeller ('prop') is not "
        "imported (direct thrusters only)"
    ]


def _fcs(components: str, aero: set[str], **kw):
    root = _root(
        f"<flight_control name='f'><channel name='c'>{components}</channel></flight_control>"
    )
    return control_map(root, lambda name: None, aero, **kw)


def _scale(name, inp, out, rng, domain=None, extra=""):
    dom = f"<domain><min>{domain[0]}</min><max>{domain[1]}</max></domain>" if domain else ""
    return (
        f"<aerosurface_scale name='{name}'><input>{inp}</input>{dom}"
        f"<range><min>{rng[0]}</min><max>{rng[1]}</max></range>{extra}"
        f"<output>{out}</output></aerosurface_scale>"
    )


def test_static_norm_maps_and_held_controls():
    comps = (
        _scale("E", "fcs/pitch-cmd", "fcs/elevator-pos-rad", (-0.4, 0.2))
        + _scale("En", "fcs/elevator-pos-rad", "fcs/elevator-pos-norm", (-1, 1), (-0.4, 0.4))
        + "<pure_gain name='R'><input>-fcs/yaw-cmd</input><gain>0.3</gain>"
        "<clipto><min>-0.3</min><max>0.3</max></clipto><output>fcs/rudder-pos-rad</output></pure_gain>"
        + "<kinematic name='F'><input>fcs/flap-cmd</input><traverse>"
        "<setting><position>0</position><time>0</time></setting>"
        "<setting><position>40</position><time>5</time></setting></traverse>"
        "<output>fcs/flap-pos-deg</output></kinematic>"
    )
    aero = {"fcs/elevator-pos-norm", "fcs/mag-rudder-pos-rad", "fcs/flap-pos-deg", "aero/alpha-rad"}
    r = _fcs(comps, aero, engines=True, throttle_max=0.99)
    assert r.substitutions == {
        "fcs/elevator-pos-norm": ("elevator", 1 / 0.4),
        "fcs/mag-rudder-pos-rad": ("abs(rudder)", 1.0),
        "fcs/flap-pos-deg": ("flap_pos", 180 / math.pi),
    }
    assert r.controls == {
        "throttle": {"min": 0.0, "max": 0.99},
        "flap_pos": {"min": "0.0 deg", "max": "40.0 deg", "value": "0.0 deg"},
        "elevator": {"min": "-0.4 rad", "max": "0.2 rad"},
        "rudder": {"min": "-0.3 rad", "max": "0.3 rad"},
    }
    assert r.warnings == [] and r.refusals == []


def test_a_norm_not_linear_through_zero_is_refused():
    comps = _scale("E", "fcs/pitch-cmd", "fcs/elevator-pos-rad", (-0.4, 0.2)) + _scale(
        "En", "fcs/elevator-pos-rad", "fcs/elevator-pos-norm", (-1, 1), (-0.4, 0.2)
    )
    r = _fcs(comps, {"fcs/elevator-pos-norm"})
    assert r.refusals == [
        "JSBSim aircraft 'toy': the aero reads fcs/elevator-pos-norm, written from "
        "fcs/elevator-pos-rad by <aerosurface_scale> 'En', which is not linear through 0: "
        "it scales by 5.0 above 0 and 2.5 below"
    ]


def test_a_state_fed_into_a_surface_is_warned_of_with_its_chain():
    comps = (
        "<pure_gain name='Damper'><input>velocities/r-aero-rad_sec</input><gain>2</gain></pure_gain>"
        "<summer name='Sum'><input>fcs/rudder-cmd</input><input>fcs/damper</input></summer>"
        + _scale("Rudder", "fcs/sum", "fcs/rudder-pos-rad", (-0.5, 0.5))
    )
    r = _fcs(comps, {"fcs/rudder-pos-rad"})
    assert r.warnings == [
        "JSBSim aircraft 'toy': rudder (fcs/rudder-pos-rad) is fed a state through the FCS: "
        "fcs/rudder-pos-rad ← 'Rudder' ← 'Sum' ← 'Damper' ← velocities/r-aero-rad_sec; "
        "JSBSim's own modes include this feedback, the imported deck's (FCS bypassed) do not"
    ]
    assert r.controls == {"rudder": {"min": "-0.5 rad", "max": "0.5 rad"}}
