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

from __future__ import annotations

import importlib
import sys
import types
from typing import TYPE_CHECKING, Any

from .errors import DeckError, StudyError, SymflightError, TrimError, UsageError

if TYPE_CHECKING:  # (imported on first use: `import symflight` stays cheap)
    from .deck import Deck, load_deck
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

#: public name -> the module that defines it (loaded when the name is first used)
_LAZY = {
    "Deck": "deck", "load_deck": "deck",
    "LinearModel": "linear", "linearize": "linear",
    "Model": "model", "build_model": "model",
    "Mode": "modes", "modal_response": "modes", "modes": "modes",
    "OperatingPoint": "trim", "trim": "trim",
}  # fmt: skip


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'symflight' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


class _Package(types.ModuleType):
    """``symflight.trim`` and ``symflight.modes`` are the functions, also once the submodules
    of the same names are imported (the import system then sets the package attribute)."""

    @property
    def trim(self) -> Any:
        return _function("trim")

    @trim.setter
    def trim(self, value: Any) -> None:  # the submodule: sys.modules keeps it
        pass

    @property
    def modes(self) -> Any:
        return _function("modes")

    @modes.setter
    def modes(self, value: Any) -> None:
        pass


def _function(name: str) -> Any:
    """The function ``name`` of the submodule ``name``, as it is now (imported on first use;
    then a look-up in ``sys.modules``, not an import statement: a tenth of the time)."""
    module = sys.modules.get(f"{__name__}.{name}")
    if module is None:
        module = importlib.import_module(f".{name}", __name__)
    return getattr(module, name)


sys.modules[__name__].__class__ = _Package
