"""HOSIDF estimation against closed forms and python-control; the F-test's calibration.

Also the contracts of the helpers, exactly: a record without a fundamental (an all-zero,
constant or noise-only output, a round-off fundamental, an input without a component at f0)
is refused, or flagged with an infinite cost when asked not to refuse; :func:`check_fundamental`
refuses a batch, no fundamental and a stage that hardly moves; :func:`analyze_harmonics`' messages
for ``t0_s``, the Nyquist limit at f0 != 1 Hz and values whose squares would overflow, the
period slip judged over the record's length, and the percentage in its
:class:`NotASinusoidWarning`; H_k = Y_k / U^k with an input amplitude U != 1, and the DC bin
never "significant"; the names in :func:`cut_periods`' and :func:`single_sided_spectra`'s
messages; the public defaults of :func:`static_hosidf` (``n_samples``) and of
:func:`closed_loop_noise_floor` against the explicit values, bit for bit; the options
:func:`closed_loop_noise_analysis` sets itself, the sample rate and the analysed periods its
records keep; the refusal of a loop whose noise response outlasts a period; ``k_min`` reaching
:func:`calibration_rows`.
"""


import control
import numpy as np
import pytest
from scipy import stats

from shaketable_lab import simulate
from shaketable_lab.hosidf import (HarmonicAnalysis, NotASinusoidWarning, analyze_harmonics,
                                   analyze_simulation, calibration_rows, check_fundamental,
                                   closed_loop_noise_analysis, cut_periods, f_critical,
                                   flagged_fraction, single_sided_spectra, static_hosidf, with_eta)
from shaketable_lab.hosidf.closed_loop import closed_loop_noise_floor
from shaketable_lab.hosidf.noise_calibration import noise_only_analysis
from shaketable_lab.tuning import hosidf_cost
from record_support import A3, A5, F0, PERIODS, U, known_harmonics_record  # noqa: F401


def test_single_sided_reads_back_amplitude_and_phase():
    fs, f0 = 1000.0, 5.0
    t = np.arange(2000) / fs
    y = 0.3 + 0.7 * np.cos(2 * np.pi * 3 * f0 * t + 0.4)
    Y = single_sided_spectra(cut_periods(y, fs, f0, 0), 5, fs_hz=fs, f0_hz=f0)
    np.testing.assert_allclose(Y[:, 0], 0.3, atol=1e-12)
    np.testing.assert_allclose(Y[:, 3], 0.7 * np.exp(0.4j), atol=1e-12)
    np.testing.assert_allclose(np.abs(Y[:, [1, 2, 4, 5]]), 0.0, atol=1e-12)


def test_phases_are_relative_to_t_zero_after_skipping_and_offset():
    fs, f0 = 1000.0, 2.0
    t0 = 0.25
    t = t0 + np.arange(5000) / fs
    u = np.cos(2 * np.pi * f0 * t)
    y = np.cos(2 * np.pi * 2 * f0 * t + 1.0)
    a = analyze_harmonics(u, y + u, fs_hz=fs, f0_hz=f0, harmonics=3, skip_periods=2, t0_s=t0)
    assert np.angle(a.Y[2]) == pytest.approx(1.0, abs=1e-9)
    assert np.angle(a.U[1]) == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("gamma", [0.5, 1.0, 3.0])
def test_sign_nonlinearity_closed_form(gamma):
    H = static_hosidf(np.sign, gamma, harmonics=9, n_samples=1 << 14)
    Y = np.abs(H) * gamma ** np.arange(10)
    for k in range(1, 10):
        expected = 4 / (np.pi * k) if k % 2 else 0.0
        assert Y[k] == pytest.approx(expected, abs=2e-3)


@pytest.mark.parametrize("gamma", [0.5, 2.0])
def test_cubic_closed_form(gamma):
    H = static_hosidf(lambda u: u**3, gamma, harmonics=7)
    assert abs(H[1]) == pytest.approx(3 * gamma**2 / 4, rel=1e-12)
    assert abs(H[3]) == pytest.approx(0.25, rel=1e-12)
    np.testing.assert_allclose(np.abs(H[[0, 2, 4, 5, 6, 7]]), 0.0, atol=1e-12)


