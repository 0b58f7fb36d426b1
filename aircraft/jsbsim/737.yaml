# symflight deck imported from JSBSim aircraft '737' (aircraft/737/737.xml) by `symflight import-jsbsim 737 --out aircraft/jsbsim/737.yaml`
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
#   imported 25 terms (CD 9, CY 1, CL 3, Cl 5, Cm 4, Cn 3)
#   functions: kCDge, kCLge, kCLsb, kCLsp
#   held controls: flap_pos_norm, speedbrake_pos_norm, spoiler_pos_norm, gear_pos_norm, h_b_mac
#   note: ground effect: h_b_mac held out of ground effect (set it with -c h_b_mac=…)
#   note: mass: empty weight + 0 point masses + 3 tanks at their default contents = 107000.0 lb, CG (610.8130841121496, 0.0, -35.06542056074766) in
#   note: propulsion: 2 × 'CFM56' (turbine, direct thruster): milthrust 20000.0 lbf, bleed 0.04, steady thrust, no power state (JSBSim's spool-up is a rate limit, not a lag)
#   warning: JSBSim aircraft '737': rudder (fcs/rudder-pos-rad) is fed a state through the FCS: fcs/rudder-pos-rad ← 'Rudder Control' ← 'Rudder Sum' ← 'Yaw Damper Final' ← 'Yaw Damper' ← velocities/r-aero-rad_sec; JSBSim's own modes include this feedback, the imported deck's (FCS bypassed) do not
#   left out: the landing gear (ground reactions): in flight only
#   left out: the FCS (bypassed: the surfaces are the deck's controls)
#   left out: the input port
name: "737 (JSBSim)"
model: six_dof
mass:  # <mass_balance>: empty weight + point masses + tanks
  m: 3325.661622508252 slug
  Ixx: 591572.3456383009 slug ft^2
  Iyy: 1539552.6887960227 slug ft^2
  Izz: 1986235.3649231757 slug ft^2
  Ixz: -19109.131861384914 slug ft^2
