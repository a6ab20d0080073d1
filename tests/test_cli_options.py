"""Every model and analysis option of the command line changes the result, as the library says.

Each test runs the command in-process, reads its JSON, and checks two things against an
independent route: the number equals the library's for the documented meaning of the option
(so an option that is ignored or wired to the wrong parameter fails), and it moves in the
direction the physics gives (so a test cannot pass because both routes share a mistake in the
option's default).
"""

from __future__ import annotations

import io
import json
import math

import numpy as np
import pytest

from shaketable_lab import LuGre, Stribeck, Viscous, simulate
from shaketable_lab.cli import main
from shaketable_lab.measurements import analyze_measurement, read_measurement
from shaketable_lab.model.control_design import design_pd
from shaketable_lab.model.plant import PlantParameters

SHORT = ["--periods", "3"]


def run_json(*argv) -> dict:
    out, err = io.StringIO(), io.StringIO()
    code = main([*argv, "--json"], out=out, err=err)
    assert code == 0, err.getvalue()
    return json.loads(out.getvalue())


def rms(**kw) -> float:
    return simulate(periods=3, **kw).metrics().rms_error_m


def test_friction_model_viscous_and_viscous_coefficient():
    base = run_json("simulate", *SHORT)["rms_error"]
    got = run_json("simulate", *SHORT, "--friction-model", "viscous", "--viscous", "5")["rms_error"]
    assert got == pytest.approx(rms(friction=Viscous(2.0, 5.0)), rel=1e-12)
    assert got > 1.2 * base  # the drag b·v adds to the error (measured: ×1.3)


def test_viscous_coefficient_scales_the_drag():
    low = run_json("simulate", *SHORT, "--friction-model", "viscous", "--viscous", "2")["rms_error"]
    high = run_json("simulate", *SHORT, "--friction-model", "viscous", "--viscous", "20")["rms_error"]
    assert high > low
    assert high == pytest.approx(rms(friction=Viscous(2.0, 20.0)), rel=1e-12)


def test_static_level_and_stribeck_velocity():
    coulomb = run_json("simulate", *SHORT)["rms_error"]
    got = run_json("simulate", *SHORT, "--friction-model", "stribeck", "--static", "4",
                   "--stribeck-velocity", "0.002")["rms_error"]  # not the default 1.5·F_c = 3 A
    assert got == pytest.approx(rms(friction=Stribeck(2.0, 4.0, 0.002)), rel=1e-12)
    assert got > coulomb  # a breakaway level above F_c holds the stage longer at reversals
    wider = run_json("simulate", *SHORT, "--friction-model", "stribeck", "--static", "4",
                     "--stribeck-velocity", "0.02")["rms_error"]
    assert wider == pytest.approx(rms(friction=Stribeck(2.0, 4.0, 0.02)), rel=1e-12)
    assert wider > got  # the extra friction persists to higher speeds


def test_stribeck_defaults_are_the_documented_ones():
    got = run_json("simulate", *SHORT, "--friction-model", "stribeck")["rms_error"]
    assert got == pytest.approx(rms(friction=Stribeck(2.0, 3.0, 5e-3)), rel=1e-12)


def test_friction_model_lugre():
    got = run_json("simulate", *SHORT, "--friction-model", "lugre", "--sigma0", "1e5")
    assert got["rms_error"] == pytest.approx(
        rms(friction=LuGre(2.0, None, 1e-3, 1e5, 300.0, 0.5)), rel=1e-9)
    assert got["friction"].startswith("LuGre(")


def test_acceleration_feedforward_cancels_the_inertia():
    plain = run_json("simulate", *SHORT, "--friction", "0")["rms_error"]
    got = run_json("simulate", *SHORT, "--friction", "0", "--acceleration-ff")["rms_error"]
    assert got == pytest.approx(rms(friction=Viscous(0.0, 0.0), acceleration_ff=True), rel=1e-9)
    assert got < 0.05 * plain  # on the linear plant only the sampling lag remains


