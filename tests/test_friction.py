"""The friction laws of :mod:`shaketable_lab.friction`: their forces, defaults and messages.

``Viscous()`` is F_c = 2 A, b = 5 A·s/m; a negative or NaN ``static_a`` is refused under that
name; :meth:`LuGre.level` and :meth:`LuGre.dynamic_force` are computed in double precision
whatever the input's float type (single-precision velocities give exactly the result of the
same values in double precision).
"""


import numpy as np
import pytest

from shaketable_lab._validate import ParameterError
from shaketable_lab.friction import Coulomb, Friction, LuGre, NoFriction, Stribeck, Viscous


def test_coulomb_is_sign_law():
    np.testing.assert_array_equal(Coulomb(2.0).force([-1.0, -1e-9, 0.0, 1e-9, 3.0]),
                                  [-2.0, -2.0, 0.0, 2.0, 2.0])
    assert Coulomb().coulomb_a == 2.0 and not Coulomb().has_stribeck


def test_viscous_adds_linear_term():
    f = Viscous(1.0, 10.0)
    assert f.force(0.1) == pytest.approx(2.0)
    assert f.force(-0.1) == pytest.approx(-2.0)


def test_stribeck_decays_from_breakaway_to_coulomb():
    f = Stribeck(2.0, 3.0, 1e-3)
    assert f.force(1e-9) == pytest.approx(3.0, rel=1e-6)
    assert f.force(0.1) == pytest.approx(2.0, rel=1e-9)
    assert f.breakaway_a == 3.0 and f.has_stribeck


def test_scaled_keeps_the_type():
    f = Stribeck(2.0, 3.0, 1e-3, 1.0).scaled(0.5)
    assert isinstance(f, Stribeck)
    assert (f.coulomb_a, f.static_a, f.viscous_a_s_per_m) == (1.0, 1.5, 0.5)
    assert isinstance(Coulomb(2).scaled(2), Coulomb)


def test_no_friction():
    assert NoFriction().coulomb_a == 0.0


@pytest.mark.parametrize("kw, name", [
    ({"coulomb_a": -1}, "coulomb_a"), ({"coulomb_a": float("nan")}, "coulomb_a"),
    ({"static_a": 1.0, "coulomb_a": 2.0}, "static_a"),
    ({"stribeck_velocity_m_s": 0}, "stribeck_velocity_m_s"),
    ({"viscous_a_s_per_m": -2}, "viscous_a_s_per_m"),
])
def test_bad_friction(kw, name):
    with pytest.raises(ValueError, match=name):
        Friction(**kw)


def test_lugre_is_a_friction_whose_steady_state_is_the_stribeck_curve():
    from shaketable_lab.friction import LuGre

    f = LuGre(2.0, 3.0, 1e-3, viscous_a_s_per_m=0.4)
    assert isinstance(f, Friction) and f.has_stribeck and f.breakaway_a == 3.0
    v = np.array([-0.2, -1e-3, 0.0, 5e-4, 0.3])
    np.testing.assert_allclose(f.force(v), Stribeck(2.0, 3.0, 1e-3, 0.4).force(v))
    assert f.kernel_parameters() == (2.0, 3.0, 1e-3, 0.4)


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


@pytest.mark.parametrize("law", [Coulomb(2.0), Viscous(2.0, 1.0), Stribeck(2.0, 3.0, 5e-3)],
                         ids=["coulomb", "viscous", "stribeck"])
def test_friction_scaled_negative_factor_names_factor(law):
    with pytest.raises(ValueError) as info:
        law.scaled(-1.5)
    assert str(info.value) == "factor must be >= 0, got -1.5"
    assert info.value.parameters == ("factor",)


# ---------------------------------------------------------------------------------------------
# Viscous's defaults; the static level named


def test_viscous_defaults_are_2_a_and_5_a_s_per_m():
    """``Viscous()`` is ``Viscous(2.0, 5.0)``: F_c = F_s = 2 A, b = 5 A·s/m."""
    f = Viscous()
    assert (f.coulomb_a, f.static_a, f.viscous_a_s_per_m) == (2.0, 2.0, 5.0)
    assert f.kernel_parameters() == Viscous(2.0, 5.0).kernel_parameters()
    # F = F_c sgn(v) + b v at ±0.1 m/s
    assert f.force([-0.1, 0.1]).tolist() == [-2.0 - 5.0 * 0.1, 2.0 + 5.0 * 0.1]


@pytest.mark.parametrize("static_a, message", [
    (-1.0, "static_a must be >= 0, got -1"),
    (float("nan"), "static_a must be a finite real number, got nan"),
])
def test_friction_static_level_errors_name_static_a(static_a, message):
    with pytest.raises(ParameterError) as info:
        Stribeck(coulomb_a=0.0, static_a=static_a)
    assert str(info.value) == message
    assert info.value.parameters == ("static_a",)


# ---------------------------------------------------------------------------------------------
# LuGre's level and dynamic force in double precision


V32 = np.array([-0.05, -1e-3, 3e-4, 0.0123, 0.2], dtype=np.float32)


Z = np.array([-1e-5, 2e-6, 3e-6, 7e-6, 1e-5])


def test_lugre_level_is_computed_in_double_precision():
    """float32 velocities: a float64 result, bit for bit that of the same values as float64."""
    f = LuGre()
    out = f.level(V32)
    assert out.dtype == np.float64
    assert out.tobytes() == f.level(V32.astype(np.float64)).tobytes()


def test_lugre_dynamic_force_is_computed_in_double_precision():
    """float32 velocities give exactly the float64 result (σ0|v| and σ2 v not rounded to float32)."""
    f = LuGre(viscous_a_s_per_m=0.7)
    out = f.dynamic_force(V32, Z)
    assert out.dtype == np.float64
    assert out.tobytes() == f.dynamic_force(V32.astype(np.float64), Z).tobytes()
