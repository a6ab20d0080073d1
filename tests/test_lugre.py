"""LuGre friction: the closed loop against an independent stiff solver, and the 1995 paper's signatures.

The accuracy grid (F_c, FF, f0, A) runs a representative subset by default
(every value of every axis at least once, about 10 s) and the whole
54-case grid only when ``-m slow`` is given (about two minutes).

The law's own methods, exactly:

* ``scaled(factor)`` multiplies every force coefficient (F_c, F_s, σ0, σ1, σ2) by ``factor``
  and keeps the Stribeck velocity: each of the six fields is checked, on a model whose F_s is
  *not* the default 1.5·F_c, for float and integer factors; a bad factor is refused with a
  message that names ``factor``.
* ``bristle_rate(v, z)`` is :math:`\\dot z = v - \\sigma_0 |v| z / g(v)` evaluated in float64:
  its values against the formula written here, zero in steady sliding, and the same numbers
  for a list, integers, float32 or a scalar as for the float64 array of the same values.
"""

import itertools
import math

import numpy as np
import pytest
from reference_solver import sampled_lugre_loop

from shaketable_lab import PAPER_GAINS, Coulomb, simulate, simulate_batch
from shaketable_lab._validate import ParameterError, ParameterTypeError
from shaketable_lab.friction import LuGre, Stribeck
from shaketable_lab.friction.experiments import (breakaway_force, frictional_lag, presliding,
                                                 run_open_loop, stick_slip)
from shaketable_lab.simulation import lugre_substeps_per_sample


def _harmonics(x, per_period, K=9):
    n = x.size // per_period
    Y = np.fft.rfft(x[: n * per_period].reshape(n, per_period), axis=1)[:, : K + 1] * 2 / per_period
    return np.abs(Y.mean(axis=0))


def _worst_fraction_of_tolerance(F_c, ff_factor, f0, A, periods=3):
    """Largest |H_k(ours) - H_k(ref)| / tol_k, k = 1..9, tol = max(1 % of H_k, 1e-4 H_1)."""
    ff = ff_factor * F_c
    friction = LuGre(F_c)
    res = simulate(ff_gain=ff, friction=friction, f0_hz=f0, amplitude_m=A, periods=periods)
    P = res.samples_per_period()
    g = PAPER_GAINS
    ref = sampled_lugre_loop(res.t.size, fs=res.fs_hz, F_c=F_c, F_s=friction.static_a,
                             v_s=friction.stribeck_velocity_m_s,
                             sigma0=friction.bristle_stiffness_a_per_m,
                             sigma1=friction.bristle_damping_a_s_per_m,
                             sigma2=friction.viscous_a_s_per_m, FF=ff, f0=f0, A=A,
                             K_f=g.K_f, K_P=g.K_P, K_D=g.K_D)
    ours, theirs = _harmonics(res.x[P:], P), _harmonics(ref[P:], P)  # skip 1 period
    tol = np.maximum(0.01 * theirs, 1e-4 * theirs[1])
    return float(np.max(np.abs(ours - theirs)[1:] / tol[1:]))


GRID = list(itertools.product([0.5, 2.0, 5.0], [0.0, 1.0, 3.0], [0.5, 1.0, 2.0], [0.1, 0.01]))
SUBSET = [(2.0, 0.0, 1.0, 0.1), (2.0, 1.0, 1.0, 0.1), (0.5, 3.0, 2.0, 0.01),
          (5.0, 1.0, 0.5, 0.01), (5.0, 0.0, 2.0, 0.1)]


@pytest.mark.parametrize("F_c, ff_factor, f0, A", SUBSET)
def test_harmonics_match_stiff_reference_subset(F_c, ff_factor, f0, A):
    """Noise-free position harmonics 1…9 within 1 % or 1e-4 of the fundamental of LSODA's."""
    assert _worst_fraction_of_tolerance(F_c, ff_factor, f0, A) <= 1.0


@pytest.mark.slow
@pytest.mark.parametrize("F_c, ff_factor, f0, A", GRID)
def test_harmonics_match_stiff_reference_full_grid(F_c, ff_factor, f0, A):
    """The whole grid (about 100 s): ``pytest -m slow tests/test_lugre.py``."""
    assert _worst_fraction_of_tolerance(F_c, ff_factor, f0, A) <= 1.0