def test_derivative_cutoff():
    none = run_json("simulate", *SHORT)["rms_error"]
    got = run_json("simulate", *SHORT, "--derivative-cutoff", "50")["rms_error"]
    assert got == pytest.approx(rms(derivative_cutoff_hz=50.0), rel=1e-12)
    assert got != pytest.approx(none, rel=1e-3)


def test_lead_screw_2pi_uses_the_physical_force_constant():
    paper = run_json("simulate", *SHORT)
    got = run_json("simulate", *SHORT, "--lead-screw-2pi")
    physical = PlantParameters(lead_screw_2pi=True)
    assert got["K_f"] == pytest.approx(physical.K_f, rel=1e-12)
    assert got["K_f"] == pytest.approx(paper["K_f"] / (2 * math.pi), rel=1e-12)
    gains = design_pd(plant=physical)
    assert got["K_P"] == pytest.approx(gains.K_P, rel=1e-12)
    assert got["rms_error"] == pytest.approx(rms(plant=physical), rel=1e-12)
    # the same 2 A of friction is 2π times stronger against a 2π-times lighter plant
    assert got["rms_error"] > 2 * paper["rms_error"]


def test_skip_periods_drops_the_transient(tmp_path):
    path = tmp_path / "run.csv"
    assert main(["simulate", "--periods", "5", "--csv", str(path)], out=io.StringIO(),
                err=io.StringIO()) == 0
    m = read_measurement(path)
    for skip in (0, 1, 2):
        got = run_json("analyze", str(path), "--f0", "1", "--skip-periods", str(skip))
        api = analyze_measurement(m, f0_hz=1.0, skip_periods=skip)
        assert got["periods"] == 5 - skip
        assert got["cost"] == pytest.approx(api.cost, rel=1e-12)
    with_transient = run_json("analyze", str(path), "--f0", "1", "--skip-periods", "0")
    steady = run_json("analyze", str(path), "--f0", "1", "--skip-periods", "1")
    assert with_transient["cost"] != pytest.approx(steady["cost"], rel=1e-3)


@pytest.mark.parametrize("method", ["paper", "sum", "distortion"])
def test_analyze_method_is_the_library_cost(tmp_path, method):
    path = tmp_path / "run.csv"
    assert main(["simulate", "--periods", "4", "--noise", "1e-5", "--csv", str(path)],
                out=io.StringIO(), err=io.StringIO()) == 0
    got = run_json("analyze", str(path), "--f0", "1", "--method", method)
    api = analyze_measurement(read_measurement(path), f0_hz=1.0, method=method)
    assert got["method"] == method
    assert got["cost"] == pytest.approx(api.cost, rel=1e-12)


def test_methods_give_different_costs(tmp_path):
    path = tmp_path / "run.csv"
    assert main(["simulate", "--periods", "4", "--csv", str(path)], out=io.StringIO(),
                err=io.StringIO()) == 0
    costs = {m: run_json("analyze", str(path), "--f0", "1", "--method", m)["cost"]
             for m in ("paper", "distortion")}
    assert costs["paper"] != pytest.approx(costs["distortion"], rel=1e-2)


def test_tune_method_reaches_the_library():
    from shaketable_lab.tuning import tune_feedforward

    got = run_json("tune", "--periods", "3", "--method", "distortion", "--ff-max", "6")
    api = tune_feedforward(method="distortion", ff_max=6.0, periods=3)
    assert got["method"] == "distortion"
    assert got["ff_opt"] == pytest.approx(api.ff_opt, abs=1e-12)
    np.testing.assert_allclose(got["cost"], api.cost, rtol=1e-12)


def test_one_period_is_reported_as_one_period():
    out, err = io.StringIO(), io.StringIO()
    assert main(["simulate", "--periods", "1"], out=out, err=err) == 0
    text = out.getvalue()
    assert "period 1" in text and "2…1" not in text and "2...1" not in text
