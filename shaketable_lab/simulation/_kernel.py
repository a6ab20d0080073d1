"""The compiled inner loop of :mod:`shaketable_lab.simulation` (numba).

Imported lazily by :func:`shaketable_lab.simulation.simulate` so that
``import shaketable_lab`` does not pay for numba; the compiled code is cached
on disk after the first call, stamped by this file *and* ``friction/laws.py``,
whose laws it inlines (:mod:`shaketable_lab.simulation._numba_cache`): an edit to either
recompiles.

Per controller sample :math:`k` (period :math:`T = 1/f_s`):

1. measure :math:`y_k = x_k + n_k`, rounded to the nearest multiple of the
   encoder resolution :math:`q` when one is given
   (:math:`y_k = q\\lfloor (x_k + n_k)/q + 1/2 \\rfloor`: the noise acts
   before the encoder counts), and form :math:`e_k = r_k - y_k`;
2. derivative :math:`d_k = \\alpha d_{k-1} + (1-\\alpha)(e_k - e_{k-1})/T`
   (:math:`d_0 = 0`);
3. current :math:`u_k = K_P e_k + K_D d_k + FF\\,\\mathrm{sgn}(\\dot r_k)
   + g_a K_f \\ddot r_k`; with the measured-velocity option the sign is that
   of :math:`y_k - y_{k-1}` (0 at :math:`k = 0`) instead of :math:`\\dot r_k`;
4. the plant receives :math:`i_k = \\mathrm{clip}(u_{k-N}, \\pm i_{max})`
   (:math:`u_{k-N} = 0` for :math:`k < N`; no clipping without a limit),
   held over :math:`[kT, (k+1)T)`; samples where the clip acts are counted;
5. advance :math:`K_f \\ddot x = i_k - F` over the sample: for Coulomb and
   viscous friction exactly (constant acceleration or an exponential in each
   sliding phase), with the instant of each velocity zero crossing solved
   for in closed form and stick/slip decided there; for Stribeck friction by
   RK4 sub-steps with the crossing interpolated inside the sub-step; for
   LuGre friction by :func:`_advance_lugre` (no sticking logic: the bristle
   state carries it).

LuGre sub-step (length :math:`h`, state :math:`x, v, z`).  The bristle
equation :math:`\\dot z = v - \\lambda(v) z`, :math:`\\lambda = \\sigma_0|v|/g(v)`,
is stiff while sliding (:math:`\\lambda h` up to about 50 at 10 kHz), so
:math:`z` is never stepped explicitly:

* predictor: the implicit-Euler rate
  :math:`\\dot z_p = (v_0 - \\lambda_0 z_0)/(1 + \\lambda_0 h)` (bounded for
  any :math:`\\lambda h`) gives a friction estimate and the end velocity
  :math:`v_p = v_0 + h (i - F_p)/K_f`;
* corrector: with :math:`v` linear from :math:`v_0` to :math:`v_p` and
  :math:`\\lambda` frozen at the mid velocity, the linear bristle equation
  is solved exactly (exponential integrator, :math:`\\varphi_1, \\varphi_2,
  \\varphi_3` functions of :math:`y = \\lambda h`, by their Taylor series
  below :math:`y = 0.02`), which gives :math:`z(h)`
  and the exact means of :math:`z` and :math:`\\dot z` over the sub-step;
  their friction :math:`\\bar F = \\sigma_0 \\bar z + \\sigma_1 \\bar{\\dot z}
  + \\sigma_2 \\bar v` updates :math:`v` and the trapezoidal rule :math:`x`.

The scheme is second order in :math:`h` whatever :math:`\\lambda h`; the
number of sub-steps is chosen by the caller from the presliding spring and
the bristle damping (see ``shaketable_lab.simulation``).
"""

import math

import numpy as np
from numba import prange

from shaketable_lab.friction import laws as _law
from shaketable_lab.simulation._numba_cache import jit as _jit

# Every file whose code the kernel compiles: the cache is stale when any of them changes.
SOURCES = (__file__, _law.__file__)

LAW_EXACT, LAW_STRIBECK, LAW_LUGRE = 0, 1, 2


# The friction laws are friction/laws.py's own functions, compiled here (one copy of each law).
_sliding_friction = _jit(SOURCES, inline="always")(_law.sliding_friction_a)
_static_friction = _jit(SOURCES, inline="always")(_law.static_friction_a)
_lugre_friction = _jit(SOURCES, inline="always")(_law.lugre_friction_a)


@_jit(SOURCES, inline="always")
def _slide_level(speed, F_c, F_s, v_s):
    """The Stribeck level g(|v|), A."""
    return _sliding_friction(speed, 1.0, F_c, F_s, v_s, 0.0)


