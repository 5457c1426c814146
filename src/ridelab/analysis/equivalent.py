"""Statistical (equivalent) linearisation of the suspension's curves on a random road.

A curve ``C(s)`` (a damper's force against the extension rate, a bump stop's against the
travel, an anti-roll bar's against the travel difference: every kind of `ridelab.elements`)
acted on by a Gaussian argument ``s ~ N(m, σ²)`` is replaced
by the linear law that minimises the mean-square error (Booton 1954; Roberts & Spanos,
*Random Vibration and Statistical Linearization*, 1990, ch. 4):

    C(s) ≈ E[C] + g (s - m),   g = E[(s - m) C(s)] / σ²  (= E[C'(s)], Stein's lemma).

For a piecewise-linear curve both expectations are closed forms in the normal distribution's
partial moments (`gaussian_gain`). The iteration starts at the tangents (the linear model),
computes the arguments' RMS by covariance analysis (`covariance_rms`) with the equivalent
rates ``tangent + g`` and the arguments' means from the constant part ``E[C] - g m`` (an
asymmetric damper's mean force jacks the body down: its mean travel is ``-bias / k``), and
repeats until the rates settle.

**The residual.** The linear law leaves out ``r = C(s) - E[C] - g (s - m)``, which is
uncorrelated with ``s`` but not small: an asymmetric damper's force holds a rectified part
``~ |v|`` whose slow fluctuations drive the body mode. Classical statistical linearisation
drops it and, for a damper with rebound three times compression on the quarter car,
under-predicts body acceleration by 3-5 % and travel by 7-9 %. Here the residual is kept as
a second, independent excitation of the equivalent linear system (the Wiener-Hermite
expansion of a function of a Gaussian process; Roberts & Spanos ch. 4, Price's theorem):
with ``C(m + σu) = Σ b_n He_n(u) / √n!`` and the arguments' correlation functions
``ρ_ij(τ)``, the residuals' cross-covariances are ``Σ_{n≥2} b_in b_jn ρ_ij(τ)^n`` (uncorrelated
with the road, since every He_n, n ≥ 2, is orthogonal to the Gaussian inputs). Their spectra
(FFT on a uniform grid up to four times the road's top frequency) drive the correction
inputs through the equivalent model; the outputs' variances add (`_residual`, once the rates
have settled: iterating the rates with the residual's share in each σ gains 0.5 % at most
and runs away with a stiff bump stop, whose residual feeds its own engagement). Only the
dampers' residuals are kept: a stiff bump stop's residual is no independent excitation (it
arises only when the travel is large and acts against it), and keeping it over-predicts
(class D, the catalogue damper below: body acceleration +2.8 % with it, -1.4 % without; the
stops, the springs and the anti-roll bars are linearised classically). With it
the quarter car's errors against long simulations fall to about 1 % (body acceleration),
2 % (tyre load) and 4 % (travel, whose remaining deficit sits below 1 Hz: the true rate is
skewed, not Gaussian; `tests/test_curves.py` has the figures). The outputs' RMS include
their means (what a long simulation measures). The tyres are taken as never lifting off.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr

from ..elements import CurveKind, placed_curves
from ..errors import ComputationError, InputError
from ..metrics.weighting import weighting_response
from ..models.build import build_linear_model
from ..params.vehicle import Corner, VehicleParams
from ..roads import Road, WheelPosition
from ..vehicle import Vehicle
from ._random_case import RMSResult, _case
from .covariance import covariance_rms
from .spectral import _resolvent, _track_response

__all__ = ["equivalent_rms", "gaussian_gain", "hermite_coefficients"]

_TOL = 1e-7  # relative change of every equivalent rate at which the iteration stops [-]
_MAX_ITER = 200


def _phi(u: np.ndarray) -> np.ndarray:
    return np.where(np.isfinite(u), np.exp(-0.5 * np.where(np.isfinite(u), u, 0.0) ** 2)
                    / math.sqrt(2.0 * math.pi), 0.0)


def gaussian_gain(x: np.ndarray, f: np.ndarray, mean: float, sigma: float
                  ) -> tuple[float, float]:
    """``(E[C], g)`` of a piecewise-linear curve (breakpoints ``x``, ``f``; extrapolated along
    its end segments) for a Gaussian argument of ``mean`` and standard deviation ``sigma``:
    the mean value and the equivalent gain ``E[(s - m) C(s)] / σ²``."""
    slopes = np.diff(f) / np.diff(x)
    if not sigma > 0.0:
        j = int(np.clip(np.searchsorted(x, mean) - 1, 0, slopes.size - 1))
        return float(np.interp(mean, x, f) if x[0] <= mean <= x[-1]
                     else f[j] + slopes[j] * (mean - x[j])), float(slopes[j])
    edges = np.concatenate([[-np.inf], x[1:-1], [np.inf]])
    a = (edges[:-1] - mean) / sigma
    b = (edges[1:] - mean) / sigma
    pa, pb = _phi(a), _phi(b)
    p0 = ndtr(b) - ndtr(a)  # E[1], E[u], E[u^2] over each segment, u = (s - m) / σ
    p1 = pa - pb
    with np.errstate(invalid="ignore"):
        p2 = p0 + np.where(np.isfinite(a), a * pa, 0.0) - np.where(np.isfinite(b), b * pb, 0.0)
    offset = f[:-1] - slopes * x[:-1] + slopes * mean  # the segment's C at s = m
    mean_c = float(np.sum(offset * p0 + slopes * sigma * p1))
    gain = float(np.sum(offset * p1 + slopes * sigma * p2) / sigma)
    return mean_c, gain


@dataclass(frozen=True)
class _Element:
    """A curve of the vehicle (`ridelab.elements`): its kind, place (corner names), where
    (corner or axle, for the details), its argument's output and correction input, its
    correction curve over the linear model's tangent."""

    kind: CurveKind
    place: tuple[str, ...]
    where: str
    argument: str
    input: str
    x: np.ndarray
    c: np.ndarray


