"""The studies beyond the paper: each prediction against the simulator, and the operating map."""

import numpy as np
import pytest

from shaketable_lab import (Coulomb, NoFriction, Stribeck, Viscous, simulate, simulate_batch,
                            studies, theory)
from shaketable_lab.hosidf import analyze_simulation
from shaketable_lab.tuning import hosidf_cost

STRIBECK = Stribeck(2.0, 3.0, 5e-3)


@pytest.fixture(scope="module")
def small_map():
    return studies.operating_map((0.5, 1.0, 10.0), (0.001, 0.01, 0.1), periods=4)


def test_default_periods_cover_ten_seconds_within_four_to_ten_periods():
    assert [studies.default_periods(f) for f in (0.25, 0.5, 1.0, 2.0, 10.0)] == [4, 5, 10, 10, 10]
    with pytest.raises(ValueError, match="f0_hz"):
        studies.default_periods(0.0)


@pytest.mark.parametrize("f0, amp", [(1.0, 0.1), (1.0, 0.01), (2.0, 0.02)])
def test_measured_stick_time_matches_the_theory(f0, amp):
    run = simulate(f0_hz=f0, amplitude_m=amp, periods=4)
    measured = studies.stick_time_per_reversal_s(run)
    assert measured == pytest.approx(theory.stick_time_s(f0_hz=f0, amplitude_m=amp), rel=0.02)


def test_stick_time_of_a_batch_is_one_value_per_row_and_zero_with_ff():
    batch = simulate_batch([0.0, 2.0], periods=3, store=("x",))
    st = studies.stick_time_per_reversal_s(batch)
    assert st.shape == (2,) and st[0] > 0.005 and st[1] == 0.0
    with pytest.raises(ValueError, match="store"):
        studies.stick_time_per_reversal_s(simulate_batch([0.0], periods=3, store=("y",)))


@pytest.mark.parametrize("f0", [0.5, 4.0, 10.0])
def test_linear_error_formula_matches_the_frictionless_simulator(f0):
    run = simulate(friction=NoFriction(), f0_hz=f0, periods=4)
    assert studies.linear_error_rms_m(f0_hz=f0) == pytest.approx(run.metrics().rms_error_m, rel=2e-3)


def test_viscous_fundamental_and_error_match_the_simulator():
    coul, visc = (simulate(ff_gain=2.0, friction=f, periods=4) for f in (Coulomb(2.0), Viscous(2.0, 5.0)))
    y_visc = analyze_simulation(visc).Y[1]
    assert abs(y_visc) == pytest.approx(abs(studies.predicted_fundamental(viscous_a_s_per_m=5.0)), rel=1e-4)
    assert np.angle(y_visc) == pytest.approx(np.angle(studies.predicted_fundamental(viscous_a_s_per_m=5.0)),
                                             abs=1e-4)
    assert visc.metrics().rms_error_m == pytest.approx(
        studies.linear_error_rms_m(viscous_a_s_per_m=5.0), rel=5e-3)
    assert coul.metrics().rms_error_m == pytest.approx(studies.linear_error_rms_m(), rel=5e-3)


def test_noise_error_formula_matches_a_frictionless_noisy_run():
    clean = simulate(friction=NoFriction(), acceleration_ff=True, periods=4)
    noisy = simulate(friction=NoFriction(), acceleration_ff=True, periods=4, noise_m=1e-5, seed=3)
    part = np.sqrt(np.mean((noisy.x - clean.x)[10_000:] ** 2))
    assert part == pytest.approx(studies.noise_error_rms_m(1e-5), rel=0.06)
    assert studies.noise_error_rms_m(0.0) == 0.0


def test_velocity_dither_formula_matches_the_simulator():
    clean = simulate(friction=NoFriction(), periods=3)
    noisy = simulate(friction=NoFriction(), periods=3, noise_m=1e-5, seed=7)
    std = np.std(np.diff(noisy.x - clean.x)) * clean.fs_hz
    assert std == pytest.approx(studies.velocity_dither_m_s(1e-5) / np.sqrt(6), rel=0.03)


def test_loop_lag_matches_the_phase_of_the_fundamental():
    run = simulate(friction=NoFriction(), f0_hz=10.0, periods=4)
    lag = -(analyze_simulation(run).phase_deg[1] + 90.0)
    assert lag == pytest.approx(studies.loop_lag_deg(f0_hz=10.0), rel=0.02)
    assert studies.loop_lag_deg(f0_hz=1.0, viscous_a_s_per_m=5.0) > studies.loop_lag_deg(f0_hz=1.0)


