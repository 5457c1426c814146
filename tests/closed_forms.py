"""Closed forms shared by the tests: the quarter car on white road velocity."""

from __future__ import annotations

import math

from ridelab.roads import N0, class_level

# mathworks-quarter (MathWorks active-suspension example): kg, N/m, N s/m
MS, MU, KS, CS, KT = 300.0, 60.0, 16000.0, 1000.0, 190000.0


def white_velocity_intensity(road_class: str, speed: float) -> float:
    """q [m^2/s] with E[ż_r(t) ż_r(t+τ)] = q δ(τ) for an ISO 8608 road of waviness 2.

    G_d(n) = G0 n0² / n², so at speed v the road velocity ż_r = v dz/dx has the one-sided
    temporal PSD (2π f)² G_d(f / v) / v = 4π² G0 n0² v, constant; a one-sided PSD 2q.
    """
    return 2.0 * math.pi**2 * class_level(road_class) * N0**2 * speed


def quarter_car_variances(q: float, *, cs: float = CS) -> dict[str, float]:
    """Classic quarter-car variances for white road velocity of intensity q (no tyre damping),
    at suspension damping ``cs`` [N s/m].

    ms z̈s = −ks (zs − zu) − cs (żs − żu);  mu z̈u = ks (zs − zu) + cs (żs − żu) − kt (zu − zr).
    With Δ(s) = ms mu s⁴ + cs (ms + mu) s³ + (ks (ms + mu) + kt ms) s² + cs kt s + ks kt the
    transfer functions from ż_r are: body acceleration kt (cs s² + ks s) / Δ, suspension travel
    −kt ms s / Δ, tyre deflection −(ms mu s³ + cs (ms + mu) s² + ks (ms + mu) s) / Δ. The
    fourth-order mean-square integral (James, Nichols & Phillips 1947; Newland, "Random
    Vibrations", appendix 1), var = (q / 2π) ∫ |H(jω)|² dω, simplifies to the forms below.
    """
    m = MS + MU
    return {
        "body.a": q / (2.0 * MS**2) * (KT * cs + KS**2 * m / cs),
        "susp.travel": q * m / (2.0 * cs),
        "tire.defl": q / (2.0 * cs * KT**2 * MS**2) * (
            KT**2 * MS**2 * MU + KT * cs**2 * m**2 - 2.0 * KT * KS * MS * MU * m
            + KS**2 * m**3),
    }