@pytest.mark.parametrize("amplitude", [0.5, 1.5, 4.0, 10.0])
def test_first_hosidf_of_saturation_is_python_controls_describing_function(amplitude):
    sat = control.saturation_nonlinearity(1.0)
    expected = control.describing_function(sat, amplitude)
    H = static_hosidf(lambda u: np.clip(u, -1, 1), amplitude, harmonics=5, n_samples=1 << 14)
    assert complex(H[1]) == pytest.approx(complex(expected), abs=1e-4)


@pytest.mark.parametrize("f0", [1.0, 5.0, 20.0])
def test_linear_system_first_hosidf_is_frequency_response(f0):
    G = control.tf([2.0 * (2 * np.pi * 10) ** 2], [1, 2 * 0.3 * 2 * np.pi * 10, (2 * np.pi * 10) ** 2])
    fs = 2000.0
    t = np.arange(int(fs / f0) * 12) / fs
    u = 0.2 * np.cos(2 * np.pi * f0 * t)
    y = control.forced_response(G, T=t, U=u).outputs
    a = analyze_harmonics(u, y, fs_hz=fs, f0_hz=f0, harmonics=5, skip_periods=6)
    Gj = complex(G(2j * np.pi * f0))
    assert abs(a.H[1]) == pytest.approx(abs(Gj), rel=1e-3)
    assert np.angle(a.H[1]) == pytest.approx(np.angle(Gj), abs=2e-3)
    assert np.all(a.amplitude[2:] < 1e-4 * a.amplitude[1])


def test_statistics_equations_3_to_6():
    rng = np.random.default_rng(0)
    fs, f0, N = 200.0, 1.0, 8
    t = np.arange(int(fs) * (N + 1)) / fs
    u = np.cos(2 * np.pi * t)
    y = u + rng.normal(0, 1e-3, t.size)
    a = analyze_harmonics(u, y, fs_hz=fs, f0_hz=f0, harmonics=6)
    Yn = a.output_periods
    np.testing.assert_allclose(a.Y, Yn.mean(axis=0))  # Eq. 3
    var = np.sum(np.abs(Yn - Yn.mean(axis=0)) ** 2, axis=0) / (N * N - N)  # Eq. 4
    np.testing.assert_allclose(a.variance, var)
    assert a.average_variance == pytest.approx(var[2:].mean())  # Eq. 5, k = 2..K
    spread = np.mean((np.sqrt(var[2:]) - np.sqrt(var[2:].mean())) ** 2)  # Eq. 6
    assert a.variance_spread == pytest.approx(spread)
    # white noise of std s: a single-sided bin (2/P)·sum has E|Y_n|^2 = 4 s^2 / P, and the
    # variance of the mean divides by N; the average over K - 1 = 5 harmonics of a chi-square
    # estimate with 2(N - 1) degrees of freedom each has a relative spread of about 17 %
    P = int(fs)
    assert a.average_variance == pytest.approx(4 * 1e-6 / P / N, rel=0.5)


def test_threshold_is_the_f_quantile():
    assert f_critical(0.95, 9) == pytest.approx(stats.f.ppf(0.95, 2, 16))
    with pytest.raises(ValueError, match="eta"):
        f_critical(1.0, 5)
    with pytest.raises(ValueError, match="n_periods"):
        f_critical(0.95, 1)


@pytest.mark.parametrize("eta", [0.9, 0.95, 0.99])
def test_f_test_is_calibrated_on_noise_only_data(eta):
    """Over 3000 noise-only records the flagged fraction of bins is 1 − η within 4 sigma."""
    rng = np.random.default_rng(int(eta * 100))
    trials, N, P, K = 3000, 6, 64, 20
    fs, f0 = float(P), 1.0
    t = np.arange(P * (N + 1)) / fs
    u = np.cos(2 * np.pi * t)
    noise = rng.uniform(-1e-3, 1e-3, (trials, t.size))
    a = analyze_harmonics(u, u + noise, fs_hz=fs, f0_hz=f0, harmonics=K, eta=eta)
    flagged = a.significant[:, 2:]
    n_bins = flagged.size
    expected = 1 - eta
    sigma = np.sqrt(expected * eta / n_bins)
    assert abs(flagged.mean() - expected) < 4 * sigma


