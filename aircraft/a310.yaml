# Airbus A310 — data of the flight-mechanics course (SI; rate
# derivatives per the k = 1, V* = V_ref convention: q̂ = q·c/V_ref).
name: Airbus A310
description: Wide-body twin-jet transport, course data set
model: longitudinal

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
