"""Independent high-accuracy solutions of the shake-table loop, for the tests only.

:func:`continuous_loop`: continuous PD (no sampling), Coulomb friction with
sticking, integrated by :func:`scipy.integrate.solve_ivp` (DOP853, tight
tolerances) with a terminal event at every velocity zero crossing; stick
phases end at the root of |i(t)| = F_c found by :func:`scipy.optimize.brentq`.

:func:`sampled_lugre_loop`: the sampled-data PD loop (backward-difference
derivative, zero-order hold) with LuGre friction, stepped sample by sample;
inside each sample the state (x, v, z) is integrated with the held current by
LSODA (:class:`scipy.integrate.ode`, a stiff BDF/Adams solver with an
analytic Jacobian), restarted at every sample so that no step crosses a
current jump.

Neither shares code with :mod:`shaketable_lab.simulation._kernel`.
"""

import math

import numpy as np
from scipy.integrate import ode, solve_ivp
from scipy.optimize import brentq


def continuous_loop(t_eval, *, F_c, FF, f0, A, K_f, K_P, K_D, rtol=1e-11, atol=1e-14):
    """Position x(t_eval) of the continuous PD loop with Coulomb friction and FF·sgn(dr/dt)."""
    w = 2 * math.pi * f0
    T_end = float(t_eval[-1])

    def r(t):
        return A * math.sin(w * t)

    def rd(t):
        return A * w * math.cos(w * t)

    def current(t, x, v, sgn_rd):
        return K_P * (r(t) - x) + K_D * (rd(t) - v) + FF * sgn_rd

    # instants where dr/dt changes sign split the integration (FF jumps there)
    reversals = [(2 * m + 1) / (4 * f0) for m in range(int(4 * f0 * T_end) + 2)]
    bounds = [0.0] + [tr for tr in reversals if tr < T_end] + [T_end]

    out = np.empty_like(t_eval, dtype=float)
    x, v, stuck = 0.0, 0.0, True
    for a, b in zip(bounds[:-1], bounds[1:]):
        sgn_rd = math.copysign(1.0, rd(0.5 * (a + b)))
        t = a
        while t < b - 1e-15:
            if stuck:
                def excess(tt, x=x, sgn_rd=sgn_rd):
                    return abs(current(tt, x, 0.0, sgn_rd)) - F_c
                grid = np.linspace(t, b, max(3, int((b - t) / 2e-5)))
                vals = np.array([excess(g) for g in grid])
                idx = np.nonzero(vals > 0)[0]
                if idx.size == 0:
                    mask = (t_eval >= t) & (t_eval <= b)
                    out[mask] = x
                    t = b
                    continue
                j = idx[0]
                t_b = grid[0] if j == 0 else brentq(excess, grid[j - 1], grid[j], xtol=1e-15)
                mask = (t_eval >= t) & (t_eval <= t_b)
                out[mask] = x
                t = t_b
                s = math.copysign(1.0, current(t, x, 0.0, sgn_rd))
                stuck = False
            else:
                s = math.copysign(1.0, v)

            def rhs(tt, z, s=s, sgn_rd=sgn_rd):
                return [z[1], (current(tt, z[0], z[1], sgn_rd) - s * F_c) / K_f]

            def zero_velocity(tt, z):
                return z[1]

            zero_velocity.terminal = True
            zero_velocity.direction = -s
            sol = solve_ivp(rhs, (t, b), [x, v], method="DOP853", rtol=rtol, atol=atol,
                            events=zero_velocity, dense_output=True)
            t_stop = sol.t[-1]
            mask = (t_eval >= t) & (t_eval <= t_stop)
            out[mask] = sol.sol(t_eval[mask])[0]
            x, v = sol.y[0, -1], sol.y[1, -1]
            if sol.status == 1:  # stopped at zero velocity
                v = 0.0
                stuck = True
            t = t_stop
    return out


