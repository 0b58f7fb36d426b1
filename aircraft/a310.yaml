# Airbus A310 — longitudinal data of the flight-mechanics course (SI; rate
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

limits:
  alpha: {min: -10 deg, max: 20 deg}

flying_qualities: {class: III, category: B}
