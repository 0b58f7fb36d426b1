# symflight deck imported from JSBSim aircraft 'B747' (aircraft/B747/B747.xml) by `symflight import-jsbsim B747 --out aircraft/jsbsim/B747.yaml`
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
#   imported 26 terms (CD 8, CY 1, CL 4, Cl 5, Cm 4, Cn 4)
#   held controls: flap_pos, speedbrake_pos_norm, gear_pos_norm
#   note: mass: empty weight + 0 point masses + 5 tanks at their default contents = 551098.0 lb, CG (1327.0, 0.0, -26.255934044398636) in
#   note: propulsion: 4 × 'GE-CF6-80C2-B1F' (turbine, direct thruster): milthrust 58000.0 lbf, steady thrust, no power state (JSBSim's spool-up is a rate limit, not a lag)
#   note: propulsion: water injection is not imported (off, as JSBSim starts)
#   warning: JSBSim aircraft 'B747-400': rudder (fcs/rudder-pos-rad) is fed a state through the FCS: fcs/rudder-pos-rad ← 'Rudder Control' ← 'Rudder Sum' ← 'Yaw Damper Final' ← 'Yaw Damper Sum' ← 'Yaw Damper Beta' ← aero/beta-rad; JSBSim's own modes include this feedback, the imported deck's (FCS bypassed) do not
#   left out: the landing gear (ground reactions): in flight only
#   left out: the FCS (bypassed: the surfaces are the deck's controls)
name: B747 (JSBSim)
model: six_dof
mass:  # <mass_balance>: empty weight + point masses + tanks
  m: 17128.649241505165 slug
  Ixx: 18211622.93945931 slug ft^2
  Iyy: 33111622.93945931 slug ft^2
  Izz: 49700000.0 slug ft^2
  Ixz: 970000.0 slug ft^2
geometry: {S: 5648.0 ft^2, b: 211.5 ft, c: 27.31 ft}  # <metrics>: wingarea, wingspan, chord
atmosphere: {model: jsbsim, altitude: geometric}  # JSBSim's standard atmosphere, geometric altitude
aero:
  axes: wind
  rates: {length: c, factor: 2, speed: airspeed}  # aero/bi2vel = b/(2V), aero/ci2vel = c̄/(2V)
  reference: {x: -50.0 in, y: 0.0 in, z: -2.2559340443986358 in}  # <location name="AERORP"> relative to the CG, body axes
  CD:  # <axis name="DRAG">
    terms:
      CD0:  # aero/coefficient/CD0
        table:
          breakpoints: {alpha: [-1.57, -0.26, 0.0, 0.26, 1.57]}
          units: {alpha: rad}
          data: [1.5, 0.034, 0.017, 0.034, 1.5]
          clamp: true
      CDi: {value: 0.042, times: {CL_squared: 1}}  # aero/coefficient/CDi
      CDmach:  # aero/coefficient/CDmach
        table:
          breakpoints: {Mach: [0.0, 0.79, 1.1, 1.8]}
          data: [0.0, 0.0, 0.023, 0.015]
          clamp: true
      CDflap: {value: 0.1050231638474799, times: {flap_pos: 1}}  # aero/coefficient/CDflap
      CDgear: {value: 0.011, times: {gear_pos_norm: 1}}  # aero/coefficient/CDgear
      CDsb: {value: 0.017, times: {speedbrake_pos_norm: 1}}  # aero/coefficient/CDsb
      CDbeta:  # aero/coefficient/CDbeta
        table:
          breakpoints: {beta: [-1.57, -0.26, 0.0, 0.26, 1.57]}
          units: {beta: rad}
          data: [1.23, 0.05, 0.0, 0.05, 1.23]
          clamp: true
      CDde: {value: 0.055, times: {abs(elevator): 1}}  # aero/coefficient/CDde
  CY: {terms: {CYb: {value: -1.0, times: {beta: 1}}}}  # <axis name="SIDE">
  CL:  # <axis name="LIFT">
    terms:
      CLalpha:  # aero/coefficient/CLalpha
        table:
          breakpoints: {alpha: [-0.2, 0.0, 0.23, 0.6]}
          units: {alpha: rad}
          data: [-0.68, 0.2, 1.2, 0.6]
          clamp: true
      dCLflap: {value: 2.8647889756541165, times: {flap_pos: 1}}  # aero/coefficient/dCLflap
      dCLsb: {value: -0.08, times: {speedbrake_pos_norm: 1}}  # aero/coefficient/dCLsb
      CLde: {value: 0.2, times: {elevator: 1}}  # aero/coefficient/CLde
  Cl:  # <axis name="ROLL">
    terms:
      Clb: {value: -0.1, times: {beta: 1}}  # aero/coefficient/Clb
      Clp: {value: -0.4, times: {p_hat: 1}}  # aero/coefficient/Clp
      Clr: {value: 0.15, times: {r_hat: 1}}  # aero/coefficient/Clr
      Clda:  # aero/coefficient/Clda
        table: {breakpoints: {Mach: [0.0, 2.0]}, data: [0.1, 0.033], clamp: true}
        times: {aileron: 1}
      Cldr: {value: 0.01, times: {rudder: 1}}  # aero/coefficient/Cldr
  Cm:  # <axis name="PITCH">
    terms:
      Cmalpha: {value: -0.7, times: {alpha: 1}}  # aero/coefficient/Cmalpha
      Cmde:  # aero/coefficient/Cmde
        table: {breakpoints: {Mach: [0.0, 2.0]}, data: [-1.3, -0.325], clamp: true}
        times: {elevator: 1}
      Cmq: {value: -21.0, times: {q_hat: 1}}  # aero/coefficient/Cmq
      Cmadot: {value: -4.0, times: {alphadot_hat: 1}}  # aero/coefficient/Cmadot
  Cn:  # <axis name="YAW">
    terms:
      Cnb: {value: 0.12, times: {beta: 1}}  # aero/coefficient/Cnb
      Cnr: {value: -0.15, times: {r_hat: 1}}  # aero/coefficient/Cnr
      Cndr: {value: -0.1, times: {rudder: 1}}  # aero/coefficient/Cndr
      Cnda: {value: 0.0, times: {aileron: 1}}  # aero/coefficient/Cnda
