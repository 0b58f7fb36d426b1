# symflight deck imported from JSBSim aircraft 'F4N' (aircraft/F4N/F4N.xml) by `symflight import-jsbsim F4N --out aircraft/jsbsim/F4N.yaml`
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
#   imported 27 terms (CL 5, CD 8, CY 1, Cl 5, Cm 4, Cn 4)
#   held controls: flap_pos_norm, speedbrake_pos_norm, gear_pos_norm, blc_active
#   note: mass: empty weight + 0 point masses + 1 tank at their default contents = 41000.0 lb, CG (0.0, 0.0, -5.992682926829268) in
#   note: propulsion: 2 × 'J79-GE-11A' (turbine, direct thruster): milthrust 10000.0 lbf, steady thrust, no power state (JSBSim's spool-up is a rate limit, not a lag)
#   note: propulsion: the afterburner (augmethod 1) is not imported: the throttle stops at 0.99 (military power)
#   warning: JSBSim aircraft 'F4N': systems/BLC/active (held control blc_active) is fed the engines through the FCS: systems/BLC/active ← 'systems/BLC/switch' (a switch on propulsion/engine[0]/n2) ← propulsion/engine[0]/n2; the deck holds it at its value
#   warning: JSBSim aircraft 'F4N': rudder (fcs/rudder-pos-rad) is fed a state through the FCS: fcs/rudder-pos-rad ← 'Rudder Control' ← 'Rudder Sum' ← 'Yaw Damper Final' ← 'Yaw Damper Sum' ← 'Yaw Damper Beta' ← aero/beta-rad; JSBSim's own modes include this feedback, the imported deck's (FCS bypassed) do not
#   left out: the landing gear (ground reactions): in flight only
#   left out: external forces
#   left out: the systems
name: F4N (JSBSim)
model: six_dof
mass:  # <mass_balance>: empty weight + point masses + tanks
  m: 1274.3189394657788 slug
  Ixx: 36382.499167515336 slug ft^2
  Iyy: 132761.49916751534 slug ft^2
  Izz: 124386.0 slug ft^2
  Ixz: 0.0 slug ft^2
geometry: {S: 530.0 ft^2, b: 38.4 ft, c: 13.8 ft}  # <metrics>: wingarea, wingspan, chord
atmosphere: {model: jsbsim, altitude: geometric}  # JSBSim's standard atmosphere, geometric altitude
aero:
  axes: wind
  rates: {length: c, factor: 2, speed: airspeed}  # aero/bi2vel = b/(2V), aero/ci2vel = c̄/(2V)
  reference: {x: 0.0 in, y: 0.0 in, z: 4.007317073170732 in}  # <location name="AERORP"> relative to the CG, body axes
  CL:  # <axis name="LIFT">
    terms:
      CLalpha:  # aero/coefficient/CLalpha
        table:
          breakpoints: {alpha: [-0.2, 0.0, 0.26, 0.4, 0.6, 1.3]}
          units: {alpha: rad}
          data: [-0.64, 0.08, 1.0, 0.95, 0.4, 0.05]
          clamp: true
      dCLflap: {value: 0.4, times: {flap_pos_norm: 1}}  # aero/coefficient/dCLflap
      dCLsb: {value: -0.05, times: {speedbrake_pos_norm: 1}}  # aero/coefficient/dCLsb
      CLde: {value: 0.25, times: {elevator: 1}}  # aero/coefficient/CLde
      dCLBLC: {value: 0.15, times: {blc_active: 1, flap_pos_norm: 1}}  # aero/coefficient/dCLBLC
  CD:  # <axis name="DRAG">
    terms:
      CD0:  # aero/coefficient/CD0
        table:
          breakpoints: {alpha: [-1.57, -0.26, 0.0, 0.26, 1.57]}
          units: {alpha: rad}
          data: [1.5, 0.031, 0.021, 0.031, 1.5]
          clamp: true
      CDi: {value: 0.14, times: {CL_squared: 1}}  # aero/coefficient/CDi
      CDmach:  # aero/coefficient/CDmach
        table:
          breakpoints: {Mach: [0.0, 0.81, 1.1, 1.4, 2.0]}
          data: [0.0, 0.0, 0.018, 0.009, 0.004]
          clamp: true
      CDflap: {value: 0.14, times: {flap_pos_norm: 1}}  # aero/coefficient/CDflap
      CDgear: {value: 0.028, times: {gear_pos_norm: 1}}  # aero/coefficient/CDgear
      CDsb: {value: 0.03, times: {speedbrake_pos_norm: 1}}  # aero/coefficient/CDsb
      CDbeta:  # aero/coefficient/CDbeta
        table:
          breakpoints: {beta: [-1.57, -0.26, 0.0, 0.26, 1.57]}
          units: {beta: rad}
          data: [1.23, 0.05, 0.0, 0.05, 1.23]
          clamp: true
      CDde: {value: 0.048, times: {abs(elevator): 1}}  # aero/coefficient/CDde
  CY: {terms: {CYb: {value: -1.0, times: {beta: 1}}}}  # <axis name="SIDE">
  Cl:  # <axis name="ROLL">
    terms:
      Clb: {value: -0.05, times: {beta: 1}}  # aero/coefficient/Clb
      Clp: {value: -0.4, times: {p_hat: 1}}  # aero/coefficient/Clp
      Clr: {value: 0.13, times: {r_hat: 1}}  # aero/coefficient/Clr
      Clda:  # aero/coefficient/Clda
        table: {breakpoints: {Mach: [0.0, 2.0]}, data: [0.12, 0.04], clamp: true}
        times: {aileron: 1}
      Cldr: {value: 0.005, times: {rudder: 1}}  # aero/coefficient/Cldr
  Cm:  # <axis name="PITCH">
    terms:
      Cmalpha: {value: -0.3, times: {alpha: 1}}  # aero/coefficient/Cmalpha
      Cmde:  # aero/coefficient/Cmde
        table: {breakpoints: {Mach: [0.0, 2.0]}, data: [-0.7, -0.2], clamp: true}
        times: {elevator: 1}
      Cmq: {value: -18.0, times: {q_hat: 1}}  # aero/coefficient/Cmq
      Cmadot: {value: -9.0, times: {alphadot_hat: 1}}  # aero/coefficient/Cmadot
  Cn:  # <axis name="YAW">
    terms:
      Cnb: {value: 0.12, times: {beta: 1}}  # aero/coefficient/Cnb
      Cnr: {value: -0.15, times: {r_hat: 1}}  # aero/coefficient/Cnr
      Cndr: {value: -0.08, times: {rudder: 1}}  # aero/coefficient/Cndr
      Cnda: {value: 0.0, times: {aileron: 1}}  # aero/coefficient/Cnda
