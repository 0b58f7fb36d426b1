# symflight deck imported from JSBSim aircraft 'A320' (aircraft/A320/A320.xml) by `symflight import-jsbsim A320 --out aircraft/jsbsim/A320.yaml`
# The FCS is bypassed: elevator, aileron and rudder are the surface positions (rad)
# the aerodynamics read, with the position limits the FCS gives them; every other
# property the aerodynamics read that the FCS or a system writes is a held control
# (set it with -c NAME=VALUE).
# throttle is the engines' throttle position as the engine model reads it (0 idle,
# 1 military, all engines together), not the pilot's command through the FCS: an
# FCS may scale it (the f16's doubles it, so JSBSim's own f16 trims at half this
# throttle). Steady thrust only: the spool-up is a rate limit in JSBSim, no lag here.
# Left out: the landing gear, the FCS and the systems. JSBSim's tables clamp at their
# ends (clamp: true) and take the cell below on a breakpoint; the slopes here there
# are the cell above's (abs(v) too: +1 at v = 0).
# This aircraft:
#   imported 22 terms (CD 6, CY 1, CL 2, Cl 5, Cm 5, Cn 3)
#   held controls: flap_pos, speedbrake_pos_norm, gear_pos_norm
#   note: mass: empty weight + 0 point masses + 2 tanks at their default contents = 141000.0 lb, CG (656.6808510638298, 0.0, -35.744680851063826) in
#   note: propulsion: 2 × 'CFM56_5' (turbine, direct thruster): milthrust 25000.0 lbf, steady thrust, no power state (JSBSim's spool-up is a rate limit, not a lag)
#   warning: JSBSim aircraft 'A320-200': rudder (fcs/rudder-pos-rad) is fed a state through the FCS: fcs/rudder-pos-rad ← 'Rudder Control' ← 'Rudder Sum' ← 'Yaw Damper Rate' ← velocities/r-rad_sec; JSBSim's own modes include this feedback, the imported deck's (FCS bypassed) do not
#   left out: the landing gear (ground reactions): in flight only
#   left out: the FCS (bypassed: the surfaces are the deck's controls)
name: A320 (JSBSim)
model: six_dof
mass:  # <mass_balance>: empty weight + point masses + tanks
  m: 4382.413913772557 slug
  Ixx: 997365.1011674792 slug ft^2
  Iyy: 2817384.4187256903 slug ft^2
  Izz: 3676444.522941065 slug ft^2
  Ixz: 2659.6054862116553 slug ft^2
