"""The BDF driver: the run advanced segment by segment between checkpoints.

Time integration: why not Dedalus
---------------------------------
Dedalus 3.0.5 can evaluate arbitrary grid functions of the fields
(``GeneralFunction``/``UnaryGridFunction``), so the f_i(φ) could be written
as explicit nonlinear terms of an IMEX scheme (RK222/SBDF2) with the
linearisation about the USF on the implicit side.  We do not, for two
reasons measured on this problem:

* The remainder is stiff.  In the banded state the coefficients are far from
  their base values (η ranges over 0.44–3.3 against η0 = 0.46 for φ0 = 0.5,
  H = 40), so the explicit part holds diffusion operators (η − η0)/(φH²) ∂²:
  the spectral radius of J(saturated) − J(USF) is 1.7e4 at N = 64 (with
  eigenvalues up to Re = +5.5).  An IMEX step would need dt ≲ 1e-4, i.e.
  ~1e8 steps to reach t ~ 1e4, where the ω ~ 1e-3 dynamics happens, and the
  "implicit coefficient at least half the true one" rule of semi-implicit
  schemes is violated 7-fold.  Re-linearising Dedalus's implicit operator
  every step is not something its IVP solver supports.
* Exact mass conservation.  Dedalus's tau terms enter the continuity
  equation and their integral does not vanish in general, so ∫φ would be
  conserved only to the truncation error.

We therefore use ``scipy.integrate.BDF`` (variable-order, variable-step BDF
with Newton iterations): fully implicit, so the step is limited by accuracy
alone and follows the slow dynamics (it takes the cap ``dt`` in the linear
and saturated phases).  The Jacobian is ours (``ChannelModel.jacobian``,
central differences with a fixed step, one vectorised call): scipy's own
finite-difference Jacobian scales its step with |X| and atol, ~1e-18 on a
1e-4 perturbation, and Newton then stalls.  (``scipy.integrate.Radau``, an
L-stable method, gives the same trajectories, so the wall instability above
is not a time-stepping artefact.)

Segments.  Between two checkpoints BDF runs from the segment's start state to
its end (``t_bound``) with the step capped at dt; every sample time k dt
passed by a step is recorded from BDF's dense output (or the step's own
state when it lands on it).  Should a step fail, BDF is restarted from the
last accepted state with a looser atol (``simulate``, rtol and atol); a
state leaving the model's domain stops the run with everything up to the
last valid state kept.
"""
from __future__ import annotations

import logging
import time

import numpy as np

from .checkpoints import RunState, _write_checkpoint
from .model import ChannelModel, _OutOfDomain
from .result import _Recorder

logger = logging.getLogger(__package__)

MAX_RESTARTS = 3


def _bdf(BDF, cm: ChannelModel, t0, X0, t_bound, dt, rtol, atol):
    return BDF(lambda _t, X: cm.rhs(X), t0, X0, t_bound, max_step=dt, rtol=rtol, atol=atol,
               jac=lambda _t, X: cm.jacobian(X), vectorized=True)


