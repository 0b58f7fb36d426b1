# Which deck numbers move the A310's short period over the envelope, and how much: the
# exact derivatives of ω_n and ζ (and of the trim's α) with respect to the pitch damping,
# the static stability, the mass and the pitch inertia, at every trimmed point.
#
#   symflight study aircraft/studies/a310_sensitivities.yaml --out a310_sensitivities
aircraft: ../a310.yaml
name: a310_sensitivities
description: A310 short-period sensitivities over the V-H envelope
grid:
  V: {from: 120 m/s, to: 300 m/s, num: 37}
  H: {from: 0 m, to: 10000 m, step: 2500 m}
condition: {gamma: 0 deg}
outputs: [trim, modes, flying_qualities, sensitivities]
states: [V, gamma, q, alpha, H]
sensitivities:
  of: [short_period.zeta, short_period.wn, CAP, trim.alpha]
  wrt: [aero.Cm.q, aero.Cm.alpha, mass.m, mass.Iyy]
flying_qualities: {class: III, category: B}
plots:
  - {y: "d(short_period.zeta)/d(aero.Cm.q)", x: V, series: H}
  - {y: "d(short_period.wn)/d(aero.Cm.alpha)", x: V, series: H}
  - {y: "d(CAP)/d(mass.Iyy)", x: V, series: H}
