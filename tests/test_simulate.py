"""The simulator: exactness against an independent solver, sticking, determinism, batch, validation.

Also: the peak and RMS errors in per cent of the amplitude A (not of 2A); the linear loop
stable just above the computed limit; the default ``stribeck_substeps`` is 20 (bit for bit);
``plant``, ``encoder_resolution_m``, ``limits`` and ``lugre_substeps`` reach a batch's runs (the
batch row equals :func:`simulate`'s run with the same keyword, bit for bit, and differs from the
run without it).  The argument checks are in ``test_simulate_arguments.py``, the memory and work
budgets in ``test_budgets.py``.
"""


import dataclasses
import re

import numpy as np
import pytest
from reference_solver import continuous_loop, sampled_loop

from shaketable_lab import (PAPER_GAINS, Coulomb, NoFriction, SampledReference, Stribeck, Viscous,
                            simulate, simulate_batch)
from shaketable_lab.friction import Coulomb, LuGre, Stribeck, Viscous
from shaketable_lab.model.control_design import closed_loop_transfer_function
from shaketable_lab.model.plant import PAPER_PLANT
from shaketable_lab.model.sampled_loop import minimum_stable_sample_rate
from shaketable_lab.model.tables import TableLimits
from shaketable_lab.simulation import lugre_substeps_per_sample, simulate
from shaketable_lab.simulation.signals import SampledReference


def _harmonics(x, per_period, K=9):
    n = x.size // per_period
    Y = np.fft.rfft(x[: n * per_period].reshape(n, per_period), axis=1)[:, : K + 1] * 2 / per_period
    return np.abs(Y.mean(axis=0))


@pytest.mark.parametrize("f0", [0.5, 1.0, 2.0])
@pytest.mark.parametrize("F_c", [0.5, 2.0, 5.0])
@pytest.mark.parametrize("ff_factor", [0.0, 1.0, 3.0])
def test_harmonics_match_independent_solution(f0, F_c, ff_factor):
    """Noise-free position harmonics 1…9 within 1 % or 1e-4 of the fundamental of solve_ivp's."""
    ff = ff_factor * F_c
    res = simulate(ff_gain=ff, friction=Coulomb(F_c), f0_hz=f0, periods=3)
    P = res.samples_per_period()
    ref = continuous_loop(res.t, F_c=F_c, FF=ff, f0=f0, A=0.1, K_f=PAPER_GAINS.K_f,
                          K_P=PAPER_GAINS.K_P, K_D=PAPER_GAINS.K_D)
    ours, theirs = _harmonics(res.x[P:], P), _harmonics(ref[P:], P)
    tol = np.maximum(0.01 * theirs, 1e-4 * theirs[1])
    assert np.all(np.abs(ours - theirs)[1:] <= tol[1:])


def test_linear_loop_matches_closed_loop_transfer_function():
    res = simulate(friction=NoFriction(), f0_hz=2.0, periods=4)
    P = res.samples_per_period()
    amp = _harmonics(res.x[P:], P, K=1)[1]
    T = closed_loop_transfer_function()
    assert amp == pytest.approx(0.1 * abs(T(2j * np.pi * 2.0)), rel=2e-3)


def test_stage_sticks_without_chattering():
    # a drive below F_c never moves the stage: reference far smaller than F_c/K_P
    res = simulate(friction=Coulomb(5.0), amplitude_m=1e-4, periods=2)
    assert np.all(res.x == 0.0)
    assert np.all(np.abs(res.friction_force) <= 5.0)
    np.testing.assert_allclose(res.friction_force, res.i)  # static friction balances the drive


def test_stick_phase_at_reversal_then_breakaway():
    res = simulate(ff_gain=0.0, periods=2)
    v = np.diff(res.x) * res.fs_hz
    P = res.samples_per_period()
    peak = int(1.25 * P)  # the positive peak of the second period
    window = slice(peak - 200, peak + 400)
    stuck = np.sum(v[window] == 0.0)
    assert stuck > 10  # several samples stuck at the reversal: friction bites
    assert np.all(np.abs(res.i[window][v[window] == 0.0]) <= 2.0 + 1e-9)


def test_same_seed_same_run_and_different_seed_differs():
    a = simulate(noise_m=1e-5, seed=3, periods=2)
    b = simulate(noise_m=1e-5, seed=3, periods=2)
    c = simulate(noise_m=1e-5, seed=4, periods=2)
    np.testing.assert_array_equal(a.y, b.y)
    assert not np.array_equal(a.y, c.y)


