"""What the commands print, exactly: JSON keys and values, text lines, options, messages.

The other command-line tests check that a key exists or that a word appears in the output.
These check the whole promise, in-process so that mutation testing sees them:

* the exact key set of a JSON object, and its values recomputed here from the same inputs
  (the RMS of r − y from the CSV ``experiment`` wrote, the errors of ``replay`` from its CSV,
  the cost of a record whose harmonics are known by construction);
* each human-readable line compared whole, rebuilt from the JSON of the same run;
* that an option reaches the computation (run with two values, the result moves as it must);
* the one-line message for a bad option value, word for word.

The records are small and exact: a cosine sampled 6 times per period has no second harmonic at
all (amplitude exactly 0), and adding ``c·cos(2ωt)`` gives a second harmonic of exactly ``c``.
"""

import io
import json

import numpy as np
import pytest

from shaketable_lab.cli import main
from shaketable_lab.cli.output import real_table_lines

G = 9.80665  # m/s² per g

# one period of 2·cos(2π k/6): exact in binary, and its DFT has no second harmonic
COSINE_6 = np.array([2.0, 1.0, -1.0, -2.0, -1.0, 1.0])
# one period of cos(2·2π k/6): the second harmonic, amplitude 1
SECOND_6 = np.array([1.0, -0.5, -0.5, 1.0, -0.5, -0.5])
PERIODS = 6  # periods in each record (the first is skipped by default)


def run(*argv):
    """Run the command line in-process: (status, standard output, standard error)."""
    out, err = io.StringIO(), io.StringIO()
    status = main(list(argv), out=out, err=err)
    return status, out.getvalue(), err.getvalue()


