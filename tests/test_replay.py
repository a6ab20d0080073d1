"""Earthquake replay: the command (scaling, baseline, limits), the controllers, ILC and spectra."""

import numpy as np
import pytest

from shaketable_lab import PAPER_PLANT, Coulomb, Stribeck, _validate
from shaketable_lab.earthquakes import (DEFAULT_STROKE_M, MAX_COMMAND_M, MIN_COMMAND_M,
                                        CommandLimits, compare_controllers, ilc_update, replay,
                                        table_command)
from shaketable_lab.earthquakes.ground_motion import (MAX_PGA_G, G, el_centro_1940,
                                                      kanai_tajimi)


@pytest.fixture(scope="module")
def record():
    return el_centro_1940()


@pytest.fixture(scope="module")
def command(record):
    return table_command(record, fit_stroke=True)


def test_fit_stroke_uses_ninety_percent_of_the_stroke_and_starts_at_rest(command):
    assert command.peak_displacement_m == pytest.approx(0.9 * DEFAULT_STROKE_M, rel=1e-9)
    assert abs(command.displacement_m[0]) < 1e-9 and abs(command.displacement_m[-1]) < 1e-9
    assert abs(command.velocity_m_s[0]) < 1e-6
    assert command.t_s[1] == pytest.approx(1e-4)


def test_command_acceleration_is_the_record_inside_the_band(record, command):
    # sampled at the record's instants (after the padding), the command's acceleration is the
    # scaled record itself but for the content removed below the 0.1 Hz corner
    pad = int(round(command.pad_s * command.fs_hz))
    step = int(round(record.dt_s * command.fs_hz))
    acc = command.acceleration_m_s2[pad: pad + step * record.acceleration_g.size: step]
    target = command.target.acceleration_g * G
    assert np.sqrt(np.mean((acc - target) ** 2)) < 0.02 * np.sqrt(np.mean(target**2))


def test_scale_is_linear_and_time_scale_is_similitude(record):
    a = table_command(record, scale=0.2)
    b = table_command(record, scale=0.4)
    np.testing.assert_allclose(b.displacement_m, 2 * a.displacement_m, atol=1e-12)
    lam = 2.0
    slow = table_command(record, scale=0.2, time_scale=lam, highpass_hz=0.1 / lam, pad_s=3.0 * lam)
    assert slow.peak_displacement_m == pytest.approx(a.peak_displacement_m, rel=1e-3)
    assert slow.peak_velocity_m_s == pytest.approx(a.peak_velocity_m_s / lam, rel=1e-2)
    assert slow.peak_acceleration_g == pytest.approx(a.peak_acceleration_g / lam**2, rel=2e-2)
    assert slow.target.pga_g == pytest.approx(a.target.pga_g / lam**2)


@pytest.mark.parametrize("limits, quantity", [
    (CommandLimits(stroke_m=0.05), "displacement"),
    (CommandLimits(velocity_m_s=0.05), "velocity"),
    (CommandLimits(acceleration_m_s2=0.5), "acceleration"),
    (CommandLimits(current_a=2.5), "current"),
])
def test_a_command_beyond_a_limit_is_refused_naming_it(record, limits, quantity):
    with pytest.raises(ValueError, match=f"the {quantity} of the command peaks at"):
        table_command(record, scale=1.0, limits=limits)


def test_fit_stroke_takes_the_limits_stroke(record):
    c = table_command(record, fit_stroke=True, limits=CommandLimits(stroke_m=0.05))
    assert c.peak_displacement_m == pytest.approx(0.045)
    with pytest.raises(ValueError, match="not both"):
        table_command(record, fit_stroke=True, scale=1.0)
    with pytest.raises(TypeError, match="GroundMotion"):
        table_command(np.zeros(10))
    with pytest.raises(ValueError, match="max_samples"):
        table_command(record, fs_hz=1e7)


