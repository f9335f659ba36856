"""The wall-bounded operator of eq. Loperator as a Dedalus v3 eigenvalue problem.

An independent third discretization (next to ``ultraspherical`` and
``collocation``): Dedalus parses the equations, builds its own sparse
ultraspherical tau matrices, and we only read the eigenpairs back.  The
physics is not restated here: the right-hand side of every equation is
assembled term by term from ``terms.active_terms(state)``, each term as
``c_<name> * dy^order(field)`` with ``c_<name>`` a Dedalus parameter (a
0-dimensional field holding coefficient × H^-2 if diffusive), so a switched-off
effect is simply absent from the problem.

Formulation (y ∈ [−1/2, 1/2], Chebyshev T in x = 2y)::

    omega*phi - RHS_phi + tau_c0 + lift1(tau_c1, -1) + lift1(tau_c2, -2) = 0
    omega*u   - RHS_u   + lift2(tau_u1, -1) + lift2(tau_u2, -2) = 0     (same for v, T)
    u(∓1/2) = v(∓1/2) = 0,   dy(T)(∓1/2) = 0,   integ(phi) = 0

with lift_K the tau lifted to the top modes of the derivative basis C^(K)
(K = 1 for continuity, 2 for the others), u', v', T' of degree N (N + 1
coefficients) and φ' of degree N − 2 (N − 1 coefficients).

Why these taus and bases (the two ω = 0 eigenvalues of the naive problem).
With every field of degree N and no tau in continuity, L has a two-dimensional
kernel and Dedalus returns ω = 0 twice:

* the mean-density mode: φ' = const with the uniform T' balancing it.  The
  walls conserve mass, d/dt ∫φ' dy = −φ0 [v'] = 0, so every ω ≠ 0 mode has
  ∫φ' = 0 and this "mode" is a change of base state, not a perturbation.
  Gauge: a constant tau ``tau_c0`` in continuity (it absorbs the C^(1)_0 row)
  plus the extra equation ``integ(phi) = 0`` -- the pressure-gauge pattern of
  the Dedalus incompressible examples.  Dropping that row loses nothing:
  its content, ω∫φ' + φ0[v'] = 0, follows from the kept rows.
* a spurious density mode: continuity holds no derivative of φ', which is
  pressure-like (it enters momentum through ∂φ'/∂y only).  With equal order,
  continuity in C^(1) has N + 1 rows but φ0 ∂v'/∂y (degree N − 1) reaches
  only rows 0..N − 1: the top row of L is empty for every state, L is
  singular and a null vector made of the top density coefficient appears at
  ω = 0.  We give φ' two degrees fewer (the P_N–P_{N−2} pair of Stokes
  solvers, as in ``operators.collocation``/``ultraspherical``) and let two
  taus absorb the two top C^(1) rows of continuity.  The unknowns and rows
  then balance field by field, and the only density without a discrete
  gradient is the constant, which the gauge already removed.

This is, row for row, the pencil of ``operators.ultraspherical`` (which drops
continuity's row 0 and top two rows and builds the walls into the basis):
the finite spectrum has exactly 4N − 5 eigenvalues, no ω = 0 and no spurious
mode; the 16 tau/boundary rows give infinite eigenvalues that are discarded.

Eigen-solves.  ``sparse=True`` is Dedalus's ``solve_sparse`` (shift-invert
ARPACK about ``sigma``).  For the dense solve the default ``algorithm=
"shift-invert"`` takes Dedalus's matrices (``L_min``, ``M_min``, built with
``solver.build_matrices``, the same call ``solve_dense`` makes) and solves
W = (L + σM)^{-1}(−M) as ``solvers.eig`` does: Dedalus's ``solve_dense`` runs QZ
on (L, −M), whose backward error is relative to ‖L‖ ~ N^4 and costs the slow
leading modes digits: measured on the six leading modes, 3e-11 to 7e-10
relative at N = 48–96 for H ≤ 50 and 1e-8 to 3e-8 for (0.6, 0.9, 1000) at
N = 96–144 -- beyond the 1e-9 we require -- against 1e-13 to 2e-11 for
shift-invert.  ``algorithm="qz"`` uses ``solve_dense`` itself.

Shifts.  A shift that *is* an eigenvalue (the L1 dominant ω passed as
``target``, as ``analysis.dominant`` does) makes L + σM singular to round-off;
the shift-inverted operator's norm ~1/|ω − σ| then swamps its neighbours
(measured 1e-6 to 1e-3 relative errors on modes 2–6 of the H = 1000 state).
σ is therefore moved by a relative 1e-6 (``SHIFT_NUDGE``) before factorising.

Reading eigenvectors.  Dedalus's eigenvectors are in its subsystem layout
and its ChebyshevT coefficients are orthonormal-scaled (c_n ↔ s_n T_n with
s_0 = 1/√π, s_n = √(2/π)).  The positions of each field are found once with a
probe vector and the scales by transforming unit coefficient vectors, so
``DedalusModes.evaluate`` is a plain Clenshaw sum of T_n(2y) at any y.

Mixed sizes.  Dedalus 3.0.5 converts a Chebyshev series to a basis of larger
size with a square (input-size) matrix.  That is right as a top-left block
of an equation (the assembler places it in the leading rows; the missing
rows are zero), but an operator of the larger size applied to such a block
afterwards fails with a dimension mismatch -- as happened with the Dufour term
switched off, when ``c*phi + c*phi`` (size N − 1) was first summed with a
size-N + 1 term in C^(1) and that sum then converted to C^(2).  Dedalus
rebuilds the conversions from the order of the sums (explicit ``Convert``s
are dropped when it reinitialises the expressions), so each equation is
summed starting from its lift terms: every partial sum is already in the
equation's final basis C^(K) of size N + 1, and each φ'-term is converted
there in a single step.  The agreement with ``operators.ultraspherical`` to
~1e-13 (tests/test_dedalus.py, every effect switched off in turn) checks
these blocks.

Precision settings.  Dedalus drops NCC expansions whose amplitude is below
``ncc_cutoff`` (default 1e-6, absolute) and matrix entries below
``entry_cutoff`` (1e-12, absolute).  A diffusive coefficient × H^-2 is ~1e-7
at H = 1000, so the defaults silently delete the viscous terms of wide
channels; both cutoffs are set to 0 here.  Instead each profile's own
transform round-off (coefficients below 4 eps of its largest) is zeroed before
Dedalus sees it: a relative cut at the precision the profile has anyway, where
the absolute default cut physics (with 0, every round-off mode got a product
matrix, O(N²) sparse work: 20 of 40 s at N = 96).

Reuse.  A ``DedalusForm`` (problem + solver) is built once per (N, names of
the active terms) and cached; a new state only sets the parameter fields and
rebuilds the matrices (skipped when the values are unchanged).

Quiet.  Dedalus installs a stdout handler on the root logger and sets the root
level to 0 when first imported.  ``import_dedalus`` removes that handler,
restores the root level and sets Dedalus's loggers to WARNING, so its records
go through ordinary ``logging`` and nothing is printed (anything written to
stdout during the import itself is captured and re-logged as a warning).
``OMP_NUM_THREADS`` defaults to 1 before the import, as Dedalus asks.  Dedalus is imported
lazily: ``import shearband_spectral`` does not load it.
"""
from __future__ import annotations