@pytest.fixture
def here(tmp_path, monkeypatch):
    """Run in an empty temporary folder (the commands write relative paths)."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def write_record(path, y_period):
    """A record t,r,y at fs = 6 Hz, f0 = 1 Hz: r the cosine, y one period repeated."""
    t = np.arange(6 * PERIODS) / 6.0
    r, y = np.tile(COSINE_6, PERIODS), np.tile(y_period, PERIODS)
    path.write_text("t,r,y\n" + "".join(f"{a!r},{b!r},{c!r}\n"
                                        for a, b, c in zip(t.tolist(), r.tolist(), y.tolist())))
    return path


def refused(*argv):
    """The one error line of a refused command (status 2, nothing on standard output)."""
    status, out, err = run(*argv)
    assert (status, out) == (2, ""), err
    return err


# --- analyze ------------------------------------------------------------------------------------

def harmonic_line(row):
    """The table row ``analyze`` prints for one harmonic, from its JSON row."""
    snr = "inf" if row["snr"] is None else f"{row['snr']:.4g}"
    dbc = "—" if row["dbc"] is None else f"{row['dbc']:.1f}"
    return (f"{row['k']:>3} {row['amplitude']:>12.5g} {row['phase_deg']:>9.2f} {dbc:>8} "
            f"{row['H_magnitude']:>12.5g} {row['H_phase_deg']:>9.2f} {snr:>11}  "
            f"{'yes' if row['significant'] else 'no'}")


def dc_line(d, removed):
    return (f"DC {d['dc']:.5g}, noise floor {d['noise_floor']:.3g} (output units); "
            f"input DC {d['input_dc']:.4g}, drift {d['drift_m_s']:.3g} m/s"
            + (" (removed)" if removed else ""))


def test_analyze_a_pure_cosine_prints_a_dash_for_an_absent_harmonic_and_no_cost(here):
    write_record(here / "pure.csv", COSINE_6)
    argv = ("analyze", "pure.csv", "--f0", "1", "--harmonics", "2")
    status, out, err = run(*argv, "--json")
    assert status == 0, err
    d = json.loads(out)
    second = d["harmonics"][1]
    # no second harmonic in the record: amplitude 0, so no dB relative to the fundamental
    assert (second["k"], second["amplitude"], second["dbc"]) == (2, 0.0, None)
    assert d["cost"] == 0.0 and d["harmonics_in_cost"] == [] and d["detrended"] is False
    status, out, err = run(*argv)
    assert status == 0 and err == ""
    lines = out.splitlines()
    assert harmonic_line(second) in lines
    assert harmonic_line(second).split()[3] == "—"
    assert dc_line(d, removed=False) in lines  # no "(removed)" without --detrend
    assert lines[-1] == "cost J (Eq. 7) = 0 over 0 harmonics (k = none)"


def test_analyze_detrend_says_removed_and_the_cost_names_its_harmonic(here):
    write_record(here / "h2.csv", COSINE_6 + 0.5 * SECOND_6)
    argv = ("analyze", "h2.csv", "--f0", "1", "--harmonics", "2", "--detrend", "linear")
    d = json.loads(run(*argv, "--json")[1])
    # Eq. 7 with one significant harmonic: |Y_2| / |Y_1| = 0.5 / 2
    assert d["cost"] == pytest.approx(0.25, rel=1e-12) and d["harmonics_in_cost"] == [2]
    assert d["detrended"] is True
    status, out, err = run(*argv)
    assert status == 0, err
    lines = out.splitlines()
    assert dc_line(d, removed=True) in lines
    assert lines[-1] == f"cost J (Eq. 7) = {d['cost']:.6g} over 1 harmonics (k = 2)"
    row = d["harmonics"][1]
    assert harmonic_line(row) in lines and row["dbc"] == pytest.approx(20 * np.log10(0.25))


# --- sweep --------------------------------------------------------------------------------------

def test_sweep_prints_the_zero_cost_band_from_its_json(here):
    # FF 1, 2, 3: pure cosines (J = 0); FF 0 and 4: a second harmonic (J > 0)
    seconds = {0: 0.5, 1: 0.0, 2: 0.0, 3: 0.0, 4: 0.25}
    files = [write_record(here / f"run_ff_{ff}.csv", COSINE_6 + c * SECOND_6).name
             for ff, c in seconds.items()]
    argv = ("sweep", "--f0", "1", "--harmonics", "2", "--ff-from-name", "run_ff_{ff}.csv", *files)
    status, out, err = run(*argv, "--json")
    assert status == 0, err
    d = json.loads(out)
    assert [r["cost"] for r in d["runs"]] == pytest.approx([0.25, 0, 0, 0, 0.125], abs=1e-12)
    assert d["band"] == [1.0, 3.0] and d["ff_opt"] == 2.0
    status, out, err = run(*argv)
    assert status == 0, err
    lines = out.splitlines()
    assert lines[-3] == f"FF* = {d['ff_opt']:.6g} A (bracket {d['bracket'][0]:.6g} … " \
                        f"{d['bracket'][1]:.6g} A)"
    assert lines[-2] == f"zero-cost band: [{d['band'][0]:.6g}, {d['band'][1]:.6g}] A"
    assert lines[-2] == "zero-cost band: [1, 3] A"


def test_sweep_refuses_files_given_with_a_manifest(here):
    (here / "m.csv").write_text("file,ff\na.csv,1\n")
    err = refused("sweep", "--f0", "1", "--manifest", "m.csv", "a.csv")
    assert err == ("shaketable-lab: error: give the files either on the command line "
                   "(--ff-from-name) or in --manifest, not both\n")


# --- the CSV destination ------------------------------------------------------------------------

@pytest.mark.parametrize("argv", [["simulate"], ["experiment", "--mystery", "1"],
                                  ["replay", "--record", "elcentro"]])
def test_csv_to_standard_output_and_json_together_refused(argv, here):
    err = refused(*argv, "--csv", "-", "--json")
    assert err == ("shaketable-lab: error: --csv - and --json both write to standard output; "
                   "give --csv a file name, or leave one out\n")


# --- simulate: the real-table lines -------------------------------------------------------------

def test_simulate_stii_lines_name_its_limits_and_the_clipped_share(here):
    argv = ("simulate", "--table", "stii", "--amplitude", "0.05", "--periods", "2", "--fs", "1000")
    d = json.loads(run(*argv, "--json")[1])
    lim = d["limits"]
    assert lim["velocity_m_s"] is None  # this table states no velocity limit
    status, out, err = run(*argv)
    assert status == 0, err
    lines = out.splitlines()
    assert lines[4] == (f"table stii: reference checked against stroke ±{lim['stroke_m']:g} m, "
                        f"acceleration ≤ {lim['acceleration_m_s2']:.4g} m/s²")
    assert lines[4] == "table stii: reference checked against stroke ±0.0762 m, acceleration ≤ 24.52 m/s²"
    frac = d["current_clipped_fraction"]
    assert frac > 0
    assert lines[-1] == f"current limit ±15 A reached: clipped in {100 * frac:.3g} % of the samples"


def test_simulate_current_limit_not_reached_line(here):
    argv = ("simulate", "--current-limit", "100", "--periods", "2", "--fs", "1000")
    assert json.loads(run(*argv, "--json")[1])["current_clipped_fraction"] == 0.0
    status, out, err = run(*argv)
    assert status == 0, err
    assert out.splitlines()[-1] == "current limit ±100 A not reached"


def test_real_table_lines_list_a_velocity_limit():
    # no shipped table states a velocity limit; a table that does has it listed between the two
    summary = {"table": "demo", "limits": {"stroke_m": 0.1, "velocity_m_s": 0.5,
                                           "acceleration_m_s2": 9.80665, "current_a": None}}
    assert real_table_lines(summary) == [
        "table demo: reference checked against stroke ±0.1 m, velocity ≤ 0.5 m/s, "
        "acceleration ≤ 9.807 m/s²"]
    assert real_table_lines({"limits": {"velocity_m_s": 0.25}}) == [
        "reference checked against velocity ≤ 0.25 m/s"]


# --- experiment ---------------------------------------------------------------------------------

def test_experiment_json_and_text_recomputed_from_its_csv(here):
    from shaketable_lab.measurements import read_measurement

    argv = ("experiment", "--mystery", "5", "--ff", "1.5", "--f0", "2", "--amplitude", "0.03",
            "--periods", "2", "--repeat", "1", "--csv", "m.csv")
    status, out, err = run(*argv, "--json")
    assert status == 0, err
    d = json.loads(out)
    rec = read_measurement(here / "m.csv").record
    r, y, i = rec.column("r"), rec.column("y"), rec.column("i")
    assert set(d) == {"mystery", "ff_gain", "f0_hz", "amplitude_m", "periods", "repeat", "fs_hz",
                      "n_samples", "columns", "rms_measured_error_m", "peak_current_a", "csv"}
    assert (d["mystery"], d["ff_gain"], d["f0_hz"], d["amplitude_m"], d["periods"], d["repeat"],
            d["csv"]) == (5, 1.5, 2.0, 0.03, 2, 1, "m.csv")
    assert d["columns"] == ["t", "r", "y", "i"]
    assert d["n_samples"] == r.size == 2 * 10_000 // 2  # two periods of 0.5 s at 10 kHz
    assert d["rms_measured_error_m"] == pytest.approx(float(np.sqrt(np.mean((r - y) ** 2))),
                                                      rel=1e-9)
    assert d["rms_measured_error_m"] > 0
    assert d["peak_current_a"] == pytest.approx(float(np.max(np.abs(i))), rel=1e-9)
    status, out, err = run(*argv)
    assert status == 0, err
    assert out.splitlines() == [
        f"mystery table 5: FF = 1.5 A, 0.03 m at 2 Hz, 2 periods (repeat 1): 10000 samples at "
        f"{d['fs_hz']:.6g} Hz, columns t,r,y,i",
        f"measured error r − y: RMS {d['rms_measured_error_m']:.4g} m; "
        f"peak current {d['peak_current_a']:.4g} A",
        "wrote m.csv"]


def test_experiment_f0_whose_period_boundaries_slip_over_the_periods_refused(here):
    # fs/f0 = 10000.005: within 0.01 sample of whole over one period, not over three
    assert run("experiment", "--mystery", "1", "--f0", "0.9999995", "--periods", "1",
               "--json")[0] == 0
    err = refused("experiment", "--mystery", "1", "--f0", "0.9999995", "--periods", "3")
    assert err == ("shaketable-lab: error: --f0 must divide the mystery table's sample rate "
                   "10000 Hz into a whole number of samples per period, at least 3 (e.g. 1, 2.5 "
                   "or 10 Hz), got 0.9999995 Hz\n")


# --- replay -------------------------------------------------------------------------------------

REPLAY_KEYS = {"record", "scale", "time_scale", "highpass_hz", "pad_s", "fs_hz", "duration_s",
               "peak_displacement_m", "peak_velocity_m_s", "peak_acceleration_g", "target_pga_g",
               "rms_error_m", "peak_error_m", "rms_acceleration_error_g", "peak_current_a",
               "peak_position_m", "current_clipped_fraction", "controller", "ilc_rms_error_m",
               "spectrum", "csv"}
ELCENTRO = ("replay", "--record", "elcentro", "--fs", "1000", "--fit-stroke")


def replay_lines(d, command, damping="0.05"):
    """The text lines ``replay`` prints, from its JSON and the command's own acceleration peak."""
    sp = d["spectrum"]
    lines = [f"{d['record']}: scale {d['scale']:.4g}, time scale {d['time_scale']:g}; "
             f"command peaks {d['peak_displacement_m']:.4g} m, {d['peak_velocity_m_s']:.4g} m/s, "
             f"{command.peak_acceleration_g:.4g} g",
             f"{d['controller']}: displacement error RMS {d['rms_error_m']:.4g} m, peak "
             f"{d['peak_error_m']:.4g} m; acceleration error RMS "
             f"{d['rms_acceleration_error_g']:.4g} g",
             f"achieved/target PSA (ζ = {damping}) over 0.1–2 s: {sp['ratio_min']:.4g} … "
             f"{sp['ratio_max']:.4g}",
             f"stage peak {1e3 * d['peak_position_m']:.4g} mm (stroke ±76.2 mm), current peak "
             f"{d['peak_current_a']:.4g} A"]
    if d["ilc_rms_error_m"]:
        lines.append("ILC RMS error per run (m): "
                     + ", ".join(f"{v:.3g}" for v in d["ilc_rms_error_m"]))
    return lines


