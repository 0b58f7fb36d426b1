# Mirage height mode: the real root s_1 against the airspeed for seven altitudes, as in
# the course's figure.  With the deck's thrust (T_max 40 kN at sea level, falling with
# density) level flight is possible up to about 11000 m only; the course's figure assumes
# the thrust is there, so this study lifts the throttle limit (the height mode depends on
# n_rho, n_V and L/D, not on how much thrust is left).  Remove the `set` line to see the
# points the real engine cannot trim ("needs throttle ... (max 1)").
#
#   symflight study aircraft/studies/mirage_height_mode.yaml --out mirage_height_mode
aircraft: ../mirage.yaml
name: mirage_height_mode
description: Mirage height-mode root s_1 vs V, seven altitudes
set: {controls.throttle.max: 8}
grid:
  V: {from: 100 m/s, to: 350 m/s, step: 5 m/s}
  H: [0 m, 3000 m, 6000 m, 9000 m, 11000 m, 12000 m, 15000 m]
condition: {gamma: 0}
outputs: [trim, modes, approximations, flying_qualities]
plots:
  - {y: height.eigenvalue, x: V, series: H}
  - y: [height.eigenvalue, approx.height.eigenvalue]
    x: V
    where: {H: 6000 m}
    title: "Mirage at 6000 m: height-mode root, exact and closed form"
