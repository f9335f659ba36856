"""``solve``: the wall-bounded eigenproblem of a base state, checked.

Every solve

1. computes at N and at a second resolution N_check and keeps the eigenvalues
   that agree to within max(resolution_tol, the method's round-off floor)
   (``solvers.resolution``);
2. labels every kept mode — at k_x = 0 an L1 mode with its β or a wall mode
   (``solvers.families``, β read off the eigenfunction by ``identify``), its
   parity; at k_x ≠ 0 stationary or travelling (``solvers.symmetry``);
3. cross-checks it: at k_x = 0 against the exact spectrum (L1 and the boundary
   determinant), at k_x ≠ 0 against a second discretization solved at the same
   N; and counts the reference modes less stable than the reported leading
   one that the solve lacks;
4. recovers such missing modes (shift-invert at each; a finer grid when their
   β needs one) or refuses with ``UnresolvedModesError``: a more stable mode is
   never returned as the leading one.

A check that still fails is marked (``crosscheck_ok``) and warned about.
"""
from __future__ import annotations

import warnings
from collections import OrderedDict

import numpy as np

from .._validation import positive_int
from ..operators.collocation import collocation_family
from ..operators.pencil import check_kx, check_kz, check_N
from ..operators.reduced import dispersion_parts
from ..operators.shift_invert import nearest
from ..operators.ultraspherical import ultraspherical_family
from .eig import dense_eigs, dense_eigvals, sparse_eigs
from .families import match, missing as missing_exact, resolvable_beta
from .identify import identify_modes
from .resolution import drift_ratios, roundoff_floor
from .spectrum import Spectrum
from .symmetry import parity as parity_of, streamwise_class

FAMILIES = {"ultraspherical": ultraspherical_family, "collocation": collocation_family}
DEDALUS_METHODS = ("dedalus", "dedalus-sparse")
METHODS = tuple(FAMILIES) + DEDALUS_METHODS
# the largest N a solve refines to on its own: the banded sparse path scales
# to N = 4096; the dense ones (collocation, Dedalus) cost O(N^3) and stop earlier
MAX_REFINE = {"ultraspherical": 4096, "collocation": 768, "dedalus": 768, "dedalus-sparse": 1536}
MATCH_TOL = 1e-6           # relative distance within which a mode *is* a reference mode
SECOND_METHOD = {"ultraspherical": "collocation", "collocation": "ultraspherical",
                 "dedalus": "ultraspherical", "dedalus-sparse": "ultraspherical"}


class CrossCheckWarning(UserWarning):
    """A solve disagrees with its reference (exact spectrum, second method)."""


class UnresolvedModesError(ValueError):
    """Reference modes less stable than the leading one could not be resolved:
    the solve refuses rather than report a more stable mode as leading."""


def rate_scale(state) -> float:
    """The spectrum's natural rate a30 = f5 √T0 / φ0 (thermal relaxation of a
    uniform T'; of the reference USF for a non-uniform base state), used to
    judge |ω| near 0 on an absolute footing."""
    if hasattr(state, "reference_usf"):
        state = state.reference_usf()
    return float(dispersion_parts(state, 1)["a30"])


def minimum_N(beta: int) -> int:
    """Smallest Chebyshev degree that resolves mode β to near round-off
    (about 2.5 points per half-wavelength beyond a base of 24)."""
    return int(np.ceil(24 + 2.5 * beta))


def critical_layer_N(state, kx: float, kz: float = 0.0) -> int:
    """The least Chebyshev degree that puts two points across the thinnest
    layer of a (k_x, k_z) ≠ 0 mode (the interior spacing is about π/(2N)):
    the viscous critical layer δ = (ν/k_x)^{1/3}, ν = η/(φ0 H²), and the
    spanwise decay length 1/|k_z| of a wall layer; below it no such mode is
    resolved."""
    if kx == 0 and kz == 0:
        return 8
    delta = np.inf
    if kx != 0:
        nu = float(state.eta / state.phi) / float(state.H) ** 2
        delta = (nu / abs(kx)) ** (1.0 / 3.0)
    if kz != 0:
        delta = min(delta, 1.0 / abs(kz))
    return int(np.ceil(max(24.0, np.pi / delta)))


