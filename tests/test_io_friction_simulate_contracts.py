"""Contracts of ``io``, ``friction`` and ``simulate`` that the other tests leave open.

* :func:`shaketable_lab.io.check_input_file` — what a path should be is "a file" unless told.
* :func:`shaketable_lab.io.describe_path` — the exact words for a link to nothing and for a
  socket.
* :func:`shaketable_lab.io.check_output_path` — the type named in its type error, the message
  for a name longer than the file system allows, and its write probe being a hidden
  ``.tmp-*.probe`` file beside the target.
* :func:`shaketable_lab.io.write_record` — for root, an existing file's owner *and* group kept
  (a root-owned file of group 1 included); without ``/proc/self/status`` (not Linux) the umask
  is read by setting and restoring it: a new file still gets ``0666`` less the umask, and the
  umask is left as it was.
* :func:`shaketable_lab.io.read_record` — the exact messages for a folder given as the CSV
  file ("is a folder, not a CSV file") and for a header naming a column twice or leaving one
  unnamed (the header quoted back as written, comma-separated).
* :class:`shaketable_lab.friction.Viscous` — its defaults, F_c = 2 A and b = 5 A·s/m; a negative
  or NaN ``static_a`` is refused under that name.
* :meth:`shaketable_lab.friction.LuGre.level` and :meth:`~shaketable_lab.friction.LuGre.dynamic_force`
  — computed in double precision whatever the input's float type: single-precision velocities
  give exactly the result of the same values in double precision.
* the run's checks (``simulate``): the type errors for ``plant``, ``gains`` and ``reference``
  and the ``ff_sign``, ``noise_m`` and ``amplitude_m`` messages, each naming its parameter; the work-budget
  refusal naming the row that needs the most sub-steps, and, for LuGre with 2σ1 = σ2, the
  bristle damping first; a run whose state overflowed (the kernel stubbed to return inf) is
  refused in one sentence; the messages for fs not a whole multiple of f0, a sampled reference
  too short for ``duration_s`` and a run under 2 samples; a ``duration_s`` shorter than one
  period of f0 is refused, one period exactly is accepted; an unstable delay's message gives
  the largest pole modulus *with* the derivative filter; the memory budget counts the four
  signals a single run keeps.
* :func:`shaketable_lab.simulation.tracking_metrics` — a non-positive amplitude is refused under
  the name ``amplitude_m``.
* :func:`shaketable_lab.simulation.simulate` — the default ``stribeck_substeps`` is 20 (bit for
  bit), and an ``ff_gain`` over the model's current range is refused with unit and reason.
* :func:`shaketable_lab.simulation.simulate_batch` — ``ff_gains``: a 0-d array is one gain, a 2-D
  one is refused, an array's bad element is reported as the Python value it holds (``bool
  True``, ``str '1.0'``), as for a list, a gain over the range is refused with unit and reason;
  a ``friction`` of the wrong type is named; and ``plant``, ``encoder_resolution_m``,
  ``limits`` and ``lugre_substeps`` reach the run (the batch row equals :func:`simulate`'s run
  with the same keyword, bit for bit, and differs from the run without it).
* :func:`shaketable_lab.model.sampled_loop.delayed_loop_poles` — the poles are those of the gains passed
  (with no delay, the poles of :func:`~shaketable_lab.model.sampled_loop.sampled_loop_poles`), and
  anything but a :class:`~shaketable_lab.model.control_design.PDGains` is refused.
"""

import builtins
import dataclasses
import os
import re
import socket
import stat

import numpy as np
import pytest
from fs_support import assert_one_hidden_probe_removed, umask, unlinks_seen

import shaketable_lab.io as sio
from shaketable_lab._validate import ParameterError, ParameterTypeError
from shaketable_lab.friction import LuGre, Stribeck, Viscous
from shaketable_lab.io import (check_input_file, check_output_path, describe_path, read_record,
                               write_record)