import contextlib
import importlib
import io
import logging
import os
import sys
from collections import OrderedDict

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sparse
import scipy.sparse.linalg as spla
from numpy.polynomial import chebyshev as C

from ..equations.evaluate import linear_terms
from ..equations.statement import FIELDS_3D
from .pencil import FIELDS, check_kx, check_kz, check_N, spanwise_wall_order, wall_ratio
from .shift_invert import nearest_eigenpairs
from .walls import boundary_coefficients, has_wall_rows

# scripts/setup.sh builds Dedalus with the system OpenMPI's mpicc; mpi4py >= 4.1 loads the first libmpi it
# finds, and an MPICH wheel in the same environment (pulled in by another package) made it pick the MPICH
# ABI, which that build cannot import ("mpi4py.MPI.Datatype size changed")
MPI_ABI = "openmpi"
INSTALL_HINT = "Dedalus is not installed; run `bash scripts/setup.sh` (builds dedalus==3.0.5 with CC=mpicc)"
DEDALUS_LOG_LEVEL = logging.WARNING
DEFAULT_K = 10
CACHE_SIZE = 8
WALL_FIELDS = {"u": 0, "v": 0, "T": 1}        # BC derivative order: Dirichlet, Dirichlet, Neumann
LIFT_LEVEL = {"phi": 1, "u": 2, "v": 2, "w": 2, "T": 2}

