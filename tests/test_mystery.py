"""The mystery table: hidden, seeded, reproducible, and only what a real table gives."""

import numpy as np
import pytest

from shaketable_lab import simulate
from shaketable_lab.io import read_record
from shaketable_lab.model.plant import PlantParameters
from shaketable_lab.model.tables import SHAKE_TABLE_II
from shaketable_lab.simulation.mystery import (COULOMB_RANGE_A, MASS_FACTOR_RANGE,
                                               NOISE_RANGE_COUNTS, MysteryTable)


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


def test_hidden_parameters_lie_in_their_ranges():
    enc = SHAKE_TABLE_II.encoder_resolution_m
    for seed in range(20):
        p = MysteryTable(seed).reveal()
        assert MASS_FACTOR_RANGE[0] * 15 <= p.total_mass_kg <= MASS_FACTOR_RANGE[1] * 15
        assert COULOMB_RANGE_A[0] <= p.friction.coulomb_a <= COULOMB_RANGE_A[1]
        assert p.friction.static_a > p.friction.coulomb_a
        assert NOISE_RANGE_COUNTS[0] * enc <= p.noise_m <= NOISE_RANGE_COUNTS[1] * enc
        assert p.current_limit_a == 15.0 and p.encoder_resolution_m == enc
    assert len({MysteryTable(s).reveal().friction.coulomb_a for s in range(20)}) == 20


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
    same = simulate(ff_gain=1.0, friction=p.friction, periods=2, noise_m=p.noise_m,
                    seed=np.random.default_rng([5, 2]), table="stii", plant=plant,
                    gains=table.gains, amplitude_m=0.05)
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
    back = read_record(path)
    assert list(back.columns) == ["t", "r", "y", "i"] and back.fs_hz == pytest.approx(1e4)
    for name in "tryi":
        np.testing.assert_allclose(back.column(name), rec.column(name), rtol=1e-11, atol=1e-15)
