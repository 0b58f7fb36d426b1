# Golden study (tests/test_golden.py): the A310 on a small V-H grid, crossed with three
# cases so that the table holds converged points, climbs and both kinds of failure
# ("needs throttle ... (max 1)" at high speed, "needs alpha ... (limit 3°)" with a
# lowered alpha limit), with every output group.  Regenerate its golden table only on
# purpose: python tests/golden/regenerate.py (see its docstring).
aircraft: ../../aircraft/a310.yaml
name: study_small
description: golden A310 study (grid x cases, all outputs, trim failures)
grid:
  V: {from: 150 m/s, to: 300 m/s, num: 4}
  H: [0 m, 6000 m]
cases:
  - {name: level, gamma: 0 deg, limits.alpha.max: 20 deg}
  - {name: climb, gamma: 3 deg, limits.alpha.max: 20 deg}
  - {name: low_alpha_limit, gamma: 0 deg, limits.alpha.max: 3 deg}
outputs: [trim, linear, modes, approximations, flying_qualities]
table: csv