def _check_state(state):
    from ..equations.base_flow import ChannelProfile
    from ..physics.base_state import USF
    if not isinstance(state, (USF, ChannelProfile)):
        raise ValueError(f"state must be a USF or a ChannelProfile, got {type(state).__name__}")
    if not state.scalar:
        raise ValueError(f"solve needs a single state (scalar phi, e, H), got shape {state.shape}")


def _effective_degree(c, tol: float = 1e-13) -> int:
    """Degree of a Chebyshev series after dropping trailing coefficients below
    ``tol`` relative to its largest (round-off of a converged profile)."""
    a = np.abs(np.asarray(c, dtype=float))
    keep = np.nonzero(a > tol * max(a.max(), 1e-300))[0]
    return int(keep[-1]) if keep.size else 0


def _uniform(state) -> bool:
    from ..physics.base_state import USF
    return isinstance(state, USF)


# the largest dense (collocation) pencil whose k-mode eigenvalues are taken from its whole spectrum
DENSE_REFERENCE_MAX = 1500


def _eigs(method, state, N, k, sigma, kx, kz=0.0, vectors=True):
    """(modes, eigenvalues, eigenvectors) of one discretization (eigenvectors
    None when not ``vectors``: the check grid and the reference need only the
    eigenvalues, and a dense solve without vectors costs about half)."""
    if method in DEDALUS_METHODS:
        from ..operators.dedalus_form import dedalus_eigs  # imports Dedalus lazily
        modes, lam, Z = dedalus_eigs(state, N, k=k, sigma=sigma, kx=kx, kz=kz,
                                     sparse=(method == "dedalus-sparse" or k is not None))
        modes.field_scale = {"phi": float(state.phi), "u": 1.0, "v": 1.0, "w": 1.0, "T": float(state.T0)}
        return modes, lam, Z
    pencil = family(method, state, N, streamwise=(kx != 0), spanwise=(kz != 0)).pencil(kx, kz)
    if k is None and not vectors:
        return pencil, dense_eigvals(pencil, sigma), None
    if not pencil.sparse and not vectors and k is not None and pencil.size <= DENSE_REFERENCE_MAX:
        # a dense pencil (collocation) of moderate size: ARPACK needs thousands of dense solves for tens
        # of modes (measured: 2.7 s against 1.7 s for the whole spectrum at size 972, 7.7 s against
        # 4.7 s at 1460); the k eigenvalues nearest σ, as ARPACK's LM of 1/(ω − σ) would give, taken
        # from the whole spectrum.  Larger ones stay with ARPACK (the O(n³) whole spectrum: 20 s at 2350)
        lam = dense_eigvals(pencil, sigma)
        return pencil, lam[nearest(lam, sigma, k)], None
    lam, Z = dense_eigs(pencil, sigma) if k is None else sparse_eigs(pencil, k, sigma)
    return pencil, lam, Z


_FAMILY_CACHE: "OrderedDict[tuple, object]" = OrderedDict()


def family(method: str, state, N: int, streamwise: bool, spanwise: bool = False):
    """The assembled wavenumber-polynomial parts for (method, state, N), cached:
    the resolution check, recoveries and sweeps reuse one assembly."""
    shape = (method, N, bool(streamwise), bool(spanwise))
    key = ((*shape, float(state.phi), float(state.e), float(state.H), state.model, state.effects,
            state.thermal_wall, getattr(state, "spanwise_wall", "no-slip")) if _uniform(state)
           else (*shape, id(state)))
    hit = _FAMILY_CACHE.get(key)
    if hit is None or hit[0] is not state and not _uniform(state):
        hit = _FAMILY_CACHE[key] = (state, FAMILIES[method](state, N, streamwise=streamwise, spanwise=spanwise))
        while len(_FAMILY_CACHE) > 16:
            _FAMILY_CACHE.popitem(last=False)
    else:
        _FAMILY_CACHE.move_to_end(key)
    return hit[1]


