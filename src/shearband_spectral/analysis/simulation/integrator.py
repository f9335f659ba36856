"""``simulate``: one nonlinear run from a perturbed USF -- validation, the
initial state, resume from a checkpoint, the BDF segments (``stepping``), the
result and its files.

A run's life: the arguments are checked and fingerprinted; the initial state
is built (``initial``); with ``out`` an existing checkpoint of the same
fingerprint is resumed (``checkpoints``); the segments are integrated, each
ending in a checkpoint; a run that stops early (left the domain, BDF failed)
writes its last checkpoint with that status; finally the result is assembled
(``result``) and its files written (``outputs``).  During all of it SIGINT and
SIGTERM stop the run cleanly (``interrupts``; simulate's docstring).
"""
from __future__ import annotations

import logging
import math
import sys
from pathlib import Path

import numpy as np

from ..._validation import positive_int, real_array
from ...physics.base_state import USF
from .checkpoints import CHECKPOINT, RunState, _fingerprint, _meta, _resume, _write_checkpoint
from .closure import DEFAULT_SMOOTHING
from .initial import DEFAULT_WALLED_INIT, _init_key, _initial_state, _normalise_init
from .interrupts import SimulationInterrupted, hand_on, interruptible, signal_name
from .model import DEFAULT_THERMAL_WALL, ChannelModel
from .outputs import DEFAULT_FORMATS, write_outputs
from .result import SimulationResult, _band, _checks, _Recorder
from .stepping import integrate
from .walls import WalledChannelModel

logger = logging.getLogger(__package__)


def _multiple(name, value, dt, default):
    """A cadence given in time units, rounded to a whole number (>= 1) of dt."""
    if value is None:
        return default
    v = float(real_array(name, value))
    if not v > 0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return max(1, int(round(v / dt)))