def test_generator_seed_is_accepted():
    a = simulate(noise_m=1e-5, seed=np.random.default_rng(5), periods=1)
    b = simulate(noise_m=1e-5, seed=np.random.default_rng(5), periods=1)
    np.testing.assert_array_equal(a.y, b.y)


def test_batch_rows_match_an_independent_solution_of_their_own_model():
    """Each row of a mixed, noise-free batch against reference_solver.sampled_loop (no shared code).

    The exact integrator agrees with DOP853 at rtol 1e-11 to round-off (at most 1.9e-16 m
    here); 1e-12 m leaves three orders of margin and still sees a wrong viscous sign (0.9 and
    1.5 mm off for the viscous rows) or a row run with another row's gain (0.2 mm).
    """
    fs = 2000.0  # the reference steps sample by sample in Python: a low rate keeps it ~1 s a row
    gains = [2.5, 0.0, 1.0]
    frictions = [Coulomb(0.5), Viscous(1.0, 3.0), Viscous(2.0, 5.0)]
    b = simulate_batch(gains, frictions, fs_hz=fs, periods=2)
    g = PAPER_GAINS
    for j, (ff, fr) in enumerate(zip(gains, frictions)):
        F_c, F_s, v_s, visc = fr.kernel_parameters()
        x_ref, _, _ = sampled_loop(b.t.size, fs=fs, F_c=F_c, F_s=F_s, v_s=v_s, b=visc, FF=ff,
                                   f0=1.0, A=0.1, K_f=g.K_f, K_P=g.K_P, K_D=g.K_D)
        assert np.max(np.abs(b.x[j] - x_ref)) < 1e-12, f"row {j}: {fr.describe()}, FF = {ff}"


def test_batch_rows_do_not_depend_on_the_batch_they_run_in():
    """A row's run is the same alone, in another order and beside other models (one noise draw)."""
    gains = [0.0, 1.0, 2.5]
    frictions = [Coulomb(2.0), Viscous(1.0, 3.0), Coulomb(0.5)]
    kw = dict(noise_m=2e-5, seed=9, periods=2)
    b = simulate_batch(gains, frictions, **kw)
    other = simulate_batch([3.0, 2.5, 1.0, 0.0], [Stribeck(2.0, 3.0, 5e-3), Coulomb(0.5),
                                                  Viscous(1.0, 3.0), Coulomb(2.0)], **kw)
    for j, k in zip(range(3), (3, 2, 1)):
        s = simulate(ff_gain=gains[j], friction=frictions[j], **kw)
        for name in ("x", "y", "i"):
            np.testing.assert_array_equal(getattr(b, name)[j], getattr(s, name))
            np.testing.assert_array_equal(getattr(other, name)[k], getattr(s, name))
    assert not np.array_equal(b.x[0], b.x[2])  # the rows do differ


def test_batch_store_selection():
    b = simulate_batch([0.0, 1.0], store=("y",), periods=1)
    assert b.x is None and b.i is None and b.y.shape == (2, 10_000)
    with pytest.raises(ValueError, match="store"):
        simulate_batch([0.0], store=("v",), periods=1)


def test_feedforward_equal_to_friction_cancels_harmonics():
    off = simulate(ff_gain=0.0)
    on = simulate(ff_gain=2.0)
    P = off.samples_per_period()
    a_off, a_on = _harmonics(off.x[P:], P), _harmonics(on.x[P:], P)
    assert np.all(a_on[2:] < 0.01 * a_off[3])


def test_acceleration_feedforward_removes_linear_error():
    pd = simulate(friction=NoFriction()).metrics()
    acc = simulate(friction=NoFriction(), acceleration_ff=True).metrics()
    assert acc.rms_error_m < 1e-3 * pd.rms_error_m


def test_derivative_filter_cuts_current_noise():
    raw = simulate(noise_m=1e-4, seed=1, periods=2).metrics()
    filt = simulate(noise_m=1e-4, seed=1, periods=2, derivative_cutoff_hz=200.0).metrics()
    # about 2 K_D a fs = 150 A peak without a filter
    assert raw.peak_current_a == pytest.approx(2 * PAPER_GAINS.K_D * 1e-4 * 1e4, rel=0.1)
    assert filt.rms_current_a < 0.2 * raw.rms_current_a


def test_stribeck_and_viscous_run_and_respect_breakaway():
    res = simulate(friction=Stribeck(2.0, 3.0, 5e-3), periods=2)
    moving_from_rest = (res.x[1:] != res.x[:-1]) & (np.r_[True, res.x[1:-1] == res.x[:-2]])
    assert np.all(np.abs(res.i[:-1][moving_from_rest]) > 3.0 - 1e-9)


