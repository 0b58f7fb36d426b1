# symflight deck imported from JSBSim aircraft '787-8' (aircraft/787-8/787-8.xml) by `symflight import-jsbsim 787-8 --out aircraft/jsbsim/787-8.yaml`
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
#   imported 26 terms (CL 4, CD 8, CY 1, Cl 5, Cm 4, Cn 4)
#   functions: kCLge
#   held controls: flap_pos, speedbrake_pos_norm, gear_pos_norm, h_b_mac
#   note: ground effect: h_b_mac held out of ground effect (set it with -c h_b_mac=…)
#   note: mass: empty weight + 6 point masses + 3 tanks at their default contents = 420027.35731092654 lb, CG (-13.81884274671984, 0.0, 15.561569377736166) in
#   note: mass: the total Ixy of 0.015488805 slug ft^2 is dropped (tiny)
#   note: mass: JSBSim's inertia violates Izz <= Ixx + Iyy (24197283.819951136 > 16442102.495835261 slug ft^2), which no rigid body can: kept as JSBSim has it (mass.nonphysical: true)
#   note: propulsion: 2 × 'trent_1000' (turbine, direct thruster): milthrust 66500.0 lbf, bleed 0.04, steady thrust, no power state (JSBSim's spool-up is a rate limit, not a lag)
#   warning: JSBSim aircraft '787-8': rudder (fcs/rudder-pos-rad) is fed a state through the FCS: fcs/rudder-pos-rad ← 'Rudder Control' ← 'Rudder Sum' ← 'Yaw Damper Final' ← 'Yaw Damper Sum' ← 'Yaw Damper Beta' ← aero/beta-rad; JSBSim's own modes include this feedback, the imported deck's (FCS bypassed) do not
#   left out: the landing gear (ground reactions): in flight only
#   left out: external forces
#   left out: the FCS (bypassed: the surfaces are the deck's controls)
name: "787-8 (JSBSim)"
model: six_dof
mass:  # <mass_balance>: empty weight + point masses + tanks
  m: 13054.84918329448 slug
  Ixx: 9007580.76827362 slug ft^2
  Iyy: 7434521.7275616415 slug ft^2
  Izz: 24197283.819951136 slug ft^2
  Ixz: 49488.39410011882 slug ft^2
  nonphysical: true