def _sorted(lam, Z=None):
    order = np.lexsort((-lam.imag, -lam.real))
    return (lam[order], Z[:, order]) if Z is not None else lam[order]


# a rejected eigenvalue that N_check reproduces to this relative drift is a
# physical mode converging slowly, not a spurious one (those drift by O(1))
CONVERGING_DRIFT = 1e-3
# refinements (each N -> N_check, 1.5x) a solve makes on its own for such a mode before it refuses
MAX_LEADER_REFINEMENTS = 3


def _resolved(method, state, N, N2, k, sigma, kx, tol, drift_floor, kz=0.0, vectors=True, converging=False):
    """Eigenpairs at N that the N2 computation reproduces (eigenvectors None
    when not ``vectors``).  With ``converging`` also the rejected eigenvalues
    that N2 reproduces to ``CONVERGING_DRIFT`` (with their drifts): physical
    modes this grid does not resolve to ``tol``."""
    modes, lam, Z = _eigs(method, state, N, k, sigma, kx, kz, vectors)
    _, mu, _ = _eigs(method, state, N2, None if k is None else k + 4, sigma, kx, kz, vectors=False)
    if Z is None:
        lam = _sorted(lam)
    else:
        lam, Z = _sorted(lam, Z)
    _, near = drift_ratios(lam, _sorted(mu), drift_floor)
    keep = near <= tol
    out = (modes, lam[keep], None if Z is None else Z[:, keep], near[keep], int(np.count_nonzero(~keep)))
    if converging:
        slow = ~keep & (near <= CONVERGING_DRIFT)
        out += ((lam[slow], near[slow]),)
    return out


def _unresolved_leaders(slow, lam, floor, n_check):
    """The slowly converging eigenvalues (physical, not yet resolved) less
    stable than the leading resolved one — reporting that one as leading
    would be wrong — and the number of those between the leading and the
    n_check-th resolved one (the list of leading modes skips them)."""
    cand, drift = slow
    order = np.sort(lam.real)[::-1]
    lead = order[0] if order.size else -np.inf
    bar = order[min(n_check, order.size) - 1] if order.size else -np.inf
    sel = cand.real > lead + floor
    between = int(np.count_nonzero((cand.real > bar + floor) & ~sel))
    return cand[sel], drift[sel], between


def _shift(target, scale):
    """The shift, never exactly on an eigenvalue: an LU singular to round-off
    (a target equal to an exact ω, σ = 0 on the neutral curve) ruins the
    neighbouring modes.  Default: a little to the unstable side of the neutral
    line, where the leading modes of the USF lie."""
    sigma = 1e-3 * scale if target is None else complex(target)
    sigma = complex(sigma) + 1e-7 * max(abs(sigma), scale)
    return sigma.real if sigma.imag == 0 else sigma