def test_substeps_converge_at_second_order():
    kw = dict(friction=LuGre(2.0), ff_gain=1.0, periods=2, fs_hz=2000.0)
    fine = simulate(lugre_substeps=64, **kw).x
    errs = [np.max(np.abs(simulate(lugre_substeps=n, **kw).x - fine)) for n in (2, 4, 8)]
    assert errs[0] > errs[1] > errs[2]
    assert 3.0 < errs[0] / errs[1] < 5.0 and 3.0 < errs[1] / errs[2] < 5.0  # error ~ h^2
    auto = lugre_substeps_per_sample(LuGre(2.0), PAPER_GAINS.K_f, 2000.0)
    assert auto == 3 and np.max(np.abs(simulate(**kw).x - fine)) < 1e-6  # 1e-5 of A


def test_substep_rule_follows_stiffness_and_damping():
    K_f = PAPER_GAINS.K_f
    assert lugre_substeps_per_sample(LuGre(), K_f, 10_000.0) == 1
    # a 100x stiffer bristle spring: sqrt(2e7/K_f) = 6148 rad/s -> h <= 3.3e-5 s -> 4 sub-steps
    assert lugre_substeps_per_sample(LuGre(bristle_stiffness_a_per_m=2e7), K_f, 10_000.0) == 4
    # strong bristle damping: (2*3000 + 0.5)/K_f = 11339 /s -> 6 sub-steps
    assert lugre_substeps_per_sample(LuGre(bristle_damping_a_s_per_m=3000.0), K_f, 10_000.0) == 6


def test_steady_sliding_gives_the_stribeck_curve():
    f = LuGre(2.0, 3.0, 1e-3)
    v = np.array([-0.05, -2e-3, 5e-4, 1e-3, 0.2])
    z_ss = np.sign(v) * f.level(v) / f.bristle_stiffness_a_per_m
    np.testing.assert_allclose(f.bristle_rate(v, z_ss), 0.0, atol=1e-15)
    np.testing.assert_allclose(f.dynamic_force(v, z_ss), f.force(v), rtol=1e-12)
    np.testing.assert_allclose(f.force(v), Stribeck(2.0, 3.0, 1e-3, 0.5).force(v), rtol=1e-12)


def test_closed_loop_friction_force_is_the_lugre_law_and_balances_the_motion():
    res = simulate(friction=LuGre(2.0), ff_gain=0.0, periods=2)
    # K_f a = i - F on average over each sample: the velocity change per sample
    v = np.diff(res.x) * res.fs_hz
    a = np.diff(v) * res.fs_hz
    implied = res.i[1:-1] - res.settings.plant.K_f * a
    mid = 0.5 * (res.friction_force[1:-1] + res.friction_force[2:])
    sliding = np.abs(v[1:]) > 0.05
    assert np.median(np.abs(implied[sliding] - mid[sliding])) < 0.02
    # sliding fast after the start: the steady-state (Stribeck) curve, to 1.5 % of F_c
    steady = (np.abs(v) > 0.05) & (res.t[:-1] > 0.1)
    np.testing.assert_allclose(res.friction_force[:-1][steady], res.friction.force(v[steady]),
                               atol=0.03)


def test_lugre_batch_rows_equal_single_runs_and_mix_with_coulomb():
    frictions = [LuGre(2.0), Coulomb(2.0), LuGre(1.0, 1.2, 2e-3)]
    b = simulate_batch([0.0, 1.0, 0.5], frictions, periods=1, noise_m=1e-6, seed=2)
    for j, f in enumerate(frictions):
        s = simulate(ff_gain=[0.0, 1.0, 0.5][j], friction=f, periods=1, noise_m=1e-6, seed=2)
        np.testing.assert_array_equal(b.x[j], s.x)