from shaketable_lab.model.control_design import PAPER_GAINS, design_pd
from shaketable_lab.model.plant import PAPER_PLANT
from shaketable_lab.model.sampled_loop import delayed_loop_poles, sampled_loop_poles
from shaketable_lab.model.tables import TableLimits
from shaketable_lab.simulation import MAX_CURRENT_A, simulate, simulate_batch, tracking_metrics

# ---------------------------------------------------------------------------------------------
# io.check_input_file


def test_check_input_file_default_kind_is_a_file(tmp_path):
    """Unless ``kind`` is given, a folder is "not a file"."""
    with pytest.raises(ValueError) as info:
        check_input_file(tmp_path)
    assert str(info.value) == f"{tmp_path}: is a folder, not a file"


# ---------------------------------------------------------------------------------------------
# io.describe_path


def test_describe_path_of_a_link_to_nothing(tmp_path):
    link = tmp_path / "dangling.csv"
    link.symlink_to(tmp_path / "missing.csv")
    assert describe_path(link) == "a symbolic link to a missing file"
    assert describe_path(tmp_path / "missing.csv") is None  # a path that does not exist


@pytest.mark.skipif(not hasattr(socket, "AF_UNIX"), reason="no Unix sockets here")
def test_describe_path_of_a_socket(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a short relative name: AF_UNIX paths are limited to ~100 bytes
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as sock:
        sock.bind("s.sock")
        assert describe_path("s.sock") == "a socket"
        assert describe_path(tmp_path / "s.sock") == "a socket"


# ---------------------------------------------------------------------------------------------
# io.check_output_path


@pytest.mark.parametrize("path, kind", [(3, "int"), (None, "NoneType"), (b"x.csv", "bytes")])
def test_check_output_path_type_error_names_the_type_given(path, kind):
    with pytest.raises(ParameterTypeError) as info:
        check_output_path(path, name="--csv")
    assert str(info.value) == f"--csv must be a file name (str or path), got {kind}"
    assert info.value.parameters == ("--csv",)


def test_check_output_path_too_long_a_name_is_measured(tmp_path):
    """A name past NAME_MAX: the message gives its length in bytes and the file system's limit."""
    name_max = os.pathconf(tmp_path, "PC_NAME_MAX")
    text = str(tmp_path / ("é" * name_max + ".csv"))  # 2 bytes per é
    with pytest.raises(ValueError) as info:
        check_output_path(text)
    size = 2 * name_max + 4
    assert str(info.value) == (f"{text[:60]}…: the file name is {size} bytes long; "
                               f"this file system allows {name_max}")


def test_check_output_path_probe_is_a_hidden_tmp_file(tmp_path):
    """The write probe (left behind only by a run killed mid-check) is a hidden ``.tmp-*.probe``."""
    with unlinks_seen() as seen:
        assert check_output_path(tmp_path / "run.csv") == tmp_path / "run.csv"
    assert_one_hidden_probe_removed(seen, tmp_path)


# ---------------------------------------------------------------------------------------------
# io.write_record: owner, group and mode


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0,
                    reason="only root can give a file to another owner")
@pytest.mark.parametrize("uid, gid", [(0, 1), (0, 5678), (1234, 0), (1234, 1)])
def test_root_keeps_the_owner_and_group_of_an_existing_file(tmp_path, uid, gid):
    """Replacing a file as root keeps its owner and group, whichever of them is not root's."""
    path = tmp_path / "theirs.csv"
    path.write_text("x\n")
    os.chown(path, uid, gid)
    path.chmod(0o640)
    write_record(path, {"t": np.arange(3.0)})
    st = os.stat(path)
    assert (st.st_uid, st.st_gid) == (uid, gid)
    assert stat.S_IMODE(st.st_mode) == 0o640


# ---------------------------------------------------------------------------------------------
# io.write_record without /proc