def simulate(state: USF, t_end: float, dt: float, N: int = 64, init=None, *, seed: int = 0,
             snapshot_every: float | None = None, checkpoint_every: float | None = None, out=None,
             formats=DEFAULT_FORMATS, resume: bool = True, rtol: float = 1e-6, atol: float | None = None,
             n_modes: int = 8, growth_window=(1e-3, 10.0), noise_fit_start: float | None = None,
             phi_f_smoothing: float = DEFAULT_SMOOTHING, thermal_wall: str = DEFAULT_THERMAL_WALL,
             walls=None, quiet: bool = False,
             progress: bool | None = None) -> SimulationResult:
    """Integrate the nonlinear eq. 2deqs from a perturbed USF (the equations
    and their discretization: ``model``; why BDF: ``stepping``).

    Parameters
    ----------
    state : USF or CouetteProfile
        Base state (φ0, e, H, GDL variant, effects).  The effect switches act
        on the nonlinear equations as described in the docstring of ``model``.
        A ``CouetteProfile`` (``sb.couette_state``) is the steady state between
        its own Johnson–Jackson walls: the run is about it (``walls``).
    t_end : float
        Final time (units of the inverse shear rate).
    dt : float
        Sampling interval of the time series and maximum BDF step.  BDF is
        adaptive below dt (it takes small steps in the first, fast transient
        and dt wherever its error estimate allows).
    N : int
        Chebyshev degree (even, >= 8); N + 1 Lobatto nodes.
    init : mapping or "noise"
        ``{"mode": β, "amplitude": ε}`` (default β = 1, ε = 1e-4): the USF plus
        ε times the real part of the least stable eigenfunction of mode number
        β from ``solve(state, N)`` (normalised φ'(−1/2) = 1); ``{"index": i,
        "amplitude": ε}``: the i-th resolved eigenmode; ``{"kind": "noise",
        "amplitude": ε, "n_modes": K}``: smooth random noise (K sine/cosine
        modes per field with 1/k² weights, zero mean density, max|φ'| = ε),
        seeded by ``seed``.
    snapshot_every, checkpoint_every : float
        Cadences in time units, rounded to multiples of dt (defaults 20 dt and
        500 dt).  Checkpoints are written only with ``out``.
    out : path, optional
        Output directory: ``summary.json``, ``timeseries.csv``,
        ``final_profiles.csv``, ``simulation.h5`` (and ``simulation.nc`` with
        "netcdf"), ``spacetime.png``, ``profiles.png``, ``growth.png``, and
        ``checkpoint.npz`` (resume: a rerun continues from it).
    formats : iterable
        Any of "json", "csv", "png", "hdf5", "netcdf".
    resume : bool
        Continue from ``out/checkpoint.npz`` if present (it must come from the
        same parameters); False starts afresh and overwrites.
    rtol, atol : float
        BDF tolerances on the perturbation vector.  Each segment uses
        atol_seg = max(atol, rtol · max|X|) with X the perturbation at the
        segment start (atol default 1e-6 ε): absolute errors are judged against
        the perturbation's current size, so the linear phase is resolved to
        rtol of an ε-sized perturbation and a saturated state is not held to an
        atol below the round-off of its right-hand side (~1e-12 in a strong
        band, which with atol ~ 1e-9 made Newton's convergence test fail on
        noise in a steady state).  Should BDF still fail, it is restarted from
        the last accepted state with a 10× looser atol, up to 3 times
        (``restarts`` counts them); then the run stops as ``solver_failed``.
    n_modes : int
        Number of cos(πβ(y + 1/2)) density amplitudes recorded (β = 0..n_modes).
    growth_window : (lo, hi)
        The linear phase for the growth-rate fit: from the start until
        ‖φ − φ0‖₂ first leaves (lo, hi) × its initial value.
    noise_fit_start : float, optional
        For a noise start, when the fit begins (default t_end/4, after the
        fast modes have decayed).
    phi_f_smoothing : float
        Half-width of the blend of the two branches of χ at φ_f (default 0.01;
        0 = the paper's closure with its kink; docstring of ``closure``).
    thermal_wall : {"flux", "neumann"}
        Zero heat flux κ ∂T/∂y + μ ∂φ/∂y = 0 (default) or ∂T/∂y = 0 at the walls
        (docstring of ``model``: same linear problem and steady states; "neumann" is
        unstable at high N once bands are strong).
    walls : Walls or WallPair, optional
        ``sb.idealized(thermal)`` is ``thermal_wall=thermal``; with
        ``sb.johnson_jackson(...)`` (or ``sb.wall_pair(bottom, top)``) the run starts from the steady Couette state
        between those walls (``sb.couette_state`` of the USF's φ0, e, H at degree
        N − 2, so that the P_{N−2} density holds it exactly) and the wall
        values of u and T come from the walls' conditions at every
        right-hand-side evaluation (``walls`` module of this package).  The
        init is then an ``{"index": i}`` eigenmode about that state (default
        the leading one, i = 0; its modes have no β), noise, or a state.
    quiet : bool
        No progress bar and no INFO logging of segments.
    progress : bool, optional
        Force the tqdm progress bar (stderr) on or off; default: on when not
        quiet and stderr is a terminal.

    Returns
    -------
    SimulationResult
        If φ leaves (0, φ_c) or T becomes non-positive the run stops, the
        status says so (``left_domain``) with a clear message, and everything
        up to the last valid state is kept and written.

    Raises
    ------
    SimulationInterrupted
        See Notes (only when the caller's handler for the signal returns).

    Notes
    -----
    Interrupts.  SIGINT and SIGTERM (in the main thread; a signal set to be
    ignored stays ignored) stop the run at once -- between two instructions
    of the integration or, when a checkpoint or output file is being
    written, right after that file is complete.  ``out`` then holds only
    whole files (no partial, no temporary one) and the checkpoint of the last
    segment boundary reached; a rerun with the same arguments resumes from
    it and returns the result of an uninterrupted run bit for bit (the
    interrupted segment is redone).  A warning names the signal, the
    checkpoint and its time.  The signal is then handed to the handler that
    was in place when ``simulate`` started, so the caller sees what it would
    have seen without ``simulate``'s handler: by default SIGINT raises
    ``KeyboardInterrupt`` (uncaught, Python then ends by SIGINT: exit status
    130 in a shell, returncode −2 from ``subprocess``) and SIGTERM ends the
    process (143, returncode −15); under ``shearband run`` both exit with
    130.  If that handler returns, ``SimulationInterrupted`` is raised, with
    ``signum``, ``checkpoint`` and ``t_checkpoint``.
    """
    state, thermal_wall = _base_state(state, walls, thermal_wall, N)
    walled = not isinstance(state, USF)
    t_end = float(real_array("t_end", t_end))
    dt = float(real_array("dt", dt))
    if not t_end > 0:
        raise ValueError(f"t_end must be > 0, got {t_end!r}")
    if not 0 < dt <= t_end:
        raise ValueError(f"dt must be in (0, t_end = {t_end:g}], got {dt!r}")
    init_spec = _normalise_init(init, default=DEFAULT_WALLED_INIT if walled else None)
    if walled and init_spec["kind"] == "mode":
        raise ValueError(f"init {init!r} names a mode number beta, which only the USF's modes have; about the "
                         f"Couette state between {state.walls!r} give {{'index': i}} (i = 0: the least stable mode)")
    n_modes = positive_int("n_modes", n_modes, minimum=1)
    seed = int(positive_int("seed", seed, minimum=0))
    rtol = float(real_array("rtol", rtol))
    eps = init_spec.get("amplitude", 1e-4)
    atol = float(1e-6 * eps if atol is None else real_array("atol", atol))
    if not (rtol > 0 and atol > 0):
        raise ValueError(f"rtol and atol must be > 0, got {rtol!r}, {atol!r}")
    formats = tuple(formats)
    bad = set(formats) - {"json", "csv", "png", "hdf5", "netcdf"}
    if bad:
        raise ValueError(f"unknown output format(s) {sorted(bad)}; allowed: json, csv, png, hdf5, netcdf")
    lo, hi = (float(x) for x in growth_window)
    if not 0 < lo < 1 < hi:
        raise ValueError(f"growth_window must be (lo, hi) with 0 < lo < 1 < hi, got {growth_window!r}")
    m_snap = _multiple("snapshot_every", snapshot_every, dt, 20)
    m_ckpt = _multiple("checkpoint_every", checkpoint_every, dt, 500)
    if noise_fit_start is None:
        noise_fit_start = 0.25 * t_end

    phi_f_smoothing = float(real_array("phi_f_smoothing", phi_f_smoothing))
    if walled and phi_f_smoothing > 0 and _near_kink(state, phi_f_smoothing):
        logger.warning("simulate: the base state's density reaches within phi_f_smoothing = %g of phi_f; using "
                       "the unsmoothed closure so that it stays an exact steady state", phi_f_smoothing)
        phi_f_smoothing = 0.0
    elif abs(float(state.phi) - state.model.phi_kink) <= phi_f_smoothing:
        logger.warning("simulate: phi0 = %g lies within phi_f_smoothing = %g of phi_f; using the unsmoothed "
                       "closure so that the USF stays an exact steady state", float(state.phi), phi_f_smoothing)
        phi_f_smoothing = 0.0
    n_samples = int(math.floor(t_end / dt + 1e-9))            # samples k dt, k = 0..n_samples, plus t_end
    last_k = n_samples if abs(n_samples * dt - t_end) <= 1e-9 * t_end else n_samples + 1
    out_dir = Path(out) if out is not None else None
    ckpt = out_dir / CHECKPOINT if out_dir is not None else None
    run = None
    try:
        with interruptible():          # SIGINT, SIGTERM -> SimulationInterrupted (held during file writes)
            cm = WalledChannelModel(state, N, phi_f_smoothing) if walled else \
                ChannelModel(state, N, phi_f_smoothing, thermal_wall)
            X0, info = _initial_state(cm, init_spec, seed)
            if walled:
                info["base_residual"] = cm.base_residual()
            rec = _Recorder(cm, n_modes)
            fp = _fingerprint(state, cm.N, _init_key(init_spec), seed, dt, rtol, atol, m_snap, m_ckpt, n_modes,
                              cm.smoothing, cm.thermal_wall, base=_base_key(cm) if walled else None)
            run = RunState(t=0.0, X=X0.copy(), final_X=X0.copy())
            if ckpt is not None and ckpt.exists() and resume:
                run = _resume(ckpt, fp, t_end, rec)
                if not quiet:
                    logger.info("resuming %s from t = %g", ckpt, run.t)
            if run.k_next == 0 and run.status == "running":
                viol = cm.domain_violation(X0)
                if viol is not None:
                    run.status = "left_domain"
                    run.message = f"the initial state is outside the model's domain: {viol}; nothing integrated"
                else:
                    rec.record(0.0, X0, snapshot=True)
                    run.k_next = 1

            show = (not quiet and sys.stderr.isatty()) if progress is None else bool(progress)
            try:
                from tqdm import tqdm
                bar = tqdm(total=t_end, initial=min(run.t, t_end), file=sys.stderr, disable=not show, unit="t",
                           desc=f"simulate phi={float(state.phi):g} H={float(state.H):g}", leave=False,
                           bar_format="{l_bar}{bar}| {n:.4g}/{total:.4g} [{elapsed}<{remaining}]")
            except ImportError:      # pragma: no cover - tqdm is a dependency
                bar = None
            try:
                integrate(cm, rec, run, t_end=t_end, dt=dt, last_k=last_k, m_snap=m_snap, m_ckpt=m_ckpt,
                          rtol=rtol, atol=atol, ckpt=ckpt, fp=fp, bar=bar, quiet=quiet)
            finally:
                if bar is not None:
                    bar.close()
            if run.status == "running":       # nothing left to integrate (resumed at t_end)
                run.status = "completed"
            if run.status != "completed" and ckpt is not None:
                _write_checkpoint(ckpt, _meta(fp, run, run.nfev, run.run_time), run.X, rec, run.final_X)
                run.t_saved = run.t
            if run.status != "completed":
                logger.warning("simulate: %s", run.message)
            result = _result(state, cm, rec, run, info, init_spec, (lo, hi), noise_fit_start,
                             dict(t_end=t_end, dt=dt, seed=seed, m_snap=m_snap, m_ckpt=m_ckpt, rtol=rtol, atol=atol,
                                  n_modes=n_modes))
            if out_dir is not None:
                result.files = write_outputs(result, out_dir, formats)
            return result
    except SimulationInterrupted as exc:
        stop = _interrupted(exc, ckpt, run)
    # outside the except block, so that what the caller's handler raises does not chain to ours
    logger.warning("%s", stop)
    hand_on(stop.signum)      # to the handler in place before simulate: by default the signal's own effect
    raise stop                # that handler returned: stop here all the same