@_jit(SOURCES, inline="always")
def _sliding_direction(stuck, cur, v, F_s):
    """Direction of sliding (+1 or -1), and whether a stuck stage stays stuck (|i| <= F_s)."""
    if stuck:
        if abs(cur) <= F_s:
            return 0.0, True
        return (1.0 if cur > 0.0 else -1.0), False
    return (1.0 if v > 0.0 else -1.0), False


@_jit(SOURCES, inline="always")
def _phi12_exact(y):
    """(1-e^-y)/y and (y-1+e^-y)/y^2 for y >= 0 to round-off: their series below 0.1, expm1 above.

    The two functions of the viscous phase's exact solution; both stay finite and exact as
    y -> 0 (the Coulomb limit b = 0 is y = 0: 1 and 1/2).
    """
    if y < 0.1:  # series to y^9: the truncation is below 0.1^10/11! ~ 3e-18 of the value
        p1 = 0.0
        p2 = 0.0
        term1 = 1.0 / 3628800.0  # 1/10!
        term2 = 1.0 / 39916800.0  # 1/11!
        for k in range(9, -1, -1):  # Horner in -y
            p1 = p1 * (-y) + term1
            p2 = p2 * (-y) + term2
            term1 *= k + 1.0
            term2 *= k + 2.0
        return p1, p2
    p1 = -math.expm1(-y) / y
    return p1, (1.0 - p1) / y


@_jit(SOURCES, inline="always")
def _time_to_rest(v, a0, lam):
    """Time for K_f v' = K_f a0 - b v (lam = b/K_f) to bring v to zero: log1p(w)/lam, w = -lam v/a0.

    Written as (-v/a0) log1p(w)/w so that it stays exact as lam -> 0 (the Coulomb time -v/a0).
    """
    t0 = -v / a0
    w = lam * t0
    if w < 1e-4:  # log1p(w)/w by its series: the closed form loses digits to cancellation here
        return t0 * (1.0 - w * (0.5 - w * (1.0 / 3.0 - w * 0.25)))
    return t0 * math.log1p(w) / w


@_jit(SOURCES, inline="always")
def _advance_exact(x, v, stuck, cur, h, inv_K_f, K_f, F_c, F_s, b):
    """Advance one hold interval of length h exactly (Coulomb/viscous); return (x, v, stuck).

    While sliding in direction s, K_f v' = i - s F_c - b v is linear with constant input, so
    each phase has a closed-form solution: with a0 = (i - s F_c)/K_f, lam = b/K_f, y = lam t,
    v(t) = v e^-y + a0 t phi1(y) and x(t) = x + v t phi1(y) + a0 t^2 phi2(y)
    (:func:`_phi12_exact`), exact for every b >= 0 and equal to the constant-acceleration
    formulas at b = 0.  This solves the friction law's equation of motion; it does not evaluate
    the law, which is why it is written here and not taken from ``friction/laws.py`` (the
    Stribeck and LuGre steps, which have no closed form, call the law itself).
    """
    lam = b * inv_K_f
    rem = h
    for _ in range(64):  # a hold interval holds at most a few phases
        if rem <= 0.0:
            break
        s, stays = _sliding_direction(stuck, cur, v, F_s)
        if stays:
            return x, 0.0, True
        stuck = False
        a0 = (cur - s * F_c) * inv_K_f
        if s * a0 < 0.0:  # decelerating: the stage may come to rest inside the interval
            tz = _time_to_rest(v, a0, lam)
            if tz <= rem:
                p1, p2 = _phi12_exact(lam * tz)
                x += v * tz * p1 + a0 * tz * tz * p2
                v = 0.0
                rem -= tz
                stuck = True
                continue
        p1, p2 = _phi12_exact(lam * rem)
        x += v * rem * p1 + a0 * rem * rem * p2
        v = v * math.exp(-lam * rem) + a0 * rem * p1
        rem = 0.0
    return x, v, stuck


@_jit(SOURCES)
def _advance_stribeck(x, v, stuck, cur, h, inv_K_f, F_c, F_s, v_s, b, n_sub):
    """Advance one hold interval with Stribeck friction by RK4 sub-steps."""
    rem = h
    hs = h / n_sub
    for _ in range(64):
        if rem <= 0.0:
            break
        s, stays = _sliding_direction(stuck, cur, v, F_s)
        if stays:
            return x, 0.0, True
        stuck = False
        crossed = False
        while rem > 1e-15 * h:
            dt = hs if hs < rem else rem
            k1 = (cur - _sliding_friction(v, s, F_c, F_s, v_s, b)) * inv_K_f
            v2 = v + 0.5 * dt * k1
            k2 = (cur - _sliding_friction(v2, s, F_c, F_s, v_s, b)) * inv_K_f
            v3 = v + 0.5 * dt * k2
            k3 = (cur - _sliding_friction(v3, s, F_c, F_s, v_s, b)) * inv_K_f
            v4 = v + dt * k3
            k4 = (cur - _sliding_friction(v4, s, F_c, F_s, v_s, b)) * inv_K_f
            v_new = v + dt * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
            if s * v_new <= 0.0:
                # the velocity reaches zero inside the sub-step: interpolate the instant
                tz = dt * v / (v - v_new) if v != v_new else 0.0
                x += 0.5 * v * tz
                v = 0.0
                rem -= tz
                stuck = True
                crossed = True
                break
            x += dt * (v + dt * (k1 + k2 + k3) / 6.0)
            v = v_new
            rem -= dt
        if not crossed:
            rem = 0.0
    return x, v, stuck