def test_lugre_and_coulomb_loops_agree_in_sliding_but_differ_at_reversals():
    lu = simulate(friction=LuGre(2.0, 2.0 + 1e-9, viscous_a_s_per_m=0.0), periods=3)
    co = simulate(friction=Coulomb(2.0), periods=3)
    P = lu.samples_per_period()
    h_lu, h_co = _harmonics(lu.x[P:], P), _harmonics(co.x[P:], P)
    assert h_lu[1] == pytest.approx(h_co[1], rel=1e-3)  # same fundamental
    assert h_lu[3] == pytest.approx(h_co[3], rel=0.3)   # the friction harmonic, same order
    assert np.max(np.abs(lu.x - co.x)) < 2e-4


@pytest.mark.parametrize("kw, name", [
    ({"coulomb_a": 0.0}, "coulomb_a"), ({"coulomb_a": 2.0, "static_a": 1.0}, "static_a"),
    ({"bristle_stiffness_a_per_m": 0.0}, "bristle_stiffness_a_per_m"),
    ({"bristle_damping_a_s_per_m": -1.0}, "bristle_damping_a_s_per_m"),
    ({"viscous_a_s_per_m": float("nan")}, "viscous_a_s_per_m"),
    ({"stribeck_velocity_m_s": 0.0}, "stribeck_velocity_m_s"),
])
def test_bad_lugre_parameters(kw, name):
    with pytest.raises(ValueError, match=name):
        LuGre(**kw)


def test_lugre_defaults_scaling_and_description():
    f = LuGre()
    assert (f.coulomb_a, f.static_a, f.stribeck_velocity_m_s) == (2.0, 3.0, 1e-3)
    assert (f.bristle_stiffness_a_per_m, f.bristle_damping_a_s_per_m, f.viscous_a_s_per_m) == (
        2e5, 300.0, 0.5)
    assert f.bristle_deflection_m == pytest.approx(10e-6)
    g = f.scaled(2.0)
    assert isinstance(g, LuGre) and g.bristle_deflection_m == f.bristle_deflection_m
    v, z = np.array([0.01, -0.3]), np.array([3e-6, -1e-5])
    np.testing.assert_allclose(g.dynamic_force(v, z), 2 * f.dynamic_force(v, z))
    assert "σ0 = 200000 A/m" in f.describe() and f == LuGre() and hash(f) == hash(LuGre())
    with pytest.raises(ValueError, match="factor"):
        f.scaled(0.0)
    with pytest.raises(ValueError, match="lugre_substeps"):
        simulate(friction=f, lugre_substeps=0, periods=1)


# --- the 1995 paper's signature behaviours, in this table's units ---

def test_presliding_is_a_spring_that_returns_on_unloading():
    f = LuGre()
    F_s, s0 = f.static_a, f.bristle_stiffness_a_per_m
    for rho in (0.1, 0.5):
        run = presliding(friction=f, peak_force_a=rho * F_s, reverse=False)
        peak = int(np.argmax(run.applied_a))
        # quasi-static LuGre: x = -(F_s/σ0) ln(1 - F/F_s) on loading ...
        loading = slice(1, peak)
        expected = -(F_s / s0) * np.log(1 - run.applied_a[loading] / F_s)
        np.testing.assert_allclose(run.displacement_m[loading], expected, rtol=0.01,
                                   atol=0.01 * expected[-1])
        # ... and back to within -(F_s/σ0) ln(1 - ρ²) of the start on unloading
        residual = run.displacement_m[-1]
        assert residual == pytest.approx(-(F_s / s0) * np.log(1 - rho**2), rel=0.05)
        assert residual < 1.2 * rho * run.displacement_m[peak]  # returns to within ~ρ of the peak
    small = presliding(friction=f, peak_force_a=0.01 * F_s, reverse=False)
    k = int(np.argmax(small.applied_a))
    assert small.applied_a[k] / small.displacement_m[k] == pytest.approx(s0, rel=0.01)  # stiffness σ0
    assert np.max(np.abs(small.displacement_m)) < 2 * f.static_a / s0  # never slides