geometry: {S: 1317.0 ft^2, b: 111.3 ft, c: 14.1 ft}  # <metrics>: wingarea, wingspan, chord
atmosphere: {model: jsbsim, altitude: geometric}  # JSBSim's standard atmosphere, geometric altitude
aero:
  axes: wind
  rates: {length: c, factor: 2, speed: airspeed}  # aero/bi2vel = b/(2V), aero/ci2vel = c̄/(2V)
  reference: {x: -15.319148936170222 in, y: 0.0 in, z: -55.744680851063826 in}  # <location name="AERORP"> relative to the CG, body axes
  CD:  # <axis name="DRAG">
    terms:
      CDo: {value: 0.016}  # aero/coefficient/CDo
      CDalpha:  # aero/coefficient/CDalpha
        table:
          breakpoints: {alpha: [-0.0873, -0.0698, -0.0524, -0.0349, -0.0175, 0.0, 0.0175, 0.0349, 0.0524, 0.0698, 0.0873, 0.1047, 0.1222, 0.1396, 0.1571, 0.1745, 0.192, 0.2094, 0.2269, 0.2443, 0.2618, 0.2793, 0.2967, 0.3142, 0.3316, 0.3491], flap_pos: [0.0, 1.0, 25.0, 40.0]}
          units: {alpha: rad, flap_pos: deg}
          data:
            - [0.0041, 0.0, 0.0005, 0.0014]
            - [0.0013, 0.0004, 0.0025, 0.0041]
            - [0.0001, 0.0023, 0.0059, 0.0084]
            - [0.0003, 0.0057, 0.0108, 0.0141]
            - [0.002, 0.0105, 0.0172, 0.0212]
            - [0.0052, 0.0168, 0.0251, 0.0399]
            - [0.0099, 0.0248, 0.0346, 0.0502]
            - [0.0162, 0.0342, 0.0457, 0.0621]
            - [0.024, 0.0452, 0.0583, 0.0755]
            - [0.0334, 0.0577, 0.0724, 0.0904]
            - [0.0442, 0.0718, 0.0881, 0.1068]
            - [0.0566, 0.0874, 0.1053, 0.1248]
            - [0.0706, 0.1045, 0.124, 0.1443]
            - [0.086, 0.1232, 0.1442, 0.1654]
            - [0.0962, 0.1353, 0.1573, 0.179]
            - [0.1069, 0.1479, 0.1708, 0.193]
            - [0.118, 0.161, 0.1849, 0.2075]
            - [0.1298, 0.1746, 0.1995, 0.2226]
            - [0.1424, 0.1892, 0.2151, 0.2386]
            - [0.1565, 0.2054, 0.2323, 0.2564]
            - [0.1727, 0.224, 0.2521, 0.2767]
            - [0.1782, 0.2302, 0.2587, 0.2835]
            - [0.1716, 0.2227, 0.2507, 0.2753]
            - [0.1618, 0.2115, 0.2388, 0.2631]
            - [0.1475, 0.1951, 0.2214, 0.2451]
            - [0.1097, 0.1512, 0.1744, 0.1966]
          clamp: true
      CDde: {value: 0.05, times: {abs(elevator): 1}}  # aero/coefficient/CDde
      CDbeta: {value: 0.2, times: {abs(beta): 1}}  # aero/coefficient/CDbeta
      CDgear: {value: 0.04, times: {gear_pos_norm: 1}}  # aero/coefficient/CDgear
      CDspeedbrake: {value: 0.04, times: {speedbrake_pos_norm: 1}}  # aero/coefficient/CDspeedbrake
  CY:  # <axis name="SIDE">
    terms:
      CYb:  # aero/coefficient/CYb
        table:
          breakpoints: {beta: [-0.35, 0.0, 0.35]}
          units: {beta: rad}
          data: [0.5, 0.0, -0.5]
          clamp: true
  CL:  # <axis name="LIFT">
    terms:
      CLalpha:  # aero/coefficient/CLalpha
        table:
          breakpoints: {alpha: [-0.09, 0.0, 0.09, 0.1, 0.12, 0.14, 0.16, 0.17, 0.19, 0.21, 0.24, 0.26, 0.28, 0.3, 0.32, 0.34, 0.36], flap_pos: [0.0, 1.0, 9.0, 10.0, 40.0]}
          units: {alpha: rad, flap_pos: deg}
          data:
            - [-0.22, -0.22, -0.12, -0.12, 0.32]
            - [0.25, 0.25, 0.35, 0.35, 0.75]
            - [0.73, 0.73, 0.83, 0.83, 1.23]
            - [0.83, 0.83, 0.93, 0.93, 1.33]
            - [0.92, 0.92, 1.02, 1.02, 1.42]
            - [1.02, 1.02, 1.12, 1.12, 1.52]
            - [1.08, 1.08, 1.18, 1.18, 1.58]
            - [1.13, 1.13, 1.23, 1.23, 1.63]
            - [1.19, 1.19, 1.29, 1.29, 1.69]
            - [1.25, 1.25, 1.35, 1.35, 1.77]
            - [1.35, 1.37, 1.47, 1.48, 1.93]
            - [1.44, 1.47, 1.57, 1.62, 2.12]
            - [1.47, 1.51, 1.61, 1.78, 2.4]
            - [1.5, 1.56, 1.66, 1.9, 2.3]
            - [1.47, 1.61, 1.6, 1.7, 2.03]
            - [1.35, 1.5, 1.41, 1.5, 1.53]
            - [1.15, 1.2, 1.2, 1.2, 1.2]
          clamp: true
      CLDe: {value: 0.193, times: {elevator: 1}}  # aero/coefficient/CLDe
  Cl:  # <axis name="ROLL">
    terms:
      Clb:  # aero/coefficient/Clb
        table:
          breakpoints: {beta: [-0.35, 0.0, 0.35]}
          units: {beta: rad}
          data: [0.01, 0.0, -0.01]
          clamp: true
      Clp: {value: -0.5, times: {p_hat: 1}}  # aero/coefficient/Clp
      Clr: {value: 0.005, times: {r_hat: 1}}  # aero/coefficient/Clr
      Clda: {value: 0.2, times: {aileron: 1}}  # aero/coefficient/Clda
      Cldr: {value: 0.005, times: {rudder: 1}}  # aero/coefficient/Cldr
  Cm:  # <axis name="PITCH">
    terms:
      Cmo:  # aero/coefficient/Cmo
        table:
          breakpoints: {flap_pos: [0.0, 40.0]}
          units: {flap_pos: deg}
          data: [0.04, -0.1]
          clamp: true
      Cmalpha: {value: -4.0, times: {alpha: 1}}  # aero/coefficient/Cmalpha
      CmDe: {value: -1.5, times: {elevator: 1}}  # aero/coefficient/CmDe
      Cmq: {value: -10.0, times: {q_hat: 1}}  # aero/coefficient/Cmq
      Cmadot: {value: -12.0, times: {alphadot_hat: 1}}  # aero/coefficient/Cmadot
  Cn:  # <axis name="YAW">
    terms:
      Cnr: {value: -0.04, times: {r_hat: 1}}  # aero/coefficient/Cnr
      Cnb: {value: 0.2, times: {beta: 1}}  # aero/coefficient/Cnb
      Cndr: {value: -0.5, times: {rudder: 1}}  # aero/coefficient/Cndr
