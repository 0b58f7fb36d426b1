# Golden 6-DOF study (tests/test_golden.py): the A310 in level turns and sideslips on the
# body model, with every output group.  Regenerate only on purpose (regenerate.py).
aircraft: ../../aircraft/a310.yaml
name: study_a310_6dof_turns
description: golden A310 6-DOF study (turns and sideslips)
model: six_dof
grid:
  V: [180 m/s, 240 m/s]
  H: [3000 m]
cases:
  - {name: turn, phi: 30 deg, beta: 0 deg}
  - {name: sideslip, phi: 0 deg, beta: 4 deg}
outputs: [trim, linear, modes, approximations, flying_qualities]
table: csv
