"""ISO 8608 random road profiles: class levels, PSD, synthesis and PSD fitting.

ISO 8608 gives the displacement power spectral density of a road track as

    G_d(n) = G_d(n₀) · (n / n₀)^(−w),   n₀ = 0.1 cycles/m,

with waviness w = 2 for classification. Classes A … H have the **mean** levels
G_d(n₀) = 16 · 4^k · 10⁻⁶ m³ (k = 0 for A … 7 for H); a class spans a factor 2 each side of
its mean (the upper limits, 2× the mean, are not the class levels).

Synthesis (random-phase harmonics by inverse FFT, O(N log N)): a profile of length L sampled at
N points (dx = L / N, at most the requested spacing) is the sum of harmonics at n_k = k / L,
k = 1 … K, all strictly below the Nyquist frequency 1 / (2 dx), with uniform random phases and
amplitudes A_k = √(2 ∫ G_d dn) over the bin [n_k − 1/(2L), n_k + 1/(2L)]. Its variance is then
exactly ∫ G_d dn over the band (1/(2L), (K + ½)/L) (attribute `band`), and it repeats with
period L. A right track is identical, independent (its own phases, from a seed spawned from
the same seed) or coherent with the isotropic model of `ridelab.roads.tracks`. Between the
samples the profile is a periodic cubic spline, whose slope is its exact derivative.

The road is flat (z = 0) for x < 0 and fades in with a half-cosine taper over `fade` metres, so
a vehicle starting at x = 0 starts at rest on a flat road.

Length and track width for a run. Without ``length`` a road is synthesised over 1000 m on its
own; a run asks for the road it needs (`Iso8608Road.for_run`, called by
`ridelab.roads.wheel_inputs`): as long as the run's distance, rounded up to 1000 m × 2^k, so
a one-hour run never drives the same kilometre twice (a road that must still repeat, because
``length`` was given or 5e7 samples are not enough, comes with a one-line warning). Without
``track_width`` the coherence model takes the vehicle's track (mean of front and rear).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import sys
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np
import numpy.typing as npt
from scipy.interpolate import CubicSpline

from ..errors import InputError
from ._base import FloatArray, Road, Track, as_positions, check_track
from ._params import format_spec, require, require_finite, spec_field
from .tracks import TRACK_MODES, TrackMode, coherent_spectrum, track_coherence

__all__ = [
    "N0",
    "ROAD_CLASSES",
    "Iso8608Road",
    "RoadPsdFit",
    "class_level",
    "classify_level",
    "fit_road_psd",
    "iso8608_psd",
    "iso8608_variance",
]

_COMPILED_FROM = 64  # positions from which `profile` takes the compiled loop (if loaded)

N0: float = 0.1
"""Reference spatial frequency of ISO 8608 [cycles/m]."""

ROAD_CLASSES: tuple[str, ...] = ("A", "B", "C", "D", "E", "F", "G", "H")
"""The ISO 8608 road classes, smoothest first."""

_LEVEL_A: float = 16e-6  # mean G_d(n0) of class A [m^3]
_MAX_SAMPLES: int = 50_000_000

DEFAULT_LENGTH: float = 1000.0
"""Length a random road is synthesised with when none is given and no run asks for more [m]."""

DEFAULT_TRACK_WIDTH: float = 1.5
"""Track width of the coherence model when none is given and no vehicle gives one [m]."""

_CACHED_SAMPLES: int = 200_000  # fitted roads up to this many samples (10 km) are cached



def class_level(road_class: str) -> float:
    """Mean level G_d(n₀) of an ISO 8608 class, 16 · 4^k · 10⁻⁶ m³ (k = 0 for A).

    Parameters
    ----------
    road_class : str
        one of ``A`` … ``H`` (case-insensitive).

    Returns
    -------
    float
        G_d(0.1 cycles/m) [m^3], e.g. 256e-6 for class C.
    """
    key = str(road_class).strip().upper()
    if key not in ROAD_CLASSES:
        raise InputError(f"road class {road_class!r} is not one of: {', '.join(ROAD_CLASSES)}",
                         where="iso8608")
    return _LEVEL_A * 4.0 ** ROAD_CLASSES.index(key)


def classify_level(level: float) -> str:
    """The ISO 8608 class whose range holds a level G_d(n₀) (mean/2 … 2·mean; clipped to A … H).

    Parameters
    ----------
    level : float
        G_d(0.1 cycles/m) [m^3], > 0.
    """
    if not (math.isfinite(level) and level > 0.0):
        raise InputError(f"level={level!r} must be > 0 [m^3]", where="iso8608")
    k = round(math.log(level / _LEVEL_A, 4.0))
    return ROAD_CLASSES[min(max(k, 0), len(ROAD_CLASSES) - 1)]


def _check_waviness(waviness: float) -> None:
    require_finite("iso8608", waviness=waviness)
    require(waviness > 0.0, "iso8608", "waviness", waviness, "must be > 0")


def iso8608_psd(n: npt.ArrayLike, road_class: str, *, waviness: float = 2.0) -> FloatArray:
    """Displacement PSD G_d(n) = G_d(n₀) (n / n₀)^(−w) of an ISO 8608 class.

    Parameters
    ----------
    n : array_like
        spatial frequency [cycles/m], > 0.
    road_class : str
        ``A`` … ``H``; the class mean level is used.
    waviness : float
        exponent w [-], > 0 (2 in ISO 8608's classification).

    Returns
    -------
    ndarray
        one-sided PSD [m^3] (m² per cycle/m), same shape as `n`.
    """
    n = np.asarray(n, dtype=np.float64)
    _check_waviness(waviness)
    if not np.all(np.isfinite(n) & (n > 0.0)):
        raise InputError("spatial frequencies must be finite and > 0 [cycles/m]",
                         where="iso8608")
    return class_level(road_class) * (n / N0) ** (-waviness)


def _power_law_integral(level: float, waviness: float, low: FloatArray,
                        high: FloatArray) -> FloatArray:
    """∫ level (n/n₀)^(−w) dn from `low` to `high` (arrays) [m^2]."""
    if abs(waviness - 1.0) < 1e-12:
        return level * N0 * np.log(high / low)
    e = 1.0 - waviness
    return level * N0**waviness * (high**e - low**e) / e


def iso8608_variance(road_class: str, n_min: float, n_max: float, *,
                     waviness: float = 2.0) -> float:
    """Variance of a class profile over a band, ∫ G_d(n) dn from n_min to n_max.

    Parameters
    ----------
    road_class : str
        ``A`` … ``H``.
    n_min, n_max : float
        band edges [cycles/m], 0 < n_min < n_max.
    waviness : float
        exponent w [-].

    Returns
    -------
    float
        variance of the elevation [m^2]; its square root is the RMS [m].
    """
    _check_waviness(waviness)
    if not (0.0 < n_min < n_max < math.inf):
        raise InputError(f"band ({n_min!r}, {n_max!r}) must satisfy 0 < n_min < n_max "
                         "[cycles/m]", where="iso8608")
    low, high = np.array([n_min]), np.array([n_max])
    return float(_power_law_integral(class_level(road_class), waviness, low, high)[0])


@dataclass(frozen=True)
class RoadPsdFit:
    """ISO 8608 parameters fitted to a measured or synthesised profile.

    Attributes
    ----------
    level : float
        fitted G_d(n₀) [m^3].
    waviness : float
        fitted exponent w [-].
    road_class : str
        the ISO 8608 class holding `level`.
    frequency : ndarray
        Welch frequencies used in the fit [cycles/m].
    psd : ndarray
        Welch PSD at those frequencies, averaged over the profiles [m^3].
    """

    level: float
    waviness: float
    road_class: str
    frequency: FloatArray = field(repr=False)
    psd: FloatArray = field(repr=False)


def _segment_samples(n_samples: int, dx: float, n_min: float) -> int:
    """Welch segment length: a power of two with bins ≤ n_min / 10, at most the profile."""
    wanted = 2 ** math.ceil(math.log2(10.0 / (n_min * dx)))
    return min(wanted, n_samples)


def fit_road_psd(z: npt.ArrayLike, dx: float, *, n_min: float = 0.05, n_max: float = 2.0,
                 segment: int | None = None) -> RoadPsdFit:
    """Estimate G_d(n₀) and w of road profiles: Welch PSD, then a log-log least-squares line.

    log G = log G_d(n₀) − w log(n / n₀) is fitted to the Welch estimate (Hann window, half
    overlap, mean removed) at every frequency bin in [n_min, n_max].

    Parameters
    ----------
    z : array_like
        elevations sampled every `dx` [m]; a 2-D array holds one profile per row and their
        PSDs are averaged before the fit (several seeds reduce the estimator's bias and scatter).
    dx : float
        sample spacing [m], > 0.
    n_min, n_max : float
        fitting band [cycles/m], 0 < n_min < n_max ≤ 1 / (2 dx).
    segment : int or None
        Welch segment length [samples]; by default the power of two giving bins of at most
        n_min / 10 (capped at the profile length).

    Returns
    -------
    RoadPsdFit
        the fitted level, waviness and class, with the PSD used.
    """
    z = np.atleast_2d(np.asarray(z, dtype=np.float64))
    if not (math.isfinite(dx) and dx > 0.0):
        raise InputError(f"dx={dx!r} must be > 0 [m]", where="fit_road_psd")
    if not 0.0 < n_min < n_max <= 0.5 / dx:
        raise InputError(f"band ({n_min!r}, {n_max!r}) must satisfy 0 < n_min < n_max <= "
                         f"1/(2 dx) = {0.5 / dx:g} [cycles/m]", where="fit_road_psd")
    if not np.all(np.isfinite(z)) or z.shape[-1] < 16:
        raise InputError("profile must hold at least 16 finite samples", where="fit_road_psd")
    nperseg = segment or _segment_samples(z.shape[-1], dx, n_min)
    from scipy.signal import welch

    frequency, psd = welch(z, fs=1.0 / dx, nperseg=nperseg, axis=-1)
    psd = psd.mean(axis=0)
    band = (frequency >= n_min) & (frequency <= n_max)
    if np.count_nonzero(band) < 3:
        raise InputError(f"fewer than 3 frequency bins in [{n_min:g}, {n_max:g}] cycles/m; "
                         "use a longer profile or segment", where="fit_road_psd")
    slope, intercept = np.polyfit(np.log(frequency[band] / N0), np.log(psd[band]), 1)
    level = float(np.exp(intercept))
    return RoadPsdFit(level=level, waviness=float(-slope), road_class=classify_level(level),
                      frequency=frequency[band], psd=psd[band])


@dataclass(frozen=True)
class _Synthesis:
    """Sampled tracks of one synthesis: x_k = k dx for k < N, and the band carried."""

    x: FloatArray
    left: FloatArray
    right: FloatArray
    band: tuple[float, float]


def _bin_amplitudes(level: float, waviness: float, length: float, n_bins: int,
                    n_low: float) -> FloatArray:
    """Harmonic amplitudes A_k = √(2 ∫ G_d dn over bin k above n_low), k = 1 … n_bins [m]."""
    k = np.arange(1, n_bins + 1, dtype=np.float64)
    low, high = np.maximum((k - 0.5) / length, n_low), (k + 0.5) / length
    power = np.where(high > low, _power_law_integral(level, waviness, low,
                                                     np.maximum(high, low)), 0.0)
    return np.sqrt(2.0 * power)


def _random_spectrum(amplitudes: FloatArray, seed: np.random.SeedSequence
                     ) -> npt.NDArray[np.complex128]:
    phases = np.random.default_rng(seed).uniform(0.0, 2.0 * np.pi, size=amplitudes.size)
    return amplitudes * np.exp(1j * phases)


def _to_profile(spectrum: npt.NDArray[np.complex128], n_samples: int) -> FloatArray:
    """Σ_k |S_k| cos(2π k j / N + arg S_k) for j < N, by one inverse real FFT."""
    full = np.zeros(n_samples // 2 + 1, dtype=np.complex128)
    full[1:spectrum.size + 1] = 0.5 * n_samples * spectrum
    return np.ascontiguousarray(np.fft.irfft(full, n=n_samples))


def _synthesize(road: Iso8608Road, n_samples: int) -> _Synthesis:
    n_bins = (n_samples + 1) // 2 - 1  # every bin strictly below Nyquist
    n_low = 0.5 / road.longest
    amplitudes = _bin_amplitudes(class_level(road.road_class), road.waviness, road.period,
                                 n_bins, n_low)
    left_seed, right_seed = np.random.SeedSequence(road.seed).spawn(2)
    left = _random_spectrum(amplitudes, left_seed)
    if road.track_mode == "identical":
        right = left
    else:
        right = _random_spectrum(amplitudes, right_seed)
        if road.track_mode == "coherent":
            n = np.arange(1, n_bins + 1) / road.period
            gamma = track_coherence(n, road.width, waviness=road.waviness)
            right = coherent_spectrum(left, right, gamma)
    x = np.arange(n_samples, dtype=np.float64) * (road.period / n_samples)
    band = (n_low, (n_bins + 0.5) / road.period)
    z_left = _to_profile(left, n_samples)
    z_right = z_left if road.track_mode == "identical" else _to_profile(right, n_samples)
    return _Synthesis(x=x, left=z_left, right=z_right, band=band)


def _spline_and_derivative(spline: CubicSpline, x: FloatArray) -> tuple[FloatArray, FloatArray]:
    """A cubic spline's value and first derivative at x (inside its breakpoints) from one
    interval search, by Horner's rule on its coefficients (as `CubicSpline.__call__`)."""
    i = np.clip(np.searchsorted(spline.x, x, side="right") - 1, 0, spline.c.shape[1] - 1)
    t = x - spline.x[i]
    c3, c2, c1, c0 = spline.c[:, i]
    return ((c3 * t + c2) * t + c1) * t + c0, (3.0 * c3 * t + 2.0 * c2) * t + c1


def _periodic_spline(x: FloatArray, z: FloatArray, period: float) -> CubicSpline:
    return CubicSpline(np.append(x, period), np.append(z, z[0]), bc_type="periodic")


@dataclass(frozen=True, eq=False)
class _UniformSpline:
    """A periodic cubic spline on uniform breakpoints ``k h``: the interval of x is
    ``floor(x / h)``, no search (the spline's own polynomials, coefficients stored contiguous
    per power for the gathers).

    A breakpoint's rounding may put x in the neighbouring interval, where the other
    polynomial gives the same value and slope to round-off (the spline is C²).
    """

    h: float
    c3: FloatArray
    c2: FloatArray
    c1: FloatArray
    c0: FloatArray

    @classmethod
    def of(cls, spline: CubicSpline, h: float) -> _UniformSpline:
        c = np.ascontiguousarray(spline.c)
        return cls(h, *(np.ascontiguousarray(row) for row in c))

    def _interval(self, x: FloatArray) -> tuple[npt.NDArray[np.intp], FloatArray]:
        """Interval index of each x and the offset from its breakpoint [m]."""
        t = np.multiply(x, 1.0 / self.h)
        i = t.astype(np.intp)  # x >= 0: truncation is the floor
        np.clip(i, 0, self.c0.size - 1, out=i)
        np.multiply(i, self.h, out=t)
        np.subtract(x, t, out=t)
        return i, t

    def value(self, x: FloatArray) -> FloatArray:
        """Value at x in [0, period) [m]."""
        i, t = self._interval(x)
        z = np.take(self.c3, i)
        gathered = np.empty_like(z)
        for c in (self.c2, self.c1, self.c0):  # Horner's rule, in place
            z *= t
            z += np.take(c, i, out=gathered)
        return z

    def value_and_slope(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Value [m] and first derivative [-] at x in [0, period) [m] (Horner's rule in
        place: no temporaries beyond one gather buffer; `ridelab.roads._sampling` is the
        same arithmetic as one compiled loop)."""
        i, t = self._interval(x)
        g = np.take(self.c3, i)
        z = g * t
        d = 3.0 * z
        np.take(self.c2, i, out=g)
        z += g
        z *= t
        g *= 2.0
        d += g
        d *= t
        np.take(self.c1, i, out=g)
        z += g
        z *= t
        d += g
        z += np.take(self.c0, i, out=g)
        return z, d


@dataclass(frozen=True, kw_only=True)
class Iso8608Road(Road):
    """ISO 8608 random road on two tracks (spec ``iso8608:C,seed=1,...``).

    Parameters
    ----------
    road_class : str
        ISO 8608 class ``A`` … ``H``; the class mean level G_d(n₀) is used.
    seed : int
        seed of the random phases, ≥ 0 (same seed, same road).
    track_mode : {"coherent", "independent", "identical"}
        spec key ``tracks``: how the right track relates to the left: isotropic-surface
        coherence over `track_width` (default), independent phases, or the same profile.
    waviness : float
        PSD exponent w [-], > 0 (ISO 8608: 2).
    length : float or None
        length synthesised [m]; the profile repeats with this period (`period`) and its lowest
        frequency is 1 / length. None (default): `DEFAULT_LENGTH` on its own, and as long as a
        run needs when the run asks (`for_run`: the run's distance rounded up to 1000 m × 2^k).
    max_wavelength : float or None
        the band starts at 1 / (2 max_wavelength) [cycles/m], the lower edge of that
        wavelength's harmonic [m], ≤ length; None (default): the length. A road lengthened
        for a run keeps the 1000 m road's band (`for_run` sets it), so its statistics do not
        change with the run's length.
    dx : float
        largest sample spacing [m]; the spacing used (`sample_spacing`) divides `length`.
        The highest frequency carried is below 1 / (2 dx).
    track_width : float or None
        distance between the tracks for the coherence model [m], > 0. None (default): the
        vehicle's track in a run (`for_run`), else `DEFAULT_TRACK_WIDTH` (`width`).
    fade : float
        length of the half-cosine fade-in from the flat road at x = 0 [m], ≥ 0.
    """

    kind: ClassVar[str] = "iso8608"
    road_class: str = spec_field(dataclasses.MISSING, "class", choices=ROAD_CLASSES)
    seed: int = spec_field(0, "integer")
    track_mode: TrackMode = spec_field("coherent", "choice", choices=TRACK_MODES, key="tracks")  # noqa: RUF009 - a Field
    waviness: float = spec_field(2.0, "number")
    length: float | None = spec_field(None, "length")
    max_wavelength: float | None = spec_field(None, "length")
    dx: float = spec_field(0.05, "length")
    track_width: float | None = spec_field(None, "length")
    fade: float = spec_field(5.0, "length")
    _samples: _Synthesis = field(init=False, repr=False, compare=False)
    _splines: tuple[CubicSpline, CubicSpline] = field(init=False, repr=False, compare=False)
    _uniform: tuple[_UniformSpline, _UniformSpline] = field(init=False, repr=False,
                                                            compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "road_class", str(self.road_class).strip().upper())
        self._validate()
        n_samples = math.ceil(self.period / self.dx - 1e-9)
        samples = _synthesize(self, n_samples)
        left = _periodic_spline(samples.x, samples.left, self.period)
        right = left if self.track_mode == "identical" else _periodic_spline(
            samples.x, samples.right, self.period)
        object.__setattr__(self, "_samples", samples)
        object.__setattr__(self, "_splines", (left, right))
        h = self.period / n_samples
        fast_left = _UniformSpline.of(left, h)
        fast_right = fast_left if right is left else _UniformSpline.of(right, h)
        object.__setattr__(self, "_uniform", (fast_left, fast_right))

    def _validate(self) -> None:
        class_level(self.road_class)
        require(isinstance(self.seed, int) and not isinstance(self.seed, bool)
                and self.seed >= 0, self.kind, "seed", self.seed, "must be an integer >= 0")
        require(self.track_mode in TRACK_MODES, self.kind, "tracks", self.track_mode,
                f"must be one of: {', '.join(TRACK_MODES)}")
        _check_waviness(self.waviness)
        require_finite(self.kind, length=self.length, max_wavelength=self.max_wavelength,
                       dx=self.dx,
                       track_width=self.track_width, fade=self.fade)
        for name in ("length", "max_wavelength", "dx", "track_width"):
            value = getattr(self, name)
            require(value is None or value > 0.0, self.kind, name, value, "must be > 0 [m]")
        require(self.fade >= 0.0, self.kind, "fade", self.fade, "must be >= 0 [m]")
        require(self.longest <= self.period * (1.0 + 1e-12), self.kind, "max_wavelength",
                self.max_wavelength, f"must be <= length = {self.period:g} [m]")
        samples = self.period / self.dx
        require(8 <= samples <= _MAX_SAMPLES, self.kind, "dx", self.dx,
                f"must give 8 to {_MAX_SAMPLES:.0e} samples over length={self.period!r}")

    @property
    def period(self) -> float:
        """Length synthesised, after which the profile repeats [m]."""
        return DEFAULT_LENGTH if self.length is None else self.length

    @property
    def longest(self) -> float:
        """Wavelength whose harmonic's lower edge starts the band [m] (`max_wavelength`)."""
        return self.period if self.max_wavelength is None else self.max_wavelength

    @property
    def width(self) -> float:
        """Track width the coherence model uses [m]."""
        return DEFAULT_TRACK_WIDTH if self.track_width is None else self.track_width

    def for_run(self, *, reach: float, step: float, track_width: float | None = None
                ) -> tuple[Road, tuple[str, ...]]:
        """The road a run needs: as long as the run and with the vehicle's track width.

        Without a given ``length`` a run longer than `period` gets a road synthesised over the
        run's distance rounded up to 1000 m × 2^k (so runs of similar length share one road),
        limited to 5e7 samples of ``dx``; without a given ``track_width`` a coherent road takes
        the vehicle's. A road that still repeats within the run (a given length, or the sample
        limit) comes with a one-line warning saying where and why.

        Parameters
        ----------
        reach : float
            the farthest road position a wheel reaches in the run [m].
        step : float
            the longest distance the vehicle travels in one time step [m].
        track_width : float or None
            distance between the left and right wheels [m]; None for one track.
        """
        changes: dict[str, float] = {}
        notes: list[str] = []
        if self.track_mode == "coherent" and self.track_width is None and (
                track_width is not None and track_width != self.width):
            changes["track_width"] = float(track_width)
        if self.length is None and reach > self.period:
            doublings = math.ceil(math.log2(reach / DEFAULT_LENGTH) - 1e-12)
            most = math.floor(math.log2(_MAX_SAMPLES * self.dx / DEFAULT_LENGTH))
            changes["length"] = DEFAULT_LENGTH * 2.0 ** min(doublings, most)
            if self.max_wavelength is None:  # the band of the 1000 m road: same statistics
                changes["max_wavelength"] = DEFAULT_LENGTH
        period = changes.get("length", self.period)
        if reach > period * (1.0 + 1e-9):
            why = (f"the given length={period:g}" if self.length is not None else
                   f"the most {_MAX_SAMPLES:.0e} samples of dx = {self.dx:g} m allow")
            notes.append(f"road {self.kind}:{self.road_class} repeats every {period:g} m "
                         f"({why}); the run drives {reach:.6g} m, {reach / period:.3g} times "
                         "its length")
        if not changes:
            return self, tuple(notes)
        return _fitted(self, tuple(sorted(changes.items()))), tuple(notes)

    def elevation(self, x: npt.ArrayLike, *, track: Track = "left") -> FloatArray:
        x = as_positions(x)
        flat = x.reshape(-1)
        value = self._fast(track).value(self._wrapped(flat))
        self._fade_in(flat, value)
        return value.reshape(x.shape)[()]  # a scalar for a scalar x

    def slope(self, x: npt.ArrayLike, *, track: Track = "left") -> FloatArray:
        return self.profile(x, track=track)[1]

    def profile(self, x: npt.ArrayLike, *, track: Track = "left") -> tuple[FloatArray, FloatArray]:
        x = as_positions(x)
        flat = np.ascontiguousarray(x.reshape(-1))
        spline = self._fast(track)
        if "numba" in sys.modules and flat.size >= _COMPILED_FROM:  # the same numbers, faster
            from ._sampling import spline_profile

            value, derivative = spline_profile(spline.c3, spline.c2, spline.c1, spline.c0,
                                               spline.h, self.period, flat)
        else:
            value, derivative = spline.value_and_slope(self._wrapped(flat))
        self._fade_in(flat, value, derivative)
        return value.reshape(x.shape)[()], derivative.reshape(x.shape)[()]

    def _spline(self, track: Track) -> CubicSpline:
        return self._splines[0 if check_track(track) == "left" else 1]

    def _fast(self, track: Track) -> _UniformSpline:
        return self._uniform[0 if check_track(track) == "left" else 1]

    def _wrapped(self, x: FloatArray) -> FloatArray:
        """x folded into one period [m]; x itself when it lies in (-period, period), as in a
        fitted run (x < 0 is the flat lead-in, where `_fade_in` zeroes whatever the first
        polynomial gives)."""
        if x.size and -self.period < float(np.min(x)) and float(np.max(x)) < self.period:
            return x
        return np.mod(x, self.period)

    def _fade_in(self, x: FloatArray, value: FloatArray,
                 derivative: FloatArray | None = None) -> None:
        """Apply the flat lead-in and the fade in place, only where x < fade (the taper is 1
        beyond it): ``z = taper z``, ``dz = taper dz + taper' z``."""
        where = np.flatnonzero(x < self.fade if self.fade > 0.0 else x < 0.0)
        if where.size == 0:
            return
        # a run's positions increase: the first samples only, a slice (no gathers)
        near: slice | npt.NDArray[np.intp] = (slice(0, where.size)
                                              if where[-1] == where.size - 1 else where)
        xs = x[near]
        taper, rate = self._taper(xs), self._taper_slope(xs)
        if derivative is not None:
            derivative[near] = taper * derivative[near] + rate * value[near]
        value[near] = taper * value[near]

    def _taper(self, x: FloatArray) -> FloatArray:
        if self.fade == 0.0:
            return np.where(x < 0.0, 0.0, 1.0)
        ramp = 0.5 * (1.0 - np.cos(np.pi * np.clip(x, 0.0, self.fade) / self.fade))
        return np.where(x < 0.0, 0.0, ramp)

    def _taper_slope(self, x: FloatArray) -> FloatArray:
        if self.fade == 0.0:
            return np.zeros_like(x)
        inside = (x >= 0.0) & (x <= self.fade)
        return np.where(inside, 0.5 * np.pi / self.fade * np.sin(np.pi * x / self.fade), 0.0)

    @property
    def spec(self) -> str:
        return format_spec(self.kind, self)

    @property
    def identical_tracks(self) -> bool:
        return self.track_mode == "identical"

    @property
    def level(self) -> float:
        """G_d(n₀) of the class [m^3].

        Parameters
        ----------
        x : array_like
            positions along the road [m].
        track : str
            ``"left"`` or ``"right"``.
        """
        return class_level(self.road_class)

    @property
    def band(self) -> tuple[float, float]:
        """Spatial-frequency band the synthesis carries, (n_low, n_high) [cycles/m]."""
        return self._samples.band

    @property
    def sample_spacing(self) -> float:
        """Spacing of the synthesised samples, length / N ≤ dx [m]."""
        return self.period / self._samples.x.size

    def psd(self, n: npt.ArrayLike) -> FloatArray:
        """Target PSD G_d(n) of each track [m^3] (n in cycles/m).

        Parameters
        ----------
        n : array_like
            spatial frequencies [cycles/m].
        """
        return iso8608_psd(n, self.road_class, waviness=self.waviness)

    def coherence(self, n: npt.ArrayLike) -> FloatArray:
        """Coherence function γ(n) between the tracks [-]: 1 identical, 0 independent.

        Parameters
        ----------
        n : array_like
            spatial frequencies [cycles/m].
        """
        n = np.asarray(n, dtype=np.float64)
        if self.track_mode == "coherent":
            return track_coherence(n, self.width, waviness=self.waviness)
        return np.full(n.shape, 1.0 if self.track_mode == "identical" else 0.0)

    def describe(self) -> str:
        return (f"ISO 8608 class {self.road_class} random road (G_d(0.1) = {self.level:.3g} m^3,"
                f" w = {self.waviness:g}), seed {self.seed}, {self.track_mode} tracks"
                f" {self.width:g} m apart, period {self.period:g} m, band from"
                f" {self.band[0]:.3g} cycles/m,"
                f" dx = {self.sample_spacing:.3g} m")


def _fitted(road: Iso8608Road, changes: tuple[tuple[str, float], ...]) -> Iso8608Road:
    """`road` with other keys: cached up to 10 km of samples (a study reruns one road)."""
    length = dict(changes).get("length", road.period)
    if length / road.dx <= _CACHED_SAMPLES:
        return _fitted_cached(road, changes)
    return _replaced(road, changes)


@functools.lru_cache(maxsize=16)
def _fitted_cached(road: Iso8608Road, changes: tuple[tuple[str, float], ...]) -> Iso8608Road:
    return _replaced(road, changes)


def _replaced(road: Iso8608Road, changes: tuple[tuple[str, float], ...]) -> Iso8608Road:
    """`road` with some numeric fields (length, width) replaced."""
    fields: dict[str, Any] = dict(changes)
    return dataclasses.replace(road, **fields)