logger = logging.getLogger(__name__)


class DedalusNotInstalledError(ImportError):
    """Dedalus (an optional dependency) could not be imported."""


_quieted = False


def _quiet_dedalus(root_level=None) -> None:
    """Remove Dedalus's root stdout handler (once) and put its loggers at
    ``DEDALUS_LOG_LEVEL`` unless the application configured them."""
    global _quieted
    root = logging.getLogger()
    if not _quieted:
        dlog = sys.modules.get("dedalus.tools.logging")
        handler = getattr(dlog, "stdout_handler", None)
        if handler is not None and handler in root.handlers:
            root.removeHandler(handler)
        if root_level is not None:
            root.setLevel(root_level)
        elif root.level == logging.NOTSET:      # what Dedalus set: back to Python's default
            root.setLevel(logging.WARNING)
        _quieted = True
    names = {"dedalus"} | {m.rsplit(".", 1)[-1] for m in list(sys.modules) if m.startswith("dedalus.")}
    for name in names:
        lg = logging.getLogger(name)
        if lg.level == logging.NOTSET:
            lg.setLevel(DEDALUS_LOG_LEVEL)


def import_dedalus():
    """``dedalus.public`` imported quietly; ``DedalusNotInstalledError`` (an
    ImportError) naming the install step when it is unavailable."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ.setdefault("MPI4PY_MPIABI", MPI_ABI)
    fresh = sys.modules.get("dedalus") is None or "dedalus.public" not in sys.modules
    root = logging.getLogger()
    level, handlers = root.level, list(root.handlers)
    captured = io.StringIO()
    try:
        with contextlib.redirect_stdout(captured):
            d3 = importlib.import_module("dedalus.public")
    except ImportError as exc:
        raise DedalusNotInstalledError(f"{INSTALL_HINT} ({exc})") from exc
    finally:
        if fresh:   # undo what a (possibly partial) first import did to the root logger
            for h in list(root.handlers):
                if h not in handlers:
                    root.removeHandler(h)
            root.setLevel(level)
    _quiet_dedalus(level if fresh else None)
    text = captured.getvalue().strip()
    if text:
        logger.warning("Dedalus import: %s", text)
    return d3


def _chebyshev_scale(dist, basis) -> np.ndarray:
    """Per-mode factor s_n with Dedalus coefficient c_n ↔ s_n T_n(2y), measured
    by transforming unit coefficient vectors (Dedalus's ChebyshevT is
    orthonormal: s = 1/√π, √(2/π), ...)."""
    M = basis.size
    f = dist.Field(bases=basis)
    vals = np.empty((M, M), dtype=complex)
    for n in range(M):
        f["c"] = 0
        f["c"][n] = 1
        vals[:, n] = f["g"]
    x = 2.0 * np.real(dist.local_grid(basis)).ravel()
    A = np.linalg.solve(C.chebvander(x, M - 1), vals)
    s = np.real(np.diag(A)).copy()
    off = A - np.diag(np.diag(A))
    if np.max(np.abs(off)) > 1e-10 * np.max(np.abs(s)):
        raise RuntimeError("unexpected Dedalus Chebyshev coefficient convention")
    return s


def _signature(t) -> tuple:
    """What fixes a term's place in the Dedalus problem (not its value)."""
    return (t.name, t.equation, t.field, t.kx_power, t.y_order, not t.constant, t.kz_power)


