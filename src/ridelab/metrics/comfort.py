"""ISO 2631-1:1997 whole-body vibration: evaluation of acceleration signals for comfort.

Metrics follow ISO 2631-1 clause 6: the weighted r.m.s. a_w (eq. 1), the running r.m.s. a_w(t0)
(eq. 3, linear integration over τ; eq. 4, exponential, on request), MTVV = max a_w(t0) (eq. 5),
VDV = (∫ a_w⁴ dt)^¼ (eq. 6), the crest factor, the basic-method checks of 6.3.1 (eq. 7, 8), the
vector sum (eq. 9) and the comfort reactions of Annex C.2.3. :func:`evaluate_comfort` computes
them all for one record.

The signals are frequency-weighted by the digital filters of :mod:`ridelab.metrics.weighting`
(Wk, Wd, Wf, Wc, We, Wj of ISO 2631-1 Annex A).

Start-up transient. A measured record is a window of a longer signal whose past is unknown: a
filter switched on at its first sample rings (a sine's crest factor read 1.5-2.8 instead of √2,
its MTVV up to 16 % above a_w). As an ISO 8041 instrument indicates only after its settling
time, such a record (``start="unknown"``, the default) is evaluated after the weighting's
`settling_time` (the slowest free response decayed to 0.1 %: 3.89 s for Wk, 19.4 s for Wf);
every metric (a_w, VDV, MTVV, crest factor) and the duration T cover the rest. A record that
starts at rest (``start="rest"``: a simulation from static equilibrium) has a known, still
past: the filter starts from rest and every sample counts.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ridelab.errors import InputError

from .weighting import _canonical, _check_fs, check_sample_rate, settling_time, weighting_filter

__all__ = [
    "COMFORT_BANDS", "BasicMethodCheck", "ComfortResult", "check_basic_method", "comfort_label",
    "comfort_reactions", "crest_factor", "evaluate_comfort", "mtvv", "running_rms",
    "settled_samples", "vdv",
    "vector_sum", "weighted_rms", "weighted_signal",
]

RunningMethod = Literal["linear", "exponential"]
Start = Literal["unknown", "rest"]
FloatArray = NDArray[np.float64]

# Basic-method limits of ISO 2631-1 clause 6.3.1 (crest factor, eq. 7 and eq. 8).
CREST_FACTOR_LIMIT = 9.0
MTVV_RATIO_LIMIT = 1.5
VDV_RATIO_LIMIT = 1.75

COMFORT_BANDS: tuple[tuple[str, float, float], ...] = (
    ("not uncomfortable", 0.0, 0.315),
    ("a little uncomfortable", 0.315, 0.63),
    ("fairly uncomfortable", 0.5, 1.0),
    ("uncomfortable", 0.8, 1.6),
    ("very uncomfortable", 1.25, 2.5),
    ("extremely uncomfortable", 2.0, math.inf),
)
"""ISO 2631-1 Annex C.2.3 reactions (label, lower, upper) [m/s²]; a band holds lower <= a_w < upper.
The bands overlap, so one a_w can carry two labels."""


# --------------------------------------------------------------------------- signal metrics
def _signal(a: ArrayLike, where: str = "a") -> FloatArray:
    """Validate a 1-D finite signal with at least two samples."""
    x = np.asarray(a, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise InputError(f"signal must be one-dimensional with at least 2 samples, got shape "
                         f"{x.shape}", where=where)
    if not np.all(np.isfinite(x)):
        raise InputError("signal contains NaN or infinite values", where=where)
    return x


def settled_samples(n: int, fs: float, weighting: str = "Wk",
                    start: Start = "unknown") -> int:
    """Samples left out at the start of a record of ``n`` samples: the weighting's settling
    time, or 0 from rest; an `InputError` for a record too short to keep two samples, an
    unknown weighting or start (checked before any filtering, e.g. before a simulation).

    Parameters
    ----------
    n : int
        samples in the record [-].
    fs : float
        sampling rate [Hz].
    weighting : str
        one of `WEIGHTINGS`.
    start : {"unknown", "rest"}
        as in `weighted_signal`.
    """
    return _settled_samples(n, fs, _canonical(weighting), start)


def _settled_samples(n: int, fs: float, weighting: str, start: Start) -> int:
    """Samples to leave out at the start of a record: the settling time, or 0 from rest."""
    if start == "rest":
        return 0
    if start != "unknown":
        raise InputError(f"start {start!r} must be 'unknown' or 'rest'", where="start")
    skip = math.ceil(settling_time(weighting) * fs)
    if n - skip < 2:
        raise InputError(f"record of {n / fs:g} s is too short for weighting {weighting}: its "
                         f"first {skip / fs:.3g} s are the filter's settling time (ISO 8041); "
                         "give a longer record, or start='rest' for one that starts at rest",
                         where="record")
    return skip


def weighted_signal(a: ArrayLike, fs: float, weighting: str = "Wk", *,
                    start: Start = "unknown") -> FloatArray:
    """Frequency-weighted acceleration a_w(t) [m/s²] of acceleration `a` [m/s²] sampled at `fs`.

    The filter starts in the steady state of the first sample, so a constant offset (gravity,
    sensor bias) makes no start-up transient.

    Parameters
    ----------
    a : array_like
        unweighted acceleration [m/s²].
    fs : float
        sampling rate [Hz]; it must exceed twice the top of the weighting's band
        (`check_sample_rate`).
    weighting : str
        one of :data:`WEIGHTINGS`.
    start : {"unknown", "rest"}
        ``"unknown"`` (a measured record): the weighted signal is returned from the end of the
        weighting's `settling_time` on (shorter than `a`); ``"rest"`` (the record starts at
        rest, as a simulation from equilibrium): every sample.
    """
    x = _signal(a)
    name = _canonical(weighting)
    fs = check_sample_rate(_check_fs(fs), name)
    skip = _settled_samples(x.size, fs, name, start)
    sos = weighting_filter(name, fs)
    from scipy import signal

    zi = signal.sosfilt_zi(sos) * x[0]
    return signal.sosfilt(sos, x, zi=zi)[0][skip:]


def _rms(x: FloatArray) -> float:
    return float(np.sqrt(np.mean(x * x)))


def weighted_rms(a: ArrayLike, fs: float, weighting: str = "Wk", *,
                 start: Start = "unknown") -> float:
    """Weighted r.m.s. acceleration a_w [m/s²] (ISO 2631-1 eq. 1) over the record, after the
    settling time unless it starts at rest (`weighted_signal`).

    Parameters
    ----------
    a : array_like
        unweighted acceleration [m/s^2].
    fs : float
        sampling rate [Hz].
    weighting : str
        one of `WEIGHTINGS`.
    start : {"unknown", "rest"}
        as in `weighted_signal`: leave out the settling time, or not (a record from rest).
    """
    return _rms(weighted_signal(a, fs, weighting, start=start))


def _check_tau(tau: float, n: int, fs: float) -> int:
    if not (math.isfinite(tau) and tau > 0):
        raise InputError(f"integration time tau = {tau!r} must be > 0 [s]", where="tau")
    window = round(tau * fs)
    if window < 1 or window > n:
        raise InputError(f"record of {n / fs:g} s is shorter than the running r.m.s. window "
                         f"tau = {tau:g} s (or tau is below one sample)", where="tau")
    return window


def running_rms(a_w: ArrayLike, fs: float, *, tau: float = 1.0,
                method: RunningMethod = "linear") -> FloatArray:
    """Running r.m.s. a_w(t0) [m/s²] of the weighted acceleration `a_w` (ISO 2631-1 6.3.1).

    Parameters
    ----------
    a_w : array_like
        Frequency-weighted acceleration [m/s²].
    fs : float
        Sampling rate [Hz].
    tau : float
        Integration time τ [s]; the standard recommends 1 s.
    method : {"linear", "exponential"}
        ``"linear"`` (eq. 3): mean square over the last round(τ fs) samples; only complete
        windows are returned, element i ends at sample i + round(τ fs) - 1.
        ``"exponential"`` (eq. 4): y[k] = e^(-1/(τ fs)) y[k-1] + (1 - e^(-1/(τ fs))) a_w[k]²,
        started from zero; one value per sample.
    """
    x = _signal(a_w, "a_w")
    fs = _check_fs(fs)
    window = _check_tau(tau, x.size, fs)
    if method == "exponential":
        alpha = math.exp(-1.0 / (tau * fs))
        from scipy import signal

        mean_square = signal.lfilter([1.0 - alpha], [1.0, -alpha], x * x)
        return np.sqrt(mean_square)
    if method != "linear":
        raise InputError(f"method {method!r} must be 'linear' or 'exponential'", where="method")
    cumulative = np.concatenate([[0.0], np.cumsum(x * x)])
    mean_square = (cumulative[window:] - cumulative[:-window]) / window
    return np.sqrt(np.maximum(mean_square, 0.0))


def mtvv(a_w: ArrayLike, fs: float, *, tau: float = 1.0,
         method: RunningMethod = "linear") -> float:
    """Maximum transient vibration value, max a_w(t0) [m/s²] (ISO 2631-1 eq. 5).

    Parameters
    ----------
    a_w : array_like
        frequency-weighted acceleration [m/s^2].
    fs : float
        sampling rate [Hz].
    tau : float
        running r.m.s. integration time [s].
    method : {"linear", "exponential"}
        running r.m.s. integration (see `running_rms`).
    """
    return float(np.max(running_rms(a_w, fs, tau=tau, method=method)))


def vdv(a_w: ArrayLike, fs: float) -> float:
    """Fourth-power vibration dose value (Σ a_w⁴ / fs)^¼ [m/s^1.75] (ISO 2631-1 eq. 6).

    Parameters
    ----------
    a_w : array_like
        frequency-weighted acceleration [m/s^2].
    fs : float
        sampling rate [Hz].
    """
    x = _signal(a_w, "a_w")
    return float((np.sum(x**4) / _check_fs(fs)) ** 0.25)


def crest_factor(a_w: ArrayLike) -> float:
    """Crest factor max|a_w| / a_w,rms [-]; NaN for an all-zero signal.

    Parameters
    ----------
    a_w : array_like
        frequency-weighted acceleration [m/s^2].
    """
    x = _signal(a_w, "a_w")
    rms = _rms(x)
    return float(np.max(np.abs(x)) / rms) if rms > 0 else math.nan


@dataclass(frozen=True)
class BasicMethodCheck:
    """ISO 2631-1 6.3.1: is the basic (r.m.s.) method sufficient? Ratios [-] and flags.

    Attributes
    ----------
    crest_factor : float
        peak / r.m.s. of the weighted signal [-].
    mtvv_ratio : float
        MTVV / a_w (eq. 7) [-]
    vdv_ratio : float
        VDV / (a_w T^¼) (eq. 8) [-]
    crest_factor_exceeded : bool
        crest factor > 9
    mtvv_ratio_exceeded : bool
        MTVV / a_w > 1.5
    vdv_ratio_exceeded : bool
        VDV / (a_w T^¼) > 1.75
    """

    crest_factor: float
    mtvv_ratio: float  # MTVV / a_w (eq. 7)
    vdv_ratio: float  # VDV / (a_w T^¼) (eq. 8)
    crest_factor_exceeded: bool  # crest factor > 9
    mtvv_ratio_exceeded: bool  # MTVV / a_w > 1.5
    vdv_ratio_exceeded: bool  # VDV / (a_w T^¼) > 1.75

    @property
    def basic_method_sufficient(self) -> bool:
        """True when no limit is exceeded (the r.m.s. evaluation alone is adequate)."""
        return not (self.crest_factor_exceeded or self.mtvv_ratio_exceeded
                    or self.vdv_ratio_exceeded)


def check_basic_method(*, weighted_rms: float, mtvv: float, vdv: float, crest_factor: float,
                       duration: float) -> BasicMethodCheck:
    """Apply the basic-method limits of ISO 2631-1 6.3.1.

    Parameters
    ----------
    weighted_rms : float
        a_w [m/s²].
    mtvv : float
        Maximum transient vibration value [m/s²].
    vdv : float
        Vibration dose value [m/s^1.75].
    crest_factor : float
        Crest factor of the weighted signal [-].
    duration : float
        Measurement duration T [s].
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        mtvv_ratio = float(np.divide(mtvv, weighted_rms))
        vdv_ratio = float(np.divide(vdv, weighted_rms * duration**0.25))
    return BasicMethodCheck(crest_factor, mtvv_ratio, vdv_ratio,
                            bool(crest_factor > CREST_FACTOR_LIMIT),
                            bool(mtvv_ratio > MTVV_RATIO_LIMIT), bool(vdv_ratio > VDV_RATIO_LIMIT))


