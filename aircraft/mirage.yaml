# Dassault Mirage — delta-wing fighter (course data; rates in the k = 1, V* = V_ref convention).
name: Mirage
description: Delta-wing fighter, course data set
model: longitudinal

mass:
  m: 7400 kg
  Iyy: 5.4e4 kg m^2
  Ixx: 0.9e4 kg m^2
  Izz: 6e4 kg m^2
  Ixz: 1.8e3 kg m^2

geometry:
  S: 36 m^2
  c: 5.25 m
  b: 5.25 m          # as given in the course table

aero:
  rates: {length: c, factor: 1, speed: 250 m/s}
  CL: {zero: 0, alpha: 2.204, q: 0, elevator: 0.7}
  CD: {zero: 0.015, k1: 0, k2: 0.4}
  Cm: {zero: 0, alpha: -0.17, q: -0.2, alphadot: -0.225, elevator: -0.45}
  # lateral-directional (the 6-DOF model): p̂ = p·b/V_ref, r̂ = r·b/V_ref
  CY: {beta: -0.6, p: 0, r: 0, aileron: 0.01, rudder: 0.075}
  Cl: {beta: 0, p: -0.125, r: 0.03, aileron: -0.30, rudder: 0.018}
  Cn: {beta: 0.15, p: 0.0275, r: -0.35, aileron: 0, rudder: -0.085}

propulsion:
  T_max: 40000 N
  rho_0: 1.225 kg/m^3
  V_0: 100 m/s
  n_V: 0
  n_rho: 1
  alpha_F: 0 deg
  x_F: 0 m
  z_F: 0 m

controls:
  throttle: {min: 0, max: 1}
  elevator: {min: -20 deg, max: 20 deg}
  aileron: {min: -20 deg, max: 20 deg}
  rudder: {min: -25 deg, max: 25 deg}

limits:
  alpha: {min: -10 deg, max: 25 deg}
  beta: {min: -30 deg, max: 30 deg}

flying_qualities: {class: IV, category: A}
