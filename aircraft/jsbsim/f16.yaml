# symflight deck imported from JSBSim aircraft 'f16' (aircraft/f16/f16.xml) by `symflight import-jsbsim f16 --out aircraft/jsbsim/f16.yaml`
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
#   imported 40 terms (CD 8, CY 6, CL 6, Cl 8, Cm 4, Cn 8)
#   functions: kCLge
#   held controls: flaperon_mix, lef_pos, speedbrake_pos, gear_pos_norm, h_b_mac
#   note: ground effect: h_b_mac held out of ground effect (set it with -c h_b_mac=…)
#   note: mass: empty weight + 1 point masses + 4 tanks at their default contents = 20630.0 lb, CG (-191.8917111003393, 0.0, -3.574406204556471) in
#   note: propulsion: 1 × 'F100-PW-229' (turbine, direct thruster): milthrust 17800.0 lbf, steady thrust, no power state (JSBSim's spool-up is a rate limit, not a lag)
#   note: propulsion: the afterburner (augmethod 2) is not imported: the throttle stops at 1.0 (military power)
#   warning: JSBSim aircraft 'General Dynamics F-16A': fcs/flaperon-mix-rad (held control flaperon_mix) is fed a state through the FCS: fcs/flaperon-mix-rad ← 'fcs/flaperon-mix-rad' ← 'fcs/flaperon-summer' ← 'fcs/left-flaperon-norm' ← 'fcs/tef-control' ← 'fcs/tef-pos-norm' ← 'fcs/tef-pos-rad' (a switch on velocities/vc-kts) ← velocities/vc-kts; the deck holds it at its value
#   warning: JSBSim aircraft 'General Dynamics F-16A': fcs/lef-pos-rad (held control lef_pos) is fed a state through the FCS: fcs/lef-pos-rad ← 'fcs/lef-pos-rad' (a switch on aero/alpha-rad) ← aero/alpha-rad; the deck holds it at its value
#   warning: JSBSim aircraft 'General Dynamics F-16A': the aero reads fcs/speedbrake-pos-rad, which no FCS or system component writes (0.0 in JSBSim): held control speedbrake_pos at 0.0
#   warning: JSBSim aircraft 'General Dynamics F-16A': elevator (fcs/elevator-pos-rad) is fed a state through the FCS: fcs/elevator-pos-rad ← 'fcs/elevator-position' ← 'fcs/elevator-position-normalized' ← 'fcs/pitch-scheduler-switch' (a switch) ← 'fcs/pitch-scheduler' ← 'fcs/alpha-limiter-norm' ← aero/alpha-rad; JSBSim's own modes include this feedback, the imported deck's (FCS bypassed) do not
#   warning: JSBSim aircraft 'General Dynamics F-16A': aileron (fcs/aileron-pos-rad) is fed a state through the FCS: fcs/aileron-pos-rad ← 'fcs/aileron-control' ← 'fcs/roll-rate-command' ← 'fcs/roll-rate-pid' ← 'fcs/roll-trim-error' ← 'fcs/roll-rate-norm' ← velocities/p-aero-rad_sec; JSBSim's own modes include this feedback, the imported deck's (FCS bypassed) do not
#   warning: JSBSim aircraft 'General Dynamics F-16A': rudder (fcs/rudder-pos-rad) is fed a state through the FCS: fcs/rudder-pos-rad ← 'fcs/rudder-control' ← 'fcs/rudder-position' ← 'fcs/yaw-scheduler' ← 'fcs/yaw-load-pid' ← 'fcs/yaw-trim-error' ← 'fcs/yaw-rate-norm' ← velocities/r-aero-rad_sec; JSBSim's own modes include this feedback, the imported deck's (FCS bypassed) do not
#   left out: the landing gear (ground reactions): in flight only
#   left out: external forces
#   left out: the FCS (bypassed: the surfaces are the deck's controls)
#   left out: the systems
name: f16 (JSBSim)
model: six_dof
mass:  # <mass_balance>: empty weight + point masses + tanks
  m: 641.1999931994883 slug
  Ixx: 12288.752252685077 slug ft^2
  Iyy: 57107.52277243735 slug ft^2
  Izz: 67072.31271410483 slug ft^2
  Ixz: 1059.8589065378305 slug ft^2
