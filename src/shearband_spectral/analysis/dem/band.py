"""The bands themselves with particles: ``dem_band``.

The steady banded state of the channel (``analysis.bands``: idealized walls,
no slip and zero heat flux) is also a steady state of the periodic shear box
of height L = 2H.  At a wall of the band φ' = T' = 0: the y-momentum balance
makes p uniform, p_φ φ' + p_T T' = 0, and the zero heat flux is
κ T' + μ_h φ' = 0 (eq. dimlessBalEqs, ConstRel); the two vanish together
unless their determinant does.  So φ and T continue evenly across the wall and
u oddly about its wall value, and the channel band and its mirror image are one
period of a Lees–Edwards state with mean shear rate 1 (``periodic_band``).

The test: a box started in that state (positions thinned from a dense lattice
to the band's φ(y), velocities the band's u(y) plus Gaussian noise at its T(y))
is sheared; its binned profiles, each shifted so that its n = 1 density phase
sits at the theory's, are averaged over the last part of the run and set
against the band: does it hold, dissolve, or move to another shape.  Starting
from the band rather than from the USF tests the saturated state itself; the
onset test (``onset``) is the other half (the particles' USF there did not band
from a seed, docs/dem.md).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..._validation import in_range
from ...physics.closures import as_closure
from ..critical import critical_width
from .config import VOLUME, Box, check_dimension
from .onset import growth_fit
from .series import fourier_amplitude
from .usf import DEFAULT_MODEL, _settings, simulate

HELD = 0.5              # the late n = 1 amplitude is at least this fraction of the band's: the band held
EARLY = (2.0, 12.0)     # strain window of the early profiles (after the start's velocity relaxation)
TREND_SIGMA = 3.0       # a late trend of ln A1 beyond this many standard errors: still moving, not saturated
LATTICE_MARGIN = 0.02   # the dense start lattice's solid fraction above the band's maximum


def check_band_height(phi, e, L, model) -> float:
    """H_c(φ, e) of ``model``; ValueError naming L unless L > 2 H_c (by a relative 1e-6: the branch
    needs room to leave its onset), where alone a periodic box of height L has a band."""
    Hc = float(critical_width(phi, e, model))
    if not L / 2.0 > Hc * (1 + 1e-6):
        raise ValueError(f"L={L!r} is not allowed: a periodic box of height L has a band only for L > 2 H_c = "
                         f"{2 * Hc:.6g} at phi={phi!r}, e={e!r} ({model.label})")
    return Hc


def theory_band(phi, e, L, model, N: int = 64):
    """The steady band of the channel of width H = L/2 (``band_branch`` from its
    onset at H_c to H; the branch crosses φ_f by itself).  Raises ValueError
    when L ≤ 2 H_c (no band: the USF is the box's only streamwise-independent
    steady state near it) or when the branch stops before H."""
    from ..bands import band_branch
    Hc = check_band_height(phi, e, L, model)
    H = L / 2.0
    br = band_branch(phi, e, (Hc, H), model=model, N=N)
    band = br.state(len(br) - 1)
    if abs(band.H - H) > 1e-9 * H:
        raise ValueError(f"L={L!r} is not allowed: the band branch from H_c = {Hc:.6g} stops at H = {band.H:.6g} "
                         f"< L/2 ({br.message}); the largest box is L = {2 * band.H:.6g}")
    # the branch's stability at k_x = 0 to the channel's perturbations (those even about the band's walls;
    # the periodic box also allows the odd ones, among them the neutral translation of the band)
    band.checks["branch_stability"] = dict(br.points[-1].get("stability") or {})
    return band


def periodic_band(band, y, L):
    """φ, u − y, T of the mirrored band at box heights ``y`` (diameters, any
    real), period L = 2H, the dense wall of the channel at y = L/2.  Lengths
    are H times the channel's, velocities H times (the channel's unit is the
    wall speed U_w = γ̇ H d); T is in (γ̇ d)² in both (eq. dimlessBalEqs)."""
    H = L / 2.0
    s = np.mod(np.asarray(y, float) - H, L)                 # 0 at the dense wall
    first = s <= H
    yc = np.where(first, s / H - 0.5, (L - s) / H - 0.5)     # channel coordinate in [−1/2, 1/2]
    F = band.fields(yc)
    wall = band.fields(np.array([-0.5]))["u"][0]
    # u is odd about its wall value: u(2H − s) − u_w = −(u(s) − u_w); the shear rate is continuous
    u = np.where(first, F["u"] - wall, -(F["u"] - wall)) * H
    x = np.where(first, s, s - L)                            # the distance along the period, odd about the wall
    return {"phi": F["phi"], "u_dev": u - x, "T": F["T"]}


def banded_configuration(band, lengths, d: int, seed: int):
    """(positions (N, 3), velocities (N, 3), lattice solid fraction): the
    sites of a dense lattice (triangular in 2-D, fcc in 3-D) thinned to φ(y) of
    the mirrored band by systematic sampling along y (local counts exact to one
    particle, the sites of a row in random order); peculiar velocities Gaussian
    at the band's T(y), plus u(y).  No two particles overlap: the lattice
    spacing exceeds one diameter.  The box is not stretched to make the mean
    solid fraction exactly the band's: under Lees–Edwards shear a box with
    L_x = L has zero tilt after every whole strain, where a segment ends and
    restarts (LAMMPS refuses a restart whose tilt exceeds L_x/2); the caller
    takes the band at the count's own mean instead."""
    lengths = np.array(lengths, float)
    L = lengths[1]
    rng = np.random.default_rng(seed)
    y_fine = np.linspace(0.0, L, 4001)
    prof = periodic_band(band, y_fine, L)
    top, limit = float(prof["phi"].max()), (0.88 if d == 2 else 0.72)
    phi_lat = min(limit, top + LATTICE_MARGIN)
    while True:     # whole cells fill the box at a slightly lower φ than asked: raise it until the band fits
        x = dense_lattice(lengths, d, phi_lat)
        phi_site = len(x) * VOLUME[d] / float(np.prod(lengths))
        if phi_site >= top or phi_lat >= limit:
            break
        phi_lat = min(limit, phi_lat + 0.01)
    if phi_site < top:
        raise ValueError(f"the band's maximum solid fraction {top:.4f} exceeds what a non-overlapping lattice start "
                         f"in this box holds ({phi_site:.4f})")
    keep = np.clip(np.interp(x[:, 1], y_fine, prof["phi"]) / phi_site, 0.0, 1.0)
    order = np.lexsort((rng.random(len(x)), np.round(x[:, 1], 6)))    # by row, random within a row
    c = rng.random() + np.concatenate([[0.0], np.cumsum(keep[order])])
    x = x[order[np.diff(np.floor(c)) > 0]]
    F = periodic_band(band, x[:, 1], L)
    cpec = rng.standard_normal((len(x), d)) * np.sqrt(F["T"])[:, None]
    cpec -= cpec.mean(axis=0)
    v = np.zeros((len(x), 3))
    v[:, :d] = cpec
    v[:, 0] += x[:, 1] + F["u_dev"] - F["u_dev"].mean()
    return x, v, phi_lat