@pytest.mark.parametrize("b", [5.0, 20.0])
def test_viscous_friction_sets_the_error_of_the_linear_loop(b):
    """Viscous(0, b) makes the loop linear: its error harmonic is that of K_f s^2 + b s against PD.

    E(jω)/R(jω) = (K_f s^2 + b s)/(K_f s^2 + (K_D + b) s + K_P) for the continuous loop; the
    sampled one lags by about half a sample, ωT/2 = 3.1e-4 rad at 1 Hz and 10 kHz (observed:
    3.2e-4 relative), so ωT bounds the complex difference.  The wrong viscous sign is off by
    1.7-2 (the phase of the error swings by more than 100°), no viscous term by more than 1.
    """
    res = simulate(friction=Viscous(0.0, b), periods=4)
    P = res.samples_per_period()
    E = np.fft.rfft((res.r - res.x)[P:].reshape(-1, P), axis=1)[:, 1].mean() * 2 / P
    s, g = 2j * np.pi, PAPER_GAINS
    predicted = -0.1j * (g.K_f * s**2 + b * s) / (g.K_f * s**2 + (g.K_D + b) * s + g.K_P)  # r = A sin
    assert abs(E / predicted - 1) < 2 * np.pi / res.fs_hz


def test_stribeck_substeps_converge():
    a = simulate(friction=Stribeck(2.0, 3.0, 5e-3), periods=2, stribeck_substeps=20)
    b = simulate(friction=Stribeck(2.0, 3.0, 5e-3), periods=2, stribeck_substeps=80)
    assert np.max(np.abs(a.x - b.x)) < 1e-6


def test_sampled_reference():
    fs = 10_000.0
    t = np.arange(20_000) / fs
    ref = SampledReference(0.1 * np.sin(2 * np.pi * t), fs, f0_hz=1.0)
    a = simulate(reference=ref, fs_hz=fs)
    b = simulate(periods=2)
    assert np.max(np.abs(a.x - b.x)) < 1e-6


def test_sampled_sine_with_acceleration_ff_tracks_as_the_analytic_sine():
    """The sampled reference's r'' feeds K_f r'' as the exact one does (frictionless plant).

    Its second derivative is a central difference of central differences: (sin(ωT)/(ωT))^2
    times the exact one, relative error (ωT)^2/3 = 1.3e-7 at 1 Hz and 10 kHz, i.e. 5e-7 m/s^2,
    a current error K_f·5e-7 A that the loop turns into K_f·5e-7/K_P = 6e-11 m (observed
    5.8e-11 m after the first period, where the one-sided differences at the first samples
    have died out).  1e-9 m keeps more than an order of margin; without acceleration FF, or with
    a second derivative that is wrong by a factor or a sample, the error is 0.1-0.4 mm.
    """
    fs = 10_000.0
    t = np.arange(30_000) / fs
    ref = SampledReference(0.1 * np.sin(2 * np.pi * t), fs, f0_hz=1.0)
    exact = simulate(friction=NoFriction(), acceleration_ff=True, periods=3)
    sampled = simulate(friction=NoFriction(), acceleration_ff=True, reference=ref)
    without = simulate(friction=NoFriction(), reference=ref)
    P = exact.samples_per_period()
    assert np.max(np.abs(sampled.x[P:] - exact.x[P:])) < 1e-9
    m_exact, m_sampled = exact.metrics(), sampled.metrics()
    assert m_sampled.rms_error_m == pytest.approx(m_exact.rms_error_m, rel=1e-3)
    assert m_exact.rms_error_m < 1e-6 < 1e-4 < without.metrics().rms_error_m  # the FF matters


@pytest.mark.parametrize("fs", [5_000.0, 10_000.0])
def test_a_sampled_reference_runs_for_its_own_duration(fs):
    """3 s of samples at fs are 3 s of simulated time: one controller sample per reference sample."""
    n = int(3 * fs)
    r = 0.1 * np.sin(2 * np.pi * np.arange(n) / fs)
    ref = SampledReference(r, fs, f0_hz=1.0)
    res = simulate(reference=ref, fs_hz=fs)
    assert res.t.size == res.settings.n_samples == n
    assert res.t[-1] == pytest.approx(3.0 - 1.0 / fs, rel=1e-12)
    assert res.summary()["duration_s"] == pytest.approx(3.0, rel=1e-12)
    np.testing.assert_array_equal(res.r, r)
    batch = simulate_batch([0.0, 2.0], reference=ref, fs_hz=fs, store=("y",))
    assert batch.y.shape == (2, n) and batch.t[-1] == res.t[-1]
    part = simulate(reference=ref, fs_hz=fs, duration_s=2.0)
    assert part.t.size == int(2 * fs)