def elcentro_command():
    from shaketable_lab.earthquakes import table_command
    from shaketable_lab.earthquakes.ground_motion import el_centro_1940

    return table_command(el_centro_1940(), fs_hz=1000.0, fit_stroke=True)


def test_replay_json_keys_and_errors_from_its_csv(here):
    from shaketable_lab.measurements import read_measurement

    status, out, err = run(*ELCENTRO, "--csv", "r.csv", "--json")
    assert status == 0, err
    d = json.loads(out)
    assert set(d) == REPLAY_KEYS
    assert (d["record"], d["csv"], d["controller"], d["ilc_rms_error_m"]) == \
        ("El Centro 1940 NS", "r.csv", "PD", [])
    assert set(d["spectrum"]) == {"periods_s", "damping", "target_psa_g", "achieved_psa_g",
                                  "ratio_min", "ratio_max"}
    rec = read_measurement(here / "r.csv").record
    e = rec.column("command") - rec.column("x")
    assert d["rms_error_m"] == pytest.approx(float(np.sqrt(np.mean(e ** 2))), rel=1e-9)
    assert d["peak_error_m"] == pytest.approx(float(np.max(np.abs(e))), rel=1e-9)
    assert d["peak_current_a"] == pytest.approx(float(np.max(np.abs(rec.column("i")))), rel=1e-9)
    assert d["peak_position_m"] == pytest.approx(float(np.max(np.abs(rec.column("x")))), rel=1e-9)
    assert d["current_clipped_fraction"] == 0.0  # no current limit given
    assert json.loads(run(*ELCENTRO, "--json")[1])["csv"] is None


