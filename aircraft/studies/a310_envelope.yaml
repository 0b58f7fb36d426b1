# A310 short-period sweeps of the course: ω_n and ζ of the short period against the
# airspeed for H = 0, 2000, ..., 10000 m (level flight, the deck's limits).  Points
# without a trim (too fast low down: throttle > 1; too slow high up: alpha > 20°)
# are kept in the table with their reason and leave gaps in the plots.
#
#   symflight study aircraft/studies/a310_envelope.yaml --out a310_envelope
aircraft: ../a310.yaml
name: a310_envelope
description: A310 short-period frequency and damping over the V-H envelope
grid:
  V: {from: 100 m/s, to: 300 m/s, num: 101}
  H: {from: 0 m, to: 10000 m, step: 2000 m}
condition: {gamma: 0 deg}
outputs: [trim, modes, approximations, flying_qualities]
states: [V, gamma, q, alpha, H]
flying_qualities: {class: III, category: B}
plots:
  - {y: short_period.wn, x: V, series: H}
  - {y: short_period.zeta, x: V, series: H}
  - {y: height.eigenvalue, x: V, series: H}
  - {y: fq.level, x: V, series: H, kind: scatter}