def test_a_sampled_reference_at_another_rate_is_refused():
    """A 5 kHz reference at the default 10 kHz would run 3 s of samples in 1.5 s: refused."""
    from shaketable_lab.tuning import tune_feedforward

    ref = SampledReference(0.1 * np.sin(2 * np.pi * np.arange(15_000) / 5000.0), 5000.0, f0_hz=1.0)
    for call in (lambda: simulate(reference=ref),
                 lambda: simulate(reference=ref, fs_hz=5000.0 * (1 + 1e-9)),
                 lambda: simulate_batch([0.0], reference=ref, fs_hz=10_000.0),
                 lambda: tune_feedforward(reference=ref, coarse_points=3, refine_levels=0)):
        with pytest.raises(ValueError, match=r"^fs_hz = .* must equal the sampled reference's "
                                             r"rate 5000 Hz") as info:
            call()
        assert info.value.parameters == ("fs_hz",)


def test_summary_keys_and_units():
    s = simulate(periods=2).summary()
    for key in ("K_f", "K_P", "K_D", "rms_error", "max_error", "ff_gain", "fs_hz", "f0_hz"):
        assert key in s
    assert 0 < s["rms_error"] < s["max_error"] < 0.01


@pytest.mark.parametrize("kw, name", [
    ({"ff_gain": -1.0}, "ff_gain"), ({"ff_gain": float("nan")}, "ff_gain"),
    ({"noise_m": -1e-5}, "noise_m"), ({"fs_hz": 0.0}, "fs_hz"), ({"fs_hz": float("inf")}, "fs_hz"),
    ({"f0_hz": -1.0}, "f0_hz"), ({"amplitude_m": 0.0}, "amplitude_m"),
    ({"periods": 0}, "periods"), ({"periods": 1.5}, "periods"),
    ({"duration_s": 0.5}, "duration_s"), ({"fs_hz": 1.5, "f0_hz": 1.0}, "fs_hz"),
    ({"fs_hz": 10_000.5}, "whole multiple"), ({"fs_hz": 100.0}, "too low"),
    ({"derivative_cutoff_hz": 6000.0}, "derivative_cutoff_hz"), ({"seed": -3}, "seed"),
])
def test_bad_input_names_the_parameter(kw, name):
    with pytest.raises(ValueError, match=name):
        simulate(**kw)


@pytest.mark.parametrize("kw, name", [({"friction": 2.0}, "friction"),
                                      ({"acceleration_ff": 1}, "acceleration_ff")])
def test_a_wrong_type_is_a_type_error_naming_the_parameter(kw, name):
    with pytest.raises(TypeError, match=name) as info:
        simulate(**kw)
    assert not isinstance(info.value, ValueError)


def test_stability_limit_is_computed_not_hard_coded():
    limit = minimum_stable_sample_rate()
    with pytest.raises(ValueError, match=f"{limit:.1f}"):
        simulate(fs_hz=120.0, f0_hz=1.0, periods=1)
    simulate(fs_hz=130.0, f0_hz=1.0, periods=1)  # just above the limit: runs


def test_batch_bad_input():
    with pytest.raises(ValueError, match="ff_gains"):
        simulate_batch([1.0, -1.0])
    with pytest.raises(ValueError, match="friction has 3 models"):
        simulate_batch([1.0, 2.0], [Coulomb(1.0)] * 3)


def test_measured_ff_sign_uses_the_backward_difference_of_y():
    from shaketable_lab import NoFriction

    res = simulate(ff_gain=1.5, friction=NoFriction(), ff_sign="measured", noise_m=1e-5, seed=4,
                   periods=2)
    g = res.settings.gains
    e = res.r - res.y
    pd = g.K_P * e[1:] + g.K_D * np.diff(e) * res.fs_hz
    np.testing.assert_allclose(res.i[1:] - pd, 1.5 * np.sign(np.diff(res.y)), atol=1e-6)
    assert res.summary()["ff_sign"] == "measured"


def test_measured_ff_sign_without_noise_tracks_like_the_reference_sign():
    ref = simulate(ff_gain=2.0).metrics().rms_error_m
    meas = simulate(ff_gain=2.0, ff_sign="measured").metrics().rms_error_m
    assert meas == pytest.approx(ref, rel=0.01)