def _result(state, cm, rec, run, info, init_spec, window, noise_fit_start, o) -> SimulationResult:
    """The ``SimulationResult`` of a finished or stopped run."""
    series, snap_t, snaps = rec.arrays()
    t = series.pop("t")
    series["t"] = t
    checks = _checks(t, series, info, run.status, run.message, window, noise_fit_start)
    final = {"t": float(run.final_t), "X": np.asarray(run.final_X), **cm.fields(run.final_X)}
    band = _band(cm, run.final_X, run.final_t, series, info.get("eigenvalue"))
    dt = o["dt"]
    options = {"t_end": o["t_end"], "dt": dt, "N": cm.N, "init": _init_key(init_spec), "seed": o["seed"],
               "snapshot_every": o["m_snap"] * dt, "checkpoint_every": o["m_ckpt"] * dt, "rtol": o["rtol"],
               "atol": o["atol"], "n_modes": o["n_modes"], "growth_window": list(window),
               "phi_f_smoothing": cm.smoothing, "thermal_wall": cm.thermal_wall}
    if not isinstance(cm.state, USF):
        options["walls"] = cm.state.walls.spec()
    return SimulationResult(state=state, N=cm.N, y=cm.y.copy(), t=t, series=series, snapshot_t=snap_t,
                            snapshots=snaps, final=final, checks=checks, band=band, status=run.status,
                            message=run.message, init=info, run_time=run.run_time, steps=run.steps,
                            nfev=run.nfev, restarts=run.restarts, options=options)