def band_at(band, phi):
    """The band continued to mean solid fraction ``phi`` (Newton from ``band``, a
    neighbouring state: the particle count's mean differs by < one particle)."""
    from ...physics.base_state import USF
    from ..bands import split_band, steady_band
    state = USF(phi, band.e, band.H, band.model, band.effects)
    return split_band(state, band.N, guess=band) if band.split else steady_band(state, band.N, guess=band)


def dense_lattice(lengths, d: int, phi_lat: float) -> np.ndarray:
    """Sites (M, 3) of a periodic lattice filling ``lengths`` at solid fraction
    about φ_lat (not above: cell counts rounded down), spacing ≥ 1."""
    if d == 2:
        a = math.sqrt(math.pi / (2 * math.sqrt(3) * phi_lat))        # triangular: φ = π/(2√3 a²)
        nx = int(lengths[0] // a)
        ny = 2 * int(lengths[1] // (a * math.sqrt(3)))               # rows come in pairs for periodicity
        ax, ay = lengths[0] / nx, lengths[1] / ny
        i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
        X = (i + 0.5 * (j % 2) + 0.25) * ax
        Y = (j + 0.5) * ay
        return np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    a = (4 * VOLUME[3] / phi_lat) ** (1.0 / 3.0)                     # fcc cube side
    n = [int(ln // a) for ln in lengths]
    steps = [ln / k for ln, k in zip(lengths, n)]
    grids = np.meshgrid(*[np.arange(k) for k in n], indexing="ij")
    corner = np.stack([g.ravel() for g in grids], axis=1).astype(float)
    basis = np.array([[0.25, 0.25, 0.25], [0.75, 0.75, 0.25], [0.75, 0.25, 0.75], [0.25, 0.75, 0.75]])
    return ((corner[:, None, :] + basis[None, :, :]).reshape(-1, 3) * np.array(steps))


def aligned(rows, phase, target, nb):
    """Each row of ``rows`` (strain, y) shifted by a Fourier phase so that its
    density's n = 1 phase ``phase`` becomes ``target`` (bands drift along y)."""
    k = np.fft.rfftfreq(nb, 1.0 / nb)
    return np.fft.irfft(np.fft.rfft(rows, axis=-1) * np.exp(1j * np.outer(target - phase, k)), n=nb, axis=-1)


def aligned_means(P, sel, phase, ref, nb, blocks, theory):
    """Block means and errors of the rows ``sel`` of every profile, each row aligned on the band's phase;
    u − γ̇y (defined up to the box's mean streamwise momentum) moved to the theory's mean."""
    measured, err = {}, {}
    for k, rows in P.items():
        A = aligned(rows[sel], phase[sel], ref, nb)
        B = max(2, min(blocks, A.shape[0]))
        m = (A.shape[0] // B) * B
        bm = A[:m].reshape(B, -1, nb).mean(axis=1)
        measured[k], err[k] = bm.mean(axis=0), bm.std(axis=0, ddof=1) / math.sqrt(B)
    measured["u_dev"] = measured["u_dev"] - measured["u_dev"].mean() + theory["u_dev"].mean()
    return measured, err


def n1_phase(phi_rows) -> np.ndarray:
    nb = phi_rows.shape[-1]
    return np.angle(np.fft.rfft(phi_rows, axis=-1)[..., 1]) if nb > 2 else np.zeros(phi_rows.shape[:-1])


def bin_means(band, L, nb, sub: int = 40) -> dict:
    """The mirrored band averaged over each of ``nb`` bins (what a binned particle profile measures)."""
    y = (np.arange(nb * sub) + 0.5) * L / (nb * sub)
    F = periodic_band(band, y, L)
    return {k: v.reshape(nb, sub).mean(axis=1) for k, v in F.items()}


@dataclass
class DemBand:
    """A particle box started in the theory's band (``dem_band``): the n = 1
    amplitude in time, the late aligned profiles against the band's, the verdict."""

    phi: float
    e: float
    L: float
    d: int
    H_c: float
    band: object = field(repr=False)
    y: np.ndarray = field(repr=False)
    theory: dict = field(repr=False)
    measured: dict = field(repr=False)
    measured_err: dict = field(repr=False)
    strain: np.ndarray = field(repr=False)
    amplitude: np.ndarray = field(repr=False)
    amplitude_theory: float = 0.0
    late_amplitude: float = 0.0
    noise_floor: float = 0.0
    trend: float = 0.0
    trend_err: float = 0.0
    late: float = 0.5
    early: dict = field(default_factory=dict, repr=False)
    settings: dict = field(default_factory=dict, repr=False)
    profiles: object = field(default=None, repr=False)
    series: object = field(default=None, repr=False)
    notes: list = field(default_factory=list)

    @property
    def verdict(self) -> str:
        """'dissolved' (the late amplitude at or below 3 × the noise level), 'decaying' or
        'growing' (ln A1 still trends over the late window, beyond 3 standard errors: not a
        saturated state yet), 'undetermined' (no trend could be fitted, or one within its 3
        standard errors would still halve the amplitude over the run's length: too short to
        tell a saturated band from a slowly dissolving one), else 'held' (at least half the
        band's amplitude) or 'weakened'."""
        if self.late_amplitude <= 3 * self.noise_floor:
            return "dissolved"
        if not (np.isfinite(self.trend) and np.isfinite(self.trend_err)):
            return "undetermined"
        if abs(self.trend) > TREND_SIGMA * self.trend_err:
            return "decaying" if self.trend < 0 else "growing"
        span = float(self.strain[-1] - self.strain[0]) if self.strain.size > 1 else 0.0
        if (abs(self.trend) + TREND_SIGMA * self.trend_err) * span > math.log(2.0):
            return "undetermined"
        return "held" if self.late_amplitude >= HELD * self.amplitude_theory else "weakened"

    def differences(self) -> dict:
        """max |measured − theory| of the late aligned bin profiles, per field, and where the
        measured density's extremes lie against the band's."""
        out = {k: float(np.max(np.abs(self.measured[k] - self.theory[k]))) for k in self.theory}
        out.update({"phi_max": (float(self.measured["phi"].max()), float(self.theory["phi"].max())),
                    "phi_min": (float(self.measured["phi"].min()), float(self.theory["phi"].min()))})
        return out

    def to_dict(self) -> dict:
        return {"phi": self.phi, "e": self.e, "L": self.L, "d": self.d, "H_c": self.H_c,
                "L_over_2Hc": self.L / (2 * self.H_c), "verdict": self.verdict,
                "amplitude_theory": self.amplitude_theory, "late_amplitude": self.late_amplitude,
                "noise_floor": self.noise_floor, "trend": self.trend, "trend_err": self.trend_err, "late": self.late,
                "differences": self.differences(), "y": self.y.tolist(),
                "theory": {k: v.tolist() for k, v in self.theory.items()},
                "measured": {k: v.tolist() for k, v in self.measured.items()},
                "measured_err": {k: v.tolist() for k, v in self.measured_err.items()},
                "early": {k: v.tolist() for k, v in self.early.items()}, "early_window": list(EARLY),
                "strain": self.strain.tolist(), "amplitude": self.amplitude.tolist(), "settings": self.settings,
                "band": {"H": self.band.H, "N": self.band.N, "residual": self.band.residual,
                         "closure": self.band.closure, "amplitude": self.band.amplitude},
                "notes": self.notes}


def dem_band(phi, e, L, d: int = 2, *, strain: float = 400.0, late: float = 0.5, aspect: float = 1.0,
             stiffness: float = 2e4, steps_per_contact: float = 50.0, nbins: int | None = None,
             profile: float = 1.0, blocks: int = 10, N_band: int = 64, seed: int = 1, model=None,
             segments: int | None = None, workdir=None, executable=None, progress: bool = True) -> DemBand:
    """A periodic shear box of height ``L`` started in the theory's band: do the particles hold it?

    Parameters
    ----------
    phi, e, L : float
        Mean solid fraction, restitution, box height (diameters); L > 2 H_c.
    d : {2, 3}
        Disks or spheres.
    strain : float
        Length of the run (strain units).
    late : float
        The fraction of the run at its end whose aligned profiles are averaged.
    stiffness : float
        k d²/(m T_max), relative to the band's hottest temperature (its
        softest contacts; the cold dense band is then harder still).
    nbins, profile, blocks
        Bins across y (default about one per 1.5 diameters), the profile window
        (strain) and the blocks of the late profiles' error bars.
    N_band : int
        Chebyshev degree of the theory's band.
    aspect, steps_per_contact, seed, model, segments, workdir, executable, progress
        As in ``dem_onset``.

    Returns
    -------
    DemBand
    """
    d = check_dimension(d)
    model = as_closure(model if model is not None else DEFAULT_MODEL[d])
    L = float(in_range("L", L, 2.0, 1e4, lo_open=False, hi_open=True, note="box height in diameters"))
    late = float(in_range("late", late, 0.0, 1.0, lo_open=True, hi_open=False, note="fraction of the run"))
    nb = nbins if nbins is not None else max(8, int(round(L / 1.5)))
    band0 = theory_band(phi, e, L, model, N_band)
    T_max = float(np.max(periodic_band(band0, np.linspace(0, L, 801), L)["T"]))
    settings, box0, contact = _settings(phi, e, d, None, aspect, stiffness, steps_per_contact, strain, 0.0,
                                        min(0.1, profile), blocks, nb, seed, model, T_max, L=L, profile=profile,
                                        segments=segments)
    # the box of the band's height (not rounded to the USF lattice); the count is the band's mass
    lengths = (aspect * L, L) if d == 2 else (aspect * L, L, aspect * L)
    x, v, phi_lat = banded_configuration(band0, lengths, d, seed)
    box = Box(d=d, phi=len(x) * VOLUME[d] / float(np.prod(lengths)), cells=box0.cells, lengths=lengths,
              count=len(x))
    band = band_at(band0, box.phi)
    Hc = float(critical_width(box.phi, e, model))
    settings.update(box=box.to_dict(), start="theory band", band_H=band0.H, band_N=N_band, lattice_phi=phi_lat,
                    stiffness_reference="T_max of the band")
    ser, prof = simulate(settings, box, contact, workdir, executable, progress,
                         desc=f"DEM band phi={phi:g} e={e:g} L={L:g}", start=(x, v))
    t = np.asarray(prof.strain)
    P = {k: np.asarray(prof[k]) for k in ("phi", "u_dev", "T")}
    theory = bin_means(band, L, nb)
    ref = n1_phase(theory["phi"][None, :])[0]
    phase = n1_phase(P["phi"])
    sel = t >= t[0] + (1 - late) * (t[-1] - t[0])
    measured, err = aligned_means(P, sel, phase, ref, nb, blocks, theory)
    # the first strains after the start's velocity relaxes: what the particles make of the band at once
    first = (t > EARLY[0]) & (t <= EARLY[1])
    early = aligned_means(P, first, phase, ref, nb, blocks, theory)[0] if first.sum() >= 2 else {}
    A1 = fourier_amplitude(prof)
    f = model.coefficients(box.phi, 1.0)
    floor = 2 * math.sqrt(1.0 / float(f.f1_phi) / box.N)
    st = band0.checks.get("branch_stability", {})
    stable = {True: "stable", False: f"unstable ({st.get('n_unstable')} growing)", None: "of unknown stability"}[
        st.get("stable")]
    notes = [f"theory: the band is {stable} at k_x = 0 to the channel's perturbations (by {st.get('method', '?')})",
             f"the start: {box.N} particles thinned from a lattice at phi = {phi_lat:.3f} (mean phi = {box.phi:.6g}, "
             f"asked {phi:g}); the band of H = {band.H:.6g} at that mean ({band.closure}, residual {band.residual:.1e})"]
    drift = np.unwrap(phase) * L / (2 * math.pi)
    notes.append(f"the band's position moved by {float(np.ptp(drift)):.3g} diameters over the run (phase of n = 1)")
    t_late = float(t[sel][0])
    trend, trend_err = growth_fit(t, A1, t_late, float(t[-1]))
    if np.isfinite(trend):
        notes.append(f"late trend of ln A1: {trend:+.2e} ± {trend_err:.1e} per strain (strain {t_late:g}-{t[-1]:g})")
    yb = (np.arange(nb) + 0.5) * L / nb
    return DemBand(phi=float(box.phi), e=float(e), L=L, d=d, H_c=Hc, band=band, y=yb, theory=theory,
                   measured=measured, measured_err=err, strain=t, amplitude=A1,
                   amplitude_theory=float(fourier_amplitude(theory["phi"])), late_amplitude=float(A1[sel].mean()),
                   noise_floor=floor, trend=float(trend), trend_err=float(trend_err), late=late, early=early,
                   settings=settings, profiles=prof, series=ser, notes=notes)


__all__ = ["DemBand", "dem_band", "check_band_height", "theory_band", "periodic_band", "banded_configuration", "band_at", "bin_means",
           "dense_lattice"]