def vector_sum(awx: float, awy: float, awz: float, *, kx: float = 1.4, ky: float = 1.4,
               kz: float = 1.0) -> float:
    """Vibration total value a_v = sqrt(kx² awx² + ky² awy² + kz² awz²) [m/s²] (eq. 9).

    The defaults are the seated multiplying factors of ISO 2631-1 7.2.3 (health: 1.4, 1.4, 1);
    for comfort on the seat surface (8.2.2) the standard uses kx = ky = kz = 1.

    Parameters
    ----------
    awx, awy, awz : float
        weighted r.m.s. accelerations on the three axes [m/s^2].
    kx, ky, kz : float
        the axes' multiplying factors [-] (ISO 2631-1 8.2.3: 1.4, 1.4, 1 for a seated person's
        comfort).
    """
    return float(np.sqrt((kx * awx) ** 2 + (ky * awy) ** 2 + (kz * awz) ** 2))


def comfort_reactions(a_w: float) -> tuple[str, ...]:
    """Comfort reactions of ISO 2631-1 Annex C.2.3 for an a_w (or a_v) value [m/s²].

    Returns every band holding a_w (lower <= a_w < upper): one or two labels, mildest first.

    Parameters
    ----------
    a_w : float
        weighted r.m.s. acceleration [m/s^2].
    """
    value = float(a_w)
    if not (math.isfinite(value) and value >= 0):
        raise InputError(f"acceleration a_w = {a_w!r} must be finite and >= 0 [m/s²]",
                         where="a_w")
    return tuple(label for label, low, high in COMFORT_BANDS if low <= value < high)