@_jit(SOURCES, inline="always")
def _bristle_rate_coefficient(speed, F_c, F_s, v_s, s0):
    """lambda = sigma_0 |v| / g(v), 1/s: the rate at which the bristle deflection relaxes."""
    return s0 * speed / _slide_level(speed, F_c, F_s, v_s)


@_jit(SOURCES, inline="always")
def _phi123(y):
    """phi_1..3 of the exponential integrator at -y: (1-e^-y)/y, (1-phi_1)/y, (1/2-phi_2)/y."""
    if y < 0.02:  # Taylor series: the closed forms lose digits to cancellation here
        return (1.0 - y * (0.5 - y * (1.0 / 6.0 - y * (1.0 / 24.0 - y / 120.0))),
                0.5 - y * (1.0 / 6.0 - y * (1.0 / 24.0 - y * (1.0 / 120.0 - y / 720.0))),
                1.0 / 6.0 - y * (1.0 / 24.0 - y * (1.0 / 120.0 - y * (1.0 / 720.0 - y / 5040.0))))
    inv_y = 1.0 / y
    p1 = (1.0 - math.exp(-y)) * inv_y
    p2 = (1.0 - p1) * inv_y
    return p1, p2, (0.5 - p2) * inv_y


@_jit(SOURCES, inline="always")
def _advance_lugre(x, v, z, cur, h, n_sub, inv_K_f, F_c, F_s, v_s, s0, s1, s2):
    """Advance one hold interval with LuGre friction (see the module notes); return (x, v, z)."""
    hs = h / n_sub
    inv_hs = 1.0 / hs
    for _ in range(n_sub):
        lam0 = _bristle_rate_coefficient(abs(v), F_c, F_s, v_s, s0)
        zdot_p = (v - lam0 * z) / (1.0 + lam0 * hs)
        f_p = s0 * (z + 0.5 * hs * zdot_p) + s1 * zdot_p + s2 * v
        v_p = v + hs * (cur - f_p) * inv_K_f
        v_m = 0.5 * (v + v_p)
        y = _bristle_rate_coefficient(abs(v_m), F_c, F_s, v_s, s0) * hs
        p1, p2, p3 = _phi123(y)
        slope_h2 = (v_p - v) * hs  # dv/dt * h^2
        z_end = (1.0 - y * p1) * z + v * hs * p1 + slope_h2 * p2
        z_mean = z * p1 + v * hs * p2 + slope_h2 * p3
        f = s0 * z_mean + s1 * (z_end - z) * inv_hs + s2 * v_m
        v_new = v + hs * (cur - f) * inv_K_f
        x += 0.5 * hs * (v + v_new)
        v = v_new
        z = z_end
    return x, v, z