def _parameter_name(i: int, sig) -> str:
    name, eq, field, b, n, _, bz = sig
    return f"c{i}_{name}_{field}_in_{eq}_k{b}z{bz}y{n}"


NCC_ROUNDOFF = 4 * np.finfo(float).eps     # see ``DedalusForm.set_state``


class DedalusForm:
    """The Dedalus EVP for one N, one k_x structure and one set of terms (see
    module doc)."""

    def __init__(self, N: int, terms, *, naive: bool = False, streamwise: bool = False, flux_wall: bool = False,
                 spanwise: bool = False, w_wall: int = 0, wall_rows: tuple = ()):
        """``terms``: the state's ``equations.linear_terms`` (their signatures
        fix the problem; values are set by ``set_state``).  ``streamwise``:
        the k_x ≠ 0 structure (no gauge, φ' unconstrained); ``spanwise``: with
        w' (wall condition of derivative order ``w_wall``) and the k_z terms
        (φ' unconstrained).  ``naive=True`` builds the equal-order, ungauged
        k_x = 0 problem (every field of degree N, no tau in continuity, no
        ∫φ' = 0) for diagnostics: it has the two ω = 0 eigenvalues described
        in the module docstring."""
        d3 = import_dedalus()
        self.naive = bool(naive)
        self.streamwise = bool(streamwise)
        self.spanwise = bool(spanwise)
        if self.naive and (self.streamwise or self.spanwise):
            raise ValueError("the naive diagnostic problem exists at k_x = k_z = 0 only")
        gauge = not (naive or streamwise or spanwise)
        self.N = N
        fields = self.field_names = FIELDS_3D if spanwise else FIELDS
        wall_fields = dict(WALL_FIELDS, w=int(w_wall)) if spanwise else WALL_FIELDS
        self.signatures = tuple(_signature(t) for t in terms if streamwise or t.kx_power == 0)
        coord = self.coord = d3.Coordinate("y")
        dist = self.dist = d3.Distributor(coord, dtype=np.complex128)
        bounds = (-0.5, 0.5)
        ybasis = d3.Chebyshev(coord, size=N + 1, bounds=bounds)
        pbasis = ybasis if naive else d3.Chebyshev(coord, size=N - 1, bounds=bounds)
        bases = self.bases = {name: (pbasis if name == "phi" else ybasis) for name in fields}
        f = self.fields = {name: dist.Field(name=name, bases=bases[name]) for name in fields}
        omega = dist.Field(name="omega")
        dy = lambda A: d3.Differentiate(A, coord)  # noqa: E731
        # every equation lives in C^(K) of the full size N + 1 (see "Mixed
        # sizes" in the module doc for the order of the sums below)
        eq_basis = {name: ybasis.derivative_basis(LIFT_LEVEL[name]) for name in fields}

        self.params = OrderedDict()
        rhs = {name: [] for name in fields}
        for i, sig in enumerate(self.signatures):
            _, eq, field, _, order, profile, _ = sig
            # a profile is an NCC on the basis of the field it multiplies (a
            # smaller-basis NCC times a larger-basis field fails to convert in 3.0.5)
            c = self.params[sig] = dist.Field(name=_parameter_name(i, sig),
                                              bases=bases[field] if profile else None)
            expr = f[field]
            for _ in range(order):
                expr = dy(expr)
            rhs[eq].append(c * expr)

        taus = {name: (dist.Field(name=f"tau_{name}1"), dist.Field(name=f"tau_{name}2")) for name in fields}
        tau_gauge = dist.Field(name="tau_gauge")
        tau_fields = [name for name in fields if not (naive and name == "phi")]
        variables = [f[name] for name in fields] + [x for name in tau_fields for x in taus[name]]
        if gauge:
            variables.append(tau_gauge)
        problem = d3.EVP(variables, eigenvalue=omega)
        for name in fields:
            lb = eq_basis[name]
            if name in tau_fields:   # first: the partial sums are in C^(K), size N + 1, from the start
                eq = d3.Lift(taus[name][0], lb, -1) + d3.Lift(taus[name][1], lb, -2)
                if name == "phi" and gauge:
                    eq = eq + tau_gauge
                eq = eq + omega * f[name]
            else:
                eq = omega * f[name]
            for term in rhs[name]:
                eq = eq - term
            problem.add_equation((eq, 0))
        # zero heat flux at the walls: ∂T'/∂y + r ∂φ'/∂y = 0 (r = μ/κ, set by set_state);
        # each wall value interpolated on its own basis, then summed (scalars)
        self.flux_wall = bool(flux_wall)
        self.wall_ratio = dist.Field(name="wall_ratio") if self.flux_wall else None
        # Robin walls (Johnson–Jackson): row field r at wall s gets Σ_g c_val f_g + c_slope ∂f_g/∂y
        # with one scalar parameter per nonzero coefficient (``wall_rows``: their signatures)
        self.wall_rows = tuple(wall_rows)
        self.wall_params = OrderedDict((key, dist.Field(name=f"wall_{key[0]}_{'lo' if key[1] < 0 else 'hi'}_"
                                                           f"{key[2]}_{key[3]}")) for key in self.wall_rows)
        rows_of = {}
        for key in self.wall_rows:
            rows_of.setdefault((key[0], key[1]), []).append(key)
        for (r, side_sign), keys in rows_of.items():
            bc = None
            for key in keys:
                g, order = key[2], key[3]
                expr = f[g] if order == 0 else dy(f[g])
                term = self.wall_params[key] * d3.Interpolate(expr, coord, side_sign / 2.0)
                bc = term if bc is None else bc + term
            problem.add_equation((bc, 0))
        for name, order in wall_fields.items():
            if any(r == name for r, _ in rows_of):
                continue
            expr = f[name] if order == 0 else dy(f[name])
            for side in (-0.5, 0.5):
                bc = d3.Interpolate(expr, coord, side)
                if name == "T" and self.flux_wall:
                    bc = bc + self.wall_ratio * d3.Interpolate(dy(f["phi"]), coord, side)
                problem.add_equation((bc, 0))
        if gauge:
            problem.add_equation((d3.Integrate(f["phi"], coord), 0))
        self.problem = problem
        self.solver = problem.build_solver(ncc_cutoff=0.0, entry_cutoff=0.0)
        self.subproblem = self.solver.subproblems[0]
        self.scale = {name: _chebyshev_scale(dist, bases[name]) for name in fields}
        self.values = None            # parameter values the current matrices were built with
        self._index = None
        # exact count of finite eigenvalues: zero-mean φ' of degree N-2 (naive:
        # any φ' of degree N; k_x ≠ 0: any φ' of degree N-2), and u', v', T' of
        # degree N minus two wall conditions each
        self.n_finite = (N + 1 if naive else (N - 1 if streamwise or spanwise else N - 2)) \
            + (len(fields) - 1) * (N - 1)

    # ---- parameters and matrices -------------------------------------------------
    def set_state(self, state, kx: float = 0.0, kz: float = 0.0) -> None:
        """Put the state's coefficients at wavenumbers (k_x, k_z) into the
        parameters; rebuild the matrices if they changed."""
        terms = {_signature(t): t for t in linear_terms(state, spanwise=self.spanwise)
                 if self.streamwise or t.kx_power == 0}
        if tuple(terms) != self.signatures:
            raise ValueError("the state's linear terms do not match this Dedalus form")
        if (kx != 0) != self.streamwise:
            raise ValueError(f"kx={kx!r} does not fit this {'streamwise' if self.streamwise else 'k_x = 0'} form")
        if kz != 0 and not self.spanwise:
            raise ValueError(f"kz={kz!r} needs the spanwise form")
        values = []
        for sig, t in terms.items():
            factor = (1j * kx) ** t.kx_power * (1j * kz) ** t.kz_power
            if t.constant:
                values.append(complex(factor * t.coefficient))
            else:
                grid = np.real(self.dist.local_grid(self.bases[t.field])).ravel()
                values.append(tuple(np.asarray(factor * t.coefficient(grid), dtype=complex)))
        ratio = 0.0 if self.wall_rows else wall_ratio(state)
        if bool(ratio) != self.flux_wall:
            raise ValueError("the state's thermal wall does not match this Dedalus form")
        wall = wall_parameters(state, self.spanwise) if self.wall_rows else {}
        if tuple(wall) != self.wall_rows:
            raise ValueError("the state's wall conditions do not match this Dedalus form")
        values = tuple(values) + ((complex(ratio),) if self.flux_wall else ()) + tuple(complex(v) for v in wall.values())
        if values == self.values and hasattr(self.subproblem, "L_min"):
            return
        for sig, value in zip(self.signatures, values):
            fld = self.params[sig]
            fld["g"] = np.asarray(value) if isinstance(value, tuple) else value
            if isinstance(value, tuple):
                # the transform leaves round-off in every Chebyshev coefficient of a profile (of
                # u0 = y, exactly linear, all N + 1); with ncc_cutoff = 0 Dedalus then builds a
                # product matrix for each (O(N²) sparse work: 20 s of a 40 s solve at N = 96).
                # Coefficients at the transform's round-off relative to the profile's largest add
                # nothing a double can hold to the term: they are zeroed, the rest kept exactly
                c = fld["c"]
                c[np.abs(c) <= NCC_ROUNDOFF * np.max(np.abs(c))] = 0.0
                fld["c"] = c
        if self.flux_wall:
            self.wall_ratio["g"] = ratio
        for key, v in wall.items():
            self.wall_params[key]["g"] = v
        self.solver.build_matrices([self.subproblem], ["M", "L"])
        self.values = values
        if self._index is None:
            self._index = self._layout()
        self.field_scale = {"phi": float(state.phi), "u": 1.0, "v": 1.0, "w": 1.0, "T": float(state.T0)}

    def _layout(self) -> dict:
        """Positions of each field's Dedalus coefficients in an eigenvector
        (the subsystem's gather order), found with a probe: coefficient j of
        field i is set to the exact label (i + 1) * 100000 + j + 1."""
        state = self.solver.state
        for var in state:
            var["c"] = 0
        labels = {}
        for i, name in enumerate(self.field_names):
            fld = self.fields[name]
            labels[name] = (i + 1) * 100000 + np.arange(fld["c"].size) + 1
            fld["c"] = labels[name]
        probe = np.real(self.subproblem.subsystems[0].gather(state)).copy()
        for var in state:
            var["c"] = 0
        where = {float(v): j for j, v in enumerate(probe)}
        return {name: np.array([where[float(v)] for v in labels[name]]) for name in self.field_names}

    @property
    def size(self) -> int:
        return self.subproblem.pre_right.shape[0]

    # ---- eigen-solves ------------------------------------------------------------
    def eigs_dense(self, sigma=0.0, algorithm="shift-invert"):
        sp = self.subproblem
        if algorithm == "qz":
            self.solver.solve_dense(sp)
            lam, Z = self.solver.eigenvalues, self.solver.eigenvectors
            keep = np.isfinite(lam)
            lam, Z = lam[keep], Z[:, keep]
            if lam.size > self.n_finite:       # QZ's "infinite" ones that came out finite
                keep = np.sort(np.argsort(np.abs(lam), kind="stable")[:self.n_finite])
                lam, Z = lam[keep], Z[:, keep]
            return lam, Z
        if algorithm != "shift-invert":
            raise ValueError(f"algorithm must be 'shift-invert' or 'qz', got {algorithm!r}")
        A, B, c = self._equilibrated()
        A, B = A.toarray(), B.toarray()
        if np.isrealobj(sigma) and not (A.imag.any() or B.imag.any()):
            A, B = A.real, B.real          # the problem is real: real LAPACK, ~4x faster
        lu = sla.lu_factor(A - sigma * B, check_finite=True)
        nu, V = sla.eig(sla.lu_solve(lu, B), check_finite=False)
        # the tau and boundary rows of B are zero: their ν vanish (ω = ∞)
        keep = np.sort(np.argsort(-np.abs(nu), kind="stable")[:self.n_finite])
        nu, V = nu[keep], V[:, keep]
        ok = nu != 0
        return sigma + 1.0 / nu[ok], sp.pre_right @ (c[:, None] * V[:, ok])

    def eigs_sparse(self, k, sigma=0.0):
        """The k eigenpairs nearest σ: sparse LU of the equilibrated L + σM and
        ARPACK on its shift-inverted operator (Dedalus's own ``solve_sparse``
        runs the same iteration on the unscaled matrices)."""
        n = self.subproblem.pre_right.shape[1]
        if k >= n - 1:
            raise ValueError(f"k={k} must be smaller than the problem size minus one ({n - 1}); use the dense solve")
        A, B, c = self._equilibrated()
        dtype = complex
        lu = spla.splu((A.astype(dtype) - sigma * B.astype(dtype)).tocsc())
        Bc = B.astype(dtype).tocsr()
        W = spla.LinearOperator((n, n), matvec=lambda x: lu.solve(Bc @ x), dtype=dtype)
        v0 = np.cos(np.arange(n) + 1.0).astype(dtype)        # reproducible ARPACK start

        def finish(nu, V):
            ok = np.abs(nu) > 0
            return sigma + 1.0 / nu[ok], self.subproblem.pre_right @ (c[:, None] * V[:, ok])
        return nearest_eigenpairs(W, k, sigma, v0, lambda: self.eigs_dense(sigma), finish)

    def _equilibrated(self):
        """(A', B', c): Dedalus's L and −M with their unknowns scaled by the
        natural size of their field (φ0 for φ', T0 for T', 1 otherwise) and
        every row by its largest entry; z = c · z'.  Without it a dilute state
        (T'/φ' ~ 1e8 within one mode) loses most of its digits."""
        sp_ = self.subproblem
        full = np.ones(self.size)
        for name, idx in self._index.items():
            full[idx] = self.field_scale[name]
        c = np.abs(sp_.pre_right.T @ full)           # pre_right is a permutation
        A = sp_.L_min.tocsr() @ sparse.diags(c)
        B = (-sp_.M_min).tocsr() @ sparse.diags(c)
        big = np.maximum(abs(A).max(axis=1).toarray().ravel(), abs(B).max(axis=1).toarray().ravel())
        R = sparse.diags(1.0 / np.where(big > 0, big, 1.0))
        return (R @ A).tocsr(), (R @ B).tocsr(), c

    # ---- real space ----------------------------------------------------------------
    def coefficients(self, Z) -> dict:
        """Chebyshev-T coefficients (in x = 2y) of each field, shape (M_f, m)."""
        Z = np.asarray(Z).reshape(self.size, -1)
        return {name: self.scale[name][:, None] * Z[self._index[name]] for name in self.field_names}


