"""symflight: aircraft trim, exact linearization and dynamic-stability analysis.

The pipeline, one small module per stage::

    load_deck -> build_model -> trim -> linearize -> modes

>>> import symflight as sf
>>> deck = sf.load_deck("aircraft/a310.yaml")
>>> op = sf.trim(sf.build_model(deck), V=250, H=4000)
>>> lin = sf.linearize(op)
>>> [m.name for m in sf.modes(lin)]
['short_period', 'phugoid', 'height']
"""

from .deck import Deck, load_deck
from .errors import DeckError, StudyError, SymflightError, TrimError, UsageError
from .linear import LinearModel, linearize
from .model import Model, build_model
from .modes import Mode, modal_response, modes
from .trim import OperatingPoint, trim

__version__ = "0.1.0"

__all__ = [
    "Deck",
    "DeckError",
    "LinearModel",
    "Mode",
    "Model",
    "OperatingPoint",
    "StudyError",
    "SymflightError",
    "TrimError",
    "UsageError",
    "build_model",
    "linearize",
    "load_deck",
    "modal_response",
    "modes",
    "trim",
]