def test_harmonic_well_above_noise_is_always_flagged():
    rng = np.random.default_rng(1)
    trials, N, P = 500, 6, 64
    t = np.arange(P * (N + 1)) / P
    u = np.cos(2 * np.pi * t)
    y = u + 1e-2 * np.cos(2 * np.pi * 3 * t) + rng.uniform(-1e-3, 1e-3, (trials, t.size))
    a = analyze_harmonics(u, y, fs_hz=float(P), f0_hz=1.0, harmonics=8)
    assert np.all(a.significant[:, 3])


def test_dc_is_never_tested_and_noise_free_roundoff_is_not_significant():
    res = simulate(ff_gain=2.0, periods=4)  # FF = F_c: nearly harmonic-free, no noise
    a = analyze_simulation(res, harmonics=10)
    assert not a.significant[0]
    # even harmonics are round-off (~1e-17 m relative 1e-16): below the floor
    assert not np.any(a.significant[2::2])
    b = analyze_simulation(simulate(ff_gain=0.0, periods=4), harmonics=10)
    assert np.all(b.significant[[1, 3, 5, 7, 9]])


def test_input_that_is_not_a_sinusoid_warns():
    t = np.arange(3000) / 1000.0
    u = np.sign(np.cos(2 * np.pi * t))
    with pytest.warns(NotASinusoidWarning, match="not a clean sinusoid"):
        analyze_harmonics(u, u, fs_hz=1000.0, f0_hz=1.0)


def test_harmonics_table_keys():
    a = analyze_simulation(simulate(periods=3, noise_m=1e-5), harmonics=5)
    rows = a.harmonics_table()
    assert [r["k"] for r in rows] == [1, 2, 3, 4, 5]
    assert set(rows[0]) == {"k", "amplitude", "phase_deg", "H_magnitude", "H_phase_deg", "snr", "significant"}


@pytest.mark.parametrize("kw, match", [
    (dict(fs_hz=1000.0, f0_hz=3.0), "whole multiple"),
    (dict(fs_hz=1000.0, f0_hz=1.0, harmonics=500), "Nyquist"),
    (dict(fs_hz=1000.0, f0_hz=1.0, harmonics=1), "harmonics"),
    (dict(fs_hz=1000.0, f0_hz=1.0, eta=1.5), "eta"),
    (dict(fs_hz=1000.0, f0_hz=1.0, eta=0.0), "eta"),
    (dict(fs_hz=1000.0, f0_hz=0.0), "f0_hz"),
    (dict(fs_hz=1000.0, f0_hz=1.0, skip_periods=2), "at least 2"),
])
def test_bad_analysis_input(kw, match):
    t = np.arange(3000) / 1000.0
    u = np.cos(2 * np.pi * t)
    with pytest.raises(ValueError, match=match):
        analyze_harmonics(u, u, **kw)


def test_non_finite_records_are_rejected():
    u = np.cos(2 * np.pi * np.arange(3000) / 1000.0)
    y = u.copy()
    y[5] = np.nan
    with pytest.raises(ValueError, match="finite"):
        analyze_harmonics(u, y, fs_hz=1000.0, f0_hz=1.0)


def test_calibration_table_matches_one_minus_eta():
    from shaketable_lab.hosidf import calibration

    for eta, fraction, expected in calibration(etas=(0.9, 0.99), n_trials=1000, seed=4):
        n_bins = 1000 * 19
        assert expected == pytest.approx(1 - eta)
        assert abs(fraction - expected) < 4 * np.sqrt(expected * eta / n_bins) + 1e-4


@pytest.fixture(scope="module")
def linear_records():
    from shaketable_lab.hosidf import closed_loop_noise_analysis

    return closed_loop_noise_analysis(seeds=range(60), noise_m=1e-4)


def test_closed_loop_records_have_one_row_per_seed(linear_records):
    assert linear_records.output_periods.shape == (60, 9, 11)
    assert linear_records.n_periods == 9
    # different seeds, different noise
    assert not np.allclose(linear_records.output_periods[0], linear_records.output_periods[1])