def test_coulomb_levels_are_fc_and_rotate_with_the_lag():
    lev = studies.effective_friction_levels(Coulomb(2.0), follow_loop=False, harmonics=9)
    assert np.allclose(lev[1::2], 2.0, rtol=1e-4) and np.all(np.isnan(lev[0::2]))
    phi = np.radians(studies.loop_lag_deg(f0_hz=10.0))
    lev10 = studies.effective_friction_levels(Coulomb(2.0), f0_hz=10.0, harmonics=5)
    assert np.allclose(lev10[[1, 3, 5]], 2.0 * np.exp(-1j * phi * np.array([1, 3, 5])), rtol=2e-3)


def test_viscous_part_is_moved_into_the_loop():
    lev = studies.effective_friction_levels(Viscous(2.0, 5.0), follow_loop=False, harmonics=7)
    assert np.allclose(lev[1::2], 2.0, rtol=1e-4)


def test_coulomb_levels_at_10_hz_match_the_simulated_friction():
    run = simulate(ff_gain=0.0, f0_hz=10.0, amplitude_m=0.01, periods=6)
    measured = studies.measured_friction_levels(run, harmonics=5)
    model = studies.effective_friction_levels(Coulomb(2.0), f0_hz=10.0, amplitude_m=0.01, harmonics=5)
    assert np.allclose(measured[[1, 3, 5]], model[[1, 3, 5]], atol=0.02)


@pytest.mark.parametrize("amp", [0.0025, 0.01, 0.1])
def test_stribeck_closed_form_matches_the_quadrature(amp):
    form = studies.stribeck_level_formula(STRIBECK, amplitude_m=amp)
    quad = studies.effective_friction_levels(STRIBECK, amplitude_m=amp, follow_loop=False).real
    assert np.allclose(form[1::2], quad[1::2], rtol=0.01)
    assert np.all(np.diff(form[1::2]) >= 0) or amp < 0.005  # rises with k while x_k < 1.5


def test_stribeck_levels_depend_on_the_peak_velocity_only():
    a = studies.stribeck_level_formula(STRIBECK, amplitude_m=0.01, f0_hz=1.0)
    b = studies.stribeck_level_formula(STRIBECK, amplitude_m=0.0025, f0_hz=4.0)
    assert np.allclose(a[1::2], b[1::2])


def test_predicted_harmonics_reduce_to_the_theory_for_coulomb():
    ours = studies.predicted_friction_harmonics(Coulomb(2.0), ff_gain=0.5, follow_loop=False)
    assert np.allclose(ours[2:], theory.predicted_harmonics(ff_gain=0.5)[2:])
    sim = analyze_simulation(simulate(ff_gain=0.0, periods=4)).amplitude
    ours_loop = studies.predicted_friction_harmonics(Coulomb(2.0))
    assert ours_loop[3] == pytest.approx(sim[3], rel=0.01)


def test_predicted_ff_optimum():
    assert studies.predicted_ff_optimum(Coulomb(2.0)) == pytest.approx(2.0, abs=2e-3)
    slow = studies.predicted_ff_optimum(STRIBECK, amplitude_m=0.0025)
    fast = studies.predicted_ff_optimum(STRIBECK, amplitude_m=0.1)
    assert 2.0 <= fast < slow <= 3.2
    assert studies.predicted_ff_optimum(Coulomb(2.0), f0_hz=10.0, amplitude_m=0.01) < 1.5


def test_measured_levels_need_a_single_run():
    with pytest.raises(ValueError, match="single"):
        studies.measured_friction_levels(simulate_batch([2.0], periods=3)[0])


def test_operating_map_shapes_and_consistency(small_map):
    m = small_map
    assert m.cost_on.shape == (3, 3) and m.harmonics_on.shape == (3, 3, 11)
    assert np.allclose(m.input_amplitude_m, m.amplitude_m[None, :], rtol=1e-6)
    # the same settings by hand give the same J and RMS error
    run = simulate(ff_gain=2.0, f0_hz=1.0, amplitude_m=0.01, periods=4, noise_m=1e-5, seed=7)
    i, j = m.index(1.0, 0.01)
    assert m.cost_on[i, j] == pytest.approx(hosidf_cost(analyze_simulation(run)), rel=1e-9)
    assert m.rms_error_on_m[i, j] == pytest.approx(run.metrics().rms_error_m, rel=1e-9)
    big = m.amplitude_m >= 0.01  # below, the noise's 0.6 µm share shows
    assert np.allclose(m.rms_error_linear_m[:, big], m.rms_error_linear_predicted_m[:, big], rtol=0.01)