def test_fit_stroke_scales_down_for_the_binding_limit(record):
    free = table_command(record, fit_stroke=True)
    limited = table_command(record, fit_stroke=True,
                            limits=CommandLimits(acceleration_m_s2=0.5 * free.peak_acceleration_g * G))
    # acceleration binds: used to the same 90 % as the stroke, and the stroke is not filled
    assert limited.peak_acceleration_g * G == pytest.approx(0.45 * free.peak_acceleration_g * G,
                                                            rel=1e-9)
    assert limited.peak_displacement_m < 0.9 * DEFAULT_STROKE_M
    current = table_command(record, fit_stroke=True, limits=CommandLimits(current_a=2.4),
                            friction=Coulomb(2.0))
    K_f = PAPER_PLANT.K_f
    peak_a = current.peak_acceleration_g * G
    assert K_f * peak_a + 2.0 == pytest.approx(2.0 + 0.9 * 0.4, rel=1e-6)  # 90 % of the 0.4 A left


def test_exact_feedforward_replays_the_record(command):
    pd = replay(command)
    ff = replay(command, ff_gain=2.0, acceleration_ff=True)
    assert ff.metrics()["rms_error_m"] < 0.01 * pd.metrics()["rms_error_m"]
    lo, hi = ff.ratio_range()
    assert 0.98 < lo and hi < 1.02  # spectrum of the achieved motion = target's, 0.1-2 s
    lo_pd, hi_pd = pd.ratio_range()
    assert hi_pd > 1.2  # friction spikes at reversals raise the short-period spectrum


def test_achieved_acceleration_from_the_model_is_the_second_derivative_of_x(command):
    # with the current held over each sample and constant acceleration a_k while sliding,
    # x_{k+1} - 2 x_k + x_{k-1} = T^2 (a_{k-1} + a_k) / 2 except at samples with a reversal
    r = replay(command, ff_gain=1.0)
    T = r.t_s[1] - r.t_s[0]
    second = (r.x_m[2:] - 2 * r.x_m[1:-1] + r.x_m[:-2]) / T**2
    model = 0.5 * (r.acceleration_m_s2[:-2] + r.acceleration_m_s2[1:-1])
    close = np.abs(second - model) < 1e-6 * np.max(np.abs(model)) + 1e-9
    assert np.mean(close) > 0.99


def test_ilc_reduces_the_error_of_a_mismatched_table():
    motion = kanai_tajimi(duration_s=8.0, seed=2, pga_g=0.2, strong_end_s=5.0)
    cmd = table_command(motion, fit_stroke=True, pad_s=1.0)
    r = replay(cmd, ff_gain=2.0, acceleration_ff=True, ilc_iterations=4,
               friction=Stribeck(2.5, 3.5, 5e-3))
    h = r.ilc_rms_error_m
    assert len(h) == 5
    assert h[-1] < 0.5 * h[0]
    assert r.metrics()["rms_error_m"] == pytest.approx(h[-1])


def test_compare_controllers_orders_and_names(command):
    res = compare_controllers(command, ilc_iterations=1, friction=Coulomb(2.0))
    assert list(res) == ["pd", "friction-ff", "friction-ff+acceleration", "ilc"]
    rms = [res[k].metrics()["rms_error_m"] for k in res]
    assert rms[1] < rms[0] and rms[2] <= rms[1] * 1.01
    summary = res["ilc"].summary()
    assert {"ratio_min", "ratio_max", "rms_error_m", "peak_error_m", "ilc_rms_error_m"} <= set(summary)


def test_ilc_update_is_the_documented_law():
    fs = 1000.0
    t = np.arange(2000) / fs
    d = np.sin(2 * np.pi * t)
    e = 0.01 * np.sin(2 * np.pi * 2 * t)
    out = ilc_update(d, e, fs_hz=fs, learning_gain=0.5, q_cutoff_hz=40.0)
    np.testing.assert_allclose(out[200:-200], (d + 0.5 * e)[200:-200], atol=1e-4)  # Q passes 1-2 Hz
    noisy = ilc_update(d, np.sin(2 * np.pi * 300 * t), fs_hz=fs, q_cutoff_hz=40.0)
    assert np.max(np.abs(noisy[200:-200] - d[200:-200])) < 1e-3  # Q stops 300 Hz
    with pytest.raises(ValueError, match="learning_gain"):
        ilc_update(d, e, fs_hz=fs, learning_gain=2.5)
    with pytest.raises(ValueError, match="q_cutoff_hz"):
        ilc_update(d, e, fs_hz=fs, q_cutoff_hz=600.0)


