"""The kinds and parameter layouts of the control laws, without the compiled laws.

Controller designs (`ridelab.controllers`) pack their parameters by these constants and the
compiled kernel (`ridelab.simulation.laws`) reads them; this module imports nothing heavy, so a
design, the spec parser and ``ridelab presets`` do not load numba.
"""

from __future__ import annotations

__all__ = [
    "AW_BACK",
    "AW_CLAMP",
    "AW_NONE",
    "FZ_HEAD",
    "HEADER",
    "LAW_FUZZY",
    "LAW_LINEAR",
    "LAW_PASSIVE",
    "LAW_PID",
    "LAW_SEMIACTIVE",
    "LAW_SMC",
    "PID_AW",
    "PID_KD",
    "PID_KI",
    "PID_KP",
    "PID_R",
    "PID_STATES",
    "PID_TAU",
    "PID_TS",
    "PID_TT",
    "PID_UMAX",
    "SA_ALPHA",
    "SA_CGND",
    "SA_CMAX",
    "SA_CMIN",
    "SA_CONTINUOUS",
    "SA_CSKY",
    "SA_MODE",
    "SA_ON_OFF",
    "SA_POINTS",
    "SA_VEPS",
]

#: the law kinds `ridelab.simulation.laws.step` dispatches on
LAW_PASSIVE, LAW_LINEAR = 0, 1
LAW_SEMIACTIVE, LAW_PID, LAW_SMC, LAW_FUZZY = 2, 3, 4, 5

#: length of the common header ``[n_corners, ny, n_signals, block_length]`` of the nonlinear laws
HEADER = 4

# semi-active block: c_min, c_max, c_sky, c_ground [N s/m], alpha [-], v_eps [m/s], mode,
# points m of the bound curves (0: the constant bounds), then the soft curve's m rates
# [m/s] and forces [N] and the firm curve's
SA_CMIN, SA_CMAX, SA_CSKY, SA_CGND, SA_ALPHA, SA_VEPS, SA_MODE, SA_POINTS = range(8)
SA_ON_OFF, SA_CONTINUOUS = 0, 1
# PID block: set point, kp, ki, kd, tau_d, u_max, anti-windup mode, tracking time, Ts
PID_R, PID_KP, PID_KI, PID_KD, PID_TAU, PID_UMAX, PID_AW, PID_TT, PID_TS = range(9)
AW_NONE, AW_BACK, AW_CLAMP = 0, 1, 2
# PID state per corner: integral, derivative, previous measurement
PID_STATES = 3
# fuzzy block header: observer states, predictor states, memberships, premises, delay, ring
FZ_HEAD = 6
