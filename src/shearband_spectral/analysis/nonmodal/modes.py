"""The operator on a set of kept modes, in coordinates orthonormal in a norm.

For eigenpairs (λ_j, v_j) of the pencil A v = λ B v and the norm's factor F
(‖q‖ = ‖F z‖), let F V = Q R (QR, R upper triangular K × K, modes ordered by
decreasing Re λ).  A perturbation q = V a of the span has ‖q‖ = ‖R a‖, so
b = R a are orthonormal coordinates, in which the evolution operator is

    exp(t L)|_span = R e^{Λt} R⁻¹        and the generator is  T = R Λ R⁻¹,

upper triangular with diagonal Λ: a Schur form of the operator on the span
(Reddy & Henningson 1993; Schmid & Henningson 2001, §4.4).  Hence

    G(t) = ‖R e^{Λt} R⁻¹‖₂,   numerical abscissa = λ_max((T + Tᴴ)/2) = G'(0⁺),
    ‖(z − L)⁻¹‖ = ‖R (z − Λ)⁻¹ R⁻¹‖₂.

Speed.  Modes that cannot matter at time t are dropped exactly: with
κ = ‖R‖‖R⁻¹‖, the modes j ≥ k contribute at most κ max_{j≥k} |e^{λ_j t}|,
and G(t) ≥ |e^{λ_0 t}|, so modes with (Re λ_j − Re λ_0) t < ln(ε/κ) change G
by less than ε relative (ε = 1e-16).  Because R is triangular and the modes are
sorted, the kept part R[:, :k] e^{Λ_k t} R⁻¹[:k, :] has the norm of the k × K
matrix R[:k, :k] e^{Λ_k t} R⁻¹[:k, :].
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

DROP_EPS = 1e-16
MAX_CONDITION = 1e12


@dataclass
class ModalBasis:
    """Kept eigenpairs of one pencil in one norm (see the module docstring)."""

    lam: np.ndarray              # (K,) sorted by decreasing real part
    V: np.ndarray                # (n, K) eigenvectors in the pencil's unknowns
    R: np.ndarray                # (K, K) upper triangular
    pencil: object
    norm: object
    labels: dict = field(default_factory=dict)
    _Rinv: np.ndarray = field(default=None, repr=False)
    _condition: float = field(default=None, repr=False)
    F: np.ndarray = field(default=None, repr=False)
    _real: object = field(default=None, repr=False)

    @classmethod
    def from_modes(cls, pencil, norm, lam, V, F=None, labels=None) -> "ModalBasis":
        lam = np.asarray(lam, dtype=complex)
        V = np.asarray(V)
        if V.ndim != 2 or V.shape[1] != lam.size:
            raise ValueError(f"V must have one column per eigenvalue, got {V.shape} for {lam.size} eigenvalues")
        if not lam.size:
            raise ValueError("no modes to expand in: the kept set is empty (increase N or change modes)")
        order = np.lexsort((-lam.imag, -lam.real))
        lam, V = lam[order], V[:, order]
        labels = {k: np.asarray(v)[order] for k, v in (labels or {}).items()}
        F = norm.factor(pencil) if F is None else F
        FV = F @ V
        R = np.linalg.qr(FV, mode="r")
        d = np.abs(np.diag(R))
        if np.min(d) <= np.max(d) / MAX_CONDITION:
            raise ArithmeticError(f"the kept eigenvectors are numerically dependent in the {norm.name} norm "
                                  f"(diag(R) ratio {np.min(d) / np.max(d):.3g}): a defective or spurious set")
        return cls(lam, V, R, pencil, norm, labels, F=F)

    # ---- structure ---------------------------------------------------------------------
    @property
    def size(self) -> int:
        return int(self.lam.size)

    @property
    def Rinv(self) -> np.ndarray:
        if self._Rinv is None:
            self._Rinv = sla.solve_triangular(self.R, np.eye(self.size, dtype=self.R.dtype), check_finite=False)
        return self._Rinv

    @property
    def condition(self) -> float:
        """κ = ‖R‖₂‖R⁻¹‖₂: how far the kept modes are from orthogonal."""
        if self._condition is None:
            self._condition = float(np.linalg.norm(self.R, 2) * np.linalg.norm(self.Rinv, 2))
        return self._condition

    def operator(self) -> np.ndarray:
        """T = R Λ R⁻¹: the operator on the span in orthonormal coordinates."""
        return (self.R * self.lam[None, :]) @ self.Rinv

    def numerical_abscissa(self) -> float:
        """max Re ⟨b, T b⟩ over unit b: the initial growth rate G'(0⁺)."""
        T = self.operator()
        return float(np.linalg.eigvalsh(0.5 * (T + T.conj().T))[-1])

    def eigenvalue_condition(self, j: int = 0) -> float:
        """‖v_j‖‖w_j‖/|w_jᴴ v_j| in this norm (1 for a normal operator): the
        constant that G(t) e^{−Re λ_j t} tends to when mode j alone survives."""
        e = np.zeros(self.size)
        e[j] = 1.0
        right = self.R @ e
        left = self.Rinv.conj().T @ e
        return float(np.linalg.norm(right) * np.linalg.norm(left) / abs(np.vdot(left, right)))

    def time_grid(self, n: int = 300) -> np.ndarray:
        """0 and log-spaced times from 1e-3 of the fastest kept rate to the time
        after which G(t) <= κ e^{Re λ0 t} < 1e-3 (so a stable maximum lies
        inside); an unstable or neutral leading mode ends at 50/|λ0| (or 1e6)."""
        fast = max(np.max(np.abs(self.lam)), 1e-300)
        slow = self.lam[0].real
        end = np.log(1e3 * max(self.condition, 1.0)) / -slow if slow < 0 else 50.0 / max(abs(self.lam[0]), 1e-6)
        end = max(end, 10.0 / fast)
        return np.concatenate([[0.0], np.geomspace(1e-3 / fast, end, n - 1)])

    # ---- evolution ---------------------------------------------------------------------
    def _kept(self, t: float) -> int:
        if t == 0:
            return self.size
        slack = np.log(DROP_EPS / self.condition)
        rel = (self.lam.real - self.lam[0].real) * t
        return int(max(1, np.count_nonzero(rel >= slack)))

    def propagator(self, t: float) -> np.ndarray:
        """The k × K rows of R e^{Λt} R⁻¹ that carry its norm (see module docstring)."""
        k = self._kept(t)
        with np.errstate(over="raise"):
            ex = np.exp(self.lam[:k] * t)
        return (self.R[:k, :k] * ex[None, :]) @ self.Rinv[:k, :]

    def growth(self, t) -> np.ndarray:
        """G(t) = ‖exp(tL)‖ on the span, for each t ≥ 0."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.empty(t.size)
        real = self.real_form()
        for i, ti in enumerate(t):
            P = self.propagator(ti) if real is None else real.propagator(ti, self._kept(ti))
            out[i] = _largest_singular_value(P)
        return out

    def real_form(self):
        """The same span in a real basis when the operator is real (k_x = 0)
        and the kept set is closed under conjugation, else None: real SVDs
        are about four times cheaper than complex ones."""
        if self._real is None:
            self._real = _RealForm.build(self) or False
        return self._real or None

    def optimal(self, t: float):
        """(G, a0, a_t): the optimal initial perturbation for time t and its
        response, as expansion coefficients on the kept modes (q = V a);
        ‖q(0)‖ = 1 and ‖q(t)‖ = G in this norm."""
        k = self._kept(t)
        P = self.propagator(t)
        U, s, Wh = np.linalg.svd(P)
        b0 = Wh[0].conj()
        a0 = self.Rinv @ b0
        at = np.zeros(self.size, dtype=complex)
        at[:k] = np.exp(self.lam[:k] * t) * a0[:k]
        return float(s[0]), a0, at

    def fields(self, a):
        """Callable y -> {"phi","u","v","T"} of the perturbation V a."""
        z = self.V @ np.asarray(a)
        pencil = self.pencil

        def ef(y):
            scalar = np.ndim(y) == 0
            vals = pencil.evaluate(z, np.atleast_1d(y))
            return {f: (v[0, 0] if scalar else v[:, 0]) for f, v in vals.items()}

        return ef

    def resolvent_norm(self, z) -> np.ndarray:
        """‖(z − L)⁻¹‖ on the span for each z (dense SVD per point)."""
        z = np.atleast_1d(np.asarray(z, dtype=complex))
        out = np.empty(z.size)
        for i, zi in enumerate(z):
            out[i] = sla.svdvals((self.R / (zi - self.lam)[None, :]) @ self.Rinv, check_finite=False)[0]
        return out


def _largest_singular_value(P: np.ndarray) -> float:
    """σ_max of a k × K matrix (k ≤ K) as the square root of the largest
    eigenvalue of P Pᴴ: the largest eigenvalue of the Gram matrix is
    relatively accurate to round-off (only the small singular values lose
    digits by squaring), and the selected-eigenvalue solver is three times
    faster than an SVD."""
    C = P @ P.conj().T
    k = C.shape[0]
    try:
        top = sla.eigh(C, eigvals_only=True, subset_by_index=[k - 1, k - 1], check_finite=False, driver="evx")[0]
    except np.linalg.LinAlgError:          # LAPACK's bisection gave up: the SVD always converges
        return float(sla.svdvals(P, check_finite=False)[0])
    return float(np.sqrt(max(top, 0.0)))


@dataclass
class _RealForm:
    """Real basis [Re v, Im v] of conjugate pairs (Re v of real modes):
    the generator is block diagonal, 2 × 2 blocks [[a, b], [−b, a]] for
    λ = a + ib, and R_r e^{Λ_r t} R_r⁻¹ has the singular values of R e^{Λt} R⁻¹."""

    R: np.ndarray
    Rinv: np.ndarray
    a: np.ndarray          # Re λ per column
    b: np.ndarray          # Im λ of the pair (0 for real modes); sign: + on the Re-column
    pair: np.ndarray       # +1: first column of a pair, −1: second, 0: real mode

    @classmethod
    def build(cls, basis):
        if basis.pencil is None:
            return None
        A, B = basis.pencil.A, basis.pencil.B
        data = [m.data if hasattr(m, "data") and not isinstance(m, np.ndarray) else m for m in (A, B)]
        if any(np.iscomplexobj(d) for d in data) or basis.F is None:
            return None
        lam, V = basis.lam, basis.V
        cols, a, b, pair = [], [], [], []
        j, K = 0, lam.size
        while j < K:
            w = lam[j]
            if w.imag == 0:
                v = V[:, j]
                v = v * (abs(v[np.argmax(np.abs(v))]) / v[np.argmax(np.abs(v))])
                if np.max(np.abs(v.imag)) > 1e-8 * np.max(np.abs(v)):
                    return None
                cols.append(v.real)
                a.append(w.real); b.append(0.0); pair.append(0)
                j += 1
            elif j + 1 < K and lam[j + 1] == np.conj(w) and w.imag > 0:
                cols += [V[:, j].real, V[:, j].imag]
                a += [w.real, w.real]; b += [w.imag, w.imag]; pair += [1, -1]
                j += 2
            else:
                return None
        R = np.linalg.qr(basis.F @ np.column_stack(cols), mode="r")
        Rinv = sla.solve_triangular(R, np.eye(K), check_finite=False)
        return cls(R, Rinv, np.array(a), np.array(b), np.array(pair))

    def propagator(self, t: float, k: int) -> np.ndarray:
        if k < self.a.size and self.pair[k] == -1:
            k += 1                                    # never split a conjugate pair
        with np.errstate(over="raise"):
            g = np.exp(self.a[:k] * t)
        c, s = g * np.cos(self.b[:k] * t), g * np.sin(self.b[:k] * t)
        Rk = self.R[:k, :k]
        out = Rk * c[None, :]
        first = np.nonzero(self.pair[:k] == 1)[0]
        # [x y] [[c, s], [−s, c]]: new x = c x − s y, new y = s x + c y
        out[:, first] -= Rk[:, first + 1] * s[first][None, :]
        out[:, first + 1] += Rk[:, first] * s[first][None, :]
        return out @ self.Rinv[:k, :]