def test_replay_options_are_validated(command):
    with pytest.raises(TypeError, match="TableCommand"):
        replay(None)
    with pytest.raises(ValueError, match="ilc_iterations"):
        replay(command, ilc_iterations=51)
    with pytest.raises(ValueError, match="reference"):
        replay(command, reference=None)


def _replay_cli(*argv):
    import io

    from shaketable_lab.cli import main

    out, err = io.StringIO(), io.StringIO()
    code = main(["replay", "--record", "elcentro", *argv], out=out, err=err)
    return code, out.getvalue(), err.getvalue()


def test_a_replay_whose_stage_leaves_the_stroke_is_refused():
    """The command fits the ±76.2 mm stroke, but the loop's error carries the stage beyond it
    (reported as a success before: |x| 78.2 mm in 237 samples); refused with both numbers."""
    code, out, err = _replay_cli("--table", "stii", "--scale", "0.52", "--encoder-counts", "1")
    assert code == 2 and out == ""
    assert "leaves the stroke" in err and "beyond ±76.2 mm" in err and len(err.splitlines()) == 1


def test_a_replay_reports_the_stage_peak_and_the_current_limit_it_hit():
    code, out, err = _replay_cli("--fit-stroke", "--current-limit", "3", "--json")
    import json

    d = json.loads(out)
    assert code == 0 and 0 < d["peak_position_m"] <= DEFAULT_STROKE_M
    clipped = d["current_clipped_fraction"]
    assert 0 < clipped < 0.05  # the kernel's count; the warning quotes it in per cent
    assert f"{100 * clipped:.3g} % of the samples" in err
    code, out, err = _replay_cli("--fit-stroke")
    assert code == 0 and "stage peak" in out and "(stroke ±76.2 mm)" in out and err == ""


def test_the_clipped_fraction_is_the_share_of_samples_at_the_limit():
    command = table_command(el_centro_1940(), fit_stroke=True)
    res = replay(command, current_limit_a=3.0)
    at_limit = float(np.mean(np.abs(res.i_a) >= 3.0 * (1 - 1e-12)))
    assert res.current_clipped_fraction == pytest.approx(at_limit, abs=1.0 / res.i_a.size)
    assert res.current_clipped_fraction > 0 and res.metrics()["peak_current_a"] == pytest.approx(3.0)


# ---------------------------------------------------------------------------------------------
# the command's ranges in the library, each named


def test_table_command_tiny_time_scale_names_time_scale(monkeypatch):
    monkeypatch.setenv(_validate.MEMORY_ENV, "1G")
    with pytest.raises(ValueError, match="memory") as info:
        table_command(el_centro_1940(), fs_hz=1000.0, time_scale=1e-9)
    assert info.value.parameters[0] == "time_scale"


def test_library_scale_and_pga_ranges():
    with pytest.raises(ValueError) as info:
        table_command(el_centro_1940(), fs_hz=1000.0, scale=1e300)
    assert info.value.parameters == ("scale",)
    with pytest.raises(ValueError, match="pga_g"):
        kanai_tajimi(pga_g=1e300)
    assert kanai_tajimi(pga_g=MAX_PGA_G, duration_s=2.0).pga_g == pytest.approx(MAX_PGA_G)


def test_stroke_range_in_the_library():
    for bad in (1e-300, MIN_COMMAND_M / 2, MAX_COMMAND_M * 2):
        with pytest.raises(ValueError, match="stroke_m"):
            CommandLimits(stroke_m=bad)
    assert CommandLimits(stroke_m=MIN_COMMAND_M).stroke_m == MIN_COMMAND_M


def test_the_naive_double_integral_is_in_metres_from_an_acceleration_in_g():
    """A constant 0.1 g from rest: the trapezoidal double integral is exact for it,
    x(t) = ½·0.1·9.80665·t² m (standard gravity, not 9.81 nor 1), times the scale."""
    from shaketable_lab.earthquakes import GroundMotion, double_integral

    motion = GroundMotion(np.full(501, 0.1), 0.01, "constant")
    t, x = double_integral(motion, scale=2.0)
    np.testing.assert_allclose(x, 0.5 * 2.0 * 0.1 * 9.80665 * t**2, rtol=1e-12, atol=1e-15)
    assert t[-1] == pytest.approx(5.0)