def test_presliding_loop_is_a_hysteresis_through_both_signs():
    run = presliding(peak_force_a=1.0)
    x, u = run.displacement_m, run.applied_a
    up, down = int(np.argmax(u)), int(np.argmin(u))
    mid = (run.t_s.size - 1) // 2  # back at zero force between the two halves
    assert x[up] > x[mid] > 0 > x[down]
    assert x[mid] - x[down] == pytest.approx(x[up], rel=0.01)  # loading: the same excursion each way
    # a loop, not a curve: at the same force the displacement depends on the direction
    at_half = np.nonzero(np.isclose(u[:mid], 0.5, atol=1e-3))[0]
    assert x[at_half[-1]] - x[at_half[0]] > 0.1 * x[up]


def test_frictional_lag_loops_widen_with_frequency():
    loops = frictional_lag(frequencies_hz=(0.016, 0.16, 1.6, 4.0))
    areas = [L.area_a_m_s for L in loops]
    assert all(a > 0 for a in areas)  # friction higher while the velocity rises
    assert areas[0] < areas[1] < areas[2] < areas[3]
    assert loops[0].max_lag_a < 0.002 * 3.0  # slow: on the steady-state curve
    assert loops[-1].max_lag_a > 0.05 * 3.0  # 25 rad/s: a wide loop
    np.testing.assert_allclose(loops[0].friction_a, loops[0].steady_state_a, atol=0.01)


def test_breakaway_force_depends_on_the_force_rate():
    b = breakaway_force([0.1, 1.0, 10.0, 30.0])
    assert b.breakaway_force_a[0] == pytest.approx(3.0, rel=0.01)  # slow: F_s
    assert np.all(np.diff(b.breakaway_force_a) < 0)  # falls as the rate rises (1995, Fig. 5)
    assert b.breakaway_force_a[-1] < 0.8 * 3.0
    assert np.all(b.applied_force_a >= b.breakaway_force_a)


def test_stick_slip_at_a_slow_pull_and_steady_sliding_at_a_fast_one():
    from scipy.signal import find_peaks

    k, vp = 2000.0, 1e-3
    slow = stick_slip(spring_a_per_m=k, pull_velocity_m_s=vp, duration_s=5.0)
    late = slow.t_s > 1.0
    v, u = slow.velocity_m_s[late], slow.applied_a[late]
    assert 0.5 < np.mean(np.abs(v) < 0.1 * vp) < 0.99  # sticks most of the time ...
    assert v.max() > 10 * vp  # ... and slips much faster than the pull
    slips, _ = find_peaks(u, prominence=0.5)
    assert slips.size >= 3  # a limit cycle
    np.testing.assert_allclose(u[slips], u[slips[0]], rtol=1e-3)  # periodic
    # each slip starts at a breakaway force: the spring loads at a rate <= k·v_p (the stage
    # creeps), so between the breakaway of a k·v_p ramp and that of a very slow one
    fast_ramp, slow_ramp = breakaway_force([k * vp, 0.1]).breakaway_force_a
    assert fast_ramp <= u[slips[0]] <= slow_ramp
    assert u.min() < 0.7 * 2.0  # the spring unloads well below F_c
    fast = stick_slip(spring_a_per_m=k, pull_velocity_m_s=0.1, duration_s=1.0)
    assert np.all(fast.velocity_m_s[fast.t_s > 0.3] > 0.1 * 0.1)  # never sticks


def test_open_loop_experiments_validate_their_input():
    with pytest.raises(TypeError, match="friction"):
        presliding(friction=Coulomb(2.0))
    with pytest.raises(ValueError, match="peak_force_a"):
        presliding(peak_force_a=3.5)
    with pytest.raises(ValueError, match="velocity_amplitude_m_s"):
        frictional_lag(mean_velocity_m_s=1e-3, velocity_amplitude_m_s=2e-3)
    with pytest.raises(ValueError, match="force_rates_a_per_s"):
        breakaway_force([-1.0])
    with pytest.raises(TypeError, match="force"):
        run_open_loop(3.0, 1.0)


