"""Contracts of the HOSIDF helpers that the other tests leave open (issue 14, surviving mutants).

Pinned down here: the public defaults of :func:`static_hosidf` (``n_samples``) and of
:func:`closed_loop_noise_floor` (``noise_m``, ``fs_hz`` …) against the explicit values, bit for
bit; messages that name the parameter (``harmonics``, ``samples_per_period``, the options
:func:`closed_loop_noise_analysis` sets itself); the sample rate carried by the closed-loop
records; the refusal of a loop whose noise response outlasts a period; ``k_min`` reaching
:func:`calibration_rows`; the exact refusals of :func:`check_fundamental` (a batch, no
fundamental, a stage that hardly moves) and the name ``y`` that :func:`analyze_harmonics` gives;
:func:`analyze_harmonics`' messages for ``t0_s``, the Nyquist limit at f0 != 1 Hz and values whose
squares would overflow, the period slip judged over the record's length, and the percentage in
its :class:`NotASinusoidWarning`; the names in :func:`cut_periods`' and
:func:`single_sided_spectra`'s messages.
"""

import numpy as np
import pytest

from shaketable_lab.hosidf import (NotASinusoidWarning, analyze_harmonics, calibration_rows,
                                   check_fundamental, closed_loop_noise_analysis,
                                   closed_loop_noise_floor, cut_periods, flagged_fraction,
                                   noise_only_analysis, single_sided_spectra, static_hosidf,
                                   with_eta)

FS = 1000.0
T = np.arange(5000) / FS
R = 0.1 * np.sin(2 * np.pi * T)


# --- check_fundamental and analyze_harmonics' refusal ----------------------------------------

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
        "(below 50 %); friction exceeds the drive, and no HOSIDF or cost would mean anything")


# --- analyze_harmonics' checks ---------------------------------------------------------------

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


# --- cut_periods and single_sided_spectra ----------------------------------------------------

def test_cut_periods_names_fs_hz():
    with pytest.raises(ValueError) as info:
        cut_periods(R, -1.0, 1.0)
    assert str(info.value) == "fs_hz must be > 0, got -1"


def test_single_sided_spectra_names_harmonics():
    with pytest.raises(ValueError) as info:
        single_sided_spectra(np.zeros((2, 10)), 0, fs_hz=10.0, f0_hz=1.0)
    assert str(info.value) == "harmonics must be a whole number >= 1, got 0"


# --- static_hosidf ---------------------------------------------------------------------------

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


# --- noise_only_analysis ---------------------------------------------------------------------

def test_noise_only_analysis_needs_four_samples_per_period():
    """Fewer than 4 samples per period is refused by name, before any other check."""
    with pytest.raises(ValueError) as info:
        noise_only_analysis(samples_per_period=3, n_trials=2)
    assert str(info.value) == "samples_per_period must be a whole number >= 4, got 3"


# --- closed_loop_noise_analysis --------------------------------------------------------------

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


# --- closed_loop_noise_floor -----------------------------------------------------------------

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


# --- calibration_rows ------------------------------------------------------------------------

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