def sampled_lugre_loop(n_samples, *, fs, F_c, F_s, v_s, sigma0, sigma1, sigma2, FF, f0, A, K_f,
                       K_P, K_D, rtol=1e-10):
    """Position x_k at the sample instants of the sampled PD loop with LuGre friction.

    Per sample k: y_k = x_k, e_k = r_k - y_k, d_k = (e_k - e_{k-1}) fs (0 at k = 0),
    i_k = K_P e_k + K_D d_k + FF sgn(dr/dt(t_k)), held over [t_k, t_{k+1}) while
    K_f v' = i_k - F, F = sigma0 z + sigma1 z' + sigma2 v, z' = v - sigma0 |v| z / g(v).
    """
    w = 2 * math.pi * f0

    def level(v):
        e = math.exp(-(v / v_s) ** 2)
        return F_c + (F_s - F_c) * e, (F_s - F_c) * e * (-2.0 * v / v_s ** 2)

    def rhs(t, s, cur):
        _, v, z = s
        g, _ = level(v)
        zd = v - sigma0 * abs(v) * z / g
        return [v, (cur - sigma0 * z - sigma1 * zd - sigma2 * v) / K_f, zd]

    def jac(t, s, cur):
        _, v, z = s
        g, dg = level(v)
        sg = 1.0 if v > 0 else (-1.0 if v < 0 else 0.0)
        dzd_dv = 1.0 - sigma0 * z * (sg * g - abs(v) * dg) / g ** 2
        dzd_dz = -sigma0 * abs(v) / g
        return [[0.0, 1.0, 0.0],
                [0.0, -(sigma1 * dzd_dv + sigma2) / K_f, -(sigma0 + sigma1 * dzd_dz) / K_f],
                [0.0, dzd_dv, dzd_dz]]

    z_scale = F_c / sigma0
    solver = ode(rhs, jac).set_integrator("lsoda", rtol=rtol, nsteps=100_000,
                                          atol=[1e-8 * z_scale, 1e-12, 1e-8 * z_scale])
    state = np.zeros(3)
    x = np.empty(n_samples)
    e_prev = 0.0
    for k in range(n_samples):
        t = k / fs  # the simulator's instants, bit for bit
        x[k] = state[0]
        e = A * math.sin(w * t) - state[0]
        d = 0.0 if k == 0 else (e - e_prev) * fs
        e_prev = e
        rd = math.cos(w * t)
        cur = K_P * e + K_D * d + FF * (1.0 if rd > 0 else (-1.0 if rd < 0 else 0.0))
        solver.set_initial_value(state, t).set_f_params(cur).set_jac_params(cur)
        state = solver.integrate((k + 1) / fs)
        if not solver.successful():
            raise RuntimeError(f"LSODA failed at sample {k}")
    return x


def sampled_loop(n_samples, *, fs, F_c, F_s, v_s, b, FF, f0, A, K_f, K_P, K_D,
                 rtol=1e-11, atol=1e-15):
    """States at the sample instants of the sampled PD loop with Coulomb, viscous or Stribeck friction.

    The loop the simulator runs (backward-difference derivative, no filter, zero-order hold):
    y_k = x_k, e_k = r_k - y_k, d_k = (e_k - e_{k-1}) fs (0 at k = 0),
    i_k = K_P e_k + K_D d_k + FF sgn(dr/dt(t_k)), held over [t_k, t_{k+1}), and

        K_f v' = i_k - s (F_c + (F_s - F_c) exp(-(v/v_s)^2)) - b v   while sliding in direction s,

    with sticking: a stage at rest stays at rest while |i_k| <= F_s (static friction equals i_k),
    and slides in the direction of i_k otherwise.  Each sliding phase is integrated by
    solve_ivp (DOP853) with a terminal event where v reaches zero; the law is written out here,
    independently of :mod:`shaketable_lab.friction` and the kernel.

    Returns
    -------
    x, v, F : numpy.ndarray
        Position (m), velocity (m/s) and friction (A) at each sample instant t_k = k/fs;
        the friction at an instant of rest is the static friction, i_k clipped to +-F_s.
    """
    w = 2 * math.pi * f0
    h = 1.0 / fs

    def law(v, s):
        return s * (F_c + (F_s - F_c) * math.exp(-(v / v_s) ** 2)) + b * v

    x, v, stuck = 0.0, 0.0, True
    xs, vs, Fs = (np.empty(n_samples) for _ in range(3))
    e_prev = 0.0
    for k in range(n_samples):
        t = k * h
        e = A * math.sin(w * t) - x
        d = 0.0 if k == 0 else (e - e_prev) * fs
        e_prev = e
        rd = math.cos(w * t)
        cur = K_P * e + K_D * d + FF * (1.0 if rd > 0 else (-1.0 if rd < 0 else 0.0))
        xs[k], vs[k] = x, v
        Fs[k] = (max(-F_s, min(F_s, cur)) if stuck else law(v, math.copysign(1.0, v)))
        rem = h
        while rem > 1e-15 * h:
            if stuck:
                if abs(cur) <= F_s:
                    break
                s, stuck = math.copysign(1.0, cur), False
            else:
                s = math.copysign(1.0, v)

            def rhs(_, z, s=s):
                return [z[1], (cur - law(z[1], s)) / K_f]

            def stop(_, z):
                return z[1]

            stop.terminal = True
            stop.direction = -s
            sol = solve_ivp(rhs, (0.0, rem), [x, v], method="DOP853", rtol=rtol, atol=atol,
                            events=stop)
            x, v = float(sol.y[0, -1]), float(sol.y[1, -1])
            if sol.status == 1:  # the velocity reached zero: decide stick or slip there
                v, stuck = 0.0, True
                rem -= float(sol.t[-1])
            else:
                rem = 0.0
    return xs, vs, Fs
