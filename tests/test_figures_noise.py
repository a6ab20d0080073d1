"""Figures of chapters 6 and 7 (noise floor, false alarms, zero band): one-sentence alt texts with their numbers."""

import numpy as np
from test_figures import assert_one_sentence, assert_states

from shaketable_lab.figures import noise
from shaketable_lab.figures.style import alt_text

K = np.arange(2, 11)


def test_noise_floor_and_flag_rate_alts():
    meas = np.linspace(1, 4, 9) * 1e-8
    text = alt_text(noise.noise_floor_figure(K, meas, predicted_m=1.01 * meas, friction_m=np.full(9, 1e-7)))
    assert_one_sentence(text)
    assert_states(text, 1e-8, "m")
    assert_states(text, 4e-8, "m")
    assert_states(text, 100 * (1 - 1 / 1.01), "%")  # the exact prediction's largest relative gap
    rate = np.linspace(0, 0.07, 9)
    text = alt_text(noise.flag_rate_figure(K, rate, 0.95, n_records=100, open_loop_rate=np.full(9, 0.05)))
    assert_one_sentence(text)
    assert_states(text, rate.mean())
    assert_states(text, 0.05)
    assert_states(text, 2 * np.sqrt(0.05 * 0.95 / 100))


def test_period_window_and_band_alts():
    state = np.r_[np.zeros(2), np.ones(5), np.zeros(2)] > 0
    text = alt_text(noise.period_states_figure(np.arange(1, 10), [state * 1e-7 + 1e-9], ["k = 2"], state=state))
    assert_one_sentence(text)
    assert "5 periods shaded" in text
    assert_states(text, 1.01e-7, "m")
    t = np.arange(1000) / 1000
    mismatch = np.where(np.abs(t - 0.25) < 0.003, 0.4, 0.01)
    text = alt_text(noise.residual_window_figure(t, mismatch, 0.004, center_s=0.25))
    assert_one_sentence(text)
    assert_states(text, 0.4, "A")
    assert "inside the predicted window" in text
    assert_states(text, 0.01, "A")
    ff = 2 + np.linspace(-1e-3, 1e-3, 21)
    text = alt_text(noise.zero_band_figure(ff, np.abs(np.linspace(-1, 1, 21)) * 1e-6, band=(1.9995, 2.0005),
                                           predicted_half_width_a=5e-4, center_a=2.0))
    assert_one_sentence(text)
    assert_states(text, 1e-3, "A")  # the measured band's width
    assert_states(text, 5e-4, "A")
    assert "21 FF values" in text