@pytest.mark.parametrize("y", [0.0, 1e-6, 1e-3, 0.005, 0.0199999, 0.02, 0.1, 1.0, 50.0])
def test_exponential_integrator_functions_against_their_definitions(y):
    # phi_1 = (1 - e^-y)/y, phi_2 = (1 - phi_1)/y, phi_3 = (1/2 - phi_2)/y, with their limits
    # 1, 1/2, 1/6 at y = 0; written here from the exact series sum_n (-y)^n / (n + k)! (30 terms:
    # converges to round-off for y <= 1) and from expm1 for larger y, where cancellation is mild
    from math import expm1, factorial

    from shaketable_lab.simulation._kernel import _phi123

    if y <= 1.0:
        exact = [sum((-y) ** n / factorial(n + k) for n in range(30)) for k in (1, 2, 3)]
    else:
        p1 = -expm1(-y) / y
        p2 = (1.0 - p1) / y
        exact = [p1, p2, (0.5 - p2) / y]
    # the kernel's Taylor branch (y < 0.02) is truncated after y^4: its error is below
    # y^5/5! < 3e-11 at y = 0.02; the closed forms lose about eps/y^3 to cancellation at y = 0.02
    assert np.allclose(_phi123(y), exact, rtol=2e-10, atol=0.0)


# ---------------------------------------------------------------------------------------------
# LuGre.scaled


# every value a short binary fraction, so the products below are exact
MODEL = LuGre(coulomb_a=2.0, static_a=2.5, stribeck_velocity_m_s=2e-3,
              bristle_stiffness_a_per_m=1.25e5, bristle_damping_a_s_per_m=200.0,
              viscous_a_s_per_m=0.25)


def _fields(f):
    return (f.coulomb_a, f.static_a, f.stribeck_velocity_m_s, f.bristle_stiffness_a_per_m,
            f.bristle_damping_a_s_per_m, f.viscous_a_s_per_m)


@pytest.mark.parametrize("factor", [3.0, 3, 0.5, np.float64(4.0)])
def test_scaled_multiplies_every_force_coefficient_and_keeps_v_s(factor):
    g = MODEL.scaled(factor)
    assert type(g) is LuGre
    k = float(factor)
    assert _fields(g) == (2.0 * k, 2.5 * k, 2e-3, 1.25e5 * k, 200.0 * k, 0.25 * k)
    assert all(type(x) is float for x in _fields(g))
    assert _fields(MODEL) == (2.0, 2.5, 2e-3, 1.25e5, 200.0, 0.25)  # the original is unchanged
    # the bristle deflection F_c/σ0 (and so the presliding displacement) does not change
    assert g.bristle_deflection_m == MODEL.bristle_deflection_m


def test_scaled_keeps_the_ratio_of_breakaway_to_coulomb():
    # F_s/F_c = 1.25 here, not LuGre's default 1.5: the scaled law keeps the model's own ratio
    g = MODEL.scaled(2.0)
    assert g.static_a / g.coulomb_a == 1.25
    assert g.level(0.0) == 2.0 * MODEL.level(0.0) == 5.0
    assert g == LuGre(4.0, 5.0, 2e-3, 2.5e5, 400.0, 0.5)


def test_scaled_friction_is_factor_times_larger_at_every_state():
    v = np.array([-0.3, -1e-3, 0.0, 2e-3, 0.01])
    z = np.array([-1.6e-5, 4e-6, 1e-6, -2e-6, 1.6e-5])
    g = MODEL.scaled(4.0)  # a power of two: every product is exact
    np.testing.assert_array_equal(g.dynamic_force(v, z), 4.0 * MODEL.dynamic_force(v, z))
    np.testing.assert_array_equal(g.level(v), 4.0 * MODEL.level(v))
    np.testing.assert_array_equal(g.bristle_rate(v, z), MODEL.bristle_rate(v, z))


@pytest.mark.parametrize("factor, message", [
    (0.0, "factor must be > 0, got 0"),
    (-2.0, "factor must be > 0, got -2"),
    (-1, "factor must be > 0, got -1"),
    (math.inf, "factor must be a finite real number, got inf"),
    (math.nan, "factor must be a finite real number, got nan"),
])
def test_scaled_refuses_a_bad_factor_by_name(factor, message):
    with pytest.raises(ParameterError, match=f"^{message}$") as info:
        MODEL.scaled(factor)
    assert info.value.parameters == ("factor",)


def test_scaled_refuses_a_factor_of_the_wrong_type_by_name():
    with pytest.raises(ParameterTypeError, match=r"^factor must be a real number, got str '2'$"):
        MODEL.scaled("2")


