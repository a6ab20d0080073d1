"""Ground motions: the shipped El Centro record, PEER AT2 files (both dialects), synthetic motion."""

import numpy as np
import pytest

from shaketable_lab.earthquakes.ground_motion import (GroundMotion, el_centro_1940, kanai_tajimi,
                                                      read_at2, read_plain)


def test_el_centro_is_the_tabulated_record():
    m = el_centro_1940()
    assert m.acceleration_g.size == 1560 and m.dt_s == 0.02
    k = int(np.argmax(np.abs(m.acceleration_g)))
    assert m.acceleration_g[k] == pytest.approx(-0.319, abs=5e-4)
    assert m.time_s[k] == pytest.approx(2.04)
    assert m.duration_s == pytest.approx(31.18)
    with pytest.raises(ValueError):
        m.acceleration_g[0] = 1.0  # read-only


def _write_at2(path, values, size_line, per_row=5):
    rows = [" ".join(f"{v:.7E}" for v in values[i:i + per_row]) for i in range(0, len(values), per_row)]
    path.write_text("PEER NGA STRONG MOTION DATABASE RECORD\n"
                    "Test event 2026, Station X, 90\n"
                    "ACCELERATION TIME SERIES IN UNITS OF G\n"
                    f"{size_line}\n" + "\n".join(rows) + "\n")
    return path


@pytest.mark.parametrize("size_line, per_row", [
    ("NPTS=   13, DT=   .0100 SEC", 5),
    ("  13   0.0100   NPTS, DT", 8),
])
def test_at2_both_dialects(tmp_path, size_line, per_row):
    values = np.linspace(-0.2, 0.3, 13)
    m = read_at2(_write_at2(tmp_path / "rec.AT2", values, size_line, per_row))
    np.testing.assert_allclose(m.acceleration_g, values, rtol=1e-7)
    assert m.dt_s == pytest.approx(0.01)
    assert "Test event" in m.name


def test_at2_errors_name_the_problem(tmp_path):
    values = np.linspace(-0.2, 0.3, 13)
    with pytest.raises(ValueError, match="NPTS = 14 but the file holds 13"):
        read_at2(_write_at2(tmp_path / "a.AT2", values, "NPTS=   14, DT=   .0100 SEC"))
    with pytest.raises(ValueError, match="no 'NPTS"):
        read_at2(_write_at2(tmp_path / "b.AT2", values, "POINTS 13"))
    bad = _write_at2(tmp_path / "c.AT2", values, "NPTS=   13, DT=   .0100 SEC")
    bad.write_text(bad.read_text().replace("-2.0000000E-01", "abc", 1))
    with pytest.raises(ValueError, match="line 5: 'abc' is not a number"):
        read_at2(bad)
    with pytest.raises(ValueError, match="no such file"):
        read_at2(tmp_path / "missing.AT2")
    with pytest.raises(ValueError, match="folder"):
        read_at2(tmp_path)
    with pytest.raises(ValueError, match="DT must be > 0"):
        read_at2(_write_at2(tmp_path / "d.AT2", values, "NPTS=   13, DT=   0.0 SEC"))


def test_plain_file_with_dt(tmp_path):
    p = tmp_path / "acc.txt"
    p.write_text("# g\n0.0\n0.1\n-0.2\n0.05\n0.0\n")
    m = read_plain(p, 0.005)
    assert m.acceleration_g.tolist() == [0.0, 0.1, -0.2, 0.05, 0.0] and m.dt_s == 0.005
    with pytest.raises(ValueError, match="dt_s"):
        read_plain(p, 0.0)


