"""Table presets and limits: the cited constants, the checks before a run, the overrides."""

import numpy as np
import pytest

from shaketable_lab import PAPER_PLANT, SampledReference, simulate, simulate_batch
from shaketable_lab.model.control_design import design_pd
from shaketable_lab.model.tables import (SHAKE_TABLE_II, STANDARD_GRAVITY_M_S2, TABLES, TableLimits,
                                         TablePreset, get_table)


def test_shake_table_ii_constants():
    t = SHAKE_TABLE_II
    p = t.plant
    assert p.torque_constant_nm_per_a == 0.360 and p.screw_pitch_m_per_rev == 0.0127
    assert t.stage_mass_kg == 7.74 and p.load_mass_kg == 7.26
    assert p.total_mass_kg == pytest.approx(t.stage_mass_kg + p.load_mass_kg, abs=1e-12)
    assert t.limits.stroke_m == 0.0762 and t.limits.current_a == 15.0
    assert t.limits.acceleration_m_s2 == pytest.approx(2.5 * 9.80665)
    assert t.limits.velocity_m_s is None  # no velocity rating collected: not checked
    assert t.encoder_counts_per_rev == 8192
    assert t.encoder_resolution_m == pytest.approx(1.55e-6, rel=1e-3)
    assert p == PAPER_PLANT and design_pd(plant=p) == design_pd()  # the paper's gains
    assert TABLES == {"stii": t} and get_table("stii") is t and get_table(t) is t
    assert STANDARD_GRAVITY_M_S2 == 9.80665


def test_the_papers_signal_exceeds_the_stroke():
    with pytest.raises(ValueError, match=r"reference position peak 0\.1 m exceeds the stroke "
                                         r"±0\.0762 m of Shake Table II"):
        simulate(table="stii")
    simulate()  # the ideal table runs it, as the paper did


def test_acceleration_and_velocity_limits_name_quantity_peak_and_limit():
    with pytest.raises(ValueError, match=r"acceleration peak 49\.35 m/s² exceeds the acceleration "
                                         r"limit 24\.52 m/s²"):
        simulate(table=SHAKE_TABLE_II, amplitude_m=0.05, f0_hz=5.0, periods=1)
    lim = TableLimits(velocity_m_s=0.2, name="my table")
    with pytest.raises(ValueError, match=r"velocity peak 0\.3142 m/s exceeds the velocity limit "
                                         r"0\.2 m/s of my table"):
        simulate(limits=lim, amplitude_m=0.05, f0_hz=1.0, periods=1)
    simulate(limits=lim, amplitude_m=0.03, f0_hz=1.0, periods=1)  # 0.19 m/s: fine


def test_limits_check_a_sampled_reference_from_its_samples():
    fs = 1000.0
    t = np.arange(2000) / fs
    ramp = SampledReference(np.minimum(t, 0.09), fs)  # 0.09 m: beyond nothing but the stroke
    simulate(reference=ramp, fs_hz=fs, limits=TableLimits(stroke_m=0.1))
    with pytest.raises(ValueError, match="position peak 0.09 m"):
        simulate(reference=ramp, fs_hz=fs, limits=TableLimits(stroke_m=0.08))


def test_preset_switches_on_encoder_current_limit_and_limits_and_options_override():
    res = simulate(table="stii", amplitude_m=0.05, periods=2)
    s = res.settings
    assert s.table == "stii" and s.limits == SHAKE_TABLE_II.limits
    assert s.encoder_resolution_m == SHAKE_TABLE_II.encoder_resolution_m
    assert s.current_limit_a == 15.0 and np.max(np.abs(res.i)) <= 15.0
    counts = res.y / s.encoder_resolution_m
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-6)
    # the unfiltered D term kicks at the start (r jumps by A ω/fs per sample): the amplifier clips
    assert res.hit_current_limit and res.current_clipped_fraction < 0.01
    summary = res.summary()
    assert summary["table"] == "stii" and summary["limits"]["stroke_m"] == 0.0762
    other = simulate(table="stii", amplitude_m=0.05, periods=2, current_limit_a=60.0,
                     encoder_resolution_m=1e-5)
    assert other.settings.current_limit_a == 60.0 and other.current_clipped_fraction == 0.0
    assert other.settings.encoder_resolution_m == 1e-5
    b = simulate_batch([0.0, 1.0], table="stii", amplitude_m=0.05, periods=1)
    assert b.settings.table == "stii" and np.all(np.abs(b.i) <= 15.0)


def test_explicit_limits_current_is_the_current_limit():
    res = simulate(limits=TableLimits(current_a=5.0), periods=1)
    assert res.settings.current_limit_a == 5.0 and np.max(np.abs(res.i)) <= 5.0


def test_limits_and_presets_are_validated():
    with pytest.raises(ValueError, match="stroke_m"):
        TableLimits(stroke_m=-1.0)
    with pytest.raises(ValueError, match="current_a"):
        TableLimits(current_a=float("nan"))
    with pytest.raises(TypeError, match="name"):
        TableLimits(name=3)
    with pytest.raises(ValueError, match="'stii'"):
        get_table("quanser")
    with pytest.raises(TypeError, match="table"):
        get_table(3)
    with pytest.raises(ValueError, match="table must be one of"):
        simulate(table="nope", periods=1)
    with pytest.raises(TypeError, match="plant"):
        TablePreset("x", "x", plant=None, limits=TableLimits(), encoder_counts_per_rev=1,
                    stage_mass_kg=1.0)
    with pytest.raises(ValueError, match="encoder_counts_per_rev"):
        TablePreset("x", "x", PAPER_PLANT, TableLimits(), encoder_counts_per_rev=0,
                    stage_mass_kg=1.0)


def test_replay_accepts_the_presets_limits():
    replay = pytest.importorskip("shaketable_lab.earthquakes")
    lim = replay.CommandLimits.of(SHAKE_TABLE_II.limits)
    assert lim.stroke_m == 0.0762 and lim.current_a == 15.0


def test_limits_as_dict_names_each_limit_by_its_quantity_and_unit():
    """The JSON summaries read these keys (replay's command and achieved motion)."""
    from shaketable_lab.model.tables import get_table

    limits = get_table("stii").limits
    assert limits.as_dict() == {"stroke_m": limits.stroke_m, "velocity_m_s": limits.velocity_m_s,
                                "acceleration_m_s2": limits.acceleration_m_s2,
                                "current_a": limits.current_a}
