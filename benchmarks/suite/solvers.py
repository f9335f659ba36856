"""The solvers under test: the raw eigen-solve of each path and the checked
``solve``, as zero-argument callables to time.

raw = pencil assembly + factorisation + eigen-solve (``dense_eigs`` /
``sparse_eigs`` / ``dedalus_eigs``), checked = the full ``solve`` (second
resolution, β identification, L1 cross-check).  Dedalus keeps its parsed
problem per N (as in a sweep over states) but rebuilds its matrices on every
timed call (as for a new state, ``dedalus_reset_matrices``); its first call at
each N, with the problem built from scratch, is recorded as ``t_cold``."""
from __future__ import annotations

import warnings

import shearband_spectral as sb
from shearband_spectral.solvers.eig import dense_eigs, sparse_eigs
from shearband_spectral.solvers.solve import rate_scale

from .config import BUILDERS, K, SolvePath


def dedalus_available() -> bool:
    try:
        from shearband_spectral.operators.dedalus_form import import_dedalus
        import_dedalus()
        return True
    except ImportError:
        return False


def dedalus_reset_matrices():
    """Force the next Dedalus solve to rebuild its matrices (new-state cost)."""
    from shearband_spectral.operators import dedalus_form as df
    for form in df._CACHE.values():
        form.values = None


def dedalus_cold():
    from shearband_spectral.operators import dedalus_form as df
    df.clear_cache()


def solve_sigma(state, target):
    """The shift ``solve`` factorises at for this target (same nudge)."""
    scale = rate_scale(state)
    sigma = 1e-3 * scale if target is None else complex(target)
    sigma = complex(sigma) + 1e-7 * max(abs(sigma), scale)
    return sigma.real if sigma.imag == 0 else sigma


def raw_solver(path: SolvePath, state, N: int, sigma):
    if path.family == "dedalus":
        from shearband_spectral.operators.dedalus_form import dedalus_eigs

        def run():
            return dedalus_eigs(state, N, k=K if path.sparse else None, sigma=sigma, sparse=path.sparse)
        return run
    build = BUILDERS[path.family]

    def run():
        pencil = build(state, N)
        lam, Z = sparse_eigs(pencil, K, sigma) if path.sparse else dense_eigs(pencil, sigma)
        return pencil, lam, Z
    return run


def checked_solver(path: SolvePath, state, N: int, target):
    def run():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sb.CrossCheckWarning)
            return sb.solve(state, N, method=path.method, k=K if path.sparse else None, target=target)
    return run