propulsion:  # <propulsion>: the engines at steady state
  steady_turbine:
    milthrust: 10000.0 lbf
    count: 2
    idle:
      breakpoints: {Mach: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0], H: [-10000.0, 0.0, 10000.0, 20000.0, 30000.0, 40000.0, 50000.0]}
      units: {H: ft}
      data:
        - [0.043, 0.0488, 0.0528, 0.0694, 0.0899, 0.1183, 0.1467]
        - [0.05, 0.0501, 0.0335, 0.0544, 0.0797, 0.1049, 0.1342]
        - [0.004, 0.0047, 0.002, 0.0272, 0.0595, 0.0891, 0.1203]
        - [0.0, 0.0, 0.0, 0.0, 0.0276, 0.0718, 0.1073]
        - [0.0, 0.0, 0.0, 0.0, 0.0474, 0.0868, 0.09]
        - [0.0, 0.0, 0.0, 0.0, 0.0, 0.0552, 0.08]
      clamp: true
    military:
      breakpoints: {Mach: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 2.4], H: [-10000.0, 0.0, 10000.0, 20000.0, 30000.0, 40000.0, 50000.0]}
      units: {H: ft}
      data:
        - [1.26, 1.0, 0.74, 0.534, 0.372, 0.241, 0.149]
        - [1.171, 0.934, 0.697, 0.506, 0.355, 0.231, 0.143]
        - [1.15, 0.921, 0.692, 0.506, 0.357, 0.233, 0.145]
        - [1.181, 0.951, 0.721, 0.532, 0.378, 0.248, 0.154]
        - [1.258, 1.02, 0.782, 0.582, 0.417, 0.275, 0.17]
        - [1.369, 1.12, 0.871, 0.651, 0.475, 0.315, 0.205]
        - [1.485, 1.23, 0.975, 0.744, 0.598, 0.399, 0.245]
        - [1.5941, 1.34, 1.086, 0.845, 0.738, 0.534, 0.293]
        - [2.1396, 1.89, 1.641, 1.35, 1.043, 0.724, 0.453]
      clamp: true
  alpha_F: 0.0 rad
  beta_F: 0.0 rad
  x_F: -15.833333333333332 ft
  y_F: 0.0 ft
  z_F: 1.0756097560975608 ft
controls:  # the surfaces the aerodynamics read; the FCS bypassed
  throttle: {min: 0, max: 0.99}
  flap_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  speedbrake_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  gear_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  blc_active: {min: 0.0, max: 1.0, value: 0.0}
  elevator: {min: -0.35 rad, max: 0.3 rad}
  aileron: {min: -0.35 rad, max: 0.35 rad}
  rudder: {min: -0.25 rad, max: 0.25 rad}