def solve(state, N: int = 64, method: str = "ultraspherical", k: int | None = None, target=None, *,
          kx: float = 0.0, kz: float = 0.0, N_check: int | None = None, resolution_tol: float = 1e-8,
          crosscheck_tol: float = 1e-8, n_check: int = 6, recover: bool = True,
          crosscheck: bool = True, min_purity=None, _refinements: int = 0) -> Spectrum:
    """Eigenvalues of the wall-bounded problem (eq. matevp, and its k_x ≠ 0
    generalisation) for a USF, resolution-checked, labelled and cross-checked.

    Parameters
    ----------
    state : USF
        A single base state.
    N : int
        Chebyshev degree (N + 1 nodes or coefficients), at least 8.
    method : {"ultraspherical", "collocation", "dedalus", "dedalus-sparse"}
        Discretization (see ``operators``); the Dedalus paths need Dedalus.
    k : int, optional
        Compute only the k modes nearest ``target`` (sparse shift-invert);
        default: the whole spectrum (dense).
    target : complex, optional
        Shift σ (default 1e-3 a30, just on the unstable side of the neutral line).
    kx : float
        Streamwise wavenumber (perturbations ∝ exp(i k_x x + ω t)); 0 is the
        paper's streamwise-independent problem.
    kz : float
        Spanwise wavenumber (perturbations ∝ exp(i k_z z), with the spanwise
        velocity w'): d = 3 only; 0 is the in-plane problem.
    N_check : int, optional
        Second resolution of the resolution check (default N + max(8, N // 2)).
    resolution_tol : float
        Largest nearest-drift ratio kept (raised to the method's round-off
        floor at N_check where that is larger, ``resolution.roundoff_floor``).
    crosscheck_tol : float
        Largest relative difference to the reference on the ``n_check``
        leading modes before a ``CrossCheckWarning``; also the matching
        tolerance of the family labels.
    recover : bool
        Recover missing reference modes (shift-invert, finer grid) instead of
        reporting them missing; if they cannot be recovered the solve raises
        ``UnresolvedModesError``.
    crosscheck : bool
        k_x ≠ 0 or k_z ≠ 0 only: also solve with a second discretization (the reference).
    min_purity : ignored
        Accepted for compatibility; no resolved mode is dropped for its shape.
    """
    _check_state(state)
    if method not in METHODS:
        raise ValueError(f"method must be one of {list(METHODS)}, got {method!r}")
    N = check_N(N)
    kx, kz = check_kx(kx), check_kz(kz)
    if kz != 0:
        from ..equations.evaluate import check_spanwise
        check_spanwise(state)
    N2 = check_N(N_check if N_check is not None else N + max(8, N // 2), "N_check")
    if N2 <= N:
        raise ValueError(f"N_check must exceed N={N}, got {N2}")
    if k is not None:
        k = positive_int("k", k, minimum=1)
    n_check = positive_int("n_check", n_check, minimum=1)
    from ..operators.supremum import ill_posed
    if _uniform(state) and bool(ill_posed(state)):
        raise ValueError(f"the linear problem is ill-posed at {state!r}: a diffusivity of the operator is negative "
                         "(e.g. kappa < 0 in the kinetic variant near its no-USF boundary); its growth rates rise "
                         "without bound with resolution, so no grid has a leading mode to report")
    if not _uniform(state):
        degree = max(_effective_degree(p.coefficients) for p in state.profiles.values())
        if N < degree:
            # the operator's coefficients would be truncated to degree N: the spectrum of another base state,
            # and the resolution check (N against N_check, both truncated) cannot tell
            raise ValueError(f"N={N} is below the base profile's Chebyshev degree {degree} (coefficients above "
                             f"1e-13 of the largest): its coefficients would be truncated; use N >= {degree}")
    if (kx != 0 or kz != 0) and N < critical_layer_N(state, kx, kz):
        raise ValueError(f"N={N} is too small for (kx, kz)=({kx:g}, {kz:g}) at H={float(state.H):g}: the "
                         f"critical layer (ν/k_x)^(1/3) and the spanwise layer 1/|k_z| need "
                         f"N >= {critical_layer_N(state, kx, kz)}")
    scale = rate_scale(state)
    floor = 1e-6 * scale          # |ω| below this is judged absolutely in the cross-check
    drift_floor = floor           # the same floor in the resolution check: a kept mode is resolved to
                                  # resolution_tol on the scale it is cross-checked on
    sigma = _shift(target, scale)
    drift_tol = max(float(resolution_tol), roundoff_floor(method, N2))
    kk = None if k is None else k + max(4, k // 2)
    modes, lam, Z, near, rejected, slow = _resolved(method, state, N, N2, kk, sigma, kx, drift_tol, drift_floor, kz,
                                                    converging=True)
    notes: list = []
    # the exact families (L1 or L1(β, k_z), and the wall modes) exist: k_x = 0 about the USF, and
    # at k_z ≠ 0 with stress-free spanwise walls (the cos/sin separation)
    exact = kx == 0 and _uniform(state) and (kz == 0 or getattr(state, "spanwise_wall", "") == "stress-free")
    # without an exact reference (a non-uniform base state, k_x or k_z != 0 off the exact family) a physical mode
    # the grid does not yet resolve would be lost silently: both discretizations reject it alike.  (With the
    # exact spectrum every L1 mode and wall mode is accounted for below, accumulating families included.)
    leaders, leader_drift, between = (_unresolved_leaders(slow, lam, floor, n_check) if not exact
                                      else (np.empty(0), np.empty(0), 0))
    if between:
        notes.append(f"{between} physical mode(s) between the leading resolved one and the {n_check}th converge "
                     f"but are not resolved to {drift_tol:.0e} at N={N}: left out of the list (a finer N has them)")
    if leaders.size:
        # a physical mode less stable than every resolved one, not yet resolved to drift_tol at N: the resolved
        # leading mode is not the leading mode.  Refine (N -> N_check) while the path allows, else refuse.
        why = (f"{leaders.size} mode(s) less stable than the leading resolved one are not resolved at N={N} "
               f"(e.g. {complex(leaders[0]):.6g}, drift {float(leader_drift[0]):.1e} > {drift_tol:.1e})")
        if recover and N2 <= MAX_REFINE[method] and _refinements < MAX_LEADER_REFINEMENTS:
            spec = solve(state, N2, method, k, target, kx=kx, kz=kz, resolution_tol=resolution_tol,
                         crosscheck_tol=crosscheck_tol, n_check=n_check, recover=True, crosscheck=crosscheck,
                         _refinements=_refinements + 1)
            spec.notes = [f"refined from N={N} to N={N2}: {why}"] + spec.notes
            spec.N_requested = N
            return spec
        if recover:
            raise UnresolvedModesError(f"{method} solve of {state!r}, kx={kx:g}, kz={kz:g}: {why}, after "
                                       f"{_refinements} refinement(s) (at most {MAX_LEADER_REFINEMENTS}, and N <= "
                                       f"{MAX_REFINE[method]} on this path); solve at a larger N")
    # identity (which exact mode is it?) is judged more loosely than accuracy
    # (how close is it?): a mode 1e-7 off its L1 value is that mode, inaccurate
    ctx = dict(method=method, state=state, N=N, N2=N2, sigma=sigma, kx=kx, kz=kz, drift_tol=drift_tol, exact=exact,
               drift_floor=drift_floor, floor=floor, tol=float(crosscheck_tol), k=k,
               match_tol=max(MATCH_TOL, 100.0 * float(crosscheck_tol)))
    labels = _labels(ctx, modes, lam, Z)
    if exact:
        miss, at_acc = missing_exact(state, lam, N, ctx["match_tol"], floor, kz)
        reference_name = "exact: L1 + boundary determinant" if kz == 0 else \
            "exact: L1(beta, kz) + the wall modes (stress-free spanwise walls)"
    else:
        ref_lam, reference_name = _method_reference(ctx) if crosscheck else (None, "none")
        miss, at_acc = _missing_from(ref_lam, lam, ctx["match_tol"], floor), False
        labels = _compare(labels, lam, ref_lam, floor)
    if k is not None and lam.size > k:          # the k kept modes nearest the target
        sel = np.sort(np.argsort(np.abs(lam - sigma), kind="stable")[:k])
        lam, Z, near = lam[sel], Z[:, sel], near[sel]
        labels = {key: v[sel] for key, v in labels.items()}
    if k is not None:
        miss = _inside_window(miss, lam, sigma)
    if miss and recover:
        need = max((minimum_N(b) for _, b in miss if b is not None and b > resolvable_beta(N)), default=0)
        if exact and not at_acc and N < need <= MAX_REFINE[method]:
            # a missing mode's β needs a finer grid: solve there (no shift at N can resolve it)
            spec = solve(state, need, method, k, target, kx=kx, kz=kz, resolution_tol=resolution_tol,
                         crosscheck_tol=crosscheck_tol, n_check=n_check, recover=True, crosscheck=crosscheck)
            top = max(b for _, b in miss if b is not None)
            spec.notes = [f"refined from N={N} to N={need}: mode beta={top} needs it"] + spec.notes
            spec.N_requested = N
            return spec
        lam, Z, near, labels, miss, got = _recover(ctx, modes, lam, Z, near, labels, miss)
        if got:
            notes.append(f"recovered {got} missing mode(s) by shift-invert at N={N}")
        if miss or at_acc:
            raise UnresolvedModesError(_refusal(state, method, N, kx, miss, at_acc, kz))
    rel = labels["relative_difference"]
    worst = float(np.max(rel[:n_check])) if lam.size else np.inf
    if not exact and not crosscheck:
        worst = np.nan
    nmiss = len(miss) + int(at_acc) + int(leaders.size)       # leaders: only when not recovering
    ok = bool(lam.size and (worst <= crosscheck_tol or (not exact and not crosscheck)) and nmiss == 0
              and not np.any(labels["family"][:n_check] == "unmatched"))
    if not ok:
        why = (f"{nmiss} reference mode(s) less stable than the reported leading one were not resolved" if nmiss
               else "no mode was resolved" if not lam.size
               else f"leading modes differ from the reference ({reference_name}) by {worst:.3g} "
                    f"(> {crosscheck_tol:g})")
        warnings.warn(f"{method} solve of {state!r} at N={N}, kx={kx:g}, kz={kz:g}: {why}; treat these eigenvalues "
                      "with care",
                      CrossCheckWarning, stacklevel=2)
    return Spectrum(state=state, method=method, N=N, N_check=N2, eigenvalues=lam, beta=labels["beta"],
                    purity=labels["purity"], reference=labels["reference"], relative_difference=rel,
                    crosscheck=worst if nmiss == 0 else np.inf, crosscheck_ok=ok, crosscheck_tol=crosscheck_tol,
                    rejected=rejected, drift=near, target=sigma, k=k, missing=nmiss, kx=kx, kz=kz,
                    family=labels["family"], beta_determined=labels["beta_determined"], parity=labels["parity"],
                    crosscheck_reference=reference_name, drift_tol=drift_tol, N_requested=N, notes=notes,
                    _vectors=Z, _pencil=modes, _scale=_normalisation(modes, Z))


# ---- labels and references ---------------------------------------------------------------

def _labels(ctx, modes, lam, Z) -> dict:
    scale = getattr(modes, "field_scale", None)
    beta_ef, share = identify_modes(modes, Z, scale)
    coeffs = modes.coefficients(Z) if Z.shape[1] else {}
    if ctx["exact"]:
        family, beta, det, ref, rel = match(ctx["state"], lam, beta_ef, share, ctx["N"], ctx["match_tol"],
                                            ctx["floor"], kz=ctx.get("kz", 0.0))
        par = parity_of(coeffs, scale) if Z.shape[1] else np.zeros(0, dtype=object)
    else:
        m = lam.size
        kx, kz = ctx["kx"], ctx.get("kz", 0.0)
        name = ("oblique" if kx != 0 and kz != 0 else "spanwise" if kz != 0 else "streamwise" if kx != 0
                else "profile")
        family = np.full(m, name, dtype=object)
        beta, det = np.full(m, -1), np.zeros(m, dtype=bool)
        ref, rel = np.full(m, np.nan + 0j), np.full(m, np.nan)
        par = (streamwise_class(lam, ctx["tol"], ctx["floor"]) if (kx != 0 or kz != 0)
               else parity_of(coeffs, scale) if Z.shape[1] else np.zeros(0, dtype=object))
    return {"family": family, "beta": beta, "beta_determined": det, "reference": ref,
            "relative_difference": rel, "purity": share, "parity": par}




def _method_reference(ctx):
    """The second discretization's resolved eigenvalues at the same N: the
    whole spectrum for a whole-spectrum solve, a window three times as wide
    as the checked one around the same shift for a k-mode solve."""
    other = SECOND_METHOD[ctx["method"]]
    # a k-mode solve is judged inside its window only (``_inside_window``): the reference's modes
    # nearest the same shift, three times as many, cover it at any N
    k = None if ctx["k"] is None else 3 * ctx["k"] + 8
    _, lam, _, _, _ = _resolved(other, ctx["state"], ctx["N"], ctx["N2"], k, ctx["sigma"], ctx["kx"],
                                max(ctx["drift_tol"], roundoff_floor(other, ctx["N2"])), ctx["drift_floor"],
                                ctx.get("kz", 0.0), vectors=False)
    return lam, f"method: {other} at N={ctx['N']}"


def _compare(labels, lam, ref_lam, floor):
    if ref_lam is None or not lam.size:
        return labels
    if not ref_lam.size:
        labels["relative_difference"] = np.full(lam.size, np.inf)
        return labels
    j = np.argmin(np.abs(lam[:, None] - ref_lam[None, :]), axis=1)
    labels["reference"] = ref_lam[j]
    labels["relative_difference"] = np.abs(lam - ref_lam[j]) / np.maximum(np.abs(ref_lam[j]), floor)
    return labels


def _missing_from(ref_lam, lam, tol, floor):
    if ref_lam is None:
        return []
    top = lam[0].real if lam.size else -np.inf
    out = []
    for w in ref_lam[ref_lam.real > top + floor]:
        if not lam.size or np.min(np.abs(lam - w) / np.maximum(np.abs(w), floor)) > tol:
            out.append((complex(w), None))
    return out


def _inside_window(miss, lam, sigma):
    """For a k-mode solve: only reference modes inside the searched disc count."""
    if not lam.size:
        return miss
    radius = np.max(np.abs(lam - sigma))
    return [(w, b) for w, b in miss if abs(w - sigma) <= radius]


def _recover(ctx, modes, lam, Z, near, labels, miss):
    """Shift-invert at every missing reference eigenvalue (same N, so the
    eigenvectors belong to the same discretization)."""
    got = 0
    # a mode whose β this grid cannot resolve needs a finer grid, not a shift
    targets = [w for w, b in miss if b is None or b <= resolvable_beta(ctx["N"])]
    for w in targets[:8]:
        m2, l2, Z2, n2, _ = _resolved(ctx["method"], ctx["state"], ctx["N"], ctx["N2"], 4,
                                      _shift(w, ctx["floor"] * 1e6), ctx["kx"], ctx["drift_tol"], ctx["drift_floor"],
                                      ctx.get("kz", 0.0))
        if not l2.size:
            continue
        i = int(np.argmin(np.abs(l2 - w)))
        if abs(l2[i] - w) > ctx["match_tol"] * max(abs(w), ctx["floor"]):
            continue
        if lam.size and np.min(np.abs(lam - l2[i])) <= 1e-12 * max(abs(w), ctx["floor"]):
            continue
        if Z2.shape[0] != Z.shape[0]:
            continue          # not the same vector layout: cannot join this spectrum
        lam = np.append(lam, l2[i])
        Z = np.column_stack([Z, Z2[:, i]])
        near = np.append(near, n2[i])
        got += 1
    lam, order = _sorted_index(lam)
    Z, near = Z[:, order], near[order]
    labels = _labels(ctx, modes, lam, Z)
    if ctx["exact"]:
        miss, _ = missing_exact(ctx["state"], lam, ctx["N"], ctx["match_tol"], ctx["floor"], ctx.get("kz", 0.0))
    else:
        ref = np.array([w for w, _ in miss])
        miss = _missing_from(ref, lam, ctx["match_tol"], ctx["floor"])
    if ctx["k"] is not None:
        miss = _inside_window(miss, lam, ctx["sigma"])
    return lam, Z, near, labels, miss, got


def _sorted_index(lam):
    order = np.lexsort((-lam.imag, -lam.real))
    return lam[order], order


def _refusal(state, method, N, kx, miss, at_acc, kz=0.0) -> str:
    parts = []
    if at_acc:
        parts.append("the supremum of the growth rate over β is the accumulation point ω_∞ (β → ∞, "
                     "see analysis.dominant.accumulation_point), which no grid resolves")
    if miss:
        desc = ", ".join(f"{w.real:.6g}{w.imag:+.3g}i" + (f" (beta={b}, needs N >= {minimum_N(b)})"
                                                          if b is not None else "") for w, b in miss[:4])
        parts.append(f"{len(miss)} less stable reference mode(s) not resolved: {desc}")
    return (f"{method} solve of {state!r} at N={N}, kx={kx:g}, kz={kz:g} cannot report its leading mode: "
            + "; ".join(parts) + f" (this grid resolves beta <= {resolvable_beta(N)}; {method} refines on its own "
            f"up to N = {MAX_REFINE[method]})")


def _normalisation(modes, Z) -> np.ndarray:
    """Per-mode divisor making φ'(−1/2) = 1 (T'(−1/2) = 1 when φ' vanishes
    there)."""
    if Z.shape[1] == 0:
        return np.zeros(0, dtype=complex)
    wall = modes.evaluate(Z, np.array([-0.5]))
    grid = modes.evaluate(Z, np.linspace(-0.5, 0.5, 33))
    size = {f: np.max(np.abs(v), axis=0) for f, v in grid.items()}
    total = sum(size.values())
    use_phi = np.abs(wall["phi"][0]) >= 1e-8 * total
    return np.where(use_phi, wall["phi"][0], wall["T"][0]).astype(complex)


def reference_eigenvalues(state, omega: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """The L1 eigenvalue of mode β nearest each ω (β = 0: the thermal mode)."""
    from ..operators.reduced import homogeneous_modes, reduced_eigenvalues
    ref = np.empty(np.shape(omega), dtype=complex)
    for b in np.unique(beta):
        sel = beta == b
        cand = homogeneous_modes(state)[-1:] if b == 0 else reduced_eigenvalues(state, int(b))
        ref[sel] = cand[np.argmin(np.abs(np.asarray(omega)[sel, None] - cand[None, :]), axis=1)]
    return ref


def mode_eigenvalues(state, beta: int, N: int | None = None, method: str = "ultraspherical", **kw):
    """The wall-bounded eigenvalues identified as mode ``beta`` (up to four),
    computed near L1's eigenvalues of that β with a sparse shift-invert solve.

    N defaults to the minimum that resolves β; a smaller N is an error naming it."""
    from ..operators.reduced import reduced_eigenvalues
    beta = positive_int("beta", beta, minimum=1)
    need = minimum_N(beta)
    if N is None:
        N = need
    elif N < need:
        raise ValueError(f"N={N} is too small for mode beta={beta}: the minimum is N={need}")
    ref = reduced_eigenvalues(state, beta)
    target = ref[0].real
    kw.setdefault("recover", False)
    spec = solve(state, N, method=method, k=kw.pop("k", 12), target=target, **kw)
    return spec.eigenvalues[spec.beta == beta], spec