def test_replay_text_lines_with_ilc(here):
    argv = (*ELCENTRO, "--ilc-iterations", "1", "--csv", "r.csv")
    d = json.loads(run(*argv, "--json")[1])
    assert len(d["ilc_rms_error_m"]) == 2
    status, out, err = run(*argv)
    assert status == 0 and err == ""
    assert out.splitlines() == replay_lines(d, elcentro_command()) + ["wrote r.csv"]


def test_replay_csv_to_standard_output_moves_the_text_to_standard_error(here):
    d = json.loads(run(*ELCENTRO, "--json")[1])
    status, out, err = run(*ELCENTRO, "--csv", "-")
    assert status == 0
    assert out.splitlines()[0] == "t,command,drive,x,y,i,acceleration"
    assert "PSA" not in out
    assert err.splitlines() == replay_lines(d, elcentro_command())


def test_replay_damping_reaches_the_spectra(here):
    from shaketable_lab.earthquakes.ground_motion import el_centro_1940
    from shaketable_lab.earthquakes.response_spectra import response_spectrum

    low = json.loads(run(*ELCENTRO, "--damping", "0.02", "--json")[1])
    high = json.loads(run(*ELCENTRO, "--damping", "0.2", "--json")[1])
    assert (low["spectrum"]["damping"], high["spectrum"]["damping"]) == (0.02, 0.2)
    periods = np.array(high["spectrum"]["periods_s"])
    # the target spectrum is the record's own, times the scale, at the damping given
    motion = el_centro_1940()
    for d, zeta in ((low, 0.02), (high, 0.2)):
        ref = response_spectrum(motion.acceleration_g, motion.dt_s, periods, zeta).psa_g
        np.testing.assert_allclose(d["spectrum"]["target_psa_g"], d["scale"] * ref, rtol=1e-6)
    # more damping, a lower spectrum
    assert np.mean(np.array(high["spectrum"]["target_psa_g"])
                   / np.array(low["spectrum"]["target_psa_g"])) < 0.8
    status, out, err = run(*ELCENTRO, "--damping", "0.2")
    assert status == 0, err
    assert out.splitlines() == replay_lines(high, elcentro_command(), damping="0.2")