def test_kanai_tajimi_is_seeded_scaled_and_shaped():
    a = kanai_tajimi(seed=3, pga_g=0.25)
    b = kanai_tajimi(seed=3, pga_g=0.25)
    c = kanai_tajimi(seed=4, pga_g=0.25)
    assert np.array_equal(a.acceleration_g, b.acceleration_g)
    assert not np.array_equal(a.acceleration_g, c.acceleration_g)
    assert a.pga_g == pytest.approx(0.25)
    # the envelope: quiet at the start, strong in the middle, decaying at the end
    x = np.abs(a.acceleration_g)
    n = x.size
    assert x[: n // 40].max() < 0.2 * x[n // 5: n // 2].max()
    assert x[-n // 20:].max() < 0.3 * x[n // 5: n // 2].max()
    # the spectrum peaks near the soil frequency omega_g = 5 pi rad/s (2.5 Hz), not at 0
    f = np.fft.rfftfreq(n, a.dt_s)
    spectra = [np.abs(np.fft.rfft(kanai_tajimi(seed=s).acceleration_g)) ** 2 for s in range(20)]
    mean = np.mean(spectra, axis=0)
    band = [mean[(f >= lo) & (f < lo + 0.5)].mean() for lo in np.arange(0.0, 10.0, 0.5)]
    assert 1.0 <= 0.5 * int(np.argmax(band)) < 4.0          # the peak band is near 2.5 Hz
    assert mean[(f > 0) & (f < 0.1)].mean() < 0.02 * max(band)  # Clough–Penzien removes the lowest


def test_ground_motion_validation():
    with pytest.raises(ValueError, match="acceleration_g"):
        GroundMotion([0.0, np.nan, 0.1, 0.2], 0.01)
    with pytest.raises(ValueError, match="dt_s"):
        GroundMotion([0.0, 0.1, 0.1, 0.2], -1)
    with pytest.raises(ValueError, match="strong_end_s"):
        kanai_tajimi(build_up_s=5.0, strong_end_s=4.0)
    with pytest.raises(ValueError, match="at most 10 000 000"):
        kanai_tajimi(duration_s=1e6, dt_s=1e-3)
    with pytest.raises(ValueError, match="factor"):
        el_centro_1940().scaled(0.0)


def test_complex_samples_are_a_type_error_not_a_silent_real_part():
    """Complex arrays lost their imaginary part silently (GroundMotion, response_spectrum)."""
    from shaketable_lab.earthquakes import GroundMotion, response_spectrum

    a = np.sin(np.linspace(0.0, 20.0, 200)) * (1 + 0.5j)
    with pytest.raises(TypeError, match="acceleration_g must be an array of real numbers"):
        GroundMotion(a, 0.01)
    with pytest.raises(TypeError, match="acceleration must be an array of real numbers"):
        response_spectrum(a, 0.01, [0.5, 1.0])
    with pytest.raises(TypeError, match="periods_s must be an array of real numbers"):
        response_spectrum(a.real, 0.01, [0.5 + 1j])


def test_a_record_file_is_sized_against_the_memory_budget_before_it_is_read(tmp_path, monkeypatch):
    """A 2 GiB .AT2 peaked at 4.2 GB whatever the budget; its size is checked before reading."""
    path = tmp_path / "huge.AT2"
    with open(path, "wb") as fh:
        fh.truncate(2 * 2**30)  # a hole: no disk used
    monkeypatch.setenv("SHAKETABLE_LAB_MAX_MEMORY", "100M")
    with pytest.raises(ValueError, match=r"huge.AT2 \(2 GiB of text\) would need about"):
        read_at2(path)


def test_synthetic_motion_messages_name_the_parameter():
    from shaketable_lab.earthquakes.ground_motion import kanai_tajimi
    from shaketable_lab.earthquakes.response_spectra import response_spectrum

    with pytest.raises(ValueError, match=r"^dt_s must be > 0, got -0\.01$"):
        kanai_tajimi(dt_s=-0.01)
    with pytest.raises(ValueError, match="^dt_s must be given for an array of samples"):
        response_spectrum(np.zeros(10), None, [0.5])


def test_kanai_tajimi_default_seed_is_seed_0():
    """The same motion every run unless a seed is given (the chapter's numbers rest on it)."""
    from shaketable_lab.earthquakes.ground_motion import kanai_tajimi

    np.testing.assert_array_equal(kanai_tajimi().acceleration_g, kanai_tajimi(seed=0).acceleration_g)
    assert not np.array_equal(kanai_tajimi(seed=1).acceleration_g, kanai_tajimi(seed=0).acceleration_g)