def test_ff_sign_is_validated():
    with pytest.raises(ValueError, match="ff_sign"):
        simulate(ff_sign="velocity")
    with pytest.raises(TypeError, match="ff_sign"):
        simulate_batch([0.0], ff_sign=None)


def test_default_model_is_the_ideal_table():
    res = simulate(periods=1)
    s = res.settings
    assert (s.encoder_resolution_m, s.current_limit_a, s.delay_samples, s.limits, s.table) == (
        None, None, 0, None, None)
    assert res.current_clipped_fraction == 0.0 and not res.hit_current_limit
    summary = res.summary()
    assert summary["current_clipped_fraction"] == 0.0 and summary["table"] is None


def test_encoder_rounds_the_noisy_position_to_counts():
    from shaketable_lab.simulation.signals import uniform_noise

    q, a = 1e-5, 3e-6
    res = simulate(encoder_resolution_m=q, noise_m=a, seed=5, periods=2)
    counts = res.y / q
    np.testing.assert_allclose(counts, np.round(counts), rtol=0, atol=1e-6)  # whole counts
    noise = uniform_noise(a, res.t.size, 5)  # the run's noise: added before the rounding
    np.testing.assert_array_equal(res.y, q * np.floor((res.x + noise) / q + 0.5))
    err = res.y - (res.x + noise)
    assert np.max(np.abs(err)) <= q / 2 * (1 + 1e-9)
    # the stage crosses many counts: the rounding error is uniform on ±q/2
    assert np.std(err[1000:]) == pytest.approx(q / np.sqrt(12), rel=0.03)
    total = res.y - res.x  # noise and rounding are independent: variances add
    assert np.var(total[1000:]) == pytest.approx(a**2 / 3 + q**2 / 12, rel=0.05)


def test_encoder_quantisation_alone_changes_only_what_the_counts_explain():
    ideal = simulate(ff_gain=2.0, periods=3)
    coarse = simulate(ff_gain=2.0, periods=3, encoder_resolution_m=1e-6)
    # the loop now acts on y with an error of at most q/2: the position moves by about that
    assert 0 < np.max(np.abs(coarse.x - ideal.x)) < 20e-6
    with pytest.raises(ValueError, match="encoder_resolution_m"):
        simulate(encoder_resolution_m=0.0, periods=1)


def test_current_limit_clips_counts_and_drives_the_stage_at_the_limit():
    from shaketable_lab import Coulomb

    limit = 4.0  # just below what the 0.1 m, 1 Hz sine needs: K_f A w^2 + F_c = 4.09 A
    free = simulate(ff_gain=0.0, friction=Coulomb(2.0), periods=2)
    lim = simulate(ff_gain=0.0, friction=Coulomb(2.0), periods=2, current_limit_a=limit)
    assert np.max(np.abs(lim.i)) <= limit
    at_limit = np.abs(lim.i) == limit
    assert lim.current_clipped_fraction == pytest.approx(at_limit.sum() / lim.t.size, abs=1e-12)
    assert 0.05 < lim.current_clipped_fraction < 0.95 and lim.hit_current_limit
    first = int(np.argmax(np.abs(free.i) > limit))
    np.testing.assert_array_equal(lim.x[: first + 1], free.x[: first + 1])  # same until the clip
    assert lim.i[first] == np.sign(free.i[first]) * limit
    # while clipped at +limit and sliding forward the acceleration is (limit - F_c)/K_f exactly
    v = np.diff(lim.x) * lim.fs_hz
    k = np.nonzero((lim.i[1:-1] == limit) & (lim.i[:-2] == limit) & (v[:-1] > 0.01)
                   & (v[1:] > 0.01))[0] + 1
    assert k.size > 50
    second = lim.x[k + 1] - 2 * lim.x[k] + lim.x[k - 1]
    np.testing.assert_allclose(second * lim.fs_hz**2, (limit - 2.0) / lim.settings.plant.K_f,
                               rtol=1e-6)
    assert lim.metrics().rms_error_m > 2 * free.metrics().rms_error_m  # tracking suffers
    s = lim.summary()
    assert s["current_limit_a"] == limit and s["current_clipped_fraction"] == lim.current_clipped_fraction
    high = simulate(ff_gain=0.0, friction=Coulomb(2.0), periods=2,
                    current_limit_a=1.01 * np.max(np.abs(free.i)))
    np.testing.assert_array_equal(high.x, free.x)
    assert high.current_clipped_fraction == 0.0