def _closed_loop(r, rdot, rddot, noise, dt, K_f, K_P, K_D, alpha, acc_gain, ff_measured,
                 ff_gains, law, F_c, F_s, v_s, b, sigma0, sigma1, n_sub,
                 quantum, current_limit, delay,
                 x_out, y_out, i_out, f_out, clipped_out,
                 store_x, store_y, store_i, store_f):
    """Run len(ff_gains) closed loops on the same reference and noise (rows in parallel).

    Row j uses feedforward gain ff_gains[j] and the friction law law[j]
    (LAW_EXACT, LAW_STRIBECK or LAW_LUGRE) with (F_c[j], F_s[j], v_s[j],
    b[j], sigma0[j], sigma1[j]) and n_sub[j] sub-steps per sample.
    ``ff_measured`` takes the feedforward's sign from the backward difference
    of the measured position instead of the reference velocity.
    ``quantum`` > 0 rounds the measurement to that resolution; the plant gets
    the current computed ``delay`` samples earlier, clipped to
    ±``current_limit`` (``inf``: no limit).
    Writes x, y, i and friction at each sample into the outputs selected by
    the flags, and the number of clipped samples of row j into clipped_out[j].
    """
    n = r.shape[0]
    fs = 1.0 / dt
    inv_K_f = 1.0 / K_f
    for j in prange(ff_gains.shape[0]):
        ff = ff_gains[j]
        lj = law[j]
        fc = F_c[j]
        fs_ = F_s[j]
        vs = v_s[j]
        bj = b[j]
        s0 = sigma0[j]
        s1 = sigma1[j]
        nsub = n_sub[j]
        pending = np.zeros(delay + 1)  # currents computed but not yet applied (ring buffer)
        x = 0.0
        v = 0.0
        z = 0.0
        stuck = True
        e_prev = 0.0
        y_prev = 0.0
        d = 0.0
        clipped = 0
        for k in range(n):
            y = x + noise[k]
            if quantum > 0.0:
                y = quantum * math.floor(y / quantum + 0.5)
            e = r[k] - y
            raw = 0.0 if k == 0 else (e - e_prev) * fs
            d = alpha * d + (1.0 - alpha) * raw
            e_prev = e
            direction = rdot[k]
            if ff_measured:
                direction = 0.0 if k == 0 else y - y_prev
            y_prev = y
            sr = 0.0
            if direction > 0.0:
                sr = 1.0
            elif direction < 0.0:
                sr = -1.0
            cur = K_P * e + K_D * d + ff * sr + acc_gain * K_f * rddot[k]
            if delay > 0:
                pending[k % (delay + 1)] = cur
                cur = pending[(k + 1) % (delay + 1)]  # computed at k - delay (0 before)
            if cur > current_limit:
                cur = current_limit
                clipped += 1
            elif cur < -current_limit:
                cur = -current_limit
                clipped += 1
            if store_x:
                x_out[j, k] = x
            if store_y:
                y_out[j, k] = y
            if store_i:
                i_out[j, k] = cur
            if store_f:
                if lj == LAW_LUGRE:
                    f_out[j, k] = _lugre_friction(v, z, _slide_level(abs(v), fc, fs_, vs),
                                                  s0, s1, bj)
                elif stuck:
                    f_out[j, k] = _static_friction(cur, fs_)
                else:
                    f_out[j, k] = _sliding_friction(v, 1.0 if v > 0.0 else -1.0, fc, fs_, vs, bj)
            if lj == LAW_EXACT:
                x, v, stuck = _advance_exact(x, v, stuck, cur, dt, inv_K_f, K_f, fc, fs_, bj)
            elif lj == LAW_STRIBECK:
                x, v, stuck = _advance_stribeck(x, v, stuck, cur, dt, inv_K_f, fc, fs_, vs, bj, nsub)
            else:
                x, v, z = _advance_lugre(x, v, z, cur, dt, nsub, inv_K_f, fc, fs_, vs, s0, s1, bj)
        clipped_out[j] = clipped
    return 0


closed_loop = _jit(SOURCES, parallel=True)(_closed_loop)
closed_loop_serial = _jit(SOURCES)(_closed_loop)  # one row: no thread start-up


def run(r, rdot, rddot, noise, dt, K_f, K_P, K_D, alpha, acc_gain, ff_measured,
        ff_gains, law, F_c, F_s, v_s, b, sigma0, sigma1, n_sub,
        quantum=0.0, current_limit=math.inf, delay=0, store=("x", "y", "i", "friction")):
    """Allocate the outputs named in ``store`` and call :func:`closed_loop`.

    Per-row arrays (length B = len(ff_gains)): ``law`` (int), ``F_c``, ``F_s``,
    ``v_s``, ``b``, ``sigma0``, ``sigma1`` (float), ``n_sub`` (int).
    Returns a dict with an array of shape (B, len(r)) per stored name, and
    ``"clipped"``: the number of clipped samples of each row, shape (B,).
    """
    n_batch, n = ff_gains.shape[0], r.shape[0]
    names = ("x", "y", "i", "friction")
    arrays = [np.empty((n_batch, n)) if name in store else np.empty((1, 1)) for name in names]
    clipped = np.zeros(n_batch, dtype=np.int64)

    def rows(a, dtype=float):
        return np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=dtype), (n_batch,)))

    kernel = closed_loop if n_batch > 1 else closed_loop_serial
    kernel(r, rdot, rddot, noise, float(dt), float(K_f), float(K_P), float(K_D), float(alpha),
           float(acc_gain), bool(ff_measured), np.ascontiguousarray(ff_gains, dtype=float),
           rows(law, np.int64), rows(F_c), rows(F_s), rows(v_s), rows(b), rows(sigma0),
           rows(sigma1), rows(n_sub, np.int64), float(quantum), float(current_limit), int(delay),
           *arrays, clipped, *(name in store for name in names))
    out = {name: a for name, a in zip(names, arrays) if name in store}
    out["clipped"] = clipped
    return out
