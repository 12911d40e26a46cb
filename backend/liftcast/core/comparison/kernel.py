"""The Welch segmenting of a comparison and its window's spectral statistics.

Frequencies are ω [rad/s]; the bin width is ``2π fs / nperseg``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import scipy.signal as ss

FloatArray = npt.NDArray[np.float64]
TWO_PI = 2.0 * np.pi


@dataclass(frozen=True)
class WelchKernel:
    """Segmenting of a Welch estimate, with the window's spectral statistics.

    Attributes
    ----------
    rate_hz : [Hz] sample rate of the common time base.
    nperseg : samples per segment; noverlap : shared with the next segment.
    window : scipy window name.
    """

    rate_hz: float
    nperseg: int
    noverlap: int
    window: str = "hann"

    @property
    def resolution(self) -> float:
        """[rad/s] bin width ``2π fs / nperseg``."""
        return TWO_PI * self.rate_hz / self.nperseg

    def taper(self) -> FloatArray:
        return np.asarray(ss.get_window(self.window, self.nperseg), dtype=float)

    def bin_correlation(self, max_lag: int = 8) -> FloatArray:
        """``ρ_m`` (m = 0…max_lag): correlation of spectral estimates m bins apart.

        For a Gaussian process with a smooth spectrum, periodogram ordinates ``m`` bins
        apart correlate by ``ρ_m = |Σ h_t² e^{−2πi m t/N}|² / (Σ h_t²)²`` (Hann: 0.44
        at one bin, 0.03 at two). Welch averaging keeps the correlation.
        """
        h2 = self.taper() ** 2
        t = np.arange(self.nperseg)
        m = np.arange(max_lag + 1)
        w = np.exp(-2j * np.pi * np.outer(m, t) / self.nperseg) @ h2
        return np.abs(w) ** 2 / np.sum(h2) ** 2

    def spectral_window(self, oversample: int = 3, half_width_bins: int = 3
                        ) -> tuple[FloatArray, FloatArray]:
        """Offsets [rad/s] and weights (sum 1) of the Welch spectral window.

        The expected Welch estimate at ω_k is ``∫ S(ω) K(ω_k − ω) dω`` with
        ``K ∝ |Σ_t h_t e^{−iδ t/fs}|²``; it is sampled at ``oversample`` points per bin
        out to ``half_width_bins`` bins either side (Hann: > 99.9 % of its area).
        """
        m = np.arange(-half_width_bins * oversample, half_width_bins * oversample + 1)
        delta_bins = m / oversample
        t = np.arange(self.nperseg)
        h = self.taper()
        resp = np.exp(-2j * np.pi * np.outer(delta_bins, t) / self.nperseg) @ h
        k = np.abs(resp) ** 2
        return delta_bins * self.resolution, k / k.sum()
