# The JSBSim 737, imported (aircraft/jsbsim/737.yaml), over its envelope: Mach 0.30 to its
# Mmo of 0.82 and sea level to 40 000 ft (geometric, JSBSim's standard atmosphere),
# wings-level trims of the 6-DOF model, its modes and the MIL-F-8785C Levels of a Class III
# airplane in cruise (Category B).  Clean and out of ground effect: the held controls at
# their deck values (flaps, gear, speedbrake and spoilers retracted).  The FCS is bypassed,
# so the Dutch roll is the bare airframe's: JSBSim's own 737 flies with a yaw damper.
#
# The slow corner high up has no trim: the lift table (CLalpha) peaks at alpha = 0.23 rad
# (13.2°), so below that speed no angle of attack carries the weight (the trims reach
# 13.1°); those points are kept in the table with their reason and leave gaps in the plots.
# The aerodynamics and the engine are JSBSim's piecewise-linear tables, and the modes show
# their breakpoints: the drag rise (CDmach) starting at Mach 0.79 damps the phugoid, the
# thrust tables' Mach breakpoints (0.2, 0.4, 0.6) and the pitch tables' at alpha = 0 put
# kinks in the phugoid and the short period.
#
#   symflight study aircraft/studies/737_envelope.yaml --out 737_envelope
aircraft: ../jsbsim/737.yaml
name: 737_envelope
description: JSBSim 737 (imported) modes and MIL-F-8785C Levels over Mach and altitude
grid:
  Mach: {from: 0.3, to: 0.82, step: 0.02}
  H: {from: 0 ft, to: 40000 ft, step: 5000 ft}
outputs: [trim, modes, flying_qualities]
flying_qualities: {class: III, category: B}
plots:
  - {y: alpha, x: Mach, series: H, yunit: deg}
  - {y: throttle, x: Mach, series: H}
  - {y: short_period.wn, x: Mach, series: H}
  - {y: short_period.zeta, x: Mach, series: H}
  - {y: phugoid.zeta, x: Mach, series: H}
  - {y: dutch_roll.wn, x: Mach, series: H}
  - {y: dutch_roll.zeta, x: Mach, series: H}
  - {y: roll.time_to_half, x: Mach, series: H}
  - {y: spiral.eigenvalue, x: Mach, series: H}
  - {y: fq.level, x: Mach, series: H, kind: scatter}
