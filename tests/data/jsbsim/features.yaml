# the deck features of issue 19 the imported decks use (tests/test_import_jsbsim.py)
name: features
model: six_dof
mass: {m: 2000 slug, Ixx: 5e5 slug ft^2, Iyy: 1e6 slug ft^2, Izz: 1.4e6 slug ft^2, Ixz: 0 slug ft^2}
geometry: {S: 1000.0 ft^2, b: 90.0 ft, c: 12.0 ft}
atmosphere: {model: jsbsim, altitude: geometric}
aero:
  axes: wind
  rates: {length: c, factor: 2, speed: airspeed}
  reference: {x: -10.0 in, y: 0.0 in, z: -2.0 in}
  functions:
    k:
      terms: {table: {table: {breakpoints: {h_b_mac: [0.0, 1.0]}, data: [0.9, 1.0], clamp: true}}}
  CL: {terms: {CL0: {value: 0.2, times: {k: 1}}, CLa: {value: 5.0, times: {alpha: 1}}}}
  CD: {terms: {CD0: {value: 0.02}, CDi: {value: 0.04, times: {CL_squared: 1}}}}
  Cm: {terms: {Cma: {value: -1.0, times: {alpha: 1}}, Cmde: {value: -1.0, times: {elevator: 1}}, Cmq: {value: -10.0, times: {q_hat: 1}}}}
  CY: {terms: {CYb: {value: -1.0, times: {beta: 1}}}}
  Cl: {terms: {Clb: {value: -0.1, times: {beta: 1}}, Clp: {value: -0.4, times: {p_hat: 1}}}}
  Cn: {terms: {Cnb: {value: 0.1, times: {beta: 1}}, Cnr: {value: -0.3, times: {r_hat: 1}}}}
propulsion:
  steady_turbine:
    milthrust: 20000 lbf
    count: 2
    idle: {breakpoints: {Mach: [0.0, 1.0]}, data: [0.05, 0.0], clamp: true}
    military: {breakpoints: {Mach: [0.0, 1.0]}, data: [1.0, 0.8], clamp: true}
controls:
  throttle: {min: 0, max: 1}
  h_b_mac: {min: 0, max: 100, value: 10}
