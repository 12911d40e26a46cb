"""Modelled cross-spectra: channel transfer functions times the record's 2-D wave spectrum.

Same conventions as the measured ones (one-sided, per rad/s, ``G_ij = H_i conj(H_j) S``);
the transfer functions come from :mod:`liftcast.core.channel_model`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from liftcast.core.channel_model import (
    ChannelModelError,
    channel_transfer_functions,
    model_frequency_range,
)
from liftcast.core.comparison.inputs import ComparisonError, _select_channels, _wave_input
from liftcast.core.comparison.kernel import WelchKernel
from liftcast.core.conventions import nautical_from_to_vessel_beta
from liftcast.core.hydro import HydroDatabase
from liftcast.core.model import StageModel
from liftcast.core.rao import DisplacementRAO
from liftcast.core.records import LiftRecord

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]


@dataclass(frozen=True, eq=False)
class ModelSpectra:
    """Modelled cross-spectral matrix of record channels on a frequency grid.

    Attributes
    ----------
    omega : (nω,) [rad/s].
    names : (nc,) channel names.
    H : (nω, nθ, nc) complex transfer functions per metre of wave amplitude at the
        record's energetic wave directions ``direction_from_deg`` (vessel-relative
        ``beta``).
    G : (nω, nc, nc) complex cross-spectral density per rad/s, waves plus noise
        (``G_ij = Σ_θ H_i conj(H_j) S Δθ``, window-smoothed when a kernel was given).
    G_waves : the wave part of ``G`` alone.
    noise : (nc,) white sensor-noise density per rad/s on the diagonal,
        ``σ_n² / (π f_s)`` with ``f_s`` the channel's own rate (0 if undeclared).
    beta : (nθ,) [rad] vessel-relative propagation directions.
    direction_from_deg : (nθ,) [deg] nautical coming-from directions of the spectrum.
    wave_density : (nω, nθ) [m² s/rad] ``S(ω, θ) Δθ`` used (per direction bin).
    smoothed : True if ``G`` is the Welch-window-convolved (expected) estimate.
    """

    omega: FloatArray
    names: tuple[str, ...]
    H: ComplexArray
    G: ComplexArray
    G_waves: ComplexArray
    noise: FloatArray
    beta: FloatArray
    direction_from_deg: FloatArray
    wave_density: FloatArray
    smoothed: bool = False

    @property
    def auto(self) -> FloatArray:
        """(nω, nc) auto-spectral densities including noise."""
        return np.real(np.einsum("kii->ki", self.G))

    def index(self, name: str) -> int:
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"no channel {name!r} (have {list(self.names)})") from None


def _interp_density(spec_omega: FloatArray, density: FloatArray, omega: FloatArray
                    ) -> FloatArray:
    """Linear interpolation of (nωs, nθ) columns to ``omega``, zero outside the grid."""
    i = np.clip(np.searchsorted(spec_omega, omega) - 1, 0, spec_omega.size - 2)
    w = (omega - spec_omega[i]) / (spec_omega[i + 1] - spec_omega[i])
    out = density[i] * (1 - w)[:, None] + density[i + 1] * w[:, None]
    outside = (omega < spec_omega[0]) | (omega > spec_omega[-1])
    out[outside] = 0.0
    return out


def model_cross_spectra(
    model: StageModel,
    hydro: Mapping[str, HydroDatabase] | None,
    record: LiftRecord,
    omega: npt.ArrayLike,
    *,
    channels: Sequence[str] | None = None,
    motions: Mapping[str, DisplacementRAO] | None = None,
    kernel: WelchKernel | None = None,
    specific_force: bool | Mapping[str, bool] = True,
    include_noise: bool = True,
) -> ModelSpectra:
    """Modelled cross-spectral matrix of the record's channels at ``omega``.

    ``G_ij(ω) = Σ_θ H_i(ω, β(θ)) conj(H_j(ω, β(θ))) S(ω, θ) Δθ + δ_ij N_i`` with the
    record's 2-D wave spectrum ``S`` (nautical coming-from directions, turned into the
    vessel-relative ``β = ψ − (θ_from + 180°)`` with the record's heading ψ), ``Δθ`` its
    circular bin widths, ``H`` from :func:`~liftcast.core.channel_model.
    channel_transfer_functions` (one solve for all channels and directions) and ``N_i``
    the declared white noise density. Directions without energy at these frequencies are
    skipped.

    Parameters
    ----------
    model, hydro, motions : the stage model and its data (as for ``solve_rao``).
    record : the lift record (wave spectrum, heading, channel definitions).
    omega : (nω,) [rad/s] frequencies, normally ``MeasuredSpectra.omega``.
    channels : channel names (default all, in record order).
    kernel : the measured estimate's :class:`WelchKernel` (``MeasuredSpectra.kernel``);
        if given, ``G`` is convolved with its spectral window, i.e. it is the expected
        value of the Welch estimate (narrow peaks are smoothed as in the measurement).
        ``H`` stays the unsmoothed transfer function at ``omega``.
    specific_force : see :func:`~liftcast.core.channel_model.channel_transfer_functions`.
    include_noise : add the declared sensor noise on the diagonal.
    """
    chans = _select_channels(record, channels)
    spec, heading = _wave_input(record)
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if w.ndim != 1 or w.size == 0 or np.any(~np.isfinite(w)) or np.any(w <= 0):
        raise ComparisonError("omega: frequencies must be a non-empty 1-D array > 0 rad/s")
    if kernel is not None:
        offsets, weights = kernel.spectral_window()
        grid = (w[:, None] + offsets[None, :])  # (nω, nk)
        lo_cov, hi_cov = model_frequency_range(model, hydro, motions)
        usable = (grid > max(lo_cov, 1e-6)) & (grid <= hi_cov * (1 + 1e-12))
        usable[:, offsets.size // 2] = True  # the bin itself must be solvable
        eval_w, inverse = np.unique(np.round(grid[usable], 12), return_inverse=True)
    else:
        eval_w, inverse, usable, weights = w, None, None, None
    dens = _interp_density(spec.omega, spec.density, eval_w) * spec.direction_weights[None, :]
    energetic = dens.sum(axis=0) > 1e-12 * max(float(dens.sum(axis=0).max()), 1e-300)
    if not np.any(energetic):
        raise ComparisonError("wave_spectrum: no wave energy at the requested frequencies "
                              f"{w.min():.4g}–{w.max():.4g} rad/s")
    theta_deg = np.rad2deg(spec.direction[energetic])
    beta = nautical_from_to_vessel_beta(theta_deg, heading)
    dens = dens[:, energetic]
    try:
        raos = channel_transfer_functions(model, hydro, chans, eval_w, beta, motions=motions,
                                          specific_force=specific_force)
    except ChannelModelError as exc:
        raise ComparisonError(str(exc)) from exc
    h = raos.values  # (nF, nθ, nc)
    g_fine = np.einsum("fti,ftj,ft->fij", h, np.conj(h), dens)
    if kernel is not None:
        assert usable is not None and weights is not None and inverse is not None
        pos = np.full(usable.shape, -1)
        pos[usable] = inverse
        wk = np.where(usable, weights[None, :], 0.0)
        wk = wk / wk.sum(axis=1, keepdims=True)
        gather = g_fine[np.where(pos >= 0, pos, 0)]  # (nω, nk, nc, nc)
        g_waves = np.einsum("wk,wkij->wij", wk, gather)
        centre = pos[:, offsets.size // 2]
        h_out = h[centre]
        dens_out = dens[centre]
    else:
        g_waves = g_fine
        h_out = h
        dens_out = dens
    noise = np.array([0.0 if c.noise_std is None else float(c.noise_std) ** 2
                      / (np.pi * c.sample_rate) for c in chans])
    g = g_waves.copy()
    if include_noise:
        idx = np.arange(len(chans))
        g[:, idx, idx] += noise[None, :]
    return ModelSpectra(omega=w, names=tuple(c.name for c in chans), H=h_out, G=g,
                        G_waves=g_waves, noise=noise, beta=beta,
                        direction_from_deg=theta_deg, wave_density=dens_out,
                        smoothed=kernel is not None)