propulsion:  # <propulsion>: the engines at steady state
  steady_turbine:
    milthrust: 25000.0 lbf
    count: 2
    idle:
      breakpoints: {Mach: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0], H: [-10000.0, 0.0, 10000.0, 20000.0, 30000.0, 40000.0, 50000.0, 60000.0]}
      units: {H: ft}
      data:
        - [0.042, 0.0436, 0.0528, 0.0694, 0.0899, 0.1183, 0.1467, 0.0]
        - [0.05, 0.0501, 0.0335, 0.0544, 0.0797, 0.1049, 0.1342, 0.0]
        - [0.004, 0.0047, 0.002, 0.0272, 0.0595, 0.0891, 0.1203, 0.0]
        - [0.0, 0.0, 0.0, 0.0, 0.0276, 0.0718, 0.1073, 0.0]
        - [0.0, 0.0, 0.0, 0.0, 0.0174, 0.0468, 0.09, 0.0]
        - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0422, 0.07, 0.0]
      clamp: true
    military:
      breakpoints: {Mach: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2], H: [-10000.0, 0.0, 10000.0, 20000.0, 30000.0, 40000.0, 50000.0, 60000.0]}
      units: {H: ft}
      data:
        - [1.26, 1.0, 0.74, 0.534, 0.372, 0.241, 0.149, 0.0]
        - [1.171, 0.934, 0.697, 0.506, 0.355, 0.231, 0.143, 0.0]
        - [1.15, 0.921, 0.692, 0.506, 0.357, 0.233, 0.145, 0.0]
        - [1.181, 0.951, 0.721, 0.532, 0.378, 0.248, 0.154, 0.0]
        - [1.258, 1.02, 0.782, 0.582, 0.417, 0.275, 0.17, 0.0]
        - [1.369, 1.12, 0.871, 0.651, 0.475, 0.315, 0.195, 0.0]
        - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
      clamp: true
  alpha_F: 0.0 rad
  beta_F: 0.0 rad
  x_F: -1.109929078014185 ft
  y_F: 0.0 ft
  z_F: 0.7712765957446811 ft
controls:  # the surfaces the aerodynamics read; the FCS bypassed
  throttle: {min: 0, max: 1}
  flap_pos: {min: 0.0 deg, max: 40.0 deg, value: 0.0 deg}
  speedbrake_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  gear_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  elevator: {min: -0.44999999999999996 rad, max: 0.63 rad}
  aileron: {min: -0.4 rad, max: 0.3 rad}
  rudder: {min: -0.43625 rad, max: 0.43625 rad}