def test_batch_reports_the_clipped_fraction_per_row():
    b = simulate_batch([0.0, 10.0], current_limit_a=6.0, periods=1)
    for j in range(2):
        assert b.current_clipped_fraction[j] == pytest.approx(np.mean(np.abs(b.i[j]) == 6.0))
        assert b[j].current_clipped_fraction == b.current_clipped_fraction[j]
    assert b.current_clipped_fraction[1] > b.current_clipped_fraction[0]


@pytest.mark.parametrize("N", [1, 7, 30])
def test_delay_applies_the_current_computed_n_samples_earlier(N):
    res = simulate(friction=NoFriction(), ff_gain=0.0, delay_samples=N, noise_m=1e-6, seed=3,
                   periods=1)
    g = res.settings.gains
    e = res.r - res.y
    law = g.K_P * e + g.K_D * np.r_[0.0, np.diff(e)] * res.fs_hz  # computed at each sample
    np.testing.assert_array_equal(res.i[:N], 0.0)  # nothing computed yet
    np.testing.assert_allclose(res.i[N:], law[:-N], rtol=1e-12, atol=1e-9)
    undelayed = simulate(friction=NoFriction(), noise_m=1e-6, seed=3, periods=1)
    ue = undelayed.r - undelayed.y
    np.testing.assert_allclose(undelayed.i, g.K_P * ue + g.K_D * np.r_[0.0, np.diff(ue)] * 1e4,
                               rtol=1e-12, atol=1e-9)
    assert res.summary()["delay_samples"] == N


@pytest.mark.parametrize("N", [0, 10, 40])
def test_delayed_linear_loop_matches_its_discrete_transfer_function(N):
    f0, fs = 10.0, 10_000.0
    res = simulate(friction=NoFriction(), f0_hz=f0, delay_samples=N, periods=12)
    P = res.samples_per_period()

    def fundamental(sig):
        return np.fft.rfft(sig[4 * P:].reshape(-1, P), axis=1)[:, 1].mean()

    g = PAPER_GAINS
    z = np.exp(2j * np.pi * f0 / fs)
    G = (z + 1) / (z - 1) ** 2 / (2 * g.K_f * fs**2)  # ZOH of 1/(K_f s^2)
    C = g.K_P + g.K_D * fs * (1 - 1 / z)
    L = G * C * z ** (-N)
    expected = L / (1 + L)
    assert fundamental(res.x) / fundamental(res.r) == pytest.approx(expected, rel=1e-6)
    L0 = G * C
    if N:  # near the loop's 15 Hz the delay lifts the resonance: 1.238 -> 1.264 (N=10), 1.340 (40)
        assert abs(expected) > abs(L0 / (1 + L0)) + 0.002 * N


def test_delay_stability_limit_is_computed_checked_and_real():
    from shaketable_lab.model.sampled_loop import _characteristic as _delayed_characteristic
    from shaketable_lab.model.sampled_loop import (delayed_loop_poles, largest_stable_delay,
                                                   sampled_characteristic_polynomial,
                                                   sampled_loop_poles)
    from shaketable_lab.simulation import _kernel

    g = PAPER_GAINS
    np.testing.assert_allclose(_delayed_characteristic(g.K_f, g.K_P, g.K_D, 1e4, 0.0, 0),
                               sampled_characteristic_polynomial(g, 1e4))
    for cutoff in (None, 300.0):
        np.testing.assert_allclose(np.sort_complex(delayed_loop_poles(g, 1e4, cutoff, 0)),
                                   np.sort_complex(sampled_loop_poles(g, 1e4, cutoff)), rtol=1e-9)
    n_max = largest_stable_delay()
    assert 70 < n_max < 80  # ≈ phase margin / crossover ≈ 7.7 ms at 10 kHz
    assert np.max(np.abs(delayed_loop_poles(delay_samples=n_max))) < 1
    assert np.max(np.abs(delayed_loop_poles(delay_samples=n_max + 1))) > 1
    simulate(friction=NoFriction(), delay_samples=n_max, periods=1)  # runs
    with pytest.raises(ValueError, match=f"largest stable delay is {n_max} samples"):
        simulate(delay_samples=n_max + 1, periods=1)
    # the kernel itself (no check): a step settles at n_max and grows at n_max + 1
    n = 60_000
    r = np.full(n, 1e-3)
    zeros = np.zeros(n)
    envelope = []
    for N in (n_max, n_max + 1):
        out = _kernel.run(r, zeros, zeros, zeros, 1e-4, g.K_f, g.K_P, g.K_D, 0.0, 0.0, False,
                          np.zeros(1), [0], [0.0], [0.0], [1e-3], [0.0], [0.0], [0.0], [1],
                          delay=N, store=("x",))
        e = out["x"][0] - 1e-3
        envelope.append(np.max(np.abs(e[-5000:])) / np.max(np.abs(e[5000:10_000])))
    assert envelope[0] < 0.5 < 2 < envelope[1]