geometry: {S: 3501.7984 ft^2, b: 192.0 ft, c: 38.94 ft}  # <metrics>: wingarea, wingspan, chord
atmosphere: {model: jsbsim, altitude: geometric}  # JSBSim's standard atmosphere, geometric altitude
aero:
  axes: wind
  rates: {length: c, factor: 2, speed: airspeed}  # aero/bi2vel = b/(2V), aero/ci2vel = c̄/(2V)
  reference: {x: -13.81884274671984 in, y: 0.0 in, z: 15.561569377736166 in}  # <location name="AERORP"> relative to the CG, body axes
  functions:
    kCLge:  # <function name="aero/function/kCLge">
      terms:
        table:
          table:
            breakpoints: {h_b_mac: [0.0, 0.1, 0.15, 0.2, 1.1, 1.2]}
            data: [1.3, 1.25, 1.1, 1.12, 1.1, 1.0]
            clamp: true
  CL:  # <axis name="LIFT">
    terms:
      CLalpha:  # aero/coefficient/CLalpha
        table:
          breakpoints: {alpha: [-0.2, 0.0, 0.04, 0.174, 0.3, 0.45, 0.6]}
          units: {alpha: rad}
          data: [-0.8, 0.34, 0.57, 1.0054, 1.34, 1.25, 0.8]
          clamp: true
        times: {kCLge: 1}
      Lift_flap: {value: 1.3750987083139758, times: {flap_pos: 1}}  # aero/force/Lift_flap
      Lift_speedbrake: {value: -0.2, times: {speedbrake_pos_norm: 1}}  # aero/force/Lift_speedbrake
      Lift_elevator: {value: 0.55, times: {elevator: 1}}  # aero/force/Lift_elevator
  CD:  # <axis name="DRAG">
    terms:
      Drag_basic:  # aero/force/Drag_basic
        table:
          breakpoints: {alpha: [-1.57, -0.26, 0.0, 0.26, 1.57]}
          units: {alpha: rad}
          data: [1.4, 0.02, 0.015, 0.026, 1.6]
          clamp: true
      Drag_induced: {value: 0.04, times: {CL_squared: 1}}  # aero/force/Drag_induced
      Drag_mach:  # aero/force/Drag_mach
        table:
          breakpoints: {Mach: [0.0, 0.79, 1.1, 1.8]}
          data: [0.0, 0.001, 0.043, 0.055]
          clamp: true
      Drag_flap: {value: 0.1432394487827058, times: {flap_pos: 1}}  # aero/force/Drag_flap
      Drag_gear: {value: 0.0035, times: {gear_pos_norm: 1}}  # aero/force/Drag_gear
      Drag_speedbrake: {value: 0.07, times: {speedbrake_pos_norm: 1}}  # aero/force/Drag_speedbrake
      Drag_beta:  # aero/force/Drag_beta
        table:
          breakpoints: {beta: [-1.57, -0.26, 0.0, 0.26, 1.57]}
          units: {beta: rad}
          data: [1.23, 0.05, 0.0, 0.05, 1.23]
          clamp: true
      Drag_elevator: {value: 0.025, times: {abs(elevator): 1}}  # aero/force/Drag_elevator
  CY: {terms: {Side_beta: {value: -1.0, times: {beta: 1}}}}  # <axis name="SIDE">
  Cl:  # <axis name="ROLL">
    terms:
      Roll_beta: {value: -0.08, times: {beta: 1}}  # aero/moment/Roll_beta
      Roll_damp: {value: -0.4, times: {p_hat: 1}}  # aero/moment/Roll_damp
      Roll_yaw: {value: 0.15, times: {r_hat: 1}}  # aero/moment/Roll_yaw
      Roll_aileron:  # aero/moment/Roll_aileron
        table: {breakpoints: {Mach: [0.0, 2.0]}, data: [0.1, 0.033], clamp: true}
        times: {aileron: 1}
      Roll_rudder: {value: 0.01, times: {rudder: 1}}  # aero/moment/Roll_rudder
  Cm:  # <axis name="PITCH">
    terms:
      Pitch_alpha: {value: -1.4, times: {alpha: 1}}  # aero/moment/Pitch_alpha
      Pitch_elevator:  # aero/moment/Pitch_elevator
        table: {breakpoints: {Mach: [0.0, 2.0]}, data: [-1.3, -0.32], clamp: true}
        times: {elevator: 1}
      Pitch_damp: {value: -12.0, times: {q_hat: 1}}  # aero/moment/Pitch_damp
      Pitch_alphadot: {value: -8.0, times: {alphadot_hat: 1}}  # aero/moment/Pitch_alphadot
  Cn:  # <axis name="YAW">
    terms:
      Yaw_beta: {value: 0.12, times: {beta: 1}}  # aero/moment/Yaw_beta
      Yaw_damp: {value: -0.15, times: {r_hat: 1}}  # aero/moment/Yaw_damp
      Yaw_rudder: {value: -0.1, times: {rudder: 1}}  # aero/moment/Yaw_rudder
      Yaw_aileron: {value: 0.0, times: {aileron: 1}}  # aero/moment/Yaw_aileron
propulsion:  # <propulsion>: the engines at steady state
  steady_turbine:
    milthrust: 66500.0 lbf
    bleed: 0.04
    count: 2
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
        - [1.258, 0.9, 0.702, 0.522, 0.377, 0.275, 0.17, 0.0]
        - [1.369, 1.1, 0.851, 0.641, 0.455, 0.305, 0.196, 0.0]
        - [1.485, 1.23, 0.975, 0.744, 0.545, 0.364, 0.225, 0.0]
        - [1.5941, 1.34, 1.086, 0.845, 0.628, 0.424, 0.263, 0.0]
      clamp: true
  alpha_F: 0.0 rad
  beta_F: 0.0 rad
  x_F: 16.50849477110668 ft
  y_F: 0.0 ft
  z_F: 3.904420781478014 ft
controls:  # the surfaces the aerodynamics read; the FCS bypassed
  throttle: {min: 0, max: 1}
  flap_pos: {min: 0.0 deg, max: 35.0 deg, value: 0.0 deg}
  speedbrake_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  gear_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  elevator: {min: -0.35 rad, max: 0.35 rad}
  aileron: {min: -0.25 rad, max: 0.25 rad}
  rudder: {min: -0.25 rad, max: 0.25 rad}
  h_b_mac: {min: 0, max: 100.0, value: 10.0, kind: number}  # held: aero/h_b-mac-ft, out of ground effect
