"""The physics of a deck: atmosphere, airspeeds, aerodynamic terms and tables, propulsion,
forces, and the equations of motion (:mod:`symflight.physics.eom`) compiled into a
:class:`~symflight.physics.model.Model`."""