propulsion:  # <propulsion>: the engines at steady state
  steady_turbine:
    milthrust: 58000.0 lbf
    count: 4
    idle:
      breakpoints: {Mach: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0], H: [-10000.0, 0.0, 10000.0, 20000.0, 30000.0, 40000.0, 50000.0, 60000.0]}
      units: {H: ft}
      data:
        - [0.043, 0.0488, 0.0528, 0.0694, 0.0899, 0.1183, 0.1467, 0.0]
        - [0.05, 0.0501, 0.0335, 0.0544, 0.0797, 0.1049, 0.1342, 0.0]
        - [0.004, 0.0047, 0.002, 0.0272, 0.0595, 0.0891, 0.1203, 0.0]
        - [0.0, 0.0, 0.0, 0.0, 0.0276, 0.0718, 0.1073, 0.0]
        - [0.0, 0.0, 0.0, 0.0, 0.0474, 0.0868, 0.09, 0.0]
        - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0552, 0.08, 0.0]
      clamp: true
    military:
      breakpoints: {Mach: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4], H: [-10000.0, 0.0, 10000.0, 20000.0, 30000.0, 40000.0, 50000.0, 60000.0]}
      units: {H: ft}
      data:
        - [1.26, 1.0, 0.74, 0.534, 0.372, 0.241, 0.149, 0.0]
        - [1.171, 0.934, 0.697, 0.506, 0.355, 0.231, 0.143, 0.0]
        - [1.15, 0.921, 0.692, 0.506, 0.357, 0.233, 0.145, 0.0]
        - [1.181, 0.951, 0.721, 0.532, 0.378, 0.248, 0.154, 0.0]
        - [1.258, 1.02, 0.782, 0.582, 0.417, 0.275, 0.17, 0.0]
        - [1.369, 1.12, 0.871, 0.651, 0.475, 0.315, 0.195, 0.0]
        - [1.485, 1.23, 0.975, 0.744, 0.545, 0.364, 0.225, 0.0]
        - [1.5941, 1.34, 1.086, 0.845, 0.628, 0.424, 0.263, 0.0]
      clamp: true
  alpha_F: 0.0 rad
  beta_F: 0.0 rad
  x_F: 12.583333333333334 ft
  y_F: 0.0 ft
  z_F: 6.895338829633447 ft
controls:  # the surfaces the aerodynamics read; the FCS bypassed
  throttle: {min: 0, max: 1}
  flap_pos: {min: 0.0 deg, max: 30.0 deg, value: 0.0 deg}
  speedbrake_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  gear_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  elevator: {min: -0.35 rad, max: 0.175 rad}
  aileron: {min: -0.35 rad, max: 0.35 rad}
  rudder: {min: -0.35 rad, max: 0.35 rad}