def _elements(params: VehicleParams) -> list[_Element]:
    model = build_linear_model(params, nonlinear=True)
    corners = {c.name: c for c in params.corners}
    return [_Element(kind, tuple(c.name for c in place), element.corner or element.axle,
                     element.reads[kind.argument], element.input, *curve)
            for element, kind, place, curve in placed_curves(model.catalogue, corners)]


def _place(params: VehicleParams, el: _Element) -> tuple[Corner, ...]:
    by_name = {c.name: c for c in params.corners}
    return tuple(by_name[n] for n in el.place)


def _equivalent_params(params: VehicleParams, elements: list[_Element],
                       gains: np.ndarray) -> VehicleParams:
    corners = {c.name: c for c in params.corners}
    for el, g in zip(elements, gains, strict=True):
        place = tuple(corners[n] for n in el.place)
        corners.update({c.name: c for c in el.kind.with_gain(place, float(g))})
    return dataclasses.replace(params, corners=tuple(corners[c.name] for c in params.corners))


def equivalent_rms(car: Vehicle, road: str | Road, *, speed: float | str,
                   outputs: Sequence[str] | None = None,
                   weighting: Mapping[str, str] | None = None,
                   residual: bool = True) -> RMSResult:
    """Stationary RMS on an ISO 8608 road with the suspension's curves statistically
    linearised (see the module docstring).

    Parameters
    ----------
    car : Vehicle
        the vehicle (its damper curves and bump stops; without any, the result is
        `covariance_rms`).
    road : str or Road
        an ISO 8608 road (waviness 2).
    speed : float or str
        [m/s].
    outputs : sequence of str, optional
        the model outputs (default all).
    weighting : mapping, optional
        output -> ISO 2631-1 weighting, as in `covariance_rms` (weighted keys have no mean).
    residual : bool
        keep the linearisation's residual as an independent excitation (default; the module
        docstring); False gives classical statistical linearisation.

    Returns
    -------
    RMSResult
        ``method="covariance"``; `details` gives ``linearisation="statistical"``, the
        ``iterations``, ``residual`` and each curve's ``equivalent`` rate [N s/m or N/m] and
        mean force [N].

    Raises
    ------
    ComputationError
        the iteration does not settle in 200 steps.
    """
    if not isinstance(car, Vehicle):
        raise InputError("statistical linearisation needs the Vehicle (its curves)",
                         where="linearisation")
    elements = _elements(car.params)
    from ..vehicle import vehicle_wheels

    wheels = vehicle_wheels(car)
    names = tuple(car.linear_model().outputs if outputs is None else outputs)
    asked = tuple(dict.fromkeys((*names, *(e.argument for e in elements))))
    gains, bias, res, means, iteration = _settle(car, elements, road, speed, asked, wheels,
                                                 weighting)
    added: dict[str, float] = {}
    dampers = [e for e in elements if e.kind.residual]  # the residual's elements
    if residual and dampers:
        added = _residual(_equivalent_params(car.params, elements, gains), dampers,
                          [means[e.argument] for e in dampers],
                          np.array([res[e.argument] for e in dampers]), road, speed, asked,
                          wheels, weighting)
    unasked = set(asked) - set(names)  # the curves' arguments, when not asked for
    rms = {k: math.sqrt(v**2 + added.get(k, 0.0) + means.get(k, 0.0) ** 2)
           for k, v in res.rms.items() if k not in unasked}
    details = {**res.details, "linearisation": "statistical", "iterations": iteration,
               "residual": bool(residual),
               "equivalent": [{"corner": e.where, "kind": e.kind.name,
                               "rate": float(g), "bias": float(b)}
                              for e, g, b in zip(elements, gains, bias, strict=True)]}
    return dataclasses.replace(res, rms=rms, details=details)


