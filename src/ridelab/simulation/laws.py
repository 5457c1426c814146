"""Control laws the compiled kernel can run, chosen by an integer kind.

Each law is a jitted ``f(y, xc, p, u)``: measurements ``y``, controller state ``xc`` (updated
in place), packed parameters ``p``, commands ``u`` (written). Adding a family means adding its
function here and a branch in `step`; integer dispatch (rather than passing functions) keeps
the kernel cacheable on disk, so a new process does not recompile it.

The nonlinear families (`ridelab.controllers.semiactive`, ``pid``, ``sliding``, ``fuzzy``)
share one packing rule: ``p`` starts with ``[n_corners, ny, n_signals_per_corner,
block_length]`` and a mixing matrix ``W`` of shape ``(n_corners * n_signals_per_corner, ny)``,
row-major, so the law works on derived signals ``s = W y`` (a corner's body velocity as a
combination of state measurements, for instance); then follow equal-sized per-corner blocks
whose layout each law documents. `ridelab.controllers.nonlinear.pack_law` builds them.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ..law_kinds import (
    AW_BACK,
    AW_CLAMP,
    FZ_HEAD,
    HEADER,
    LAW_FUZZY,
    LAW_LINEAR,
    LAW_PASSIVE,
    LAW_PID,
    LAW_SEMIACTIVE,
    LAW_SMC,
    PID_AW,
    PID_KD,
    PID_KI,
    PID_KP,
    PID_R,
    PID_STATES,
    PID_TAU,
    PID_TS,
    PID_TT,
    PID_UMAX,
    SA_ALPHA,
    SA_CGND,
    SA_CMAX,
    SA_CMIN,
    SA_CONTINUOUS,
    SA_CSKY,
    SA_MODE,
    SA_POINTS,
    SA_VEPS,
)

__all__ = [
    "FZ_HEAD",
    "HEADER",
    "LAW_FUZZY",
    "LAW_LINEAR",
    "LAW_PASSIVE",
    "LAW_PID",
    "LAW_SEMIACTIVE",
    "LAW_SMC",
    "fuzzy_step",
    "linear_step",
    "passive_step",
    "pid_step",
    "semiactive_step",
    "smc_step",
    "step",
]


@nb.njit(cache=True)
def passive_step(y, xc, p, u):  # pragma: no cover - compiled
    """Controller step that commands zero (a passive car has no commands at all)."""
    for i in range(u.size):
        u[i] = 0.0


@nb.njit(cache=True)
def linear_step(y, xc, p, u):  # pragma: no cover - compiled
    """Discrete linear controller: ``u = Cd xc + Dd y``; ``xc <- Ad xc + Bd y``.

    ``p`` packs ``[nc, ny, nu, Ad (nc*nc), Bd (nc*ny), Cd (nu*nc), Dd (nu*ny)]`` row-major.
    """
    nc, ny, nu = int(p[0]), int(p[1]), int(p[2])
    o_bd = 3 + nc * nc
    o_cd = o_bd + nc * ny
    o_dd = o_cd + nu * nc
    for r in range(nu):
        u[r] = _row_dot(p, o_cd + r * nc, xc) + _row_dot(p, o_dd + r * ny, y)
    xn = np.empty(nc)
    for r in range(nc):
        xn[r] = _row_dot(p, 3 + r * nc, xc) + _row_dot(p, o_bd + r * ny, y)
    for r in range(nc):
        xc[r] = xn[r]


# -- shared helpers ---------------------------------------------------------------------------
# Loops rather than ``reshape`` and ``@``: numba compiles reshape's shape checks and their error
# messages into every caller (most of the laws' first-run compile time), and ``@`` on short
# vectors calls BLAS (~100 ns a call).
@nb.njit(cache=True)
def _row_dot(p, o, v):  # pragma: no cover - compiled
    """``p[o : o + v.size] . v``."""
    acc = 0.0
    for i in range(v.size):
        acc += p[o + i] * v[i]
    return acc


@nb.njit(cache=True)
def _clip(v, lo, hi):  # pragma: no cover - compiled
    return lo if v < lo else (hi if v > hi else v)


@nb.njit(cache=True)
def _signals(y, p):  # pragma: no cover - compiled
    """Derived signals ``s = W y`` (n_corners*n_signals) and the offset of the first block."""
    nc, ny, ns = int(p[0]), int(p[1]), int(p[2])
    s = np.empty(nc * ns)
    for r in range(nc * ns):
        s[r] = _row_dot(p, HEADER + r * ny, y)
    return s, HEADER + nc * ns * ny


@nb.njit(cache=True)
def _sat(x):  # pragma: no cover - compiled
    """Unit saturation, the boundary-layer replacement of sign(x)."""
    return _clip(x, -1.0, 1.0)


# -- semi-active: skyhook, groundhook, hybrid ------------------------------------------------
@nb.njit(cache=True)
def _desired(v_abs, v_rel, gain, c_min, c_max, v_eps, continuous):  # pragma: no cover
    """Damping that makes the damper force ``-c v_rel`` follow ``-gain v_abs`` [N s/m]."""
    if continuous:
        den = v_rel if abs(v_rel) >= v_eps else (v_eps if v_rel >= 0.0 else -v_eps)
        return _clip(gain * v_abs / den, c_min, c_max)
    return c_max if v_abs * v_rel > 0.0 else c_min


@nb.njit(cache=True)
def _curve_at(p, o, m, v):  # pragma: no cover - compiled
    """The curve of ``m`` rates ``p[o:o+m]`` and forces ``p[o+m:o+2m]`` at v, extrapolated
    along its end segments."""
    j = 0
    while j < m - 2 and v >= p[o + j + 1]:
        j += 1
    x0, x1, f0, f1 = p[o + j], p[o + j + 1], p[o + m + j], p[o + m + j + 1]
    return f0 + (f1 - f0) * (v - x0) / (x1 - x0)


@nb.njit(cache=True)
def semiactive_step(y, xc, p, u):  # pragma: no cover - compiled
    """Hybrid skyhook/groundhook damping command of each corner [N s/m].

    Signals per corner: body velocity ``v_b``, extension rate ``v_rel = v_b - v_w``, wheel
    velocity ``v_w`` [m/s]. Block: ``[c_min, c_max, c_sky, c_ground, alpha, v_eps, mode]``.
    Skyhook wants the body force ``-c_sky v_b`` (achievable when ``v_b v_rel > 0``),
    groundhook the wheel force ``-c_ground v_w``; the damper puts ``+c v_rel`` on the wheel, so
    it is achievable when ``-v_w v_rel > 0``. The command is
    ``alpha c_skyhook + (1 - alpha) c_groundhook``, each part within [c_min, c_max]; with
    bound curves (``m > 0``) these are ``F_soft(v_rel) / v_rel`` and ``F_firm(v_rel) / v_rel``
    (at ``±v_eps`` for a smaller rate), so the force stays between the two characteristics.
    """
    s, o = _signals(y, p)
    nc, blk = int(p[0]), int(p[3])
    for c in range(nc):
        b = o + c * blk
        v_b, v_rel, v_w = s[3 * c], s[3 * c + 1], s[3 * c + 2]
        lo, hi, eps = p[b + SA_CMIN], p[b + SA_CMAX], p[b + SA_VEPS]
        m = int(p[b + SA_POINTS])
        if m > 0:  # bounds as curves: the soft and the firm force per rate at this rate
            v = v_rel if abs(v_rel) >= eps else (eps if v_rel >= 0.0 else -eps)
            lo = max(0.0, _curve_at(p, b + SA_POINTS + 1, m, v) / v)
            hi = max(lo, _curve_at(p, b + SA_POINTS + 1 + 2 * m, m, v) / v)
        cont = int(p[b + SA_MODE]) == SA_CONTINUOUS
        sky = _desired(v_b, v_rel, p[b + SA_CSKY], lo, hi, eps, cont)
        gnd = _desired(-v_w, v_rel, p[b + SA_CGND], lo, hi, eps, cont)
        alpha = p[b + SA_ALPHA]
        u[c] = alpha * sky + (1.0 - alpha) * gnd


# -- PID ---------------------------------------------------------------------------------------
@nb.njit(cache=True)
def pid_step(y, xc, p, u):  # pragma: no cover - compiled
    """Discrete PID of each corner on one signal toward its set point, with saturation.

    ``e = r - y``; ``u = clip(kp e + I + D, -u_max, u_max)``. D filters the derivative of
    the *measurement* (no set-point kick): backward Euler of ``-kd s / (tau_d s + 1)``.
    The integral is forward Euler; anti-windup: none, back-calculation
    (``I += Ts (ki e + (u_sat - u_raw) / T_t)``) or clamping (no integration while saturated
    in the direction of the error). State per corner: ``[I, D, previous y]``.
    """
    s, o = _signals(y, p)
    nc, blk = int(p[0]), int(p[3])
    for c in range(nc):
        b, x = o + c * blk, PID_STATES * c
        meas = s[c]
        e = p[b + PID_R] - meas
        ts, tau = p[b + PID_TS], p[b + PID_TAU]
        d = (tau * xc[x + 1] - p[b + PID_KD] * (meas - xc[x + 2])) / (tau + ts)
        raw = p[b + PID_KP] * e + xc[x] + d
        lim = p[b + PID_UMAX]
        sat = _clip(raw, -lim, lim)
        mode = int(p[b + PID_AW])
        inc = p[b + PID_KI] * e
        if mode == AW_BACK:
            inc += (sat - raw) / p[b + PID_TT]
        elif mode == AW_CLAMP and sat != raw and inc * raw > 0.0:
            inc = 0.0
        xc[x] += ts * inc
        xc[x + 1] = d
        xc[x + 2] = meas
        u[c] = sat


# -- PI sliding mode ---------------------------------------------------------------------------
@nb.njit(cache=True)
def smc_step(y, xc, p, u):  # pragma: no cover - compiled
    """Proportional-integral sliding-mode control of each corner's quarter car.

    Signals per corner: the quarter-car state ``x = [z_b, z_w, z_b', z_w']``. Block:
    ``[C (4), M = C A - C B K (4), K (4), (C B)^-1, rho, phi, u_max, Ts]``.
    ``sigma = C x - I``, ``I' = M x``; ``u = -K x - (C B)^-1 rho sat(sigma / phi)``, clipped
    to ``u_max``. State per corner: the integral ``I``.
    """
    s, o = _signals(y, p)
    nc, blk = int(p[0]), int(p[3])
    for c in range(nc):
        b = o + c * blk
        x = s[4 * c: 4 * c + 4]
        sigma = _row_dot(p, b, x) - xc[c]
        k_x = _row_dot(p, b + 8, x)
        raw = -k_x - p[b + 12] * p[b + 13] * _sat(sigma / p[b + 14])
        u[c] = _clip(raw, -p[b + 15], p[b + 15])
        xc[c] += p[b + 16] * _row_dot(p, b + 4, x)


# -- fuzzy SIRMs with a disturbance observer and a Smith predictor ---------------------------
@nb.njit(cache=True)
def _tri_module(x, centres, outputs):  # pragma: no cover - compiled
    """Output of one single-input rule module: triangular partition, singleton consequents.

    ``x`` is clipped to the outer centres; neighbouring triangles cross at 0.5, so the
    weighted mean reduces to linear interpolation between the two active rules.
    """
    n = centres.size
    x = _clip(x, centres[0], centres[n - 1])
    for j in range(n - 1):
        if x <= centres[j + 1]:
            mu = (centres[j + 1] - x) / (centres[j + 1] - centres[j])
            return mu * outputs[j] + (1.0 - mu) * outputs[j + 1]
    return outputs[n - 1]


@nb.njit(cache=True)
def _sirms(prem, p, q, nm):  # pragma: no cover - compiled
    """Sum of importance x module output over the premises; offset after the rule blocks."""
    total = 0.0
    for i in range(prem.size):
        scale, weight = p[q], p[q + 1]
        total += weight * _tri_module(prem[i] / scale, p[q + 2: q + 2 + nm],
                                      p[q + 2 + nm: q + 2 + 2 * nm])
        q += 2 + 2 * nm
    return total, q


@nb.njit(cache=True)
def _dead_time(xc, ring, nd, cmd):  # pragma: no cover - compiled
    """Push ``cmd`` into the dead-time register ``xc[ring: ring + nd]`` (newest first); return
    the command leaving it now, issued ``nd`` samples ago (0 before the first). A shift
    register rather than a ring indexed by the sample count: the law stays time-invariant, so
    its linearisation at one sample holds at every sample (`ridelab.simulation.stability`)."""
    if nd == 0:
        return cmd
    old = xc[ring + nd - 1]
    for j in range(nd - 1, 0, -1):
        xc[ring + j] = xc[ring + j - 1]
    xc[ring] = cmd
    return old


@nb.njit(cache=True)
def fuzzy_step(y, xc, p, u):  # pragma: no cover - compiled
    """SIRMs fuzzy force of each corner, premises from a road observer, Smith-predicted.

    Signals per corner: ``[body.a, wheel.a, susp.travel]``. Block (written by
    `ridelab.controllers.fuzzy.pack_fuzzy_block`): ``[no, nq, nm, npr, delay, ring]``; the
    observer ``Phi_o (no x no), G_f (no), G_y (no x 3)`` and the sensors' force feedthrough
    ``D_y (3)``; premise rows ``Px (npr x no), Py (npr x 3), Pq (npr x nq)``; the predictor
    ``Phi_q (nq x nq), G_q (nq)`` and the actuator lag's ``alpha``; per premise ``scale,
    importance, centres (nm), outputs (nm)``; then ``u_max``.

    State: ``[k, then per corner x_hat (no), dx (nq), df, f_applied, ring (ring)]``: the
    sample count, the observer estimate, the Smith predictor's state and lag differences
    (undelayed minus delayed command), the modelled applied force, and the commands still in
    the dead time (newest first, the first ``delay`` slots of a register as long as the longest
    delay of all corners).
    """
    s, o = _signals(y, p)
    nc, blk = int(p[0]), int(p[3])
    k = int(xc[0])
    for c in range(nc):
        b = o + c * blk
        no, nq, nm, npr = int(p[b]), int(p[b + 1]), int(p[b + 2]), int(p[b + 3])
        nd, nr = int(p[b + 4]), int(p[b + 5])
        # matrices packed row-major: their offsets in p
        o_phi_o = b + FZ_HEAD
        q = o_phi_o + no * no
        g_f, q = p[q: q + no], q + no
        o_g_y, q = q, q + no * 3
        d_y, q = p[q: q + 3], q + 3
        o_px, q = q, q + npr * no
        o_py, q = q, q + npr * 3
        o_pq, q = q, q + npr * nq
        o_phi_q, q = q, q + nq * nq
        g_q, q = p[q: q + nq], q + nq
        alpha = p[q]
        xs = 1 + c * (no + nq + 2 + nr)
        xh, dx = xc[xs: xs + no].copy(), xc[xs + no: xs + no + nq].copy()
        df, fa = xc[xs + no + nq], xc[xs + no + nq + 1]
        yc = s[3 * c: 3 * c + 3] - d_y * fa  # the sensors saw the force of the last step
        premises = np.empty(npr)  # Px x_hat + Py y + Pq dx
        for r in range(npr):
            premises[r] = (_row_dot(p, o_px + r * no, xh) + _row_dot(p, o_py + r * 3, yc)
                           + _row_dot(p, o_pq + r * nq, dx))
        total, q = _sirms(premises, p, q + 1, nm)
        cmd = _clip(p[q] * total, -p[q], p[q])
        old = _dead_time(xc, xs + no + nq + 2, nd, cmd)
        fa += alpha * (old - fa)
        df += alpha * ((cmd - old) - df)
        for r in range(no):  # x_hat <- Phi_o x_hat + G_f f + G_y y
            xc[xs + r] = (_row_dot(p, o_phi_o + r * no, xh) + g_f[r] * fa
                          + _row_dot(p, o_g_y + r * 3, yc))
        for r in range(nq):  # dx <- Phi_q dx + G_q df
            xc[xs + no + r] = _row_dot(p, o_phi_q + r * nq, dx) + g_q[r] * df
        xc[xs + no + nq], xc[xs + no + nq + 1] = df, fa
        u[c] = cmd
    xc[0] = k + 1.0


@nb.njit(cache=True)
def step(kind, y, xc, p, u):  # pragma: no cover - compiled
    """Run the law of the given kind."""
    if kind == LAW_LINEAR:
        linear_step(y, xc, p, u)
    elif kind == LAW_SEMIACTIVE:
        semiactive_step(y, xc, p, u)
    elif kind == LAW_PID:
        pid_step(y, xc, p, u)
    elif kind == LAW_SMC:
        smc_step(y, xc, p, u)
    elif kind == LAW_FUZZY:
        fuzzy_step(y, xc, p, u)
    else:
        passive_step(y, xc, p, u)
