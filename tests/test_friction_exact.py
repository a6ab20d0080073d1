"""Exact contracts of :meth:`LuGre.scaled` and :meth:`LuGre.bristle_rate`.

* ``scaled(factor)`` multiplies every force coefficient (F_c, F_s, σ0, σ1, σ2) by ``factor``
  and keeps the Stribeck velocity: each of the six fields is checked, on a model whose F_s is
  *not* the default 1.5·F_c, for float and integer factors; a bad factor is refused with a
  message that names ``factor``.
* ``bristle_rate(v, z)`` is :math:`\\dot z = v - \\sigma_0 |v| z / g(v)` evaluated in float64:
  its values against the formula written here, zero in steady sliding, and the same numbers
  for a list, integers, float32 or a scalar as for the float64 array of the same values.
"""

import math

import numpy as np
import pytest

from shaketable_lab._validate import ParameterError, ParameterTypeError
from shaketable_lab.friction import LuGre

# every value a short binary fraction, so the products below are exact
MODEL = LuGre(coulomb_a=2.0, static_a=2.5, stribeck_velocity_m_s=2e-3,
              bristle_stiffness_a_per_m=1.25e5, bristle_damping_a_s_per_m=200.0,
              viscous_a_s_per_m=0.25)


def _fields(f):
    return (f.coulomb_a, f.static_a, f.stribeck_velocity_m_s, f.bristle_stiffness_a_per_m,
            f.bristle_damping_a_s_per_m, f.viscous_a_s_per_m)


# ---------------------------------------------------------------------------------------------
# scaled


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
# bristle_rate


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