def test_replay_plain_record_uses_dt(here):
    values = [0.0, 0.05, -0.08, 0.12, -0.1, 0.06, -0.03, 0.01] * 50 + [0.0]  # 401 samples, g
    (here / "plain.txt").write_text("\n".join(map(str, values)) + "\n")
    for dt in (0.01, 0.02):
        status, out, err = run("replay", "--record", "plain.txt", "--dt", str(dt), "--fs",
                               "1000", "--fit-stroke", "--json")
        assert status == 0, err
        d = json.loads(out)
        assert d["record"] == "plain"
        # 400 steps of dt, with the rest padding at both ends
        assert d["duration_s"] == pytest.approx(400 * dt + 2 * d["pad_s"], abs=1e-9)
    assert refused("replay", "--record", "plain.txt", "--dt", "-1") == \
        "shaketable-lab: error: --dt must be > 0, got -1\n"
    assert refused("replay", "--record", "plain.txt") == (
        "shaketable-lab: error: --record plain.txt: give --dt for a plain file of accelerations "
        "(or use a PEER .AT2 file)\n")


@pytest.mark.parametrize("argv, message", [
    (["--synthetic", "kanai-tajimi", "--pga", "-1"], "--pga must be > 0, got -1"),
    (["--record", "elcentro", "--ilc-iterations", "-1"],
     "--ilc-iterations must be a whole number >= 0, got -1"),
])
def test_replay_bad_option_message(argv, message, here):
    assert refused("replay", *argv) == f"shaketable-lab: error: {message}\n"


def test_replay_synthetic_memory_estimate_is_16_arrays_at_100_hz(here, monkeypatch):
    monkeypatch.setenv("SHAKETABLE_LAB_MAX_MEMORY", "100000")
    # 8 bytes × 16 arrays × 10 s × 100 samples/s = 128000 bytes = 125 KiB; budget 97.7 KiB
    assert refused("replay", "--synthetic", "kanai-tajimi", "--duration", "10") == (
        "shaketable-lab: error: a synthetic motion of --duration = 10 s would need about 125 KiB "
        "of memory, beyond the budget of 97.7 KiB (SHAKETABLE_LAB_MAX_MEMORY)\n")


def test_replay_stroke_keeps_the_tables_current_limit(here):
    # with F_c = 4 A the current K_f·|a| + F_s reaches 15 A before |a| reaches 2.5 g: played
    # 4× faster, the fit is set by the current, whatever the stroke
    argv = ("replay", "--record", "elcentro", "--fs", "1000", "--fit-stroke", "--time-scale",
            "0.25", "--friction", "4", "--json")
    table = json.loads(run(*argv, "--table", "stii")[1])
    with_stroke = json.loads(run(*argv, "--table", "stii", "--stroke", "0.07")[1])
    no_current = json.loads(run(*argv, "--stroke", "0.07")[1])  # the ideal table: stroke only
    assert with_stroke["scale"] == pytest.approx(table["scale"], rel=1e-12)
    assert with_stroke["scale"] < 0.99 * no_current["scale"]  # 2.6 % lower: the current binds
    assert no_current["peak_displacement_m"] == pytest.approx(0.9 * 0.07, rel=1e-9)
    assert with_stroke["peak_displacement_m"] < 0.9 * 0.07
