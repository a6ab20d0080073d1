"""Open-loop friction experiments: the signature behaviours of LuGre friction.

Canudas de Wit, Olsson, Åström and Lischinsky (IEEE TAC 40(3), 1995) show
what their dynamic model does that a static friction curve cannot.  These
functions repeat their four experiments on the stage (mass :math:`K_f`, in
the current-equivalent units of :mod:`shaketable_lab.simulation`, so forces
are in A) without the controller:

* :func:`presliding` — a force below breakaway, raised and lowered: the
  stage moves on the bristle spring (:math:`x \\approx F/\\sigma_0`) and comes
  back when the force is removed;
* :func:`frictional_lag` — a velocity varied sinusoidally inside the
  Stribeck region: the friction–velocity curve opens into a loop that widens
  with the velocity's frequency, friction being larger while the velocity
  rises than while it falls;
* :func:`breakaway_force` — a force ramp from rest: the friction at which
  the stage breaks away depends on the ramp's rate (it falls as the rate
  rises, as the 1995 paper reports);
* :func:`stick_slip` — the stage pulled through a spring at a constant slow
  velocity: it alternately sticks and slips.

The experiments are integrated by :func:`scipy.integrate.solve_ivp` (Radau, a
stiff solver: the bristle state relaxes at rates up to :math:`\\sigma_0|v|/g`)
with the model's own :meth:`~shaketable_lab.friction.LuGre.bristle_rate` and
:meth:`~shaketable_lab.friction.LuGre.dynamic_force`; they share no code with
the simulator's compiled kernel.  Each returns a frozen result with the time
histories for plotting.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.friction import LuGre
from shaketable_lab.model.plant import PAPER_PLANT

__all__ = ["OpenLoopRun", "LagLoop", "Breakaway", "run_open_loop", "presliding",
           "frictional_lag", "breakaway_force", "stick_slip"]

_RTOL = 1e-8


@dataclass(frozen=True, eq=False)
class OpenLoopRun:
    """The stage under a prescribed force, with LuGre friction.

    Attributes
    ----------
    t_s : numpy.ndarray
        Time, s.
    applied_a : numpy.ndarray
        Applied force (current) u(t), A.
    displacement_m : numpy.ndarray
        Stage position x, m (0 at the start).
    velocity_m_s : numpy.ndarray
        Stage velocity v, m/s.
    deflection_m : numpy.ndarray
        Bristle deflection z, m.
    friction_a : numpy.ndarray
        Friction :math:`\\sigma_0 z + \\sigma_1 \\dot z + \\sigma_2 v`, A.
    friction : LuGre
        The model.
    K_f : float
        The stage's mass in current units, A·s²/m.
    """

    t_s: np.ndarray
    applied_a: np.ndarray
    displacement_m: np.ndarray
    velocity_m_s: np.ndarray
    deflection_m: np.ndarray
    friction_a: np.ndarray
    friction: LuGre
    K_f: float


def _check_lugre(friction) -> LuGre:
    if friction is None:
        return LuGre()
    if not isinstance(friction, LuGre):
        raise TypeError(f"friction must be a LuGre model, got {type(friction).__name__}")
    return friction


def _rhs_and_jacobian(friction: LuGre, K_f: float, force):
    s0, s1, s2 = (friction.bristle_stiffness_a_per_m, friction.bristle_damping_a_s_per_m,
                  friction.viscous_a_s_per_m)
    F_c, F_s, v_s = friction.coulomb_a, friction.static_a, friction.stribeck_velocity_m_s

    def level(v):
        e = math.exp(-(v / v_s) ** 2)
        return F_c + (F_s - F_c) * e, (F_s - F_c) * e * (-2.0 * v / v_s**2)

    def rhs(t, state):
        _, v, z = state
        g, _ = level(v)
        zdot = v - s0 * abs(v) * z / g
        return [v, (force(t) - s0 * z - s1 * zdot - s2 * v) / K_f, zdot]

    def jac(t, state):
        _, v, z = state
        g, dg = level(v)
        sign = 1.0 if v > 0 else (-1.0 if v < 0 else 0.0)
        dzdot_dv = 1.0 - s0 * z * (sign * g - abs(v) * dg) / g**2
        dzdot_dz = -s0 * abs(v) / g
        return [[0.0, 1.0, 0.0],
                [0.0, -(s1 * dzdot_dv + s2) / K_f, -(s0 + s1 * dzdot_dz) / K_f],
                [0.0, dzdot_dv, dzdot_dz]]

    return rhs, jac


def run_open_loop(force, duration_s: float, *, friction: LuGre | None = None,
                  K_f: float = PAPER_PLANT.K_f, n_points: int = 2001,
                  breakpoints_s=()) -> OpenLoopRun:
    """Integrate :math:`K_f \\ddot x = u(t) - F` with LuGre friction from rest.

    Parameters
    ----------
    force : callable
        The applied force u(t), A, as a function of time in s (smooth between
        ``breakpoints_s``).
    duration_s : float
        Length of the run, s.
    friction : LuGre or None
        The model (default ``LuGre()``, the defaults of :class:`~shaketable_lab.friction.LuGre`).
    K_f : float
        The stage's mass in current units, A·s²/m (default: the paper's).
    n_points : int
        Number of output instants, uniform over the run (>= 2).
    breakpoints_s : sequence of float
        Instants where u(t) has a kink; the integration restarts there.

    Returns
    -------
    OpenLoopRun

    Examples
    --------
    >>> run = run_open_loop(lambda t: 0.03, 0.1, n_points=11)   # a small step of force
    >>> round(float(run.displacement_m[-1] * 2e5 / 0.03), 2)   # the bristle spring: x ≈ F/σ0
    1.01
    """
    from scipy.integrate import solve_ivp

    friction = _check_lugre(friction)
    if not callable(force):
        raise TypeError(f"force must be a function of time, got {type(force).__name__}")
    duration_s = _validate.positive("duration_s", duration_s)
    K_f = _validate.positive("K_f", K_f)
    n_points = _validate.whole_number("n_points", n_points, minimum=2)
    rhs, jac = _rhs_and_jacobian(friction, K_f, force)
    t = np.linspace(0.0, duration_s, n_points)
    cuts = sorted({0.0, duration_s, *(float(b) for b in breakpoints_s if 0.0 < b < duration_s)})
    state = np.zeros(3)
    out = np.empty((3, n_points))
    out[:, 0] = state
    scale = friction.bristle_deflection_m
    atol = [1e-6 * scale, 1e-10, 1e-6 * scale]
    for a, b in zip(cuts[:-1], cuts[1:]):
        mask = (t > a) & (t <= b)
        t_eval = t[mask]
        if t_eval.size == 0 or t_eval[-1] != b:
            t_eval = np.append(t_eval, b)
        sol = solve_ivp(rhs, (a, b), state, method="Radau", jac=jac, rtol=_RTOL, atol=atol,
                        t_eval=t_eval)
        if not sol.success:
            raise RuntimeError(f"the open-loop integration failed: {sol.message}")
        out[:, mask] = sol.y[:, : int(mask.sum())]
        state = sol.y[:, -1]
    applied = np.array([force(tt) for tt in t], dtype=float)
    return OpenLoopRun(t, applied, out[0], out[1], out[2],
                       friction.dynamic_force(out[1], out[2]), friction, K_f)


def presliding(*, friction: LuGre | None = None, peak_force_a: float | None = None,
               ramp_s: float = 1.0, reverse: bool = True, K_f: float = PAPER_PLANT.K_f,
               n_points: int = 2001) -> OpenLoopRun:
    """Presliding: a force below breakaway raised and lowered slowly.

    The force rises linearly from 0 to ``peak_force_a`` over ``ramp_s``, falls
    back to 0 over ``ramp_s`` and, with ``reverse``, does the same on the
    negative side.  Quasi-statically (:math:`v \\ll v_s`, so
    :math:`g \\approx F_s`), LuGre gives on loading
    :math:`x = -(F_s/\\sigma_0)\\ln(1 - F/F_s)` — a spring of stiffness
    :math:`\\sigma_0` for :math:`F \\ll F_s` — and on unloading to zero a
    return to within :math:`-(F_s/\\sigma_0)\\ln(1 - \\rho^2)` of the start,
    :math:`\\rho = F_{peak}/F_s`.

    Parameters
    ----------
    friction : LuGre or None
        The model (default ``LuGre()``, the defaults of :class:`~shaketable_lab.friction.LuGre`).
    peak_force_a : float or None
        Peak force, A, below the breakaway level F_s (default F_s/2).
    ramp_s : float
        Duration of each ramp, s.
    reverse : bool
        Continue to −peak and back (the full force–displacement loop).
    K_f : float
        The stage's mass in current units, A·s²/m (default: the paper's).
    n_points : int
        Output instants.

    Returns
    -------
    OpenLoopRun
    """
    friction = _check_lugre(friction)
    peak = 0.5 * friction.static_a if peak_force_a is None else _validate.positive(
        "peak_force_a", peak_force_a)
    if peak >= friction.static_a:
        raise ValueError(f"peak_force_a must stay below the breakaway level F_s = "
                         f"{friction.static_a:g} A, got {peak!r}")
    ramp_s = _validate.positive("ramp_s", ramp_s)
    if not isinstance(reverse, bool):
        raise TypeError(f"reverse must be True or False, got {reverse!r}")
    legs = 4 if reverse else 2
    corners = np.array([0.0, 1.0, 0.0, -1.0, 0.0][: legs + 1]) * peak
    times = np.arange(legs + 1) * ramp_s

    def force(t):
        return float(np.interp(t, times, corners))

    return run_open_loop(force, legs * ramp_s, friction=friction, K_f=K_f, n_points=n_points,
                         breakpoints_s=times[1:-1])


@dataclass(frozen=True, eq=False)
class LagLoop:
    """One friction–velocity loop of :func:`frictional_lag`.

    Attributes
    ----------
    frequency_hz : float
        Frequency of the velocity variation, Hz.
    velocity_m_s : numpy.ndarray
        Velocity over the last period, m/s.
    friction_a : numpy.ndarray
        LuGre friction over the last period, A.
    steady_state_a : numpy.ndarray
        The steady-state (Stribeck) friction at the same velocities, A.
    """

    frequency_hz: float
    velocity_m_s: np.ndarray
    friction_a: np.ndarray
    steady_state_a: np.ndarray

    @property
    def area_a_m_s(self) -> float:
        """Area of the loop in the (v, F) plane, A·m/s (> 0: friction higher while v rises)."""
        v, f = self.velocity_m_s, self.friction_a
        return float(0.5 * np.sum((f[1:] + f[:-1]) * np.diff(v)))

    @property
    def max_lag_a(self) -> float:
        """Largest distance of the loop from the steady-state curve, A."""
        return float(np.max(np.abs(self.friction_a - self.steady_state_a)))


def frictional_lag(*, friction: LuGre | None = None, mean_velocity_m_s: float | None = None,
                   velocity_amplitude_m_s: float | None = None,
                   frequencies_hz=(0.16, 1.6, 4.0), periods: int = 3,
                   points_per_period: int = 2000) -> list[LagLoop]:
    """Frictional lag: friction against a velocity varied sinusoidally in the Stribeck region.

    The velocity :math:`v(t) = \\bar v + a \\sin(2\\pi f t)` is prescribed
    (no mass), so only the bristle state is integrated.  The default
    :math:`\\bar v = 1.1 v_s`, :math:`a = v_s` and f = 0.16, 1.6, 4 Hz (1, 10
    and 25 rad/s) are those of the 1995 paper.  At low frequency the loop
    collapses onto the steady-state curve; it widens as the frequency rises,
    because the bristles need about :math:`g(v)/(\\sigma_0 |v|)` to follow.

    Parameters
    ----------
    friction : LuGre or None
        The model (default ``LuGre()``, the defaults of :class:`~shaketable_lab.friction.LuGre`).
    mean_velocity_m_s : float or None
        :math:`\\bar v` > 0, m/s (default 1.1·v_s).
    velocity_amplitude_m_s : float or None
        :math:`a` (< :math:`\\bar v`, so the velocity keeps its sign), m/s
        (default v_s).
    frequencies_hz : sequence of float
        Frequencies f > 0, Hz.
    periods : int
        Periods run at each frequency; the last is returned (>= 2).
    points_per_period : int
        Output points per period (>= 16).

    Returns
    -------
    list of LagLoop
        One loop per frequency, in the order given.
    """
    from scipy.integrate import solve_ivp

    friction = _check_lugre(friction)
    v_s = friction.stribeck_velocity_m_s
    vbar = 1.1 * v_s if mean_velocity_m_s is None else _validate.positive(
        "mean_velocity_m_s", mean_velocity_m_s)
    amp = v_s if velocity_amplitude_m_s is None else _validate.positive(
        "velocity_amplitude_m_s", velocity_amplitude_m_s)
    if amp >= vbar:
        raise ValueError(f"velocity_amplitude_m_s must be below mean_velocity_m_s = {vbar:g} m/s "
                         f"(the velocity keeps its sign), got {amp!r}")
    freqs = [_validate.positive("frequencies_hz", f) for f in np.atleast_1d(frequencies_hz)]
    periods = _validate.whole_number("periods", periods, minimum=2)
    points_per_period = _validate.whole_number("points_per_period", points_per_period, minimum=16)
    s0 = friction.bristle_stiffness_a_per_m
    loops = []
    for f in freqs:
        w = 2.0 * math.pi * f

        def velocity(t, w=w):
            return vbar + amp * math.sin(w * t)

        def rhs(t, z, velocity=velocity):
            v = velocity(t)
            return [v - s0 * abs(v) * z[0] / float(friction.level(v))]

        def jac(t, z, velocity=velocity):
            v = velocity(t)
            return [[-s0 * abs(v) / float(friction.level(v))]]

        T = 1.0 / f
        t_last = np.linspace((periods - 1) * T, periods * T, points_per_period + 1)
        sol = solve_ivp(rhs, (0.0, periods * T), [0.0], method="Radau", jac=jac, rtol=1e-10,
                        atol=1e-8 * friction.bristle_deflection_m, t_eval=t_last)
        v = vbar + amp * np.sin(w * t_last)
        loops.append(LagLoop(float(f), v, friction.dynamic_force(v, sol.y[0]), friction.force(v)))
    return loops


@dataclass(frozen=True, eq=False)
class Breakaway:
    """Breakaway forces against the rate of the applied force (:func:`breakaway_force`).

    Attributes
    ----------
    force_rate_a_per_s : numpy.ndarray
        Rates of the force ramps, A/s.
    breakaway_force_a : numpy.ndarray
        Breakaway force for each rate, A: the largest friction the contact
        sustains before the stage slips (the first maximum of the friction
        force during the ramp).
    applied_force_a : numpy.ndarray
        The applied force at that instant, A (higher by the stage's inertia
        and the bristles' lag).
    """

    force_rate_a_per_s: np.ndarray
    breakaway_force_a: np.ndarray
    applied_force_a: np.ndarray


def breakaway_force(force_rates_a_per_s=(0.1, 1.0, 10.0, 30.0), *,
                    friction: LuGre | None = None,
                    K_f: float = PAPER_PLANT.K_f) -> Breakaway:
    """Breakaway force against the force rate: ramps :math:`u = \\dot u\\, t` from rest.

    Under a slow ramp the bristles load quasi-statically and the contact
    lets go close to F_s.  Under a faster ramp the stage already creeps on
    the bristles at a velocity of order :math:`\\dot u/\\sigma_0`; when that
    reaches the Stribeck velocity, :math:`g(v)` and with it the friction the
    bristles can hold have dropped, so the breakaway force *falls* as the
    rate rises (for :math:`\\dot u \\ll \\sigma_0 v_s`): the 1995 paper's
    "varying break-away force", which it reports as a loss of break-away
    force with increasing force rate.

    Parameters
    ----------
    force_rates_a_per_s : sequence of float
        Ramp rates > 0, A/s.
    friction : LuGre or None
        The model (default ``LuGre()``, the defaults of :class:`~shaketable_lab.friction.LuGre`).
    K_f : float
        The stage's mass in current units, A·s²/m (default: the paper's).

    Returns
    -------
    Breakaway

    Examples
    --------
    >>> b = breakaway_force([0.1, 30.0])
    >>> bool(b.breakaway_force_a[0] > 0.99 * 3.0 > b.breakaway_force_a[1])
    True
    """
    from scipy.integrate import solve_ivp
    from scipy.optimize import minimize_scalar

    friction = _check_lugre(friction)
    rates = np.array([_validate.positive("force_rates_a_per_s", r)
                      for r in np.atleast_1d(force_rates_a_per_s)])
    K_f = _validate.positive("K_f", K_f)
    slipped_m = 20.0 * friction.static_a / friction.bristle_stiffness_a_per_m
    peaks, applied = [], []
    for rate in rates:
        rhs, jac = _rhs_and_jacobian(friction, K_f, lambda t, rate=rate: rate * t)

        def slipped(t, state):
            return state[0] - slipped_m

        slipped.terminal = True
        slipped.direction = 1.0
        t_end = 4.0 * friction.static_a / rate + 1.0
        sol = solve_ivp(rhs, (0.0, t_end), [0.0, 0.0, 0.0], method="Radau", jac=jac, rtol=1e-10,
                        atol=[1e-9 * slipped_m, 1e-12, 1e-9 * friction.bristle_deflection_m],
                        events=slipped, dense_output=True)
        if sol.t_events[0].size == 0:
            raise RuntimeError(f"the stage did not break away at {rate:g} A/s")

        def friction_at(t, sol=sol):
            _, v, z = sol.sol(t)
            return float(friction.dynamic_force(v, z))

        grid = np.linspace(0.0, float(sol.t_events[0][0]), 4001)
        _, v_grid, z_grid = sol.sol(grid)
        values = friction.dynamic_force(v_grid, z_grid)
        k = int(np.argmax(values))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
        best = minimize_scalar(lambda t: -friction_at(t), bounds=(lo, hi), method="bounded",
                               options={"xatol": 1e-9 * max(hi, 1e-9)})
        peaks.append(max(-best.fun, values[k]))
        applied.append(rate * (best.x if -best.fun >= values[k] else grid[k]))
    return Breakaway(rates, np.array(peaks), np.array(applied))


def stick_slip(*, friction: LuGre | None = None, spring_a_per_m: float = 2000.0,
               pull_velocity_m_s: float = 1e-3, duration_s: float = 5.0,
               K_f: float = PAPER_PLANT.K_f, n_points: int = 10001) -> OpenLoopRun:
    """Stick–slip: the stage pulled through a spring whose end moves at a constant velocity.

    The applied force is :math:`u = k(v_p t - x)`.  With a breakaway level
    above the Coulomb level and a slow pull, the spring loads while the stage
    sticks, the stage slips once :math:`u` reaches the breakaway force, the
    friction drops towards F_c and the stage overshoots and sticks again: a
    limit cycle.  A fast pull slides steadily instead.

    Parameters
    ----------
    friction : LuGre or None
        The model (default ``LuGre()``, the defaults of :class:`~shaketable_lab.friction.LuGre`).
    spring_a_per_m : float
        Spring stiffness k > 0, A/m.
    pull_velocity_m_s : float
        Velocity :math:`v_p` > 0 of the spring's end, m/s.
    duration_s : float
        Length of the run, s.
    K_f : float
        The stage's mass in current units, A·s²/m (default: the paper's).
    n_points : int
        Output instants.

    Returns
    -------
    OpenLoopRun
        ``applied_a`` is the spring force.
    """
    from scipy.integrate import solve_ivp

    friction = _check_lugre(friction)
    k = _validate.positive("spring_a_per_m", spring_a_per_m)
    vp = _validate.positive("pull_velocity_m_s", pull_velocity_m_s)
    duration_s = _validate.positive("duration_s", duration_s)
    K_f = _validate.positive("K_f", K_f)
    n_points = _validate.whole_number("n_points", n_points, minimum=2)
    base_rhs, base_jac = _rhs_and_jacobian(friction, K_f, lambda t: 0.0)

    def rhs(t, state):
        d = base_rhs(t, state)
        d[1] += k * (vp * t - state[0]) / K_f
        return d

    def jac(t, state):
        J = base_jac(t, state)
        J[1][0] -= k / K_f
        return J

    t = np.linspace(0.0, duration_s, n_points)
    scale = friction.bristle_deflection_m
    sol = solve_ivp(rhs, (0.0, duration_s), [0.0, 0.0, 0.0], method="Radau", jac=jac,
                    rtol=_RTOL, atol=[1e-6 * scale, 1e-9, 1e-6 * scale], t_eval=t)
    if not sol.success:
        raise RuntimeError(f"the stick-slip integration failed: {sol.message}")
    x, v, z = sol.y
    return OpenLoopRun(t, k * (vp * t - x), x, v, z, friction.dynamic_force(v, z), friction, K_f)
