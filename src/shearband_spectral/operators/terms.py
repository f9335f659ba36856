"""The k_x = 0 USF operator as numbers per (equation, field, order) slot.

There is no hand-written registry any more: every term is generated from the
one statement of the equations (``equations.statement``), and the slots below
are the USF case of ``equations.evaluate.linear_terms`` at k_x = 0 — what L1
(eq. Qmat), the a_ij (eq. ai) and the boundary determinant are built from.
Fields are ordered (φ', u', v', T').
"""
from ..equations.evaluate import slot_coefficients
from ..equations.statement import FIELDS

INDEX = {name: i for i, name in enumerate(FIELDS)}

__all__ = ["FIELDS", "INDEX", "slot_coefficients"]