def _proc_umask():
    """The umask from /proc/self/status (None where there is none), read without setting it."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except OSError:
        pass
    return None


@pytest.mark.parametrize("mask, mode", [(0o027, 0o640), (0o077, 0o600)])
def test_write_record_without_proc_still_gives_0666_less_the_umask(tmp_path, monkeypatch,
                                                                   mask, mode):
    """/proc/self/status unreadable: the mode is still 0666 & ~umask, the umask kept."""
    def no_proc(file, *args, **kwargs):
        if os.fspath(file) == "/proc/self/status":
            raise FileNotFoundError(2, "No such file or directory", file)
        return builtins.open(file, *args, **kwargs)

    path = tmp_path / "new.csv"
    with umask(mask):
        monkeypatch.setattr(sio, "open", no_proc, raising=False)
        write_record(path, {"t": np.arange(3.0)})
        monkeypatch.undo()
        after = _proc_umask()
        if after is None:  # no /proc here either: read it the only other way
            after = os.umask(mask)
            os.umask(after)
    assert stat.S_IMODE(os.stat(path).st_mode) == mode
    assert after == mask


# ---------------------------------------------------------------------------------------------
# io.read_record


def test_read_record_of_a_folder_says_it_is_not_a_csv_file(tmp_path):
    """A folder is named as such, and what was expected is "a CSV file"."""
    folder = tmp_path / "run.csv"
    folder.mkdir()
    with pytest.raises(ValueError) as info:
        read_record(folder)
    assert str(info.value) == f"{folder}: is a folder, not a CSV file"


@pytest.mark.parametrize("header", ["t,x,x", "t,,x", "t,t"])
def test_read_record_header_naming_a_column_twice_is_quoted_back(tmp_path, header):
    """A repeated or empty column name: the message quotes the header, comma-separated."""
    path = tmp_path / "bad.csv"
    path.write_text(header + "\n" + "\n".join(",".join(["0"] * 3) for _ in range(4)) + "\n",
                    encoding="utf-8")
    with pytest.raises(ValueError) as info:
        read_record(path)
    assert str(info.value) == f"{path}: the header must name every column once, got {header}"


# ---------------------------------------------------------------------------------------------
# friction.Viscous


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
# friction.LuGre: double precision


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


# ---------------------------------------------------------------------------------------------
# simulate: argument checks and the work budget


@pytest.mark.parametrize("kwargs, error, message, name", [
    ({"plant": "x"}, ParameterTypeError, "plant must be a PlantParameters, got str", "plant"),
    ({"gains": "x"}, ParameterTypeError, "gains must be a PDGains (see design_pd), got str",
     "gains"),
    ({"reference": "x"}, ParameterTypeError,
     "reference must be a SineReference, a SampledReference or None, got str", "reference"),
    ({"ff_sign": "bad"}, ParameterError,
     "ff_sign must be one of 'reference', 'measured', got 'bad'", "ff_sign"),
    ({"noise_m": 2e3}, ParameterError, "noise_m must be at most 1000 m, got 2000 m", "noise_m"),
    ({"amplitude_m": 2e3}, ParameterError, "amplitude_m must be at most 1000 m, got 2000 m",
     "amplitude_m"),
])
def test_simulate_argument_errors_name_the_parameter(kwargs, error, message, name):
    with pytest.raises(error) as info:
        simulate(**SHORT, **kwargs)
    assert str(info.value) == message
    assert info.value.parameters[0] == name


def test_work_budget_names_the_row_with_the_most_substeps(monkeypatch):
    """Stribeck (20 sub-steps) then Coulomb (1): the Stribeck row is the one reported."""
    monkeypatch.setenv("SHAKETABLE_LAB_MAX_SUBSTEPS", "5000")
    with pytest.raises(ParameterError) as info:
        simulate_batch([0.0, 0.0], friction=[Stribeck(2.0, 3.0), Viscous()], **SHORT)
    assert str(info.value) == ("stribeck_substeps = 20 sub-steps per sample over 1000 samples × "
                               "2 row(s) would take about 2.1e+04 integrator sub-steps, beyond "
                               "the budget of 5e+03 (SHAKETABLE_LAB_MAX_SUBSTEPS)")
    assert info.value.parameters == ("stribeck_substeps",)


def test_work_budget_for_lugre_names_the_damping_first_on_a_tie(monkeypatch):
    """Damping-limited LuGre with 2σ1 = σ2 exactly: σ1 is named first, then σ2, then σ0."""
    monkeypatch.setenv("SHAKETABLE_LAB_MAX_SUBSTEPS", "5000")
    f = LuGre(bristle_stiffness_a_per_m=10.0, bristle_damping_a_s_per_m=300.0,
              viscous_a_s_per_m=600.0)
    with pytest.raises(ParameterError) as info:
        simulate(friction=f, **SHORT)
    assert info.value.parameters == ("bristle_damping_a_s_per_m", "viscous_a_s_per_m",
                                     "bristle_stiffness_a_per_m", "fs_hz")
    assert str(info.value).startswith("LuGre friction with bristle_damping_a_s_per_m = 300, "
                                      "viscous_a_s_per_m = 600 and bristle_stiffness_a_per_m = 10 "
                                      "needs 12 sub-steps per sample at fs_hz = 1000 Hz; ")


def test_duration_must_cover_one_period_of_f0():
    """Half a 0.5 Hz period is refused; one whole 2 Hz period (0.5 s) is a run of 500 samples."""
    with pytest.raises(ParameterError) as info:
        simulate(f0_hz=0.5, duration_s=1.0, fs_hz=1000.0)
    assert str(info.value) == "duration_s must cover at least one period (>= 2 s), got 1 s"
    assert info.value.parameters == ("duration_s",)
    assert simulate(f0_hz=2.0, duration_s=0.5, fs_hz=1000.0).t.size == 500


def test_run_length_messages():
    """fs not a whole multiple of f0, a sampled reference too short, a run under 2 samples."""
    from shaketable_lab.simulation.signals import SampledReference

    with pytest.raises(ParameterError) as info:
        simulate(f0_hz=1.0, fs_hz=1000.5, periods=1)
    assert info.value.parameters[0] == "fs_hz" and str(info.value).startswith("fs_hz ")
    ref = SampledReference(np.sin(np.linspace(0.0, 1.0, 100)), fs_hz=1000.0)
    with pytest.raises(ParameterError) as info:
        simulate(reference=ref, fs_hz=1000.0, duration_s=1.0)
    assert str(info.value) == "duration_s asks for 1000 samples but the reference has 100"
    with pytest.raises(ValueError) as info:
        simulate(reference=ref, fs_hz=1000.0, duration_s=0.001)
    assert str(info.value) == "the run must hold at least 2 samples, got 1"


def test_unstable_delay_message_uses_the_filtered_loop():
    from shaketable_lab.model.sampled_loop import largest_stable_delay

    largest = largest_stable_delay(PAPER_GAINS, 1000.0, 100.0)
    rho = float(np.max(np.abs(delayed_loop_poles(PAPER_GAINS, 1000.0, 100.0, largest + 1))))
    with pytest.raises(ParameterError) as info:
        simulate(fs_hz=1000.0, derivative_cutoff_hz=100.0, delay_samples=largest + 1, periods=1)
    assert f"unstable (largest pole modulus {rho:.6g}); " in str(info.value)


def test_memory_budget_counts_the_four_signals_simulate_keeps(monkeypatch):
    """1000 samples: 104 000 B with x, y, i and the friction force (96 000 B with three)."""
    from shaketable_lab.simulation import run_memory_bytes

    assert run_memory_bytes(1000, 1, 4) == 8 * 1000 * (9 + 4)
    monkeypatch.setenv("SHAKETABLE_LAB_MAX_MEMORY", "100000")
    with pytest.raises(ParameterError) as info:
        simulate(**SHORT)
    assert str(info.value) == ("a run of periods = 1 period(s) × fs_hz/f0_hz = 1000 samples per "
                               "period (1e+03 samples) would need about 102 KiB of memory, beyond "
                               "the budget of 97.7 KiB (SHAKETABLE_LAB_MAX_MEMORY)")


def test_a_run_whose_state_overflowed_is_refused(monkeypatch):
    """Non-finite output from the kernel: a ValueError saying so, not inf in the result."""
    import shaketable_lab.simulation._kernel as kernel

    def overflowed(r, *args, store, **kwargs):
        out = {name: np.full((1, r.size), np.inf) for name in store}
        out["clipped"] = np.zeros(1)
        return out

    monkeypatch.setattr(kernel, "run", overflowed)
    with pytest.raises(ValueError) as info:
        simulate(**SHORT)
    assert str(info.value) == ("the simulation left the range of float64 numbers (the state "
                               "overflowed): the loop's parameters are beyond what the model "
                               "can represent")


# ---------------------------------------------------------------------------------------------
# simulate.tracking_metrics


@pytest.mark.parametrize("amplitude, shown", [(0.0, "0"), (-1e-3, "-0.001")])
def test_tracking_metrics_amplitude_error_names_it(amplitude, shown):
    r = np.array([0.0, 1e-3, 0.0])
    with pytest.raises(ParameterError) as info:
        tracking_metrics(r, r, np.zeros(3), amplitude_m=amplitude)
    assert str(info.value) == f"amplitude_m must be > 0, got {shown}"
    assert info.value.parameters == ("amplitude_m",)


# ---------------------------------------------------------------------------------------------
# simulate.simulate

SHORT = {"periods": 1, "fs_hz": 1000.0}  # one 1 Hz period at 1 kHz: 1000 samples


def test_simulate_default_stribeck_substeps_is_20():
    """The default sub-step count of the Stribeck law is 20: same run, bit for bit."""
    friction = Stribeck(2.0, 3.0)
    default = simulate(friction=friction, **SHORT)
    assert default.x.tobytes() == simulate(friction=friction, stribeck_substeps=20, **SHORT).x.tobytes()
    assert default.x.tobytes() != simulate(friction=friction, stribeck_substeps=21, **SHORT).x.tobytes()


def test_simulate_ff_gain_over_the_current_range_is_refused_with_unit_and_reason():
    with pytest.raises(ParameterError) as info:
        simulate(ff_gain=2 * MAX_CURRENT_A, **SHORT)
    assert str(info.value) == (f"ff_gain must be at most {MAX_CURRENT_A:g} A (the model's current "
                               f"range), got {2 * MAX_CURRENT_A:.0f} A")


# ---------------------------------------------------------------------------------------------
# simulate.simulate_batch: ff_gains


def test_simulate_batch_takes_a_0d_array_as_one_gain():
    """``np.array(0.5)`` is the gain 0.5: one row, the run of ``ff_gains=0.5``."""
    batch = simulate_batch(np.array(0.5), periods=1, fs_hz=1000.0, store=("y",))
    assert batch.ff_gains.tolist() == [0.5]
    assert batch.y.tobytes() == simulate_batch(0.5, periods=1, fs_hz=1000.0, store=("y",)).y.tobytes()
    with pytest.raises(ParameterError) as info:
        simulate_batch(np.array(-1.0), periods=1, fs_hz=1000.0)
    assert str(info.value) == "ff_gains must be >= 0, got -1"


@pytest.mark.parametrize("ff_gains, message", [
    (np.array([True]), "ff_gains must be a real number, got bool True"),
    (np.array(["1.0"]), "ff_gains must be a real number, got str '1.0'"),
    (np.array([1 + 0j]), "ff_gains must be a real number, got complex complex"),
])
def test_simulate_batch_array_elements_are_reported_like_list_elements(ff_gains, message):
    """An array's bad element reads as the list's would (no ``numpy.bool``/``np.str_`` text)."""
    for given in (ff_gains, ff_gains.tolist()):
        with pytest.raises(ParameterTypeError) as info:
            simulate_batch(given, periods=1, fs_hz=1000.0)
        assert str(info.value) == message


def test_simulate_batch_refuses_a_2d_ff_gains_array():
    with pytest.raises(ParameterError) as info:
        simulate_batch(np.zeros((2, 2)), **SHORT)
    assert str(info.value) == "ff_gains must be 1-D, got shape (2, 2)"


def test_simulate_batch_ff_gain_over_the_current_range_is_refused_with_unit_and_reason():
    with pytest.raises(ParameterError) as info:
        simulate_batch([0.0, 2 * MAX_CURRENT_A], **SHORT)
    assert str(info.value) == (f"ff_gains must be at most {MAX_CURRENT_A:g} A (the model's "
                               f"current range), got {2 * MAX_CURRENT_A:.0f} A")


# ---------------------------------------------------------------------------------------------
# simulate.simulate_batch: the other keywords reach the run


def test_simulate_batch_friction_of_the_wrong_type_is_named():
    with pytest.raises(ParameterTypeError) as info:
        simulate_batch(friction="coulomb", **SHORT)
    assert str(info.value) == ("friction must be a Friction model, a list or tuple of them, or "
                               "None, got str")


def _same_run(batch_kwargs, store="x"):
    """The batch's only row and :func:`simulate`'s run with the same keywords."""
    batch = simulate_batch(0.0, store=(store,), **SHORT, **batch_kwargs)
    single = simulate(ff_gain=0.0, **SHORT, **batch_kwargs)
    return getattr(batch, store)[0], getattr(single, store), batch


def test_simulate_batch_uses_the_plant_given():
    heavy = dataclasses.replace(PAPER_PLANT, total_mass_kg=30.0)
    row, single, batch = _same_run({"plant": heavy})
    assert batch.settings.plant == heavy
    assert row.tobytes() == single.tobytes()
    assert row.tobytes() != simulate_batch(0.0, store=("x",), **SHORT).x[0].tobytes()


def test_simulate_batch_uses_the_encoder_resolution_given():
    """The measured position is quantised to the encoder's step (here 10 µm)."""
    row, single, batch = _same_run({"encoder_resolution_m": 1e-5}, store="y")
    assert batch.settings.encoder_resolution_m == 1e-5
    assert row.tobytes() == single.tobytes()
    np.testing.assert_allclose(row / 1e-5, np.round(row / 1e-5), rtol=0, atol=1e-6)


