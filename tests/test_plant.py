import math

import control
import numpy as np
import pytest

from shaketable_lab.model.plant import (PAPER_PLANT, PlantParameters, open_loop_gain,
                                        plant_transfer_function)


def test_paper_open_loop_gain_eq10():
    assert PAPER_PLANT.K_f == pytest.approx(15.0 * 0.0127 / 0.360, rel=1e-15)
    assert PAPER_PLANT.K_f == pytest.approx(0.5291667, abs=1e-7)


def test_two_pi_variant_divides_by_two_pi():
    assert PlantParameters(lead_screw_2pi=True).K_f == pytest.approx(PAPER_PLANT.K_f / (2 * math.pi))
    assert open_loop_gain(lead_screw_2pi=True) == pytest.approx(0.0842195, abs=1e-7)


def test_force_per_ampere():
    # Eq. 10 convention: K_t / P_b newtons per ampere; physical: 2π K_t / P_b
    assert PAPER_PLANT.force_per_ampere_n == pytest.approx(0.360 / 0.0127)
    assert PlantParameters(lead_screw_2pi=True).force_per_ampere_n == pytest.approx(2 * math.pi * 0.360 / 0.0127)


def test_transfer_function_eq9_is_double_integrator():
    G = plant_transfer_function()
    assert isinstance(G, control.TransferFunction)
    w = 2 * math.pi * 3.0
    assert complex(G(1j * w)) == pytest.approx(-1.0 / (PAPER_PLANT.K_f * w**2))
    np.testing.assert_allclose(sorted(np.abs(G.poles())), [0.0, 0.0], atol=1e-12)


@pytest.mark.parametrize("field, value", [
    ("total_mass_kg", 0.0), ("total_mass_kg", -1.0), ("total_mass_kg", float("nan")),
    ("screw_pitch_m_per_rev", 0.0), ("torque_constant_nm_per_a", float("inf")),
    ("load_mass_kg", -0.1), ("load_mass_kg", 20.0),
])
def test_bad_parameters_raise_naming_them(field, value):
    with pytest.raises(ValueError, match=field):
        PlantParameters(**{field: value})


def test_lead_screw_flag_must_be_bool():
    with pytest.raises(ValueError, match="lead_screw_2pi"):
        PlantParameters(lead_screw_2pi="yes")


from shaketable_lab.model.plant import identify_open_loop_gain, zoh_second_difference


def test_stage_mass_is_total_minus_load():
    assert PAPER_PLANT.stage_mass_kg == pytest.approx(7.74)


def test_zoh_second_difference_is_exact_for_held_current():
    rng = np.random.default_rng(0)
    i = rng.normal(size=200)
    T, K_f = 1e-3, 0.7
    x, v = np.zeros(201), 0.0
    for k in range(200):  # exact integration of K_f x'' = i_k over one sample
        x[k + 1] = x[k] + v * T + i[k] * T**2 / (2 * K_f)
        v += i[k] * T / K_f
    d2 = x[2:] - 2 * x[1:-1] + x[:-2]
    np.testing.assert_allclose(d2[:198], zoh_second_difference(i, 1 / T, K_f), rtol=1e-9, atol=1e-15)
    assert identify_open_loop_gain(x[:200], i, 1 / T) == pytest.approx(K_f, rel=1e-9)


def test_identify_open_loop_gain_on_the_simulator():
    from shaketable_lab import simulate
    from shaketable_lab.friction import NoFriction

    for plant in (PAPER_PLANT, PlantParameters(lead_screw_2pi=True)):
        run = simulate(friction=NoFriction(), plant=plant, periods=2)
        assert identify_open_loop_gain(run.x, run.i, run.fs_hz) == pytest.approx(plant.K_f, rel=1e-9)


@pytest.mark.parametrize("x, i, match", [
    ([0.0, 1.0], [1.0, 1.0], "same length"),
    ([0.0, 1.0, 2.0], [1.0, 1.0], "same length"),
    ([0.0, 1.0, 4.0], [0.0, 0.0, 0.0], "zero throughout"),
    ([0.0, 1.0, float("nan")], [1.0, 1.0, 1.0], "finite"),
])
def test_identify_open_loop_gain_rejects_bad_records(x, i, match):
    with pytest.raises(ValueError, match=match):
        identify_open_loop_gain(x, i, 1.0)