def _base_state(state, walls, thermal_wall, N):
    """(the run's base state, its thermal wall): the USF, or the steady Couette
    state between Johnson–Jackson walls (given, or built here)."""
    from ...physics.walls import is_wall_model
    if walls is not None and not is_wall_model(walls):
        raise ValueError(f"walls must be sb.idealized(...), sb.johnson_jackson(...) or sb.wall_pair(bottom, top), "
                         f"got {walls!r}")
    if isinstance(state, USF):
        if not state.scalar:
            raise ValueError(f"state must be a single (scalar) USF, got {state!r}")
        if walls is None:
            return state, thermal_wall
        if walls.idealized:
            if thermal_wall != DEFAULT_THERMAL_WALL and thermal_wall != walls.thermal:
                raise ValueError(f"thermal_wall={thermal_wall!r} contradicts walls={walls!r}; give one of them")
            return state, walls.thermal
        from ..couette import couette_state
        N = positive_int("N", N, minimum=8)
        return couette_state(state.phi, state.e, state.H, walls, state.model, state.effects,
                             N=max(16, N - 2)), "johnson-jackson"
    own = getattr(state, "walls", None)
    if own is None or not hasattr(state, "profiles") or not getattr(state, "steady", False):
        raise ValueError(f"state must be a single (scalar) USF or a steady CouetteProfile (sb.couette_state), "
                         f"got {state!r}")
    if walls is not None and walls != own:
        raise ValueError(f"walls={walls!r} differ from the base state's own walls {own!r}")
    if own.idealized:
        raise ValueError(f"a CouetteProfile between idealized walls is the USF: pass sb.USF(...) with "
                         f"thermal_wall={own.thermal!r} instead of {state!r}")
    return state, "johnson-jackson"