class DedalusModes:
    """What ``solve`` needs from a discretization: ``N`` and ``evaluate``."""

    method = "dedalus"

    def __init__(self, form: DedalusForm):
        self.N = form.N
        self.size = form.size
        self._coefficients = form.coefficients

    def coefficients(self, Z) -> dict:
        """Chebyshev-T coefficients (in x = 2y) of each field, shape (M_f, m)."""
        return self._coefficients(Z)

    def evaluate(self, Z, y) -> dict:
        """Fields (φ', u', v', T') at points ``y`` for eigenvector(s) ``Z``
        (shape (size,) or (size, m)); arrays of shape (len(y), m)."""
        x = 2.0 * np.atleast_1d(np.asarray(y, dtype=float))
        coeffs = self._coefficients(Z)
        return {name: C.chebval(x, c).T.reshape(x.size, -1) for name, c in coeffs.items()}


SHIFT_NUDGE = 1e-6


def _off_eigenvalue(sigma):
    """σ(1 + 1e-6) in the real part: never factorise exactly at an eigenvalue
    (see "Shifts" in the module docstring)."""
    sigma = complex(sigma)
    out = sigma + SHIFT_NUDGE * abs(sigma)
    return out.real if out.imag == 0 else out


_CACHE: "OrderedDict[tuple, DedalusForm]" = OrderedDict()