def test_closed_loop_noise_floor_matches_the_simulator(linear_records):
    from shaketable_lab.hosidf import closed_loop_noise_floor

    p = closed_loop_noise_floor(10, noise_m=1e-4, n_periods=9)
    measured = np.sqrt(linear_records.variance.mean(axis=0))
    np.testing.assert_allclose(p.eq4_sigma_m[2:], measured[2:], rtol=0.08)
    # the first-order |S| prediction holds at the top harmonics only
    assert p.periodic_sigma_m[10] == pytest.approx(measured[10], rel=0.08)
    assert p.periodic_sigma_m[2] < 0.4 * measured[2]
    # the true spread of the mean over seeds, which Eq. 4 does not see
    spread = np.sqrt(np.mean(np.abs(linear_records.Y - linear_records.Y.mean(axis=0)) ** 2, axis=0))
    np.testing.assert_allclose(p.mean_sigma_m[2:], spread[2:], rtol=0.25)
    assert p.adjacent_correlation[2] == pytest.approx(0.5, abs=0.05)
    assert p.variance_inflation[2] > 5 and p.variance_inflation[10] < 1.1


def test_noise_floor_prediction_of_white_noise_is_the_textbook_one():
    """With S = 1 (no loop) the bins are independent: V = 4σ²/P, no neighbour covariance."""
    from shaketable_lab.hosidf import NoiseFloorPrediction

    k = np.arange(4)
    P, N, a = 1000, 5, 1e-3
    V = np.where(k == 0, 1.0, 4.0) * (a * a / 3) / P
    p = NoiseFloorPrediction(k, a, N, P, np.ones(4), V, np.zeros(4, complex))
    np.testing.assert_allclose(p.eq4_sigma_m, p.mean_sigma_m)
    np.testing.assert_allclose(p.periodic_sigma_m[1:], np.sqrt(V[1:] / N))
    assert p.flag_rate(0.95)[1:] == pytest.approx(0.05)


def test_the_closed_loop_test_is_conservative_at_low_harmonics(linear_records):
    from shaketable_lab.hosidf import closed_loop_calibration, flagged_fraction, with_eta

    rows = closed_loop_calibration((0.9, 0.95), analysis=linear_records)
    for eta, fraction, expected in rows:
        assert expected == pytest.approx(1 - eta)
        assert fraction < 0.75 * expected
    assert with_eta(linear_records, 0.8).significant[:, 2:4].sum() == 0
    assert flagged_fraction(with_eta(linear_records, 0.8), k_min=8) == pytest.approx(0.2, abs=0.07)


def test_calibration_rows_and_noise_floor_rows(linear_records):
    from shaketable_lab.hosidf import (calibration_rows, closed_loop_noise_floor, noise_floor_rows,
                                       noise_only_analysis)

    rows = calibration_rows({"closed": linear_records, "white": noise_only_analysis(n_trials=300)},
                            etas=(0.9,))
    assert set(rows[0]) == {"eta", "closed", "white", "1 − η"}
    table = noise_floor_rows(closed_loop_noise_floor(), linear_records, friction_records=linear_records)
    assert [r["k"] for r in table] == list(range(2, 11))
    assert all(r["friction_ratio"] == 1.0 for r in table)


def test_closed_loop_helpers_reject_bad_input():
    from shaketable_lab.hosidf import (closed_loop_calibration, closed_loop_noise_analysis,
                                       closed_loop_noise_floor)

    with pytest.raises(ValueError, match="seeds"):
        closed_loop_noise_analysis(seeds=[])
    with pytest.raises(ValueError, match="noise_m"):
        closed_loop_noise_analysis(seeds=[1], noise_m=0.0)
    with pytest.raises(ValueError, match="sets ff_gains"):
        closed_loop_noise_analysis(seeds=[1], seed=3)
    with pytest.raises(ValueError, match="either analysis"):
        closed_loop_calibration(analysis=closed_loop_noise_analysis(seeds=[1], periods=3), seeds=[2])
    with pytest.raises(ValueError, match="harmonics"):
        closed_loop_noise_floor(6000)


# --- contracts: defaults, messages and forwarded keywords ---
# Survivors of the 2026-12-20 fresh mutation sample (seed 2): defaults, messages and forwarded keywords of control_design, hosidf and tuning


