"""``simulate`` and ``simulate_batch`` refuse bad arguments, each message naming its parameter.

* the type errors for ``plant``, ``gains`` and ``reference`` and the ``ff_sign``, ``noise_m`` and
  ``amplitude_m`` messages; a rate too high for float64 is not called too low; three samples per
  period are enough (a reference at or above fs/3 is refused naming f0 and fs);
* the messages for fs not a whole multiple of f0, a sampled reference too short for
  ``duration_s`` and a run under 2 samples; a ``duration_s`` shorter than one period of f0 is
  refused, one period exactly is accepted;
* stability: an unstable delay's message gives the largest pole modulus *with* the derivative
  filter; a derivative filter that makes the loop unstable is told the cutoff it must exceed *at
  the run's sample rate* (checked against the eigenvalues of the loop's transition matrix at that
  rate), or that no cutoff helps; a run whose state overflowed (the kernel stubbed to return inf)
  is refused in one sentence;
* :func:`~shaketable_lab.simulation.tracking_metrics` names ``amplitude_m``;
* ``ff_gain`` and ``ff_gains`` over the model's current range are refused with unit and reason;
  a 0-d ``ff_gains`` array is one gain, a 2-D one is refused, an array's bad element is reported
  as the Python value it holds (``bool True``, ``str '1.0'``), as for a list; a ``friction`` of the
  wrong type is named.
"""

import math
import re

import numpy as np
import pytest

from shaketable_lab import PAPER_GAINS, NoFriction, SampledReference, _validate
from shaketable_lab._validate import ParameterError, ParameterTypeError
from shaketable_lab.model.sampled_loop import delayed_loop_poles
from shaketable_lab.simulation import MAX_CURRENT_A, simulate, simulate_batch, tracking_metrics


SHORT = {"periods": 1, "fs_hz": 1000.0}  # one 1 Hz period at 1 kHz: 1000 samples


# ---------------------------------------------------------------------------------------------
# types and values of the run's parameters


def test_a_rate_too_high_for_float64_is_not_called_too_low():
    ref = SampledReference(np.sin(np.arange(100) / 10.0), 1e13)  # measured: unstable in float64
    with pytest.raises(ValueError, match="^fs_hz = 1e.13 Hz is too high"):
        simulate(reference=ref, fs_hz=1e13)


def test_three_samples_per_period_are_enough():
    res = simulate(periods=3, fs_hz=1000.0, f0_hz=1000.0 / 3.0, amplitude_m=1e-3)
    assert res.samples_per_period() == 3
    # the sampled reference is not degenerate: its samples reach sin(2π/3)·A
    assert np.max(np.abs(res.r)) == pytest.approx(1e-3 * np.sin(2 * np.pi / 3), rel=1e-12)
    with pytest.raises(_validate.ParameterError) as info:
        simulate(periods=3, fs_hz=1000.0, f0_hz=500.0)
    assert info.value.parameters == ("f0_hz", "fs_hz")


@pytest.mark.parametrize("kwargs, error, message, name", [
    ({"plant": "x"}, ParameterTypeError, "plant must be a PlantParameters, got str", "plant"),
    ({"gains": "x"}, ParameterTypeError, "gains must be a PDGains (see design_pd), got str",
     "gains"),
    ({"reference": "x"}, ParameterTypeError,
     "reference must be a SineReference, a SampledReference or None, got str", "reference"),
    ({"ff_sign": "bad"}, ParameterError,
     "ff_sign must be one of 'reference', 'measured', got 'bad'", "ff_sign"),
    ({"noise_m": 2e3}, ParameterError, "noise_m must be at most 1000 m, got 2000 m", "noise_m"),
    ({"amplitude_m": 2e3}, ParameterError, "amplitude_m must be at most 1000 m, got 2000 m",
     "amplitude_m"),
])
def test_simulate_argument_errors_name_the_parameter(kwargs, error, message, name):
    with pytest.raises(error) as info:
        simulate(**SHORT, **kwargs)
    assert str(info.value) == message
    assert info.value.parameters[0] == name


def test_duration_must_cover_one_period_of_f0():
    """Half a 0.5 Hz period is refused; one whole 2 Hz period (0.5 s) is a run of 500 samples."""
    with pytest.raises(ParameterError) as info:
        simulate(f0_hz=0.5, duration_s=1.0, fs_hz=1000.0)
    assert str(info.value) == "duration_s must cover at least one period (>= 2 s), got 1 s"
    assert info.value.parameters == ("duration_s",)
    assert simulate(f0_hz=2.0, duration_s=0.5, fs_hz=1000.0).t.size == 500