def comfort_label(a_w: float) -> str:
    """The reaction(s) of :func:`comfort_reactions` as one string, joined by " / ".

    Parameters
    ----------
    a_w : float
        weighted r.m.s. acceleration [m/s^2].
    """
    return " / ".join(comfort_reactions(a_w))


def _json_float(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


@dataclass(frozen=True)
class ComfortResult:
    """ISO 2631-1 evaluation of one acceleration record.

    Attributes
    ----------
    weighting : str
        the ISO 2631-1 weighting applied (``Wk``, ``Wd``, ...).
    duration : float
        record length T [s]
    weighted_rms : float
        a_w [m/s²]
    vdv : float
        [m/s^1.75]
    mtvv : float
        [m/s²]
    crest_factor : float
        [-]
    comfort : str
        Annex C.2.3 reaction(s) for a_w
    comfort_reactions : tuple of str
        every Annex C.2.3 reaction band a_w falls in.
    validity : BasicMethodCheck
        whether the basic (r.m.s.) method suffices (ISO 2631-1 6.3.1).
    settling_time : float
        start of the record left out [s] (0 from rest).
    """

    weighting: str
    duration: float  # evaluated duration T [s]: the record after `settling_time`
    weighted_rms: float  # a_w [m/s²]
    vdv: float  # [m/s^1.75]
    mtvv: float  # [m/s²]
    crest_factor: float  # [-]
    comfort: str  # Annex C.2.3 reaction(s) for a_w
    comfort_reactions: tuple[str, ...]
    validity: BasicMethodCheck
    settling_time: float = 0.0  # start of the record left out [s] (0 from rest)

    def to_dict(self) -> dict[str, object]:
        """JSON-ready dictionary; non-finite numbers become None."""
        check = self.validity
        validity = {key: (_json_float(v) if isinstance(v, float) else v)
                    for key, v in asdict(check).items()}
        validity["basic_method_sufficient"] = check.basic_method_sufficient
        return {"weighting": self.weighting, "duration": self.duration,
                "settling_time": self.settling_time,
                "weighted_rms": self.weighted_rms, "vdv": self.vdv, "mtvv": self.mtvv,
                "crest_factor": _json_float(self.crest_factor), "comfort": self.comfort,
                "comfort_reactions": list(self.comfort_reactions), "validity": validity}


def evaluate_comfort(a: ArrayLike, fs: float, *, weighting: str = "Wk", tau: float = 1.0,
                     method: RunningMethod = "linear", start: Start = "unknown"
                     ) -> ComfortResult:
    """Weight acceleration `a` [m/s²] sampled at `fs` [Hz] and compute the ISO 2631-1 metrics.

    Parameters
    ----------
    a : array_like
        Unweighted acceleration [m/s²].
    fs : float
        Sampling rate [Hz].
    weighting : str
        One of :data:`WEIGHTINGS`.
    tau : float
        Running r.m.s. integration time [s].
    method : {"linear", "exponential"}
        Running r.m.s. integration (see :func:`running_rms`).
    start : {"unknown", "rest"}
        what preceded the record: ``"unknown"`` (measured) evaluates it after the weighting's
        settling time, ``"rest"`` (a simulation from equilibrium) from its first sample (see
        the module docstring).
    """
    name = _canonical(weighting)
    a_w = weighted_signal(a, fs, name, start=start)
    n = np.asarray(a).size
    duration = a_w.size / float(fs)
    rms = _rms(a_w)
    # a record shorter than the running r.m.s. window has no MTVV (ISO 2631-1 eq. 5): NaN, and
    # the other values stand (a short simulated bump is still judged by its a_w and VDV)
    short = round(tau * fs) > a_w.size and math.isfinite(tau) and tau > 0
    transient = math.nan if short else mtvv(a_w, fs, tau=tau, method=method)
    dose, crest = vdv(a_w, fs), crest_factor(a_w)
    check = check_basic_method(weighted_rms=rms, mtvv=transient, vdv=dose, crest_factor=crest,
                               duration=duration)
    return ComfortResult(name, duration, rms, dose, transient, crest, comfort_label(rms),
                         comfort_reactions(rms), check, (n - a_w.size) / float(fs))
