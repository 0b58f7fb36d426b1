# Golden study (tests/test_golden.py): the Mirage with seeded Monte Carlo samples of the
# mass (the `samples` path), crossed with a small grid, every output group.  Regenerate
# its golden table only on purpose: python tests/golden/regenerate.py.
aircraft: ../../aircraft/mirage.yaml
name: study_mirage_samples
description: golden Mirage study (3 seeded samples of mass.m)
set: {aero.Cm.alphadot: 0}
grid:
  V: [200 m/s, 250 m/s]
  H: [0 m, 3000 m]
samples:
  num: 3
  seed: 20240611
  vary:
    mass.m: {dist: normal, rel: 0.05}
outputs: [trim, linear, modes, approximations, flying_qualities]
flying_qualities: {class: IV, category: A}
table: csv
