"""The mystery table: hidden, seeded, reproducible, and only what a real table gives."""

import numpy as np
import pytest

from shaketable_lab import simulate
from shaketable_lab.measurements import read_measurement
from shaketable_lab.model.plant import PlantParameters
from shaketable_lab.model.tables import SHAKE_TABLE_II
from shaketable_lab.model.control_design import design_pd
from shaketable_lab.simulation.mystery import MysteryTable


def test_same_seed_same_table_and_records_and_different_seeds_differ():
    a, b, c = MysteryTable(3), MysteryTable(3), MysteryTable(4)
    assert a.reveal() == b.reveal() and a.reveal() != c.reveal()
    ra = a.run(ff_gain=1.0, periods=2)
    rb = b.run(ff_gain=1.0, periods=2)
    for name in "tryi":
        np.testing.assert_array_equal(ra.column(name), rb.column(name))
    again = a.run(ff_gain=1.0, periods=2, repeat=1)  # another noise realisation
    assert not np.array_equal(again.column("y"), ra.column("y"))
    np.testing.assert_array_equal(again.column("r"), ra.column("r"))


def test_hidden_parameters_lie_in_their_documented_ranges_and_fill_them():
    """The ranges the module's docstring states (written out here, not read from its constants:
    a changed constant must fail): mass 15 kg × [0.9, 1.1], F_c in [1, 3] A, F_s/F_c in
    [1.2, 1.8], σ2 in [0.2, 1.0] A·s/m, noise in [0.5, 2] counts; over 200 seeds each draw
    also reaches both ends of its range (to 15 % of its width: a uniform draw misses that with
    probability 2 · 0.85^200 ≈ 1e-14)."""
    enc = SHAKE_TABLE_II.encoder_resolution_m
    spec = {"mass": (13.5, 16.5), "F_c": (1.0, 3.0), "ratio": (1.2, 1.8),
            "viscous": (0.2, 1.0), "noise": (0.5, 2.0)}
    drawn = {k: [] for k in spec}
    for seed in range(200):
        p = MysteryTable(seed).reveal()
        drawn["mass"].append(p.total_mass_kg)
        drawn["F_c"].append(p.friction.coulomb_a)
        drawn["ratio"].append(p.friction.static_a / p.friction.coulomb_a)
        drawn["viscous"].append(p.friction.viscous_a_s_per_m)
        drawn["noise"].append(p.noise_m / enc)
        assert p.current_limit_a == 15.0 and p.encoder_resolution_m == enc
    for name, (lo, hi) in spec.items():
        v = np.array(drawn[name])
        assert lo <= v.min() and v.max() <= hi, name
        assert v.min() < lo + 0.15 * (hi - lo) and v.max() > hi - 0.15 * (hi - lo), name


def test_record_holds_only_what_a_real_table_exports():
    table = MysteryTable(11)
    rec = table.run(ff_gain=0.5, f0_hz=2.0, amplitude_m=0.02, periods=3)
    assert list(rec.columns) == ["t", "r", "y", "i"]
    assert rec.fs_hz == 10_000.0 and rec.t.size == 15_000
    q = SHAKE_TABLE_II.encoder_resolution_m
    np.testing.assert_allclose(rec.column("y") / q, np.round(rec.column("y") / q), atol=1e-6)
    assert np.max(np.abs(rec.column("i"))) <= 15.0
    assert not hasattr(rec, "x") and "x" not in rec.columns


def test_reveal_is_the_truth_behind_the_record():
    table = MysteryTable(5)
    p = table.reveal()
    rec = table.run(ff_gain=1.0, periods=2, repeat=2)
    plant = PlantParameters(total_mass_kg=p.total_mass_kg)
    assert plant.K_f == pytest.approx(p.K_f)
    nominal = design_pd(plant=SHAKE_TABLE_II.plant)  # a lab designs its PD on the datasheet
    assert table.gains == nominal and design_pd(plant=plant) != nominal
    same = simulate(ff_gain=1.0, friction=p.friction, periods=2, noise_m=p.noise_m,
                    seed=np.random.default_rng([5, 2]), table="stii", plant=plant,
                    gains=nominal, amplitude_m=0.05)
    np.testing.assert_array_equal(rec.column("y"), same.y)
    np.testing.assert_array_equal(rec.column("i"), same.i)


def test_compensating_the_hidden_friction_cuts_the_third_harmonic():
    table = MysteryTable(8)
    F_c = table.reveal().friction.coulomb_a

    def h3(ff):
        rec = table.run(ff_gain=ff, periods=3)
        y = rec.column("y")[10_000:].reshape(2, 10_000)
        return np.abs(np.fft.rfft(y, axis=1)[:, 3].mean())

    assert h3(F_c) < 0.5 * h3(0.0)


def test_unsafe_references_are_refused_like_on_the_real_table():
    table = MysteryTable(1)
    with pytest.raises(ValueError, match="position peak 0.1 m exceeds the stroke"):
        table.run(amplitude_m=0.1)
    with pytest.raises(ValueError, match="acceleration peak"):
        table.run(amplitude_m=0.05, f0_hz=5.0)
    with pytest.raises(ValueError, match="repeat"):
        table.run(repeat=-1)
    with pytest.raises(ValueError, match="seed"):
        MysteryTable(-2)


def test_to_csv_round_trip(tmp_path):
    rec = MysteryTable(2).run(periods=1)
    path = tmp_path / "m.csv"
    rec.to_csv(path)
    back = read_measurement(path).record
    assert list(back.columns) == ["t", "r", "y", "i"] and back.fs_hz == pytest.approx(1e4)
    for name in "tryi":
        np.testing.assert_allclose(back.column(name), rec.column(name), rtol=1e-11, atol=1e-15)