def test_simulate_batch_checks_the_limits_given():
    """A 0.1 m reference on a ±0.05 m stroke is refused, as by :func:`simulate`."""
    limits = TableLimits(stroke_m=0.05, name="a short table")
    message = "reference position peak 0.1 m exceeds the stroke ±0.05 m of a short table"
    with pytest.raises(ValueError, match="^" + re.escape(message) + "$"):
        simulate(limits=limits, **SHORT)
    with pytest.raises(ValueError, match="^" + re.escape(message) + "$"):
        simulate_batch(0.0, limits=limits, **SHORT)


def test_simulate_batch_uses_the_lugre_substeps_given():
    row, single, _ = _same_run({"friction": LuGre(), "lugre_substeps": 3})
    assert row.tobytes() == single.tobytes()
    automatic = simulate_batch(0.0, friction=LuGre(), store=("x",), **SHORT).x[0]
    assert row.tobytes() != automatic.tobytes()


# ---------------------------------------------------------------------------------------------
# simulate.delayed_loop_poles


def test_delayed_loop_poles_use_the_gains_passed():
    """No delay: the poles of ``sampled_loop_poles`` for those gains, not the paper's."""
    gains = design_pd(zeta=0.3, f_n_hz=40.0)
    poles = np.sort_complex(delayed_loop_poles(gains, fs_hz=2_000.0, delay_samples=0))
    expected = np.sort_complex(sampled_loop_poles(gains, fs_hz=2_000.0))
    np.testing.assert_allclose(poles, expected, rtol=0, atol=1e-12)
    paper = np.sort_complex(delayed_loop_poles(PAPER_GAINS, fs_hz=2_000.0, delay_samples=0))
    assert np.max(np.abs(poles - paper)) > 1e-3
    # and None means the paper's gains
    np.testing.assert_array_equal(delayed_loop_poles(None, fs_hz=2_000.0, delay_samples=3),
                                  delayed_loop_poles(PAPER_GAINS, fs_hz=2_000.0, delay_samples=3))


def test_delayed_loop_poles_refuse_other_gains_types():
    """A non-PDGains ``gains`` is a TypeError naming the type given."""
    with pytest.raises(TypeError) as info:
        delayed_loop_poles("paper")
    assert str(info.value) == "gains must be a PDGains (see design_pd), got str"