def _near_kink(profile, delta) -> bool:
    """Whether the base profile's density comes within ``delta`` of χ's kink φ_f."""
    y = np.linspace(-0.5, 0.5, 401)
    phi = profile.profiles["phi"](y)
    kink = profile.model.phi_kink
    return bool(np.isfinite(kink) and phi.min() - delta <= kink <= phi.max() + delta)


def _base_key(cm) -> dict:
    """The identity of a walled run's base state (its walls and profile coefficients)."""
    import hashlib
    coeffs = np.concatenate([cm.state.profiles[f].coefficients for f in ("phi", "u", "T")])
    return {"walls": cm.state.walls.spec(), "sha1": hashlib.sha1(np.ascontiguousarray(coeffs).tobytes()).hexdigest()}


def _interrupted(exc: SimulationInterrupted, ckpt, run) -> SimulationInterrupted:
    """The exception ``simulate`` raises on a signal: which one, and what a rerun resumes from."""
    t_saved = run.t_saved if run is not None else None
    if ckpt is None:
        where, path = "nothing is kept (no out directory)", None
    elif t_saved is not None:
        where, path = f"{ckpt} holds the run up to t = {t_saved:g}; rerun with the same arguments to resume", ckpt
    elif ckpt.exists():
        where, path = f"{ckpt} is unchanged; rerun with the same arguments to resume", ckpt
    else:
        where, path = "no checkpoint was written yet (a rerun starts afresh)", None
    return SimulationInterrupted(f"simulate interrupted by {signal_name(exc.signum)}: {where}", exc.signum,
                                 None if path is None else str(path), t_saved)