def test_closed_loop_noise_floor_rejects_nonpositive_fs_hz_by_name():
    with pytest.raises(ValueError, match=r"^fs_hz must be > 0, got -1") as info:
        closed_loop_noise_floor(fs_hz=-1.0)
    assert info.value.parameters == ("fs_hz",)


def test_noise_only_analysis_adds_the_noise_to_the_fundamental():
    n_trials, n_periods, P, K, a, seed = 3, 3, 16, 4, 0.05, 7
    got = noise_only_analysis(n_trials=n_trials, n_periods=n_periods, samples_per_period=P,
                              harmonics=K, noise_m=a, seed=seed)
    rng = np.random.default_rng(seed)
    t = np.arange(P * (n_periods + 1)) / P
    u = np.cos(2 * np.pi * t)
    y = u + rng.uniform(-a, a, (n_trials, t.size))
    ref = analyze_harmonics(u, y, fs_hz=float(P), f0_hz=1.0, harmonics=K)
    np.testing.assert_allclose(got.output_periods, ref.output_periods, rtol=0, atol=1e-15)
    # the noise enters with a + sign: y - u is the noise drawn, not its negative
    np.testing.assert_allclose(got.Y - ref.Y, 0.0, atol=1e-15)


def test_harmonics_whose_input_power_leaves_float64_are_refused():
    """H_k = Y_k/U_1^k with |U_1| = 0.1 and K = 320 printed inf; refused naming the largest K."""
    t = np.arange(100_000) / 1e4
    u = 0.1 * np.sin(2 * np.pi * t)
    y = u + 1e-4 * np.sin(6 * np.pi * t)
    ok = analyze_harmonics(u, y, fs_hz=1e4, f0_hz=1.0, harmonics=300)
    assert np.all(np.isfinite(ok.H))
    with pytest.raises(ValueError, match=r"harmonics = 320: .*at most harmonics = 300") as info:
        analyze_harmonics(u, y, fs_hz=1e4, f0_hz=1.0, harmonics=320)
    assert info.value.parameters == ("harmonics",)


FS = 1000.0
T = np.arange(5000) / FS
R = 0.1 * np.sin(2 * np.pi * T)


# ---------------------------------------------------------------------------------------------
# a record without a fundamental


def test_a_round_off_fundamental_is_not_a_signal():
    y = np.full(T.size, 0.0123) + 1e-17 * np.sin(2 * np.pi * T)
    with pytest.raises(ValueError, match="y has no fundamental"):
        analyze_harmonics(R, y, fs_hz=FS, f0_hz=1.0)
    a = analyze_harmonics(R, y, fs_hz=FS, f0_hz=1.0, require_fundamental=False)
    assert not a.fundamental_detected and hosidf_cost(a) == np.inf


@pytest.mark.parametrize("y", [np.zeros(T.size), np.full(T.size, 0.0123),
                               1e-3 * np.random.default_rng(5).uniform(-1, 1, T.size)],
                         ids=["zero", "constant", "noise only"])
def test_analyze_harmonics_refuses_an_output_without_a_fundamental(y):
    # an all-zero output once gave J = 0; the API raises ValueError as the CLI refuses
    with pytest.raises(ValueError, match="y has no fundamental.*the stage does not move"):
        analyze_harmonics(R, y, fs_hz=FS, f0_hz=1.0)
    with pytest.raises(TypeError, match="require_fundamental"):
        analyze_harmonics(R, R, fs_hz=FS, f0_hz=1.0, require_fundamental="no")


def test_analyze_harmonics_refuses_an_input_without_a_fundamental():
    with pytest.raises(ValueError, match="u has no component at f0"):
        analyze_harmonics(np.zeros(T.size), R, fs_hz=FS, f0_hz=1.0)
    with pytest.raises(ValueError, match="u has no component at f0"):
        analyze_harmonics(np.full(T.size, 2.0), R, fs_hz=FS, f0_hz=1.0)


def test_harmonic_analysis_field_is_a_read_only_mask():
    a = analyze_simulation(simulate(periods=3))
    assert isinstance(a, HarmonicAnalysis) and a.fundamental_detected.dtype == bool
    with pytest.raises(ValueError):
        a.fundamental_detected[...] = False


