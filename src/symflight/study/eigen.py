"""Batched modes for studies: a re-export of :func:`symflight.analysis.modal.batch_modes`.

The implementation (eigenvalues, participation factors from the adjugate, labelling,
figures) lives in :mod:`symflight.analysis.modal`, beside the single-point :func:`symflight.modes`;
import it from there.  This module stays so that ``from symflight.study.eigen import
batch_modes`` keeps working.
"""

from __future__ import annotations

from symflight.analysis.modal import batch_modes

__all__ = ["batch_modes"]
