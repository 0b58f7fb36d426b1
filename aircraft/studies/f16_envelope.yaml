# The Stevens & Lewis F-16 over its envelope: speed and altitude, wings-level trims of the
# 6-DOF model with the turbine (power lag) state, the lateral modes and the MIL-F-8785C
# Levels (Class IV, Category A).  Without its flight-control system the F-16 at
# x_cg = 0.35 c is statically unstable in pitch (a divergent real root where the short
# period would be), so its short-period criteria are not assessed and the maps show the
# lateral-directional Levels, which it meets unaugmented only in parts of the envelope.
#
#   symflight study aircraft/studies/f16_envelope.yaml --out f16_envelope
aircraft: ../f16.yaml
name: f16_envelope
description: F-16 lateral-directional modes and Levels over speed and altitude
grid:
  V: {from: 300 ft/s, to: 900 ft/s, num: 25}
  H: [0 ft, 10000 ft, 20000 ft, 30000 ft, 40000 ft]
outputs: [trim, modes, flying_qualities]
plots:
  - {y: dutch_roll.zeta, x: V, series: H}
  - {y: dutch_roll.wn, x: V, series: H}
  - {y: roll.time_to_half, x: V, series: H}
  - {y: fq.dutch_roll, x: V, series: H, kind: scatter}