# ---------------------------------------------------------------------------------------------
# LuGre.bristle_rate


def _rate(f, v, z):
    """ż = v − σ0 |v| z / g(v), g(v) = F_c + (F_s − F_c) exp(−(v/v_s)²), in float64 scalars."""
    g = f.coulomb_a + (f.static_a - f.coulomb_a) * math.exp(-(v / f.stribeck_velocity_m_s) ** 2)
    return v - f.bristle_stiffness_a_per_m * abs(v) * z / g


V = [-0.3, -2e-3, -1e-4, 0.0, 1e-4, 2e-3, 0.01]


Z = [-1.6e-5, 4e-6, 1e-6, 3e-6, -2e-6, 2e-5, 1.6e-5]


def test_bristle_rate_values():
    rate = MODEL.bristle_rate(np.array(V), np.array(Z))
    assert rate.dtype == np.float64 and rate.shape == (7,)
    # the same formula in another order of operations: a few ulps apart; the largest term is
    # |v| (0.3 m/s) and the rate can cancel to ~1e-4 of it, so 1e-13 relative plus 1e-16 m/s
    np.testing.assert_allclose(rate, [_rate(MODEL, v, z) for v, z in zip(V, Z)],
                               rtol=1e-13, atol=1e-16)
    assert rate[3] == 0.0  # at rest the bristles do not move


def test_bristle_rate_is_zero_in_steady_sliding():
    # steady sliding: z = sgn(v) g(v)/σ0, where the bristle deflection stops changing
    v = np.array([-0.5, -3e-3, -1e-3, 1e-3, 3e-3, 0.5])
    z_ss = np.sign(v) * MODEL.level(v) / MODEL.bristle_stiffness_a_per_m
    # v − v cancels to a few ulps of |v| <= 0.5 m/s: atol 1e-15 m/s
    np.testing.assert_allclose(MODEL.bristle_rate(v, z_ss), 0.0, atol=1e-15)
    # deflected beyond it the bristles relax back (ż opposes v), short of it they load (ż with v)
    assert np.all(np.sign(MODEL.bristle_rate(v, 1.5 * z_ss)) == -np.sign(v))
    assert np.all(np.sign(MODEL.bristle_rate(v, 0.5 * z_ss)) == np.sign(v))


def test_bristle_rate_depends_on_the_values_not_on_the_input_type():
    # a list, integers, float32 (a record stored in single precision) or numpy scalars: the rate
    # is computed in float64 from the same values, exactly as for the float64 array.
    v32 = np.array(V, dtype=np.float32)
    z32 = np.array(Z, dtype=np.float32)
    reference = MODEL.bristle_rate(v32.astype(np.float64), z32.astype(np.float64))
    for v, z in [(v32, z32), (v32, z32.astype(np.float64)), (v32.tolist(), z32.tolist())]:
        rate = MODEL.bristle_rate(v, z)
        assert rate.dtype == np.float64
        np.testing.assert_array_equal(rate, reference)
    np.testing.assert_array_equal(MODEL.bristle_rate(V, Z), MODEL.bristle_rate(np.array(V),
                                                                               np.array(Z)))
    # integer velocities (1 and −2 m/s, far above v_s: g = F_c) and deflections
    ints = MODEL.bristle_rate([1, -2, 0], [0, 0, 0])
    assert ints.dtype == np.float64
    np.testing.assert_array_equal(ints, [1.0, -2.0, 0.0])
    np.testing.assert_array_equal(MODEL.bristle_rate(np.array([1, -2], dtype=np.int32), 1e-5),
                                  MODEL.bristle_rate(np.array([1.0, -2.0]), 1e-5))
    # a scalar velocity gives a 0-d float64 array with the formula's value
    scalar = MODEL.bristle_rate(np.float32(2e-3), 1e-5)
    assert scalar.shape == () and scalar.dtype == np.float64
    assert float(scalar) == pytest.approx(_rate(MODEL, float(np.float32(2e-3)), 1e-5),
                                          rel=1e-13, abs=1e-16)  # as in the values test
