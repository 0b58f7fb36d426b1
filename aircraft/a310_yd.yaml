# Airbus A310 with a yaw damper, in the 6-DOF model: a copy of aircraft/a310.yaml's
# content (the course's data, which carry the lateral-directional derivatives, inertias
# and span the six_dof model reads; that deck is not changed) with the name, the model
# and control_laws edited.  The yaw rate r goes through a 2 s washout (tau*s/(tau*s + 1):
# no rudder in a steady turn) and a gain of 0.5 rad of rudder per rad/s to the rudder
# (Cn_rudder < 0, so a positive gain opposes the yaw rate).  Measured at V = 250 m/s,
# H = 4000 m (symflight linearize aircraft/a310_yd.yaml -c V=250 -c H=4000; --open-loop
# gives the bare airframe):
#   Dutch roll   bare  -0.2851 +/- 2.4120j  zeta 0.1174  wn 2.429 rad/s  zeta*wn 0.285 1/s
#                with  -0.9695 +/- 2.0792j  zeta 0.4226  wn 2.294 rad/s  zeta*wn 0.970 1/s
#   spiral       bare  -0.005478 1/s (t_half 126.5 s); with -0.004994 1/s (t_half 138.8 s):
#                a little less stable (the washout passes a little of the slow yaw rate),
#                still stable, Level 1
#   roll         bare  -1.4247 1/s; with -1.4844 1/s
#   yaw_damper   the washout's own root, -0.5900 1/s (its own mode family, not the spiral)
# The short period and phugoid are unchanged (wings level: the lateral loop is decoupled).
# Every Level is 1 (Class III, Category B) both ways; the Dutch roll's margin on
# zeta_d >= 0.08 grows from 0.037 to 0.343.
name: Airbus A310 (yaw damper)
description: Wide-body twin-jet transport, course data set
model: six_dof

mass:
  m: 120000 kg
  Iyy: 9.72e6 kg m^2
  Ixx: 5.55e6 kg m^2
  Izz: 14.51e6 kg m^2
  Ixz: -3.3e4 kg m^2

geometry:
  S: 260 m^2
  c: 6.61 m
  b: 6.61 m          # as given in the course table

aero:
  rates: {length: c, factor: 1, speed: 250 m/s}
  CL: {zero: 0, alpha: 4.982, q: -0.35, elevator: 0.435}
  CD: {zero: 0.0175, k1: 0, k2: 0.06}
  Cm: {zero: -0.025, alpha: -1.246, q: -7.5, alphadot: -2.5, elevator: -1.46}
  # lateral-directional (the 6-DOF model): p̂ = p·b/V_ref, r̂ = r·b/V_ref
  CY: {beta: -1.5, p: 0, r: 0, aileron: 0.05, rudder: 0.3}
  Cl: {beta: -1.3, p: -6.5, r: 1.45, aileron: -0.33, rudder: 0.25}
  Cn: {beta: 1.75, p: -0.75, r: -3.75, aileron: -0.125, rudder: -1}

propulsion:
  T_max: 240000 N
  rho_0: 1.225 kg/m^3
  V_0: 250 m/s
  n_V: 0
  n_rho: 1
  alpha_F: -2 deg
  x_F: 0.5 m
  z_F: 2 m

controls:
  throttle: {min: 0, max: 1}
  elevator: {min: -20 deg, max: 20 deg}
  aileron: {min: -20 deg, max: 20 deg}
  rudder: {min: -25 deg, max: 25 deg}

limits:
  alpha: {min: -10 deg, max: 20 deg}
  beta: {min: -30 deg, max: 30 deg}

flying_qualities: {class: III, category: B}

control_laws:
  yaw_damper:  # r through a washout to the rudder: the Dutch roll's damping
    from: r
    blocks: [{washout: 2.0 s}, {gain: 0.5 s}]
    to: rudder