def test_run_length_messages():
    """fs not a whole multiple of f0, a sampled reference too short, a run under 2 samples."""
    from shaketable_lab.simulation.signals import SampledReference

    with pytest.raises(ParameterError) as info:
        simulate(f0_hz=1.0, fs_hz=1000.5, periods=1)
    assert info.value.parameters[0] == "fs_hz" and str(info.value).startswith("fs_hz ")
    ref = SampledReference(np.sin(np.linspace(0.0, 1.0, 100)), fs_hz=1000.0)
    with pytest.raises(ParameterError) as info:
        simulate(reference=ref, fs_hz=1000.0, duration_s=1.0)
    assert str(info.value) == "duration_s asks for 1000 samples but the reference has 100"
    with pytest.raises(ValueError) as info:
        simulate(reference=ref, fs_hz=1000.0, duration_s=0.001)
    assert str(info.value) == "the run must hold at least 2 samples, got 1"


# ---------------------------------------------------------------------------------------------
# an unstable loop, an overflowed state


def test_unstable_delay_message_uses_the_filtered_loop():
    from shaketable_lab.model.sampled_loop import largest_stable_delay

    largest = largest_stable_delay(PAPER_GAINS, 1000.0, 100.0)
    rho = float(np.max(np.abs(delayed_loop_poles(PAPER_GAINS, 1000.0, 100.0, largest + 1))))
    with pytest.raises(ParameterError) as info:
        simulate(fs_hz=1000.0, derivative_cutoff_hz=100.0, delay_samples=largest + 1, periods=1)
    assert f"unstable (largest pole modulus {rho:.6g}); " in str(info.value)


def _radius(gains, fs_hz, cutoff_hz):
    """Spectral radius of the loop's transition matrix on [x, v, e_prev, d_prev] (r = 0)."""
    T, a = 1.0 / fs_hz, math.exp(-2 * math.pi * cutoff_hz / fs_hz)
    e = np.array([-1.0, 0.0, 0.0, 0.0])
    d = a * np.array([0.0, 0.0, 0.0, 1.0]) + (1 - a) * fs_hz * (e - np.array([0, 0, 1.0, 0]))
    i = gains.K_P * e + gains.K_D * d
    A = np.array([np.array([1.0, T, 0, 0]) + T * T / (2 * gains.K_f) * i,
                  np.array([0.0, 1.0, 0, 0]) + T / gains.K_f * i, e, d])
    return float(np.max(np.abs(np.linalg.eigvals(A))))


@pytest.mark.parametrize("fs_hz", [1000.0, 2000.0])
def test_a_too_low_cutoff_is_told_the_cutoff_needed_at_its_own_sample_rate(fs_hz):
    with pytest.raises(ParameterError) as info:
        simulate(friction=NoFriction(), fs_hz=fs_hz, periods=1, derivative_cutoff_hz=1.5)
    assert info.value.parameters == ("derivative_cutoff_hz",)
    m = re.fullmatch(
        rf"derivative_cutoff_hz = 1\.5 Hz filters the D term so much that the sampled PD loop "
        rf"\(with K_P = 4700, K_D = 74\.81\) is unstable at fs = {fs_hz:g} Hz: it must exceed "
        r"(\S+) Hz at this sample rate", str(info.value))
    assert m, str(info.value)
    needed = float(m.group(1))  # four significant digits
    assert _radius(PAPER_GAINS, fs_hz, 1.5) > 1.0
    assert _radius(PAPER_GAINS, fs_hz, needed * (1 + 1e-3)) < 1.0
    assert _radius(PAPER_GAINS, fs_hz, needed * (1 - 1e-3)) > 1.0


def test_no_cutoff_helps_just_above_the_unfiltered_limit():
    # 121 Hz is just above the unfiltered limit, 120.5 Hz: any filter destabilises the loop
    with pytest.raises(ParameterError) as info:
        simulate(friction=NoFriction(), fs_hz=121.0, periods=1, derivative_cutoff_hz=50.0)
    assert info.value.parameters == ("derivative_cutoff_hz",)
    assert str(info.value) == (
        "derivative_cutoff_hz = 50 Hz filters the D term so much that the sampled PD loop "
        "(with K_P = 4700, K_D = 74.81) is unstable at fs = 121 Hz: no cutoff below fs/2 keeps "
        "it stable at this sample rate")
    for fc in np.geomspace(1e-3, 60.5 * (1 - 1e-9), 30):
        assert _radius(PAPER_GAINS, 121.0, fc) > 1.0


def test_a_run_whose_state_overflowed_is_refused(monkeypatch):
    """Non-finite output from the kernel: a ValueError saying so, not inf in the result."""
    import shaketable_lab.simulation._kernel as kernel

    def overflowed(r, *args, store, **kwargs):
        out = {name: np.full((1, r.size), np.inf) for name in store}
        out["clipped"] = np.zeros(1)
        return out

    monkeypatch.setattr(kernel, "run", overflowed)
    with pytest.raises(ValueError) as info:
        simulate(**SHORT)
    assert str(info.value) == ("the simulation left the range of float64 numbers (the state "
                               "overflowed): the loop's parameters are beyond what the model "
                               "can represent")


