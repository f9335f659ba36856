"""``Spectrum``: the physical eigenvalues of one wall-bounded solve and how
they were checked."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Spectrum:
    """Physical modes of the USF in a closed channel, least stable first.

    Attributes
    ----------
    eigenvalues : complex ndarray
        Kept eigenvalues ω (resolution-checked), sorted by decreasing real part.
        The mean-density mode (ω = 0) is excluded by construction.
    beta : int ndarray
        Mode number read from each eigenfunction (0: uniform T', the thermal
        relaxation mode ω = −a30).
    purity : ndarray
        Share of the eigenfunction's energy in its β (1 for an exact mode).
    reference : complex ndarray
        The L1 eigenvalue (eq. Qmat) of the identified β nearest each ω.
    relative_difference : ndarray
        |ω − reference| / max(|reference|, floor) per mode.
    crosscheck : float
        Worst ``relative_difference`` over the ``n_check`` leading modes.
    crosscheck_ok : bool
        ``crosscheck <= crosscheck_tol`` and no less stable L1 mode missing
        (``missing == 0``); a ``CrossCheckWarning`` was issued otherwise.
    missing : int
        L1 eigenvalues (resolvable β) less stable than ``eigenvalues[0]`` that
        the solve did not report (dense solves only; 0 for k-mode solves).
    rejected : int
        Eigenvalues discarded: not converged between N and N_check (resolution
        check), or an eigenfunction that is no clean single-β shape.
    drift : ndarray
        Nearest drift ratio of each kept eigenvalue (Boyd).
    """

    state: object
    method: str
    N: int
    N_check: int
    eigenvalues: np.ndarray
    beta: np.ndarray
    purity: np.ndarray
    reference: np.ndarray
    relative_difference: np.ndarray
    crosscheck: float
    crosscheck_ok: bool
    crosscheck_tol: float
    rejected: int
    drift: np.ndarray
    target: complex
    k: int | None
    missing: int = 0
    _vectors: np.ndarray = field(repr=False, default=None)
    _pencil: object = field(repr=False, default=None)
    _scale: np.ndarray = field(repr=False, default=None)

    def __len__(self) -> int:
        return int(self.eigenvalues.size)

    @property
    def leading(self) -> complex:
        """The least stable kept eigenvalue."""
        if not len(self):
            raise ValueError("no eigenvalue survived the resolution check; increase N")
        return complex(self.eigenvalues[0])

    def eigenfunction(self, i: int):
        """Callable ``ef(y)`` -> {"phi", "u", "v", "T"} of mode ``i``.

        Phase and size are fixed reproducibly: the density perturbation equals
        1 at the lower wall, φ'(−1/2) = 1, as for φ1 cos(πβ(y + 1/2)) with φ1 = 1
        (eq. analyticalSol); for the thermal β = 0 mode (φ' ≡ 0) T'(−1/2) = 1.
        Evaluation is exact polynomial interpolation (Clenshaw or barycentric)."""
        if not 0 <= i < len(self):
            raise ValueError(f"mode index i must be in [0, {len(self)}), got {i!r}")
        z = self._vectors[:, i] / self._scale[i]
        pencil = self._pencil

        def ef(y):
            scalar = np.ndim(y) == 0
            vals = pencil.evaluate(z, np.atleast_1d(y))
            return {f: (v[0, 0] if scalar else v[:, 0]) for f, v in vals.items()}

        return ef

    def to_dict(self) -> dict:
        return {
            "method": self.method, "N": self.N, "N_check": self.N_check,
            "eigenvalues": [{"re": float(w.real), "im": float(w.imag), "beta": int(b)}
                            for w, b in zip(self.eigenvalues, self.beta)],
            "crosscheck": float(self.crosscheck), "crosscheck_ok": bool(self.crosscheck_ok),
            "crosscheck_tol": float(self.crosscheck_tol), "rejected": int(self.rejected),
            "missing": int(self.missing),
        }