def dedalus_form(state, N: int, kx: float = 0.0, kz: float = 0.0) -> DedalusForm:
    """The cached Dedalus problem for (N, wavenumber structure, the state's
    term signatures), with the state's coefficients at (k_x, k_z) loaded."""
    streamwise, spanwise = kx != 0, kz != 0
    terms = linear_terms(state, spanwise=spanwise)
    rows = tuple(wall_parameters(state, spanwise)) if has_wall_rows(state) else ()
    flux = False if rows else bool(wall_ratio(state))
    w_wall = spanwise_wall_order(state) if spanwise else 0
    key = (N, streamwise, spanwise, w_wall, flux, rows,
           tuple(_signature(t) for t in terms if streamwise or t.kx_power == 0))
    form = _CACHE.get(key)
    if form is None:
        form = DedalusForm(N, terms, streamwise=streamwise, flux_wall=flux, spanwise=spanwise, w_wall=w_wall,
                           wall_rows=rows)
        _CACHE[key] = form
        while len(_CACHE) > CACHE_SIZE:
            _CACHE.popitem(last=False)
    else:
        _CACHE.move_to_end(key)
    form.set_state(state, kx, kz)
    return form


def wall_parameters(state, spanwise: bool) -> "OrderedDict[tuple, float]":
    """{(row field, s, field, derivative order): coefficient} of the linearized
    Robin walls (``operators.walls``), nonzero entries only, in a fixed order."""
    out = OrderedDict()
    for (r, side), coefs in sorted(boundary_coefficients(state, spanwise).items(), key=lambda kv: (kv[0][0], kv[0][1])):
        for g in sorted(coefs):
            for order, c in enumerate(coefs[g]):
                if c != 0:
                    out[(r, side, g, order)] = float(c)
    return out