def test_check_fundamental_refuses_a_batch_by_name():
    batch = analyze_harmonics(R, np.stack([R, 2 * R]), fs_hz=FS, f0_hz=1.0)
    with pytest.raises(ValueError) as info:
        check_fundamental(batch)
    assert str(info.value) == "analysis must be a single record, not a batch"


def test_an_output_without_fundamental_is_called_y_with_its_threshold():
    """The message of ``analyze_harmonics`` names the output ``y`` and gives the detection
    threshold sqrt(F^eta * var(Y_1)) of Eq. 8, recomputed here from the analysis."""
    noise = 1e-3 * np.random.default_rng(5).uniform(-1, 1, T.size)
    with pytest.raises(ValueError) as info:
        analyze_harmonics(R, noise, fs_hz=FS, f0_hz=1.0)
    a = analyze_harmonics(R, noise, fs_hz=FS, f0_hz=1.0, require_fundamental=False)
    floor = np.sqrt(a.variance[1] * a.threshold)
    assert a.threshold > 2.0  # so that sqrt(var * F) and sqrt(var / F) differ visibly
    assert str(info.value) == (
        f"y has no fundamental at f0 = 1 Hz (|Y_1| = {a.amplitude[1]:.3g}, detection threshold "
        f"{floor:.3g}, largest bin {a.amplitude.max():.3g}): the stage does not move (is the "
        "friction beyond what the drive can give, or the output column constant?); no HOSIDF or "
        "cost can be computed")


def test_check_fundamental_gives_the_percentage_a_stage_follows():
    """y = 1 % of the reference: |Y_1| = 0.001 against |U_1| = 0.1, refused below 50 %."""
    a = analyze_harmonics(R, 0.01 * R, fs_hz=FS, f0_hz=1.0)
    check_fundamental(a, reference_ratio=0.005)  # 1 % >= 0.5 %: accepted
    with pytest.raises(ValueError) as info:
        check_fundamental(a, name="the table", reference_ratio=0.5)
    assert str(info.value) == (
        "the table hardly moves: |Y_1| = 0.001 is 1 % of the reference's |U_1| = 0.1 "
        "(below 50 %): the stage does not move (friction exceeds the drive, or the output is not "
        "the position in the reference's unit), and no HOSIDF or cost would mean anything")


# ---------------------------------------------------------------------------------------------
# analyze_harmonics' checks


def test_analyze_harmonics_names_t0_s():
    with pytest.raises(ValueError) as info:
        analyze_harmonics(R, R, fs_hz=FS, f0_hz=1.0, t0_s=float("nan"))
    assert str(info.value) == "t0_s must be a finite real number, got nan"


def test_analyze_harmonics_refuses_harmonics_at_the_nyquist_limit():
    """K·f0 = 5 · 100 Hz reaches fs/2 = 500 Hz (at f0 = 1 Hz, K·f0 and K/f0 would agree)."""
    u = np.sin(2 * np.pi * 100.0 * np.arange(100) / 1000.0)  # 10 periods of 10 samples
    with pytest.raises(ValueError) as info:
        analyze_harmonics(u, u, fs_hz=1000.0, f0_hz=100.0, harmonics=5)
    assert str(info.value) == ("harmonics = 5 at f0 = 100 Hz reaches the Nyquist limit "
                               "fs/2 = 500 Hz: K·f0 must stay below it")
    analyze_harmonics(u, u, fs_hz=1000.0, f0_hz=100.0, harmonics=4)  # 400 Hz: below the limit


def test_the_input_warning_gives_the_share_of_dc_and_harmonics():
    """u = 2 cos + 0.1 cos(3·): the harmonic content is 5 % of the fundamental."""
    u = 2.0 * np.cos(2 * np.pi * T) + 0.1 * np.cos(6 * np.pi * T)
    with pytest.warns(NotASinusoidWarning) as record:
        analyze_harmonics(u, u, fs_hz=FS, f0_hz=1.0)
    assert [str(w.message) for w in record] == [
        "the input is not a clean sinusoid at f0: its DC and harmonic content is 5 % of the "
        "fundamental (limit 1 %); is the input column the excitation?"]


