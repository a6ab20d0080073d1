import math

import numpy as np
import pytest

from shaketable_lab.simulation.signals import (SampledReference, SineReference, as_generator,
                                               uniform_noise)


def test_sine_reference_and_derivatives():
    t, r, rd, rdd = SineReference(0.1, 2.0).sample(1000, 1000.0)
    w = 2 * math.pi * 2.0
    np.testing.assert_allclose(r, 0.1 * np.sin(w * t))
    np.testing.assert_allclose(rd, 0.1 * w * np.cos(w * t))
    np.testing.assert_allclose(rdd, -0.1 * w * w * np.sin(w * t))
    assert not r.flags.writeable  # cached and shared


def test_sampled_reference_derivative_is_central_difference():
    fs = 1000.0
    t = np.arange(2000) / fs
    ref = SampledReference(0.05 * np.sin(2 * np.pi * t), fs, f0_hz=1.0)
    _, r, rd, _ = ref.sample(2000, fs)
    np.testing.assert_allclose(rd[1:-1], 0.05 * 2 * np.pi * np.cos(2 * np.pi * t[1:-1]), rtol=0, atol=1e-5)


def test_sampled_reference_second_derivative_is_the_central_difference_twice():
    """Inside the record r'' = (r[k+2] - 2 r[k] + r[k-2]) / (2T)^2; on a sine that is exactly
    (sin(ωT)/(ωT))^2 times the true -Aω² sin(ωt), within (ωT)^2/3 of it."""
    fs, A, f0 = 1000.0, 0.05, 1.0
    T, w = 1.0 / fs, 2 * math.pi * f0
    t = np.arange(2000) * T
    r_true = A * np.sin(w * t)
    _, r, rd, rdd = SampledReference(r_true, fs, f0_hz=f0).sample(2000, fs)
    stencil = (r[4:] - 2 * r[2:-2] + r[:-4]) / (2 * T) ** 2
    np.testing.assert_allclose(rdd[2:-2], stencil, rtol=1e-9, atol=1e-12)
    factor = (math.sin(w * T) / (w * T)) ** 2
    np.testing.assert_allclose(rdd[2:-2], -factor * A * w * w * np.sin(w * t[2:-2]), rtol=0, atol=1e-9)
    exact = -A * w * w * np.sin(w * t[2:-2])
    assert np.max(np.abs(rdd[2:-2] - exact)) <= A * w * w * (w * T) ** 2 / 3
    np.testing.assert_allclose(rd[1:-1], math.sin(w * T) / (w * T) * A * w * np.cos(w * t[1:-1]),
                               rtol=0, atol=1e-12)


def test_sampled_reference_is_read_at_its_own_rate_only():
    """15 000 samples at 5 kHz are 3 s; read at 10 kHz they would be 1.5 s with r'' 4x off."""
    ref = SampledReference(np.sin(2 * np.pi * np.arange(15_000) / 5000.0), 5000.0)
    for fs in (None, 5000.0):
        t, _, _, _ = ref.sample(15_000, fs)
        assert t[-1] == pytest.approx(3.0 - 1 / 5000.0, rel=1e-12)
    with pytest.raises(ValueError, match=r"^fs_hz = 10000 Hz must equal the sampled reference's "
                                         r"rate 5000 Hz \(its samples would stand for 1.5 s "
                                         r"instead of 3 s\)") as info:
        ref.sample(15_000, 10_000.0)
    assert info.value.parameters == ("fs_hz",)


def test_noise_is_seeded_uniform_and_bounded():
    a = uniform_noise(1e-4, 100_000, seed=7)
    b = uniform_noise(1e-4, 100_000, seed=7)
    c = uniform_noise(1e-4, 100_000, seed=8)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    assert np.all(np.abs(a) < 1e-4)
    # uniform on (-a, a): variance a^2/3; 100k draws give a relative error of ~0.5 %
    assert np.var(a) == pytest.approx(1e-8 / 3, rel=0.03)


def test_zero_noise_is_zeros():
    np.testing.assert_array_equal(uniform_noise(0.0, 5), np.zeros(5))


@pytest.mark.parametrize("seed, error", [(-1, ValueError), (1.5, TypeError), ("a", TypeError),
                                         (True, TypeError)])
def test_bad_seed(seed, error):
    with pytest.raises(error, match="seed") as info:
        as_generator(seed)
    assert not (error is TypeError and isinstance(info.value, ValueError))


def test_bad_reference():
    with pytest.raises(ValueError, match="amplitude_m"):
        SineReference(amplitude_m=0)
    with pytest.raises(ValueError, match="position_m"):
        SampledReference([0.0, np.nan, 1.0, 2.0], 100.0)
