"""Control laws in the loop: linear blocks (:mod:`~symflight.physics.laws.blocks`) fed
back from a model's signals to its controls, surface actuators and delays, and the
augmentation that wraps any model plug-in with them (:mod:`~symflight.physics.laws.augment`)."""

from __future__ import annotations

from symflight.physics.laws.augment import (
    LawError,
    actuator_states,
    integrator_states,
    law_states,
    with_laws,
)

__all__ = ["with_laws", "LawError", "law_states", "actuator_states", "integrator_states"]