@pytest.mark.parametrize("which, scale", [("u", 1e200), ("y", -3e160)])
def test_analyze_harmonics_refuses_values_whose_squares_overflow(which, scale):
    """|values| above 1e150 are refused by name: Eq. 4 squares them."""
    u, y = R.copy(), R.copy()
    if which == "u":
        u = u * (scale / 0.1)
    else:
        y = y * (scale / -0.1)
    with pytest.raises(ValueError) as info:
        analyze_harmonics(u, y, fs_hz=FS, f0_hz=1.0)
    assert str(info.value) == (
        f"{which} holds values up to {abs(scale):.3g}, beyond 1e+150: their squares "
        "(the variances of Eq. 4) would overflow; rescale the record")


def test_analyze_harmonics_judges_the_period_slip_over_the_whole_record():
    """fs/f0 = 100.005: 0.005 sample of slip per period.  Over 1.5 periods (0.0075 <= 0.01) the
    rate is accepted and the record is refused as too short; over 2.5 periods (0.0125) the slip
    is what is reported, before the record's length (longer records would still slip)."""
    fs, f0 = 1000.0, 1000.0 / 100.005
    u = np.sin(2 * np.pi * f0 * np.arange(250) / fs)
    with pytest.raises(ValueError) as info:
        analyze_harmonics(u[:150], u[:150], fs_hz=fs, f0_hz=f0)
    assert str(info.value) == ("at least 2 whole periods are needed after skipping 1; the record "
                               "holds 1 periods of 100 samples")
    with pytest.raises(ValueError) as info:
        analyze_harmonics(u, u, fs_hz=fs, f0_hz=f0)
    assert str(info.value) == (
        "fs_hz must make fs a whole multiple of f0 (a whole number of samples per period): "
        "fs = 1000 Hz and f0 = 9.9995 Hz give fs/f0 = 100.005, and over 2.49988 period(s) the "
        "period boundaries would slip by more than 0.01 sample")


# ---------------------------------------------------------------------------------------------
# H_k = Y_k / U^k and the DC bin, on a record with known harmonics




@pytest.mark.parametrize("u_amp", [0.1, 0.02])
def test_hosidf_divides_by_the_input_to_the_kth_power(u_amp):
    u, y = known_harmonics_record(u_amp=u_amp)
    res = analyze_harmonics(u, y, fs_hz=FS, f0_hz=F0)
    assert abs(res.H[1]) == pytest.approx(1.0, rel=1e-5)
    assert abs(res.H[3]) == pytest.approx(A3 / u_amp**3, rel=1e-4)
    assert abs(res.H[5]) == pytest.approx(A5 / u_amp**5, rel=1e-4)


def test_dc_is_never_a_significant_harmonic():
    u, y = known_harmonics_record(dc=0.05)
    res = analyze_harmonics(u, y, fs_hz=FS, f0_hz=F0)
    assert res.amplitude[0] == pytest.approx(0.05, rel=1e-4)  # the offset is measured ...
    assert not res.significant[0]  # ... but it is not a harmonic of the excitation


# ---------------------------------------------------------------------------------------------
# cut_periods and single_sided_spectra


def test_cut_periods_names_fs_hz():
    with pytest.raises(ValueError) as info:
        cut_periods(R, -1.0, 1.0)
    assert str(info.value) == "fs_hz must be > 0, got -1"


def test_single_sided_spectra_names_harmonics():
    with pytest.raises(ValueError) as info:
        single_sided_spectra(np.zeros((2, 10)), 0, fs_hz=10.0, f0_hz=1.0)
    assert str(info.value) == "harmonics must be a whole number >= 1, got 0"


# ---------------------------------------------------------------------------------------------
# static_hosidf


def test_static_hosidf_default_is_4096_samples():
    """The default ``n_samples`` is 4096: the same numbers as passing it, bit for bit.

    The samples of the period depend on ``n_samples`` (4097 gives other numbers, checked
    below), so another default would change the result.
    """
    default = static_hosidf(np.sign, 1.0)
    assert np.array_equal(default, static_hosidf(np.sign, 1.0, 9, 4096))
    assert not np.array_equal(default, static_hosidf(np.sign, 1.0, 9, 4097))


def test_static_hosidf_names_harmonics_in_its_message():
    with pytest.raises(ValueError) as info:
        static_hosidf(np.sign, 1.0, harmonics=0)
    assert str(info.value) == "harmonics must be a whole number >= 1, got 0"