geometry: {S: 300.0 ft^2, b: 30.0 ft, c: 11.32 ft}  # <metrics>: wingarea, wingspan, chord
atmosphere: {model: jsbsim, altitude: geometric}  # JSBSim's standard atmosphere, geometric altitude
aero:
  axes: wind
  rates: {length: c, factor: 2, speed: airspeed}  # aero/bi2vel = b/(2V), aero/ci2vel = c̄/(2V)
  reference: {x: -2.3917111003393074 in, y: 0.0 in, z: -7.474406204556471 in}  # <location name="AERORP"> relative to the CG, body axes
  functions:
    kCLge:  # <function name="aero/function/kCLge">
      terms:
        table:
          table:
            breakpoints: {h_b_mac: [0.0, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1]}
            data: [1.229, 1.124, 1.116, 1.124, 1.105, 1.041, 1.034, 1.019, 1.008, 1.003, 1.001, 1.0, 1.0]
            clamp: true
  CD:  # <axis name="DRAG">
    terms:
      CDDh:  # aero/coefficient/CDDh
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785], elevator: [-0.436, -0.218, 0.0, 0.218, 0.436]}
          units: {alpha: rad, elevator: rad}
          data:
            - [0.217, 0.174, 0.156, 0.181, 0.23]
            - [0.094, 0.055, 0.041, 0.062, 0.101]
            - [0.081, 0.04, 0.021, 0.039, 0.076]
            - [0.106, 0.061, 0.04, 0.057, 0.101]
            - [0.166, 0.119, 0.096, 0.114, 0.158]
            - [0.252, 0.203, 0.182, 0.202, 0.24]
            - [0.404, 0.362, 0.347, 0.371, 0.416]
            - [0.628, 0.588, 0.577, 0.601, 0.637]
            - [0.875, 0.84, 0.826, 0.852, 0.88]
            - [1.127, 1.095, 1.084, 1.102, 1.125]
            - [1.365, 1.334, 1.326, 1.338, 1.356]
            - [1.517, 1.487, 1.478, 1.482, 1.489]
          clamp: true
      CDmach:  # aero/coefficient/CDmach
        table:
          breakpoints: {Mach: [0.0, 0.81, 1.1, 1.8]}
          data: [0.0, 0.0, 0.023, 0.015]
          clamp: true
      CDDlef:  # aero/coefficient/CDDlef
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [0.003, 0.001, 0.0, 0.001, 0.002, 0.004, 0.007, 0.011, 0.015, 0.019, 0.023, 0.024]
          clamp: true
        times: {lef_pos: 1}
      CDDflaps: {value: 0.08, times: {flaperon_mix: 1}}  # aero/coefficient/CDDflaps
      CDgear: {value: 0.027, times: {gear_pos_norm: 1}}  # aero/coefficient/CDgear
      CDDsb:  # aero/coefficient/CDDsb
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-0.0545, -0.0225, 0.0096, 0.059, 0.1244, 0.2182, 0.2324, 0.2029, 0.1435, 0.1046, 0.1363, 0.1196]
          clamp: true
        times: {speedbrake_pos: 1}
      CDq:  # aero/coefficient/CDq
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-1.265, -2.139, -0.308, 1.402, 3.369, 5.135, 6.88, 10.06, 13.201, 15.872, 23.217, 24.105]
          clamp: true
        times: {q_hat: 1}
      CDq_Dlef:  # aero/coefficient/CDq_Dlef
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [0.067, 0.034, 0.028, 0.029, 0.033, 0.059, 0.061, 0.027, 0.036, 0.047, 0.029, 0.015]
          clamp: true
        times: {lef_pos: 1, q_hat: 1}
  CY:  # <axis name="SIDE">
    terms:
      CYb: {value: -1.146, times: {beta: 1}}  # aero/coefficient/CYb
      CYb_M:  # aero/coefficient/CYb_M
        table: {breakpoints: {Mach: [0.4, 1.2, 1.6]}, data: [0.0, 0.0573, -0.1719], clamp: true}
        times: {beta: 1}
      CYDa: {value: -0.0226, times: {aileron: 1}}  # aero/coefficient/CYDa
      CYdr: {value: 0.086, times: {rudder: 1}}  # aero/coefficient/CYdr
      CYp:  # aero/coefficient/CYp
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-0.108, -0.108, -0.188, 0.11, 0.258, 0.226, 0.344, 0.362, 0.611, 0.529, 0.298, -0.227]
          clamp: true
        times: {p_hat: 1}
      CYr:  # aero/coefficient/CYr
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [0.882, 0.852, 0.876, 0.958, 0.962, 0.974, 0.819, 0.483, 0.59, 1.21, -0.493, -1.04]
          clamp: true
        times: {r_hat: 1}
  CL:  # <axis name="LIFT">
    terms:
      CLDh:  # aero/coefficient/CLDh
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785], elevator: [-0.436, -0.218, 0.0, 0.218, 0.436]}
          units: {alpha: rad, elevator: rad}
          data:
            - [-0.659, -0.709, -0.754, -0.792, -0.825]
            - [-0.151, -0.196, -0.238, -0.278, -0.316]
            - [0.183, 0.141, 0.1, 0.059, 0.017]
            - [0.491, 0.454, 0.414, 0.371, 0.326]
            - [0.797, 0.763, 0.725, 0.68, 0.63]
            - [1.108, 1.079, 1.041, 0.993, 0.94]
            - [1.395, 1.366, 1.327, 1.274, 1.214]
            - [1.615, 1.587, 1.547, 1.49, 1.427]
            - [1.804, 1.777, 1.737, 1.674, 1.61]
            - [1.9, 1.872, 1.829, 1.766, 1.699]
            - [1.898, 1.869, 1.822, 1.757, 1.689]
            - [1.753, 1.724, 1.674, 1.612, 1.546]
          clamp: true
        times: {kCLge: 1}
      CLDlef:  # aero/coefficient/CLDlef
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-0.012, -0.004, 0.002, 0.007, 0.012, 0.018, 0.022, 0.025, 0.026, 0.028, 0.028, 0.025]
          clamp: true
        times: {lef_pos: 1, kCLge: 1}
      CLDflaps: {value: 0.35, times: {flaperon_mix: 1, kCLge: 1}}  # aero/coefficient/CLDflaps
      CLDsb:  # aero/coefficient/CLDsb
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [0.3645, 0.3678, 0.3684, 0.2522, 0.271, 0.3615, 0.1283, 0.0075, -0.1311, -0.1836, -0.1161, -0.1064]
          clamp: true
        times: {kCLge: 1, speedbrake_pos: 1}
      CLq:  # aero/coefficient/CLq
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [8.7127, 25.7114, 28.9, 31.3973, 31.0872, 30.4071, 26.9735, 26.4242, 25.8647, 25.2654, 30.5158, 25.8165]
          clamp: true
        times: {kCLge: 1, q_hat: 1}
      CLq_Dsb:  # aero/coefficient/CLq_Dsb
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-0.256, -0.062, -0.01, 0.02, -0.011, 0.053, 0.063, -0.009, 0.034, 0.042, 0.005, 0.001]
          clamp: true
        times: {speedbrake_pos: 1, q_hat: 1}
  Cl:  # <axis name="ROLL">
    terms:
      Clb:  # aero/coefficient/Clb
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785], beta: [-0.524, -0.436, -0.349, -0.262, -0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524]}
          units: {alpha: rad, beta: rad}
          data:
            - [-0.009, -0.007, -0.0, 0.001, 0.003, 0.001, 0.0, -0.001, -0.003, -0.001, 0.0, 0.007, 0.009]
            - [0.011, 0.01, 0.01, 0.01, 0.009, 0.004, 0.0, -0.004, -0.009, -0.01, -0.01, -0.01, -0.011]
            - [0.023, 0.023, 0.022, 0.02, 0.017, 0.008, 0.0, -0.008, -0.017, -0.02, -0.022, -0.023, -0.023]
            - [0.037, 0.034, 0.034, 0.03, 0.024, 0.012, 0.0, -0.012, -0.024, -0.03, -0.034, -0.034, -0.037]
            - [0.05, 0.049, 0.047, 0.039, 0.03, 0.016, 0.0, -0.016, -0.03, -0.039, -0.047, -0.049, -0.05]
            - [0.068, 0.063, 0.06, 0.054, 0.041, 0.022, 0.0, -0.022, -0.041, -0.054, -0.06, -0.063, -0.068]
            - [0.089, 0.081, 0.069, 0.057, 0.045, 0.022, 0.0, -0.022, -0.045, -0.057, -0.069, -0.081, -0.089]
            - [0.088, 0.079, 0.067, 0.054, 0.04, 0.021, 0.0, -0.021, -0.04, -0.054, -0.067, -0.079, -0.088]
            - [0.091, 0.06, 0.033, 0.023, 0.016, 0.015, 0.0, -0.015, -0.016, -0.023, -0.033, -0.06, -0.091]
            - [0.076, 0.058, 0.036, 0.006, 0.002, 0.008, 0.0, -0.008, -0.002, -0.006, -0.036, -0.058, -0.076]
            - [0.077, 0.062, 0.035, 0.014, 0.01, 0.013, 0.0, -0.013, -0.01, -0.014, -0.035, -0.062, -0.077]
            - [0.076, 0.059, 0.035, 0.027, 0.019, 0.015, 0.0, -0.015, -0.019, -0.027, -0.035, -0.059, -0.076]
          clamp: true
      Clb_M:  # aero/coefficient/Clb_M
        table:
          breakpoints: {Mach: [0.6, 0.8, 1.0, 1.2, 1.4, 1.6]}
          data: [0.0, 0.1891, 0.1776, 0.1375, 0.1203, 0.0859]
          clamp: true
        times: {beta: 1}
      Clp:  # aero/coefficient/Clp
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-0.36, -0.359, -0.443, -0.42, -0.383, -0.375, -0.329, -0.294, -0.23, -0.21, -0.12, -0.1]
          clamp: true
        times: {p_hat: 1}
      Clr:  # aero/coefficient/Clr
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-0.126, -0.026, 0.063, 0.113, 0.208, 0.23, 0.319, 0.437, 0.68, 0.1, 0.447, -0.33]
          clamp: true
        times: {r_hat: 1}
      Clda:  # aero/coefficient/Clda
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785], beta: [-0.524, -0.349, -0.175, 0.0, 0.175, 0.349, 0.524]}
          units: {alpha: rad, beta: rad}
          data:
            - [0.041, 0.041, 0.042, 0.04, 0.043, 0.044, 0.043]
            - [0.052, 0.053, 0.053, 0.052, 0.049, 0.048, 0.049]
            - [0.053, 0.053, 0.052, 0.051, 0.048, 0.048, 0.047]
            - [0.056, 0.053, 0.051, 0.052, 0.049, 0.047, 0.045]
            - [0.05, 0.05, 0.049, 0.048, 0.043, 0.042, 0.042]
            - [0.056, 0.051, 0.049, 0.048, 0.042, 0.041, 0.037]
            - [0.082, 0.066, 0.043, 0.042, 0.042, 0.02, 0.003]
            - [0.059, 0.043, 0.035, 0.037, 0.036, 0.028, 0.013]
            - [0.042, 0.038, 0.026, 0.031, 0.025, 0.013, 0.01]
            - [0.038, 0.027, 0.016, 0.026, 0.021, 0.014, 0.003]
            - [0.027, 0.023, 0.018, 0.017, 0.016, 0.011, 0.007]
            - [0.017, 0.016, 0.014, 0.012, 0.011, -0.01, 0.008]
          clamp: true
        times: {aileron: 1}
      Clda_M:  # aero/coefficient/Clda_M
        table: {breakpoints: {Mach: [0.6, 1.2, 1.6]}, data: [0.0, -0.063, -0.063], clamp: true}
        times: {alpha: 1, aileron: 1}
      Cldr_M:  # aero/coefficient/Cldr_M
        table: {breakpoints: {Mach: [0.6, 1.6]}, data: [0.0, -0.0201], clamp: true}
        times: {alpha: 1, rudder: 1}
      Cldr:  # aero/coefficient/Cldr
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785], beta: [-0.524, -0.349, -0.175, 0.0, 0.175, 0.349, 0.524]}
          units: {alpha: rad, beta: rad}
          data:
            - [0.005, 0.007, 0.013, 0.018, 0.015, 0.021, 0.023]
            - [0.017, 0.016, 0.013, 0.015, 0.014, 0.011, 0.01]
            - [0.014, 0.014, 0.011, 0.015, 0.013, 0.01, 0.011]
            - [0.01, 0.014, 0.012, 0.014, 0.013, 0.011, 0.011]
            - [-0.005, 0.013, 0.011, 0.014, 0.012, 0.01, 0.011]
            - [0.009, 0.009, 0.009, 0.014, 0.011, 0.009, 0.01]
            - [0.019, 0.012, 0.008, 0.014, 0.011, 0.008, 0.008]
            - [0.005, 0.005, 0.005, 0.015, 0.01, 0.01, 0.01]
            - [0.0, 0.0, 0.0, 0.013, 0.008, 0.006, 0.006]
            - [-0.005, 0.004, 0.005, 0.011, 0.008, 0.005, 0.014]
            - [-0.011, 0.009, 0.003, 0.006, 0.007, 0.0, 0.02]
            - [0.008, 0.007, 0.005, 0.001, 0.003, 0.001, 0.0]
          clamp: true
        times: {rudder: 1}
  Cm:  # <axis name="PITCH">
    terms:
      CmDh:  # aero/coefficient/CmDh
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785], elevator: [-0.436, -0.218, 0.0, 0.218, 0.436]}
          units: {alpha: rad, elevator: rad}
          data:
            - [0.205, 0.081, -0.046, -0.174, -0.259]
            - [0.168, 0.077, -0.02, -0.145, -0.202]
            - [0.186, 0.107, -0.009, -0.121, -0.184]
            - [0.196, 0.11, -0.005, -0.127, -0.193]
            - [0.213, 0.11, -0.006, -0.129, -0.199]
            - [0.251, 0.141, 0.01, -0.102, -0.15]
            - [0.245, 0.127, 0.006, -0.097, -0.16]
            - [0.238, 0.119, -0.001, -0.113, -0.167]
            - [0.252, 0.133, 0.014, -0.087, -0.104]
            - [0.231, 0.108, 0.0, -0.084, -0.076]
            - [0.198, 0.081, -0.013, -0.069, -0.041]
            - [0.192, 0.093, 0.032, -0.006, -0.005]
          clamp: true
      Cma_M:  # aero/coefficient/Cma_M
        table:
          breakpoints: {Mach: [0.6, 0.8, 0.9, 1.0, 1.1, 1.2]}
          data: [0.0, 0.0974, -0.3323, -0.9626, -0.848, -0.7907]
          clamp: true
        times: {alpha: 1}
      CmDsb:  # aero/coefficient/CmDsb
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-0.0036, -0.0036, -0.0036, 0.0303, 0.0225, 0.0128, 0.0252, 0.0275, -0.0171, -0.0448, -0.0737, -0.0884]
          clamp: true
        times: {speedbrake_pos: 1}
      Cmq:  # aero/coefficient/Cmq
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-7.21, -5.4, -5.23, -5.26, -6.11, -6.64, -5.69, -6.0, -6.2, -6.4, -6.6, -6.0]
          clamp: true
        times: {q_hat: 1}
  Cn:  # <axis name="YAW">
    terms:
      Cnb:  # aero/coefficient/Cnb
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785], beta: [-0.524, -0.436, -0.349, -0.262, -0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524]}
          units: {alpha: rad, beta: rad}
          data:
            - [-0.079, -0.074, -0.064, -0.056, -0.038, -0.018, 0.0, 0.018, 0.038, 0.056, 0.064, 0.074, 0.079]
            - [-0.09, -0.086, -0.077, -0.057, -0.042, -0.019, 0.0, 0.019, 0.042, 0.057, 0.077, 0.086, 0.09]
            - [-0.106, -0.093, -0.076, -0.059, -0.042, -0.018, 0.0, 0.018, 0.042, 0.059, 0.076, 0.093, 0.106]
            - [-0.106, -0.089, -0.074, -0.058, -0.042, -0.019, 0.0, 0.019, 0.042, 0.058, 0.074, 0.089, 0.106]
            - [-0.096, -0.08, -0.073, -0.058, -0.043, -0.019, 0.0, 0.019, 0.043, 0.058, 0.073, 0.08, 0.096]
            - [-0.08, -0.062, -0.057, -0.053, -0.039, -0.018, 0.0, 0.018, 0.039, 0.053, 0.057, 0.062, 0.08]
            - [-0.068, -0.049, -0.029, -0.032, -0.03, -0.013, 0.0, 0.013, 0.03, 0.032, 0.029, 0.049, 0.068]
            - [-0.03, -0.022, -0.007, -0.012, -0.017, -0.007, 0.0, 0.007, 0.017, 0.012, 0.007, 0.022, 0.03]
            - [-0.064, -0.028, -0.012, -0.002, -0.004, -0.004, 0.0, 0.004, 0.004, 0.002, 0.012, 0.028, 0.064]
            - [-0.015, 0.012, 0.034, 0.046, 0.035, 0.014, 0.0, -0.014, -0.035, -0.046, -0.034, -0.012, 0.015]
            - [-0.011, 0.002, 0.065, 0.071, 0.047, 0.017, 0.0, -0.017, -0.047, -0.071, -0.065, -0.002, 0.011]
            - [0.001, 0.013, 0.041, 0.073, 0.057, 0.033, 0.0, -0.033, -0.057, -0.073, -0.041, -0.013, -0.001]
          clamp: true
      Cnb_M:  # aero/coefficient/Cnb_M
        table:
          breakpoints: {Mach: [0.6, 0.7, 0.8, 0.9, 1.0, 1.2, 1.4, 1.6]}
          data: [0.0, -0.0688, -0.0172, 0.0229, 0.0, -0.0688, 0.0057, 0.0688]
          clamp: true
        times: {beta: 1}
      Cnp:  # aero/coefficient/Cnp
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-0.061, -0.052, -0.052, 0.012, 0.013, 0.024, -0.05, -0.15, -0.13, -0.158, -0.24, -0.15]
          clamp: true
        times: {p_hat: 1}
      Cnr:  # aero/coefficient/Cnr
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785]}
          units: {alpha: rad}
          data: [-0.38, -0.363, -0.378, -0.386, -0.37, -0.453, -0.55, -0.582, -0.595, -0.637, -1.02, -0.84]
          clamp: true
        times: {r_hat: 1}
      Cnda_M:  # aero/coefficient/Cnda_M
        table:
          breakpoints: {Mach: [0.6, 0.8, 1.0, 1.2, 1.4, 1.6]}
          data: [0.0, 0.0149, -0.0011, 0.0097, 0.0126, -0.004]
          clamp: true
        times: {aileron: 1}
      Cnda:  # aero/coefficient/Cnda
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785], beta: [-0.524, -0.349, -0.175, 0.0, 0.175, 0.349, 0.524]}
          units: {alpha: rad, beta: rad}
          data:
            - [0.001, 0.002, 0.006, 0.011, 0.015, 0.024, -0.022]
            - [0.027, 0.014, 0.008, 0.011, 0.015, 0.01, -0.002]
            - [0.017, 0.016, 0.006, 0.01, 0.014, 0.004, 0.003]
            - [0.013, 0.016, 0.006, 0.009, 0.012, 0.002, 0.005]
            - [0.012, 0.014, 0.005, 0.008, 0.011, 0.001, 0.003]
            - [0.016, 0.019, 0.008, 0.006, 0.008, -0.003, 0.001]
            - [-0.001, 0.021, 0.005, -0.0, 0.002, -0.014, 0.009]
            - [-0.017, -0.002, -0.007, -0.004, -0.002, -0.006, 0.009]
            - [-0.011, -0.012, -0.004, -0.007, -0.006, 0.001, 0.001]
            - [-0.017, -0.016, -0.007, -0.01, -0.012, -0.004, -0.003]
            - [-0.008, -0.015, -0.006, -0.004, -0.011, -0.004, 0.002]
            - [-0.016, -0.011, -0.006, -0.01, -0.011, -0.006, -0.001]
          clamp: true
        times: {aileron: 1}
      Cndr:  # aero/coefficient/Cndr
        table:
          breakpoints: {alpha: [-0.175, -0.087, 0.0, 0.087, 0.175, 0.262, 0.349, 0.436, 0.524, 0.611, 0.698, 0.785], beta: [-0.524, -0.349, -0.175, 0.0, 0.175, 0.349, 0.524]}
          units: {alpha: rad, beta: rad}
          data:
            - [-0.018, -0.028, -0.037, -0.048, -0.043, -0.052, -0.062]
            - [-0.052, -0.051, -0.041, -0.045, -0.044, -0.034, -0.034]
            - [-0.052, -0.043, -0.038, -0.045, -0.041, -0.036, -0.027]
            - [-0.052, -0.046, -0.04, -0.045, -0.041, -0.036, -0.028]
            - [-0.054, -0.045, -0.04, -0.044, -0.04, -0.035, -0.027]
            - [-0.049, -0.049, -0.038, -0.045, -0.038, -0.028, -0.027]
            - [-0.059, -0.057, -0.037, -0.047, -0.034, -0.024, -0.023]
            - [-0.051, -0.052, -0.03, -0.048, -0.035, -0.023, -0.023]
            - [-0.03, -0.03, -0.027, -0.049, -0.035, -0.02, -0.019]
            - [-0.037, -0.033, -0.024, -0.045, -0.029, -0.016, -0.009]
            - [-0.026, -0.03, -0.019, -0.033, -0.022, -0.01, -0.025]
            - [-0.013, -0.008, -0.013, -0.016, -0.009, -0.014, -0.01]
          clamp: true
        times: {rudder: 1}
      Cndr_M:  # aero/coefficient/Cndr_M
        table: {breakpoints: {Mach: [0.6, 1.2, 1.6]}, data: [0.0, 0.0401, 0.0716], clamp: true}
        times: {alpha: 1, rudder: 1}