def _settle(car: Vehicle, elements: list[_Element], road: str | Road, speed: float | str,
            asked: tuple[str, ...], wheels: tuple[WheelPosition, ...],
            weighting: Mapping[str, str] | None) -> tuple[np.ndarray, np.ndarray, RMSResult,
                                                          dict[str, float], int]:
    """Iterate the equivalent rates and constant forces from the tangents to their fixed
    point; return the rates, the constant forces, the covariance result, the outputs' means
    and the number of iterations."""
    gains = np.zeros(len(elements))
    bias = np.zeros(len(elements))
    scale = np.array([e.kind.rate(_place(car.params, e)) for e in elements]) + 1.0
    for iteration in range(1, _MAX_ITER + 1):
        params = _equivalent_params(car.params, elements, gains)
        model = build_linear_model(params)
        res = covariance_rms(model, road, speed=speed, outputs=asked, wheels=wheels,
                             weighting=weighting)
        means = _means(params, elements, bias, asked)
        new_gains, new_bias = np.zeros_like(gains), np.zeros_like(bias)
        for i, el in enumerate(elements):
            m = means[el.argument]
            mean_c, g = gaussian_gain(el.x, el.c, m, res[el.argument])
            new_gains[i], new_bias[i] = g, mean_c - g * m
        done = np.all(np.abs(new_gains - gains) <= _TOL * scale) and np.all(
            np.abs(new_bias - bias) <= _TOL * (np.abs(bias) + 1.0))
        gains, bias = new_gains, new_bias
        if done:
            return gains, bias, res, means, iteration
    raise ComputationError("statistical linearisation did not settle in "
                           f"{_MAX_ITER} iterations")


_GRID = 2**16  # points of the residual's uniform frequency grid (two-sided)
_TOP = 3.0  # the grid's Nyquist frequency over the road's top frequency [-]
_TERMS = 40  # Wiener-Hermite terms of each curve (their variances fall as n^-2.5)
_CHUNK = 4096  # frequencies per resolvent


def hermite_coefficients(x: np.ndarray, c: np.ndarray, mean: float, sigma: float,
                         terms: int = _TERMS) -> np.ndarray:
    """Coefficients ``b_n`` of ``C(mean + σ u) = Σ b_n He_n(u) / √n!`` for a standard normal
    ``u`` (``b_0 = E[C]``, ``b_1 = σ g``), by quadrature on a fine grid of ``u``.

    Parameters
    ----------
    x, c : ndarray
        the curve's breakpoints [argument unit, N] (extrapolated along its end segments).
    mean, sigma : float
        the argument's mean and standard deviation [its unit].
    terms : int
        how many coefficients (n = 0 .. terms - 1).
    """
    u = np.linspace(-10.0, 10.0, 16001)
    w = np.exp(-0.5 * u * u) * ((u[1] - u[0]) / math.sqrt(2.0 * math.pi))
    arg = mean + sigma * u
    slopes = np.diff(c) / np.diff(x)
    j = np.clip(np.searchsorted(x, arg) - 1, 0, slopes.size - 1)
    values = w * (c[j] + slopes[j] * (arg - x[j]))
    out = np.empty(terms)
    prev, cur = np.zeros_like(u), np.ones_like(u)  # He_n / √n!, by the recurrence
    for n in range(terms):
        out[n] = float(np.sum(values * cur))
        prev, cur = cur, (u * cur - math.sqrt(n) * prev) / math.sqrt(n + 1)
    return out