def clear_cache() -> None:
    _CACHE.clear()


def dedalus_eigs(state, N: int, k: int | None = None, sigma=0.0, sparse: bool = False,
                 algorithm: str = "shift-invert", kx: float = 0.0, kz: float = 0.0):
    """Eigenpairs of the linear operator about ``state`` at wavenumbers (k_x, k_z) by Dedalus.

    Returns ``(modes, lam, Z)``: ``modes`` has ``N`` and ``evaluate(Z, y)``;
    ``lam`` the finite eigenvalues; ``Z`` the matching eigenvectors (columns,
    Dedalus's coefficient layout).  Dense (``sparse=False``): every finite
    eigenvalue (``k`` is ignored).  Sparse: the ``k`` (default 10) nearest
    ``sigma`` by Dedalus's ``solve_sparse``."""
    import_dedalus()            # first: a missing Dedalus is reported even with a warm cache
    N = check_N(N)
    kx, kz = check_kx(kx), check_kz(kz)
    if hasattr(state, "scalar") and not state.scalar:
        raise ValueError(f"the wall-bounded operator needs a single state (scalar phi, e, H), got shape {state.shape}")
    form = dedalus_form(state, N, kx, kz)
    sigma = _off_eigenvalue(sigma)
    if sparse:
        lam, Z = form.eigs_sparse(DEFAULT_K if k is None else int(k), sigma)
    else:
        lam, Z = form.eigs_dense(sigma, algorithm)
    return DedalusModes(form), lam, Z
