# VANT — a 20 kg fixed-wing UAV (course data; rates in the k = 1, V* = V_ref convention).
name: VANT
description: 20 kg fixed-wing UAV, propeller driven, course data set
model: longitudinal

mass:
  m: 20 kg
  Iyy: 3.881 kg m^2
  Ixx: 1.05 kg m^2
  Izz: 4.512 kg m^2
  Ixz: 0.1497 kg m^2

geometry:
  S: 0.883 m^2
  c: 0.355 m
  b: 2.486 m

aero:
  rates: {length: c, factor: 1, speed: 33 m/s}
  CL: {zero: 0.3606, alpha: 4.8677, q: 3.14375, elevator: 0.4424}
  CD: {zero: 0.08, k1: -0.0629, k2: 0.0985}
  Cm: {zero: -0.0062, alpha: -0.9402, q: -8.5771, alphadot: -2.63405, elevator: -1.5521}
  # lateral-directional (the 6-DOF model): p̂ = p·b/V_ref, r̂ = r·b/V_ref
  CY: {beta: -0.1305, p: 0, r: 0.05935, aileron: 0, rudder: 0.0968}
  Cl: {beta: -0.0684, p: -0.23295, r: 0.0583, aileron: -0.167, rudder: 0.0128}
  Cn: {beta: 0.0399, p: -0.0384, r: -0.0579, aileron: 0.0109, rudder: -0.0501}

propulsion:
  T_max: 43.4145 N
  rho_0: 1.225 kg/m^3
  V_0: 33 m/s
  n_V: -1
  n_rho: 0.75
  alpha_F: 0 deg
  x_F: 0 m
  z_F: 0 m

controls:
  throttle: {min: 0, max: 1}
  elevator: {min: -20 deg, max: 20 deg}
  aileron: {min: -20 deg, max: 20 deg}
  rudder: {min: -25 deg, max: 25 deg}

limits:
  alpha: {min: -10 deg, max: 20 deg}
  beta: {min: -30 deg, max: 30 deg}

flying_qualities: {class: I, category: B}