def test_real_table_options_are_validated():
    with pytest.raises(ValueError, match="current_limit_a"):
        simulate(current_limit_a=-1.0, periods=1)
    with pytest.raises(ValueError, match="delay_samples"):
        simulate(delay_samples=-1, periods=1)
    with pytest.raises(ValueError, match="delay_samples"):
        simulate_batch([0.0], delay_samples=1.5, periods=1)
    with pytest.raises(TypeError, match="limits"):
        simulate(limits={"stroke_m": 0.05}, periods=1)


# --- contracts: defaults, messages and forwarded keywords ---
# Survivors of the 2026-12-20 fresh mutation sample (seed 2): defaults, messages and forwarding of the command line, io, friction and simulate.
# 
# * ``simulate``'s ``--periods`` defaults to the documented 10 (JSON and text);
# * ``analyze``'s current-saturation line prints 100 × the fraction of samples at the limit;
# * ``--json`` output is indented by two spaces, exactly as ``json.dumps(..., indent=2)``;
# * ``_silence`` points a real descriptor at /dev/null (directly, and through ``main`` after a
#   broken pipe on standard output);
# * exact messages naming the parameter: ``Friction.scaled``'s ``factor``,
#   ``lugre_substeps_per_sample``'s ``fs_hz``, ``samples_per_period`` of a run without f0, and the
#   writers' "all columns must be 1-D arrays of one length" for equal-shaped 2-D columns.


def test_lugre_substeps_nonpositive_fs_names_fs_hz():
    with pytest.raises(ValueError) as info:
        lugre_substeps_per_sample(LuGre(), 0.5291667, 0.0)
    assert str(info.value) == "fs_hz must be > 0, got 0"
    assert info.value.parameters == ("fs_hz",)
    assert info.value.render({"fs_hz": "--fs"}) == "--fs must be > 0, got 0"


def test_samples_per_period_without_f0_message():
    fs = 1000.0
    ref = SampledReference(0.01 * np.sin(2 * np.pi * np.arange(500) / fs), fs)  # no f0_hz
    res = simulate(reference=ref, fs_hz=fs)
    assert res.f0_hz is None
    with pytest.raises(ValueError) as info:
        res.samples_per_period()
    assert str(info.value) == "the reference has no f0_hz, so it has no periods"


def test_small_viscous_friction_changes_the_current_in_proportion_to_b():
    """The viscous phase's exact solution stays exact as b -> 0 (issue: tau = K_f/b cancelled).

    The current's change from the Coulomb run is linear in b: max|Δi|/b = 0.855 A per A·s/m
    from b = 1e-9 to 0.1 (measured; the old closed form gave 2.3 A at b = 1e-5 and 36 A at
    5e-6). Below that the difference reaches the round-off floor of the loop (K_D·f_s ≈ 7.5e5
    A/m times the position's last bits, ~1e-11 A), which b = 1e-12 must not exceed tenfold.
    """
    base = simulate(friction=Coulomb(2.0), periods=2)
    ref = simulate(friction=Viscous(2.0, 1e-3), periods=2)
    slope = np.max(np.abs(ref.i - base.i)) / 1e-3
    assert 0.5 < slope < 1.5  # about v·(loop gain) for a 0.63 m/s peak velocity
    for b in (1e-9, 1e-7, 3e-6, 5e-6, 1e-5, 1e-1):
        run = simulate(friction=Viscous(2.0, b), periods=2)
        np.testing.assert_allclose(np.max(np.abs(run.i - base.i)) / b, slope, rtol=0.01,
                                   err_msg=f"b = {b}")
    tiny = simulate(friction=Viscous(2.0, 1e-12), periods=2)
    assert np.max(np.abs(tiny.i - base.i)) < 1e-10