def integrate(cm: ChannelModel, rec: _Recorder, run: RunState, *, t_end, dt, last_k, m_snap, m_ckpt, rtol,
              atol, ckpt, fp, bar, quiet) -> None:
    """Advance ``run`` (in place) to sample ``last_k`` or until it stops,
    recording into ``rec`` and writing ``ckpt`` (if not None) at every
    segment end.  ``run.nfev`` and ``run.run_time`` become the totals."""
    from scipy.integrate import BDF
    sample_t = lambda k: min(k * dt, t_end)                     # noqa: E731
    t_cur, X_cur, k_next = run.t, run.X, run.k_next
    status, message = run.status, run.message
    steps, nfev, restarts = run.steps, run.nfev, run.restarts
    run_time_before = run.run_time
    final_t, final_X = run.final_t, run.final_X
    t_start_wall = time.perf_counter()
    nfev0 = cm.nfev
    while status == "running" and k_next <= last_k:
        # segment end: the next checkpoint sample or the last one
        k_seg = min(((k_next - 1) // m_ckpt + 1) * m_ckpt, last_k)
        t_seg = sample_t(k_seg)
        # absolute tolerance: the user's (default 1e-6 ε) or rtol × the current
        # perturbation size, whichever is larger (rtol, atol in simulate's docstring)
        atol_seg = max(atol, rtol * float(np.max(np.abs(X_cur))))
        solver = _bdf(BDF, cm, t_cur, X_cur, t_seg, dt, rtol, atol_seg)
        t_prev = t_cur
        tries = 0
        while solver.status == "running":
            failure = None
            try:
                msg = solver.step()
                if solver.status == "failed":
                    failure = f"{msg}"
            except _OutOfDomain as exc:
                status = "left_domain"
                Fy = cm.fields(solver.y)
                viol = cm.domain_violation(solver.y) or (
                    f"min phi = {Fy['phi'].min():.6g}, max phi = {Fy['phi'].max():.6g} "
                    f"(phi_c = {cm.phi_c:g}), min T = {Fy['T'].min():.6g}")
                message = (f"stopped near t = {solver.t:.6g}: {exc} ({viol}); results up to the last "
                           f"valid state (t = {final_t:.6g}) are kept")
                break
            except (ValueError, np.linalg.LinAlgError) as exc:
                failure = f"{exc}"
            if failure is not None:
                if tries < MAX_RESTARTS:
                    # restart BDF from the last accepted state with a 10x looser atol:
                    # Newton's convergence test fails on round-off alone when the
                    # residual noise of the right-hand side is not small against atol
                    tries += 1
                    restarts += 1
                    atol_seg *= 10.0
                    logger.info("BDF failed at t = %.6g (%s); restarting with atol = %.3g",
                                solver.t, failure, atol_seg)
                    solver = _bdf(BDF, cm, final_t, final_X, t_seg, dt, rtol, atol_seg)
                    continue
                status = "solver_failed"
                message = (f"BDF failed at t = {solver.t:.6g} after {tries} restarts: {failure} (the state "
                           f"may be leaving the model's domain); last valid state kept, t = {final_t:.6g}")
                break
            steps += 1
            viol = cm.domain_violation(solver.y)
            if viol is not None:
                status = "left_domain"
                message = (f"stopped at t = {solver.t:.6g}: {viol}; results up to the last valid "
                           f"state (t = {final_t:.6g}) are kept")
                break
            t_new = solver.t
            times = []
            while k_next <= k_seg and sample_t(k_next) <= t_new + 1e-12 * max(1.0, t_new):
                times.append(k_next)
                k_next += 1
            if times:
                dense = solver.dense_output() if sample_t(times[0]) < t_new else None
                for k in times:
                    tk = sample_t(k)
                    Xk = solver.y if (dense is None or tk >= t_new) else dense(tk)
                    rec.record(tk, Xk, snapshot=(k % m_snap == 0 or k == last_k))
            final_t, final_X = t_new, solver.y.copy()
            if bar is not None:
                bar.update(min(t_new, t_end) - min(t_prev, t_end))
                t_prev = t_new
        if status != "running":
            break
        t_cur, X_cur = t_seg, solver.y.copy()
        if k_next > last_k:
            status = "completed"
        if ckpt is not None:
            meta = {"fingerprint": fp, "t": t_cur, "k_next": k_next, "status": status, "message": message,
                    "steps": steps, "nfev": nfev + cm.nfev - nfev0, "final_t": final_t, "restarts": restarts,
                    "run_time": run_time_before + time.perf_counter() - t_start_wall}
            _write_checkpoint(ckpt, meta, X_cur, rec, final_X)
            run.t_saved = t_cur
        if not quiet:
            logger.info("t = %g: amplitude %.4g, mass error %.2g", t_cur, rec.rows[-1][3], rec.rows[-1][2])
    run.t, run.X, run.k_next = t_cur, X_cur, k_next
    run.status, run.message = status, message
    run.steps, run.restarts = steps, restarts
    run.nfev = nfev + cm.nfev - nfev0
    run.run_time = run_time_before + time.perf_counter() - t_start_wall
    run.final_t, run.final_X = final_t, final_X