# ---------------------------------------------------------------------------------------------
# tracking_metrics


@pytest.mark.parametrize("amplitude, shown", [(0.0, "0"), (-1e-3, "-0.001")])
def test_tracking_metrics_amplitude_error_names_it(amplitude, shown):
    r = np.array([0.0, 1e-3, 0.0])
    with pytest.raises(ParameterError) as info:
        tracking_metrics(r, r, np.zeros(3), amplitude_m=amplitude)
    assert str(info.value) == f"amplitude_m must be > 0, got {shown}"
    assert info.value.parameters == ("amplitude_m",)


# ---------------------------------------------------------------------------------------------
# the feedforward gains


def test_simulate_ff_gain_over_the_current_range_is_refused_with_unit_and_reason():
    with pytest.raises(ParameterError) as info:
        simulate(ff_gain=2 * MAX_CURRENT_A, **SHORT)
    assert str(info.value) == (f"ff_gain must be at most {MAX_CURRENT_A:g} A (the model's current "
                               f"range), got {2 * MAX_CURRENT_A:.0f} A")


def test_simulate_batch_takes_a_0d_array_as_one_gain():
    """``np.array(0.5)`` is the gain 0.5: one row, the run of ``ff_gains=0.5``."""
    batch = simulate_batch(np.array(0.5), periods=1, fs_hz=1000.0, store=("y",))
    assert batch.ff_gains.tolist() == [0.5]
    assert batch.y.tobytes() == simulate_batch(0.5, periods=1, fs_hz=1000.0, store=("y",)).y.tobytes()
    with pytest.raises(ParameterError) as info:
        simulate_batch(np.array(-1.0), periods=1, fs_hz=1000.0)
    assert str(info.value) == "ff_gains must be >= 0, got -1"


@pytest.mark.parametrize("ff_gains, message", [
    (np.array([True]), "ff_gains must be a real number, got bool True"),
    (np.array(["1.0"]), "ff_gains must be a real number, got str '1.0'"),
    (np.array([1 + 0j]), "ff_gains must be a real number, got complex complex"),
])
def test_simulate_batch_array_elements_are_reported_like_list_elements(ff_gains, message):
    """An array's bad element reads as the list's would (no ``numpy.bool``/``np.str_`` text)."""
    for given in (ff_gains, ff_gains.tolist()):
        with pytest.raises(ParameterTypeError) as info:
            simulate_batch(given, periods=1, fs_hz=1000.0)
        assert str(info.value) == message


def test_simulate_batch_refuses_a_2d_ff_gains_array():
    with pytest.raises(ParameterError) as info:
        simulate_batch(np.zeros((2, 2)), **SHORT)
    assert str(info.value) == "ff_gains must be 1-D, got shape (2, 2)"


def test_simulate_batch_ff_gain_over_the_current_range_is_refused_with_unit_and_reason():
    with pytest.raises(ParameterError) as info:
        simulate_batch([0.0, 2 * MAX_CURRENT_A], **SHORT)
    assert str(info.value) == (f"ff_gains must be at most {MAX_CURRENT_A:g} A (the model's "
                               f"current range), got {2 * MAX_CURRENT_A:.0f} A")


def test_simulate_batch_friction_of_the_wrong_type_is_named():
    with pytest.raises(ParameterTypeError) as info:
        simulate_batch(friction="coulomb", **SHORT)
    assert str(info.value) == ("friction must be a Friction model, a list or tuple of them, or "
                               "None, got str")


def test_simulate_and_simulate_batch_take_every_loop_option_by_its_name():
    """Both hand their loop options to one validation by name: each option is a keyword of both,
    and the same call gives the same run (the batch's one row is simulate's run)."""
    import inspect

    from shaketable_lab.simulation import simulate, simulate_batch
    from shaketable_lab.simulation.run import _LOOP_OPTIONS

    for f in (simulate, simulate_batch):
        assert _LOOP_OPTIONS <= set(inspect.signature(f).parameters), f.__name__
    options = dict(amplitude_m=0.03, f0_hz=2.0, periods=2, noise_m=2e-6, seed=5,
                   derivative_cutoff_hz=300.0, ff_sign="measured", encoder_resolution_m=1e-6,
                   current_limit_a=6.0, delay_samples=1)
    one = simulate(ff_gain=1.5, **options)
    row = simulate_batch([1.5], **options)
    np.testing.assert_array_equal(row.y[0], one.y)
    np.testing.assert_array_equal(row.i[0], one.i)
    assert row.settings == one.settings
