"""Analyses of a model: flight conditions, trim, exact linearization, modes, validity,
sensitivities, inverse design, time responses and CI checks."""