# ---------------------------------------------------------------------------------------------
# noise_only_analysis, closed_loop_noise_analysis and closed_loop_noise_floor


def test_noise_only_analysis_needs_four_samples_per_period():
    """Fewer than 4 samples per period is refused by name, before any other check."""
    with pytest.raises(ValueError) as info:
        noise_only_analysis(samples_per_period=3, n_trials=2)
    assert str(info.value) == "samples_per_period must be a whole number >= 4, got 3"


@pytest.mark.parametrize("option", [{"ff_gains": [1.0]}, {"store": ("y",)}, {"seed": 3}])
def test_closed_loop_noise_analysis_refuses_each_option_it_sets(option):
    """Each of ff_gains, store and seed alone is refused with the function's own message."""
    with pytest.raises(ValueError) as info:
        closed_loop_noise_analysis(seeds=[1], **option)
    assert str(info.value) == "closed_loop_noise_analysis sets ff_gains, store and seed itself"


def test_closed_loop_records_keep_the_sample_rate():
    a = closed_loop_noise_analysis(seeds=range(2), periods=3, fs_hz=5000.0)
    assert (a.f0_hz, a.fs_hz) == (1.0, 5000.0)
    assert a.output_periods.shape == (2, 2, 11)


def test_closed_loop_records_keep_every_analysed_period_of_the_input():
    """Each seed's row holds the reference's N analysed periods, as one analysis has them.

    U is then the mean over those periods, as for any record (it was once period 0 alone,
    which a reference that is not the same in every period would get wrong).
    """
    from shaketable_lab.friction import NoFriction
    from shaketable_lab.hosidf import analyze_simulation
    from shaketable_lab.simulation import simulate_batch

    a = closed_loop_noise_analysis(seeds=range(2), periods=4)
    one = analyze_simulation(simulate_batch([0.0], NoFriction(), noise_m=1e-4, seed=0,
                                            store=("y",), periods=4))
    assert a.input_periods.shape == (2, 3, 11)
    for row in a.input_periods:
        np.testing.assert_array_equal(row, one.input_periods)
    np.testing.assert_array_equal(a.U[0], one.input_periods.mean(axis=0))


def test_closed_loop_noise_floor_defaults_are_the_documented_values():
    """``closed_loop_noise_floor()`` is K = 10, a = 1e-4 m, N = 9, f0 = 1 Hz, fs = 10 kHz."""
    default = closed_loop_noise_floor()
    explicit = closed_loop_noise_floor(10, noise_m=1e-4, n_periods=9, f0_hz=1.0, fs_hz=10_000.0,
                                       gains=None, derivative_cutoff_hz=None)
    assert default.noise_m == 1e-4
    assert default.samples_per_period == 10_000
    assert default.n_periods == 9
    assert np.array_equal(default.k, np.arange(11))
    for name in ("sensitivity", "period_variance_m2", "adjacent_covariance_m2"):
        assert np.array_equal(getattr(default, name), getattr(explicit, name)), name


def test_closed_loop_noise_floor_refuses_a_response_longer_than_a_period():
    """At f0 = 1 kHz a period is 10 samples (1 ms); the 15 Hz loop rings for far longer."""
    with pytest.raises(ValueError) as info:
        closed_loop_noise_floor(2, f0_hz=1000.0)
    assert str(info.value) == ("the loop's noise response lasts longer than one period; "
                               "the prediction needs it to die out within a period")


# ---------------------------------------------------------------------------------------------
# calibration_rows


def test_calibration_rows_count_from_k_min():
    """With ``k_min = 10`` the fractions are those of the bins k >= 10 only."""
    records = noise_only_analysis(n_trials=40, seed=5)
    etas = (0.8, 0.9)
    rows = calibration_rows({"white": records}, etas, k_min=10)
    expected = [round(flagged_fraction(with_eta(records, eta), 10), 4) for eta in etas]
    assert [r["white"] for r in rows] == expected
    # the choice of k_min matters for these records
    assert expected != [round(flagged_fraction(with_eta(records, eta), 2), 4) for eta in etas]
    assert [r["eta"] for r in rows] == [0.8, 0.9] and [r["1 − η"] for r in rows] == [0.2, 0.1]