def test_ilc_filters_the_whole_next_drive_not_only_the_correction():
    """d_{j+1} = Q(d_j + γ e_j): a drive's content above Q's cutoff is removed even with no
    error (filtering only γ e would leave it), and content well below passes as d + γ e."""
    fs = 1000.0
    t = np.arange(4000) / fs
    high = np.sin(2 * np.pi * 150.0 * t)  # far above the 40 Hz cutoff: the 4th-order Q² kills it
    low = np.sin(2 * np.pi * 1.0 * t)
    out = ilc_update(high, np.zeros_like(t), fs_hz=fs, learning_gain=0.5, q_cutoff_hz=40.0)
    assert np.max(np.abs(out[500:-500])) < 1e-3
    out = ilc_update(low, 0.2 * low, fs_hz=fs, learning_gain=0.5, q_cutoff_hz=40.0)
    np.testing.assert_allclose(out[500:-500], 1.1 * low[500:-500], atol=1e-3)


def test_a_fitted_command_leaves_the_break_away_current_under_the_limit():
    """The current a command needs is K_f |a| + F_s (the break-away level, not F_c): with a
    Stribeck table (F_s = 3 A, F_c = 1 A) and a 5 A limit that binds before the stroke, the fit
    scales the command so that K_f·max|a| + F_s = stroke_fraction·(5 A − F_s) + F_s exactly."""
    friction = Stribeck(1.0, 3.0, 0.01)
    limits = CommandLimits(stroke_m=0.5, current_a=5.0)
    cmd = table_command(el_centro_1940(), fit_stroke=True, stroke_fraction=0.9, limits=limits,
                        friction=friction)
    needed = PAPER_PLANT.K_f * float(np.max(np.abs(cmd.acceleration_m_s2)))
    assert needed == pytest.approx(0.9 * (5.0 - 3.0), rel=1e-9)
    assert cmd.peak_displacement_m < 0.9 * 0.5  # the stroke did not bind


@pytest.mark.parametrize("ratio", [0.5, 0.8, 2.0])
def test_the_baseline_high_pass_is_a_zero_phase_4th_order_butterworth(ratio):
    """A sine of acceleration at ``ratio`` times the corner comes out scaled by the squared
    magnitude of scipy's analog 4th-order Butterworth high-pass (a forward-backward pass), with
    no phase shift: 1/257 an octave below the corner, 0.996 an octave above."""
    from scipy import signal

    from shaketable_lab.earthquakes.command import _derivatives

    fc, dt = 1.0, 0.01
    f = ratio * fc
    t = np.arange(int(400 / dt)) * dt
    acc = np.sin(2 * np.pi * f * t)
    _, _, filtered = _derivatives(acc, dt, highpass_hz=fc)
    b, a = signal.butter(4, 2 * np.pi * fc, "highpass", analog=True)
    gain = abs(signal.freqs(b, a, worN=[2 * np.pi * f])[1][0]) ** 2
    mid = slice(t.size // 3, 2 * t.size // 3)  # away from the record's ends
    fit = np.linalg.lstsq(np.column_stack([np.sin(2 * np.pi * f * t[mid]), np.cos(2 * np.pi * f * t[mid])]),
                          filtered[mid], rcond=None)[0]
    assert fit[0] == pytest.approx(gain, rel=1e-3)
    assert abs(fit[1]) < 1e-3 * gain  # zero phase


def test_compare_controllers_hands_its_options_to_every_replay(command):
    """Each of the four runs is the replay its controller names, with the options given (a
    friction and a noise other than replay's defaults)."""
    options = dict(friction=Coulomb(3.0), noise_m=2e-6, seed=4)
    res = compare_controllers(command, ff_gain=1.5, ilc_iterations=1, **options)
    direct = {
        "pd": replay(command, controller="PD", **options),
        "friction-ff+acceleration": replay(command, ff_gain=1.5, acceleration_ff=True,
                                           controller="PD + friction FF + acceleration FF",
                                           **options),
    }
    for key, run in direct.items():
        np.testing.assert_array_equal(res[key].x_m, run.x_m)
    assert not np.array_equal(res["pd"].x_m, replay(command, controller="PD").x_m)