@pytest.mark.parametrize("visc", [1e-9, 1e-3, 30.0, 1e3])
def test_viscous_runs_match_an_independent_solution_from_tiny_to_stiff_b(visc):
    """b from 1e-9 to 1e3 A·s/m (a time constant K_f/b of 53 s down to 53 µs, a tenth of a sample)
    against reference_solver.sampled_loop (DOP853 at rtol 1e-11, no shared code), to 1e-12 m."""
    fs = 2000.0
    run = simulate(friction=Viscous(1.0, visc), fs_hz=fs, periods=1, ff_gain=0.5)
    g = PAPER_GAINS
    x_ref, _, _ = sampled_loop(run.t.size, fs=fs, F_c=1.0, F_s=1.0, v_s=1.0, b=visc, FF=0.5,
                               f0=1.0, A=0.1, K_f=g.K_f, K_P=g.K_P, K_D=g.K_D)
    assert np.max(np.abs(run.x - x_ref)) < 1e-12


# ---------------------------------------------------------------------------------------------
# the tracking error in per cent of the amplitude; stable just above the limit


def test_error_percentages_are_of_the_amplitude():
    res = simulate(friction=Coulomb(2.0), amplitude_m=0.05, periods=3)
    P = res.samples_per_period()
    err = res.r[P:] - res.x[P:]
    m = res.metrics()
    assert m.max_error_m == pytest.approx(np.max(np.abs(err)), rel=1e-12)
    assert m.max_error_percent == pytest.approx(100 * np.max(np.abs(err)) / 0.05, rel=1e-12)
    assert m.rms_error_percent == pytest.approx(100 * np.sqrt(np.mean(err**2)) / 0.05, rel=1e-12)


def test_linear_loop_is_stable_just_above_the_limit():
    fs = 1.05 * minimum_stable_sample_rate()
    res = simulate(friction=NoFriction(), fs_hz=round(fs), periods=3)
    assert np.all(np.isfinite(res.x)) and np.max(np.abs(res.x)) < 0.2


# ---------------------------------------------------------------------------------------------
# defaults and the keywords simulate_batch passes on to the run


SHORT = {"periods": 1, "fs_hz": 1000.0}  # one 1 Hz period at 1 kHz: 1000 samples


def test_simulate_default_stribeck_substeps_is_20():
    """The default sub-step count of the Stribeck law is 20: same run, bit for bit."""
    friction = Stribeck(2.0, 3.0)
    default = simulate(friction=friction, **SHORT)
    assert default.x.tobytes() == simulate(friction=friction, stribeck_substeps=20, **SHORT).x.tobytes()
    assert default.x.tobytes() != simulate(friction=friction, stribeck_substeps=21, **SHORT).x.tobytes()


def _same_run(batch_kwargs, store="x"):
    """The batch's only row and :func:`simulate`'s run with the same keywords."""
    batch = simulate_batch(0.0, store=(store,), **SHORT, **batch_kwargs)
    single = simulate(ff_gain=0.0, **SHORT, **batch_kwargs)
    return getattr(batch, store)[0], getattr(single, store), batch


def test_simulate_batch_uses_the_plant_given():
    heavy = dataclasses.replace(PAPER_PLANT, total_mass_kg=30.0)
    row, single, batch = _same_run({"plant": heavy})
    assert batch.settings.plant == heavy
    assert row.tobytes() == single.tobytes()
    assert row.tobytes() != simulate_batch(0.0, store=("x",), **SHORT).x[0].tobytes()


def test_simulate_batch_uses_the_encoder_resolution_given():
    """The measured position is quantised to the encoder's step (here 10 µm)."""
    row, single, batch = _same_run({"encoder_resolution_m": 1e-5}, store="y")
    assert batch.settings.encoder_resolution_m == 1e-5
    assert row.tobytes() == single.tobytes()
    np.testing.assert_allclose(row / 1e-5, np.round(row / 1e-5), rtol=0, atol=1e-6)


def test_simulate_batch_checks_the_limits_given():
    """A 0.1 m reference on a ±0.05 m stroke is refused, as by :func:`simulate`."""
    limits = TableLimits(stroke_m=0.05, name="a short table")
    message = "reference position peak 0.1 m exceeds the stroke ±0.05 m of a short table"
    with pytest.raises(ValueError, match="^" + re.escape(message) + "$"):
        simulate(limits=limits, **SHORT)
    with pytest.raises(ValueError, match="^" + re.escape(message) + "$"):
        simulate_batch(0.0, limits=limits, **SHORT)


def test_simulate_batch_uses_the_lugre_substeps_given():
    row, single, _ = _same_run({"friction": LuGre(), "lugre_substeps": 3})
    assert row.tobytes() == single.tobytes()
    automatic = simulate_batch(0.0, friction=LuGre(), store=("x",), **SHORT).x[0]
    assert row.tobytes() != automatic.tobytes()