propulsion:  # <propulsion>: the engines at steady state
  steady_turbine:
    milthrust: 17800.0 lbf
    count: 1
    idle:
      breakpoints: {Mach: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0], H: [-10000.0, 0.0, 10000.0, 20000.0, 30000.0, 40000.0, 50000.0, 60000.0]}
      units: {H: ft}
      data:
        - [0.043, 0.0488, 0.0528, 0.0694, 0.0899, 0.1183, 0.1467, 0.0]
        - [0.05, 0.0501, 0.0335, 0.0544, 0.0797, 0.1049, 0.1342, 0.0]
        - [0.004, 0.0047, 0.002, 0.0272, 0.0595, 0.0891, 0.1203, 0.0]
        - [-0.0804, -0.0804, -0.056, -0.0237, 0.0276, 0.0718, 0.1073, 0.0]
        - [-0.2129, -0.2129, -0.1498, -0.1025, 0.0474, 0.0868, 0.09, 0.0]
        - [-0.2839, -0.2839, -0.1104, -0.0469, -0.027, 0.0552, 0.08, 0.0]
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
  x_F: -15.990975925028275 ft
  y_F: 0.0 ft
  z_F: -0.2978671837130392 ft
controls:  # the surfaces the aerodynamics read; the FCS bypassed
  throttle: {min: 0, max: 1}
  flaperon_mix: {min: 0.0 rad, max: 1.5707963267948966 rad, value: 0.0 rad}
  lef_pos: {min: 0.0 rad, max: 1.5707963267948966 rad, value: 0.0 rad}
  speedbrake_pos: {min: 0.0 rad, max: 1.5707963267948966 rad, value: 0.0 rad}
  gear_pos_norm: {min: 0.0, max: 1.0, value: 0.0}
  elevator: {min: -0.436 rad, max: 0.436 rad}
  aileron: {min: -0.375 rad, max: 0.375 rad}
  rudder: {min: -0.524 rad, max: 0.524 rad}
  h_b_mac: {min: 0, max: 100.0, value: 10.0, kind: number}  # held: aero/h_b-mac-ft, out of ground effect