geometry: {S: 1171.0 ft^2, b: 94.7 ft, c: 12.31 ft}  # <metrics>: wingarea, wingspan, chord
atmosphere: {model: jsbsim, altitude: geometric}  # JSBSim's standard atmosphere, geometric altitude
aero:
  axes: wind
  rates: {length: c, factor: 2, speed: airspeed}  # aero/bi2vel = b/(2V), aero/ci2vel = c̄/(2V)
  reference: {x: -14.186915887850432 in, y: 0.0 in, z: -59.06542056074766 in}  # <location name="AERORP"> relative to the CG, body axes
  functions:
    kCDge:  # <function name="aero/function/kCDge">
      terms:
        table:
          table:
            breakpoints: {h_b_mac: [0.0, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]}
            data: [0.048, 0.515, 0.629, 0.709, 0.815, 0.882, 0.928, 0.962, 0.988, 1.0]
            clamp: true
    kCLge:  # <function name="aero/function/kCLge">
      terms:
        table:
          table:
            breakpoints: {h_b_mac: [0.0, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1]}
            data: [1.203, 1.127, 1.09, 1.073, 1.046, 1.028, 1.019, 1.013, 1.008, 1.006, 1.003, 1.002, 1.0]
            clamp: true
    kCLsb:  # <function name="aero/function/kCLsb">
      terms:
        table:
          table:
            breakpoints: {speedbrake_pos_norm: [0.0, 0.1]}
            data: [1.0, 0.85]
            clamp: true
    kCLsp:  # <function name="aero/function/kCLsp">
      terms:
        table:
          table: {breakpoints: {spoiler_pos_norm: [0.0, 0.1]}, data: [1.0, 0.6], clamp: true}
  CD:  # <axis name="DRAG">
    terms:
      CD0:  # aero/coefficient/CD0
        table:
          breakpoints: {alpha: [-1.57, -0.26, 0.0, 0.26, 1.57]}
          units: {alpha: rad}
          data: [1.5, 0.042, 0.021, 0.042, 1.5]
          clamp: true
      CDi: {value: 0.043, times: {CL_squared: 1, kCDge: 1}}  # aero/coefficient/CDi
      CDmach:  # aero/coefficient/CDmach
        table:
          breakpoints: {Mach: [0.0, 0.79, 1.1, 1.8]}
          data: [0.0, 0.0, 0.023, 0.015]
          clamp: true
      CDflap: {value: 0.059, times: {flap_pos_norm: 1}}  # aero/coefficient/CDflap
      CDgear: {value: 0.015, times: {gear_pos_norm: 1}}  # aero/coefficient/CDgear
      CDsb: {value: 0.02, times: {speedbrake_pos_norm: 1}}  # aero/coefficient/CDsb
      CDsp: {value: 0.04, times: {spoiler_pos_norm: 1}}  # aero/coefficient/CDsp
      CDbeta:  # aero/coefficient/CDbeta
        table:
          breakpoints: {beta: [-1.57, -0.26, 0.0, 0.26, 1.57]}
          units: {beta: rad}
          data: [1.23, 0.05, 0.0, 0.05, 1.23]
          clamp: true
      CDde: {value: 0.059, times: {abs(elevator): 1}}  # aero/coefficient/CDde
  CY: {terms: {CYb: {value: -1.0, times: {beta: 1}}}}  # <axis name="SIDE">
  CL:  # <axis name="LIFT">
    terms:
      CLalpha:  # aero/coefficient/CLalpha
        table:
          breakpoints: {alpha: [-0.2, 0.0, 0.23, 0.46]}
          units: {alpha: rad}
          data: [-0.68, 0.2, 1.2, 0.2]
          clamp: true
        times: {kCLge: 1, kCLsb: 1, kCLsp: 1}
      dCLflap: {value: 0.9, times: {flap_pos_norm: 1, kCLge: 1, kCLsb: 1, kCLsp: 1}}  # aero/coefficient/dCLflap
      CLde: {value: 0.2, times: {elevator: 1}}  # aero/coefficient/CLde
  Cl:  # <axis name="ROLL">
    terms:
      Clb: {value: -0.09, times: {beta: 1}}  # aero/coefficient/Clb
      Clp: {value: -0.4, times: {p_hat: 1}}  # aero/coefficient/Clp
      Clr: {value: 0.09, times: {r_hat: 1}}  # aero/coefficient/Clr
      Clda:  # aero/coefficient/Clda
        table: {breakpoints: {Mach: [0.0, 2.0]}, data: [0.1, 0.033], clamp: true}
        times: {aileron: 1}
      Cldr: {value: 0.01, times: {rudder: 1}}  # aero/coefficient/Cldr
  Cm:  # <axis name="PITCH">
    terms:
      Cmalpha: {value: -0.6, times: {alpha: 1}}  # aero/coefficient/Cmalpha
      Cmde:  # aero/coefficient/Cmde
        table: {breakpoints: {Mach: [0.0, 2.0]}, data: [-1.2, -0.3], clamp: true}
        times: {elevator: 1}
      Cmq: {value: -27.0, times: {q_hat: 1}}  # aero/coefficient/Cmq
      Cmadot: {value: -16.0, times: {alphadot_hat: 1}}  # aero/coefficient/Cmadot
  Cn:  # <axis name="YAW">
    terms:
      Cnb: {value: 0.26, times: {beta: 1}}  # aero/coefficient/Cnb
      Cnr: {value: -0.35, times: {r_hat: 1}}  # aero/coefficient/Cnr
      Cndr: {value: -0.2, times: {rudder: 1}}  # aero/coefficient/Cndr
propulsion:  # <propulsion>: the engines at steady state
  steady_turbine:
    milthrust: 20000.0 lbf
    bleed: 0.04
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
  x_F: 5.90109034267913 ft
  y_F: 0.0 ft
  z_F: 0.4112149532710282 ft
controls:  # the surfaces the aerodynamics read; the FCS bypassed
  throttle: {min: 0, max: 1}
  flap_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  speedbrake_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  spoiler_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  gear_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  elevator: {min: -0.3 rad, max: 0.3 rad}
  aileron: {min: -0.35 rad, max: 0.35 rad}
  rudder: {min: -0.35 rad, max: 0.35 rad}
  h_b_mac: {min: 0, max: 100.0, value: 10.0, kind: number}  # held: aero/h_b-mac-ft, out of ground effect