def test_operating_map_sticks_where_the_theory_says(small_map):
    m = small_map
    assert np.array_equal(m.sticks, m.stick_time_predicted_s > 0)
    assert m.stick_time_on_s.max() == 0.0  # FF = F_c pushes the stage through every reversal
    expected = 2.0 / (theory.stick_threshold_a(amplitude_m=1.0, f0_hz=1.0))
    assert m.stick_threshold_amplitude_m[1] == pytest.approx(expected)


def test_operating_map_regimes(small_map):
    m = small_map
    ratio = m.cost_on / m.cost_off
    assert ratio[m.index(1.0, 0.01)] < 0.01          # holds near the tuning point
    assert ratio[m.index(10.0, 0.1)] > 0.5            # the lag: FF alone cannot cancel
    i, j = m.index(10.0, 0.1)
    assert m.cost_acceleration[i, j] < 0.1 * m.cost_off[i, j]
    assert m.rms_error_acceleration_m[i, j] < 0.01 * m.rms_error_on_m[i, j]


def test_operating_map_table_compare_and_hosidf(small_map):
    m = small_map
    rows = m.table("cost_on", fmt=".2g", unit="J")
    assert len(rows) == 3 and list(rows[0])[1:] == ["1 mm", "10 mm", "100 mm"]
    cmp = m.compare("stick_time_off_s", "stick_time_predicted_s", [(1.0, 0.1)], scale=1e3, unit="ms")
    assert abs(float(cmp[0]["relative difference (%)"])) < 2.0
    H = m.hosidf_magnitude("off")
    assert np.allclose(H[..., 1], m.harmonics_off[..., 1] / m.input_amplitude_m)
    with pytest.raises(ValueError, match="which"):
        m.hosidf_magnitude("both")
    with pytest.raises(ValueError, match="not a point"):
        m.index(3.0, 0.1)
    with pytest.raises(ValueError, match="shape"):
        m.table(np.zeros((2, 2)))


@pytest.mark.parametrize("kwargs, match", [
    (dict(f0_grid_hz=()), "f0_grid_hz"),
    (dict(f0_grid_hz=(2.0, 1.0)), "increasing"),
    (dict(amplitude_grid_m=(-0.1,)), "amplitude_grid_m"),
    (dict(f0_grid_hz=(3.0,)), "fs_hz"),
    (dict(periods=2), "periods"),
    (dict(friction="coulomb"), "Friction"),
])
def test_operating_map_rejects_bad_options(kwargs, match):
    base = dict(f0_grid_hz=(1.0,), amplitude_grid_m=(0.1,), periods=3)
    base.update(kwargs)
    with pytest.raises(ValueError, match=match):
        studies.operating_map(**base)


def test_operating_map_with_stribeck_friction_runs_in_one_batch():
    m = studies.operating_map((1.0,), (0.01,), friction=STRIBECK, periods=3)
    assert m.stick_time_on_s[0, 0] > 0.0  # F_c + K_f a < F_s: the stage sticks even with FF = F_c


def test_ff_optimum_survey_coulomb_stays_and_stribeck_moves():
    found = studies.ff_optimum_survey(points=((1.0, 0.0025), (1.0, 0.1)),
                                      frictions=[("C", Coulomb(2.0)), ("S", STRIBECK)])
    opt = {(o.label, o.amplitude_m): o.ff_opt for o in found}
    assert opt[("C", 0.0025)] == pytest.approx(2.0, abs=0.01)
    assert opt[("C", 0.1)] == pytest.approx(2.0, abs=0.01)
    assert opt[("S", 0.1)] < opt[("S", 0.0025)] < 3.0
    row = found[0].as_row()
    assert row["A·ω0 (mm/s)"] == pytest.approx(1e3 * 2 * np.pi * 0.0025)


def test_comparison_row():
    row = studies.comparison_row("q", 2.0, 1.0, scale=1e3, unit="mm")
    assert row == {"quantity": "q", "predicted": "2000", "simulated": "1000", "unit": "mm",
                   "relative difference (%)": "100.00"}
    assert studies.comparison_row("q", 1.0, 0.0)["relative difference (%)"] == "—"


def test_controller_comparison_with_a_given_gain():
    runs = studies.controller_comparison(ff_gain=2.0, noise_m=0.0)
    rms = [r.metrics().rms_error_m for r in runs.values()]
    assert rms[0] > rms[1] > 100 * rms[2]