def _residual(params: VehicleParams, elements: list[_Element], means: Sequence[float],
              sigmas: np.ndarray, road: str | Road, speed: float | str,
              names: tuple[str, ...], wheels: tuple[WheelPosition, ...],
              weighting: Mapping[str, str] | None) -> dict[str, float]:
    """The variance [unit^2] each result key gets from the curves' residuals (module
    docstring), the equivalent model driven by them through its correction inputs."""
    model = build_linear_model(params, nonlinear=True)
    case = _case(model, road, speed=speed, wheels=wheels, outputs=names, weighting=weighting,
                 band=None)
    half = _GRID // 2
    df = 2.0 * _TOP * case.band[1] * case.speed / _GRID
    f = np.arange(half + 1) * df
    n = f / case.speed
    inside = (n >= case.band[0]) & (n <= case.band[1])
    psd = np.zeros(f.size)
    psd[inside] = case.road.psd(n[inside]) / case.speed
    s = 2j * np.pi * f
    keys = case.keys
    arg_rows = [keys.index(e.argument) for e in elements]
    per_track = {t: _track_response(case, t, s, delay=True)[arg_rows] for t in case.tracks}
    # one-sided cross-spectra of the arguments (their Gaussian parts)
    G = np.zeros((len(elements), len(elements), f.size), dtype=complex)
    for h in per_track.values():
        G += np.conj(h)[:, None] * h[None, :]
    if len(per_track) == 2:
        gamma = np.zeros(f.size)
        gamma[inside] = case.road.coherence(n[inside])
        left, right = per_track["left"], per_track["right"]
        G += gamma * (np.conj(left)[:, None] * right[None, :]
                      + np.conj(right)[:, None] * left[None, :])
    G *= psd
    full = np.zeros((*G.shape[:2], _GRID), dtype=complex)  # two-sided: S(-f) = S(f)*
    full[..., : half + 1] = 0.5 * G
    full[..., half + 1:] = 0.5 * np.conj(G[..., 1:half][..., ::-1])
    R = np.fft.ifft(full, axis=-1).real * (_GRID * df)  # correlation functions, tau = k dt
    linear = np.sqrt(np.maximum(np.diagonal(R[..., 0]), 1e-300))
    b = [hermite_coefficients(e.x, e.c, m, sg) for e, m, sg in
         zip(elements, means, sigmas, strict=True)]
    Rr = np.zeros_like(R)
    for i in range(len(elements)):
        for j in range(len(elements)):
            rho = R[i, j] / (linear[i] * linear[j])
            power = rho * rho
            for k in range(2, _TERMS):
                Rr[i, j] += b[i][k] * b[j][k] * power
                power = power * rho
    Sr = np.fft.fft(Rr, axis=-1)[..., : half + 1] / (_GRID * df)  # two-sided, f >= 0
    # the correction inputs' responses; a kernel correction is -C(s) (the sign drops out)
    cols = [model.input_index(e.input) for e in elements]
    rows = list(case.rows)
    weights = np.ones((len(keys), f.size), dtype=complex)
    for row, (_, w) in enumerate(case.weighted, start=len(case.outputs)):
        weights[row] = weighting_response(w, f)
    Sy = np.zeros((len(keys), f.size))
    lam, V = np.linalg.eig(model.A)
    direct = np.linalg.cond(V) >= 1e8  # ill-conditioned eigenvectors: solve at each s
    CV = model.C[rows] @ V
    VB = np.linalg.solve(V, model.B[:, cols]) if not direct else np.zeros((V.shape[0], 0))
    for lo in range(0, f.size, _CHUNK):
        part = slice(lo, min(lo + _CHUNK, f.size))
        if direct:
            H = np.stack([model.C[rows] @ _resolvent(model.A, np.repeat(
                model.B[:, [col]], s[part].size, axis=1), s[part]) for col in cols], axis=1)
        else:
            H = np.einsum("kx,xi,xf->kif", CV, VB, 1.0 / (s[None, part] - lam[:, None]),
                          optimize=True)
        H = (H + model.D[rows][:, cols][..., None]) * weights[:, None, part]
        Sy[:, part] = np.einsum("kif,ijf,kjf->kf", np.conj(H), Sr[..., part], H).real
    var = df * (Sy[:, 0] + 2.0 * Sy[:, 1:half].sum(axis=1) + Sy[:, half])
    return {k: float(max(v, 0.0)) for k, v in zip(keys, var, strict=True)}


def _means(params: VehicleParams, elements: list[_Element], bias: np.ndarray,
           names: tuple[str, ...]) -> dict[str, float]:
    """Mean of each output under the curves' constant forces ``-bias`` (through the
    suspensions' correction inputs): the DC gain of the equivalent simulation model."""
    if not elements or not np.any(bias):
        return dict.fromkeys(names, 0.0)
    model = build_linear_model(params, nonlinear=True)
    u = np.zeros(len(model.inputs))
    for el, b in zip(elements, bias, strict=True):
        u[model.input_index(el.input)] -= b
    x = -np.linalg.solve(model.A, model.B @ u)
    y = model.C @ x + model.D @ u
    return {n: float(y[model.output_index(n)]) for n in names}
