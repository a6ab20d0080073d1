"""The command line: ``shaketable-lab simulate | analyze | sweep | tune | reproduce | replay | experiment``.

A thin face over the library: every number comes from the same calls the
book makes.  Bad input prints one line, ``shaketable-lab: error: …``, on
standard error and exits with status 2, and nothing is written.
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import os
import re
import signal
import sys
import threading
import time
import warnings
from pathlib import Path

__all__ = ["main", "build_parser"]

PROG = "shaketable-lab"


class UsageError(Exception):
    """A problem with the command line's input (exit status 2)."""


class _Interrupted(BaseException):
    """SIGTERM (or SIGHUP) arrived: unwind, removing any temporary file, and exit 128 + signal."""

    def __init__(self, signum):
        super().__init__(signum)
        self.signum = signum


# a number argparse must read as a value, not an option: -1, -1.5, -.5, -1e-5, -inf, -nan
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-(inf|infinity|nan)$",
                              re.IGNORECASE)
_STDOUT = [None]  # where --help and --version print (the out= of main)


class _HelpFormatter(argparse.HelpFormatter):
    """argparse's own ``%(default)s``, with a float default written short (2, 0.05, 200000)."""

    def _expand_help(self, action):
        if isinstance(action.default, float):
            action = copy.copy(action)
            action.default = format(action.default, "g")
        return super()._expand_help(action)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", _HelpFormatter)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message):  # one line, exit status 2
        raise UsageError(message)

    def _print_message(self, message, file=None):
        if message:
            (_STDOUT[0] or file or sys.stdout).write(message)


def _add_model_options(p, *, with_ff: bool, periodic: bool = True):
    from shaketable_lab.model.tables import TABLES

    g = p.add_argument_group("model")
    g.add_argument("--friction", type=float, default=2.0, metavar="FC",
                   help="Coulomb friction level F_c, A (default %(default)s)")
    g.add_argument("--friction-model", choices=("coulomb", "viscous", "stribeck", "lugre"),
                   default="coulomb", help="friction law (default %(default)s)")
    g.add_argument("--viscous", type=float, default=None, metavar="B",
                   help="viscous coefficient b (LuGre: sigma_2), A·s/m "
                        "(viscous/stribeck: default 0; lugre: default 0.5)")
    g.add_argument("--static", type=float, default=None, metavar="FS",
                   help="breakaway level F_s, A (stribeck, lugre; default 1.5·F_c)")
    g.add_argument("--stribeck-velocity", type=float, default=None, metavar="VS",
                   help="Stribeck velocity v_s, m/s (stribeck: default 0.005; lugre: 0.001)")
    g.add_argument("--sigma0", type=float, default=2e5, metavar="S0",
                   help="LuGre bristle stiffness sigma_0, A/m (default %(default)s)")
    g.add_argument("--sigma1", type=float, default=300.0, metavar="S1",
                   help="LuGre bristle damping sigma_1, A·s/m (default %(default)s)")
    if with_ff:
        g.add_argument("--ff", type=float, default=0.0, metavar="FF",
                       help="friction feedforward gain FF, A (default %(default)s)")
    if periodic:
        g.add_argument("--amplitude", type=float, default=0.1, metavar="A",
                       help="reference amplitude, m (default %(default)s)")
        g.add_argument("--f0", type=float, default=1.0, metavar="HZ",
                       help="reference frequency, Hz (default %(default)s)")
        g.add_argument("--periods", type=int, default=10, metavar="N",
                       help="periods to simulate (default %(default)s)")
    g.add_argument("--fs", type=float, default=10_000.0, metavar="HZ",
                   help="controller sample rate, Hz (default %(default)s)")
    g.add_argument("--noise", type=float, default=0.0, metavar="AMPLITUDE",
                   help="sensor noise amplitude a, m: uniform on (-a, a) (default %(default)s)")
    g.add_argument("--seed", type=int, default=0, metavar="S", help="noise seed (default %(default)s)")
    g.add_argument("--derivative-cutoff", type=float, default=None, metavar="HZ",
                   help="first-order derivative filter cutoff, Hz (default: no filter)")
    g.add_argument("--acceleration-ff", action="store_true",
                   help="add the reference-acceleration feedforward K_f·r''")
    from shaketable_lab.simulation import FF_SIGN_SOURCES

    g.add_argument("--ff-sign", choices=FF_SIGN_SOURCES, default="reference",
                   help="sign of the friction feedforward from the reference velocity (the paper) "
                        "or from the backward difference of the measured position")
    g.add_argument("--lead-screw-2pi", action="store_true",
                   help="use the physical K_f = M_t P_b / (2π K_t) instead of Eq. 10")
    t = p.add_argument_group("real table (default: the paper's ideal table)")
    t.add_argument("--table", choices=("ideal", *TABLES), default="ideal",
                   help="table preset: ideal (the paper's model) or stii (a Shake Table II-class "
                        "table: 8192-count encoder, 15 A amplifier, ±76.2 mm stroke, 2.5 g)")
    t.add_argument("--encoder-counts", type=int, default=None, metavar="N",
                   help="encoder counts per screw revolution: the controller sees the position "
                        "(plus any --noise, added first) rounded to P_b/N "
                        "(default: the table's, or none)")
    t.add_argument("--current-limit", type=float, default=None, metavar="A",
                   help="amplifier current limit, A: the current is clipped to ±A "
                        "(default: the table's, or none)")
    t.add_argument("--delay-samples", type=int, default=0, metavar="N",
                   help="computation delay: the current computed at sample k is applied "
                        "at k+N (default %(default)s)")


def _add_cost_option(p):
    from shaketable_lab.tuning import COST_LABELS, COST_METHODS

    p.add_argument("--method", choices=COST_METHODS, default=COST_METHODS[0],
                   help="cost: " + ", ".join(f"{m} ({COST_LABELS[m]})" for m in COST_METHODS)
                        + " (default %(default)s)")


def _add_measurement_options(p):
    """Reading, timing and analysis options shared by ``analyze`` and ``sweep``."""
    p.add_argument("--input", default="r", metavar="COL",
                   help="input column by name or position 1, 2, … without the time (default %(default)s)")
    p.add_argument("--output", default="y", metavar="COL",
                   help="output column by name or position (default %(default)s)")
    p.add_argument("--scale", type=float, default=1.0, metavar="FACTOR",
                   help="factor on the output column, e.g. 0.001 for mm; the same as "
                        "--output-scale (default %(default)s)")
    p.add_argument("--input-scale", type=float, default=None, metavar="FACTOR",
                   help="factor on the input column (default: from its unit in a units row or "
                        "its name, pos_mm or r [mm]; else 1)")
    p.add_argument("--output-scale", type=float, default=None, metavar="FACTOR",
                   help="factor on the output column (default: from its unit, as for the input)")
    p.add_argument("--harmonics", type=int, default=10, metavar="K", help="highest harmonic (default %(default)s)")
    p.add_argument("--eta", type=float, default=0.95, help="confidence level of Eq. 8 (default %(default)s)")
    p.add_argument("--skip-periods", type=int, default=1, metavar="N",
                   help="transient periods to drop (default %(default)s)")
    _add_cost_option(p)
    g = p.add_argument_group("reading a real export")
    g.add_argument("--time", default=None, metavar="COL",
                   help="time column (default: t, time, Time (s), time_s, … in any case)")
    g.add_argument("--time-unit", choices=("s", "ms", "us"), default=None,
                   help="unit of the time column (default: from its name or units row, else s)")
    g.add_argument("--fs", type=float, default=None, metavar="HZ",
                   help="sample rate, Hz, for a file without a time column")
    g.add_argument("--fill-gaps", choices=("interpolate",), default=None,
                   help="fill missing samples by linear interpolation (default: refuse gaps)")
    g.add_argument("--dedupe", action="store_true",
                   help="remove rows that repeat a time stamp (default: refuse them)")
    g.add_argument("--drop", action="append", default=[], metavar="COL",
                   help="ignore a column (a text status column, say); may be repeated")
    g.add_argument("--decimal", choices=(".", ","), default=None,
                   help="decimal mark of a text file (default: decided from its first rows)")
    g.add_argument("--thousands", choices=(".", ",", "none"), default=None,
                   help="digit-grouping mark of a text file, or none (default: decided from its "
                        "first rows; a file where both readings stay possible is refused)")
    g = p.add_argument_group("checks")
    g.add_argument("--detrend", choices=("none", "linear"), default="none",
                   help="remove a linear drift from the output before the analysis (default %(default)s)")
    g.add_argument("--current", default=None, metavar="COL",
                   help="current column, for the saturation check")
    g.add_argument("--current-limit", type=float, default=None, metavar="A",
                   help="amplifier limit, A (default: the largest |current| in the file)")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser (also used to document the options)."""
    parser = _Parser(prog=PROG, description="Feedforward friction compensation by HOSIDFs "
                                            "on a shake table (teaching tools).")
    from shaketable_lab import __version__

    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("simulate", help="run the closed loop once")
    _add_model_options(p, with_ff=True)
    p.add_argument("--csv", metavar="FILE", help="write the samples as CSV with header t,r,x,y,i "
                                                 "('-': to standard output)")
    p.add_argument("--json", action="store_true", help="print one JSON summary object")

    p = sub.add_parser("analyze", help="HOSIDFs and significance of a measured or simulated record "
                                       "(CSV or other text export, or a MATLAB .mat file)")
    p.add_argument("file", metavar="FILE")
    p.add_argument("--f0", type=float, required=True, metavar="HZ", help="excitation frequency, Hz")
    _add_measurement_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("sweep", help="FF* from a folder of experiments: one record per FF")
    p.add_argument("files", nargs="*", metavar="FILE", help="the records (with --ff-from-name)")
    p.add_argument("--f0", type=float, required=True, metavar="HZ", help="excitation frequency, Hz")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--ff-from-name", metavar="PATTERN",
                     help="read FF from each file name, e.g. 'run_ff_{ff}.csv' (* matches anything; "
                          "2p5 reads as 2.5)")
    src.add_argument("--manifest", metavar="CSV",
                     help="a CSV with columns file,ff (paths relative to it)")
    _add_measurement_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("tune", help="find FF* by the HOSIDF cost on the model")
    _add_model_options(p, with_ff=False)
    p.add_argument("--ff-min", type=float, default=0.0, help="lower end of the search, A (default %(default)s)")
    p.add_argument("--ff-max", type=float, default=30.0, help="upper end of the search, A (default %(default)s)")
    _add_cost_option(p)
    p.add_argument("--harmonics", type=int, default=10, metavar="K", help="highest harmonic (default %(default)s)")
    p.add_argument("--eta", type=float, default=0.95, help="confidence level of Eq. 8 (default %(default)s)")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("reproduce", help="the paper's pipeline: paper-versus-ours table")
    p.add_argument("--out", metavar="DIR", help="also write the paper's figures as PNG into DIR")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("replay", help="replay an earthquake record on the table: errors and "
                                      "response spectra of the achieved motion")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--record", metavar="elcentro|FILE",
                     help="'elcentro' (El Centro 1940 NS, shipped with the package), a PEER .AT2 "
                          "file, or a plain file of accelerations in g (then --dt)")
    src.add_argument("--synthetic", choices=("kanai-tajimi",),
                     help="a seeded Kanai-Tajimi / Clough-Penzien synthetic motion (--seed, "
                          "--duration, --pga)")
    p.add_argument("--dt", type=float, default=None, metavar="S",
                   help="time step of a plain record file, s")
    p.add_argument("--duration", type=float, default=20.0, metavar="S",
                   help="length of the synthetic motion, s (default %(default)s)")
    p.add_argument("--pga", type=float, default=0.3, metavar="G",
                   help="peak ground acceleration of the synthetic motion, g (default %(default)s)")
    scale = p.add_mutually_exclusive_group()
    scale.add_argument("--scale", type=float, default=None, metavar="F",
                       help="factor on the record's acceleration (default 1: the record as it is)")
    scale.add_argument("--fit-stroke", action="store_true",
                       help="the largest scale whose displacement peaks at 90 %% of the stroke")
    p.add_argument("--time-scale", type=float, default=1.0, metavar="F",
                   help="play the record F times slower (similitude; default %(default)s)")
    p.add_argument("--stroke", type=float, default=None, metavar="M",
                   help="stroke for the limit check and --fit-stroke, m (default: the table's, "
                        "else 0.0762 for --fit-stroke and no check)")
    p.add_argument("--ilc-iterations", type=int, default=0, metavar="N",
                   help="runs of iterative drive correction after the first (default %(default)s)")
    p.add_argument("--damping", type=float, default=0.05,
                   help="damping ratio of the response spectra (default %(default)s)")
    _add_model_options(p, with_ff=True, periodic=False)
    p.add_argument("--csv", metavar="FILE",
                   help="write the run as CSV with header t,command,drive,x,y,i,acceleration "
                        "('-': to standard output)")
    p.add_argument("--json", action="store_true", help="print one JSON object")

    p = sub.add_parser("course", help="for instructors: hand a chapter out and grade it "
                                      "(nbgrader's format)")
    csub = p.add_subparsers(dest="course_command", required=True, parser_class=_Parser)
    q = csub.add_parser("release", help="write the student release of a chapter into an nbgrader "
                                        "course folder (source/chNN, release/chNN)")
    q.add_argument("chapter", type=int, metavar="CHAPTER", help="chapter number (1-14)")
    q.add_argument("--course-dir", required=True, metavar="DIR", help="the nbgrader course folder")
    q = csub.add_parser("grade", help="autograde submitted/<student>/chNN/chNN.ipynb: points per "
                                      "student and exercise")
    q.add_argument("chapter", type=int, metavar="CHAPTER", help="chapter number (1-14)")
    q.add_argument("--course-dir", required=True, metavar="DIR", help="the nbgrader course folder")
    q.add_argument("--csv", metavar="FILE", help="also write the table as CSV")

    p = sub.add_parser("experiment", help="run a mystery table (practice): a record t,r,y,i "
                                          "as a real table gives")
    p.add_argument("--mystery", type=int, required=True, metavar="SEED",
                   help="which mystery table (the same seed is the same table everywhere)")
    p.add_argument("--ff", type=float, default=0.0, metavar="FF",
                   help="friction feedforward gain FF, A (default %(default)s)")
    p.add_argument("--f0", type=float, default=1.0, metavar="HZ",
                   help="reference frequency, Hz (default %(default)s)")
    p.add_argument("--amplitude", type=float, default=0.05, metavar="M",
                   help="reference amplitude, m (default %(default)s; the stroke is ±0.0762)")
    p.add_argument("--periods", type=int, default=10, metavar="N",
                   help="periods to run (default %(default)s)")
    p.add_argument("--repeat", type=int, default=0, metavar="K",
                   help="repetition number: another noise realisation (default %(default)s)")
    p.add_argument("--csv", metavar="FILE", help="write the record as CSV with header t,r,y,i "
                                                 "('-': to standard output)")
    p.add_argument("--reveal", action="store_true",
                   help="also print the hidden parameters (for the instructor)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    return parser


def _model_kwargs(a, *, with_ff: bool) -> dict:
    from dataclasses import replace

    from shaketable_lab import _validate
    from shaketable_lab.friction import Coulomb, LuGre, Stribeck, Viscous
    from shaketable_lab.model.plant import PlantParameters
    from shaketable_lab.model.tables import get_table

    viscous = a.viscous
    if a.friction_model == "coulomb":
        friction = Coulomb(a.friction)
    elif a.friction_model == "viscous":
        friction = Viscous(a.friction, 0.0 if viscous is None else viscous)
    elif a.friction_model == "stribeck":
        static = 1.5 * a.friction if a.static is None else a.static
        friction = Stribeck(a.friction, static, 5e-3 if a.stribeck_velocity is None
                            else a.stribeck_velocity, 0.0 if viscous is None else viscous)
    else:
        friction = LuGre(a.friction, a.static, 1e-3 if a.stribeck_velocity is None
                         else a.stribeck_velocity, a.sigma0, a.sigma1,
                         0.5 if viscous is None else viscous)
    table = None if a.table == "ideal" else get_table(a.table)
    plant = replace(PlantParameters() if table is None else table.plant,
                    lead_screw_2pi=a.lead_screw_2pi)
    encoder = None
    if a.encoder_counts is not None:
        counts = _validate.whole_number("--encoder-counts", a.encoder_counts, minimum=1)
        encoder = plant.screw_pitch_m_per_rev / counts
    kw = dict(friction=friction, fs_hz=a.fs, noise_m=a.noise, seed=a.seed, derivative_cutoff_hz=a.derivative_cutoff,
              acceleration_ff=a.acceleration_ff, ff_sign=a.ff_sign, plant=plant, table=table,
              encoder_resolution_m=encoder, current_limit_a=a.current_limit,
              delay_samples=a.delay_samples)
    if hasattr(a, "periods"):  # a periodic (sine) reference
        kw.update(amplitude_m=a.amplitude, f0_hz=a.f0, periods=a.periods)
    if with_ff:
        kw["ff_gain"] = a.ff
    return kw


def _jsonable(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return value


def _print_json(obj, out):
    out.write(json.dumps(_jsonable(obj), indent=2) + "\n")


def _csv_destination(a):
    """``None`` (no CSV), ``"-"`` (standard output) or the checked file, before any computing."""
    from shaketable_lab.io import check_output_path

    if a.csv is None:
        return None
    if a.csv == "-":
        if a.json:
            raise UsageError("--csv - and --json both write to standard output; give --csv a "
                             "file name, or leave one out")
        return "-"
    return check_output_path(a.csv, name="--csv")


def _write_csv(dest, columns, out):
    """Write the CSV to a file (atomically) or to standard output; nothing for ``None``."""
    from shaketable_lab.io import write_csv, write_record

    if dest == "-":
        write_csv(out, columns)
    elif dest is not None:
        write_record(dest, columns)


def _cmd_simulate(a, out, err):
    from shaketable_lab.simulation import simulate

    dest = _csv_destination(a)
    res = simulate(**_model_kwargs(a, with_ff=True))
    summary = res.summary()
    _write_csv(dest, {"t": res.t, "r": res.r, "x": res.x, "y": res.y, "i": res.i}, out)
    if dest is not None:
        summary["csv"] = a.csv
    if a.json:
        _print_json(summary, out)
        return
    text = err if dest == "-" else out  # the CSV owns standard output
    first = summary["skip_periods"] + 1
    span = f"period {first}" if first == a.periods else f"periods {first}…{a.periods}"
    text.write(f"K_f = {summary['K_f']:.6g} A·s²/m, K_P = {summary['K_P']:.6g} A/m, "
               f"K_D = {summary['K_D']:.6g} A·s/m\n")
    text.write(f"{summary['friction']}, FF = {res.ff_gain:g} A, noise ±{summary['noise_m']:g} m "
               f"(seed {summary['seed']}), fs = {summary['fs_hz']:g} Hz\n")
    text.write(f"tracking error r − x over {span}: "
               f"RMS {summary['rms_error']:.6g} m ({summary['rms_error_percent']:.4g} % of A), "
               f"peak {summary['max_error']:.6g} m ({summary['max_error_percent']:.4g} % of A)\n")
    text.write(f"current: RMS {summary['rms_current']:.4g} A, peak {summary['peak_current']:.4g} A\n")
    for line in _real_table_lines(summary):
        text.write(line + "\n")
    if dest not in (None, "-"):
        text.write(f"wrote {a.csv}\n")


def _real_table_lines(summary: dict) -> list:
    """What the real-table options did, one line each (nothing for the ideal table)."""
    lines = []
    limits = summary.get("limits") or {}
    checked = [f"{label} {fmt.format(limits[key])}" for key, label, fmt in (
        ("stroke_m", "stroke", "±{:g} m"), ("velocity_m_s", "velocity", "≤ {:g} m/s"),
        ("acceleration_m_s2", "acceleration", "≤ {:.4g} m/s²")) if limits.get(key)]
    if summary.get("table") or checked:
        name = f"table {summary['table']}: " if summary.get("table") else ""
        lines.append(f"{name}reference checked against {', '.join(checked) or 'no limits'}")
    if summary.get("encoder_resolution_m"):
        lines.append(f"encoder: position rounded to {1e6 * summary['encoder_resolution_m']:.4g} µm")
    if summary.get("delay_samples"):
        lines.append(f"computation delay: {summary['delay_samples']} samples "
                     f"({1e3 * summary['delay_samples'] / summary['fs_hz']:.4g} ms)")
    limit = summary.get("current_limit_a")
    if limit:
        frac = summary["current_clipped_fraction"]
        if frac > 0:
            lines.append(f"current limit ±{limit:g} A reached: clipped in {100 * frac:.3g} % "
                         "of the samples")
        else:
            lines.append(f"current limit ±{limit:g} A not reached")
    return lines


def _read_measured(a, path):
    from shaketable_lab.measurements import read_measurement

    thousands = "auto" if a.thousands is None else (None if a.thousands == "none" else a.thousands)
    return read_measurement(path, time=a.time, time_unit=a.time_unit, fs_hz=a.fs,
                            fill_gaps=a.fill_gaps, dedupe=a.dedupe, drop=a.drop,
                            decimal=a.decimal, thousands=thousands)


def _analysis_options(a) -> dict:
    from shaketable_lab import _validate

    _validate.positive("--f0", a.f0)
    _validate.in_open_interval("--eta", a.eta, 0.0, 1.0)
    if a.current_limit is not None and a.current is None:
        raise UsageError("--current-limit needs --current COL")
    return dict(f0_hz=a.f0, input=a.input, output=a.output, harmonics=a.harmonics,
                skip_periods=a.skip_periods, eta=a.eta, method=a.method, scale=a.scale,
                detrend=None if a.detrend == "none" else a.detrend, current=a.current,
                current_limit_a=a.current_limit, input_scale=a.input_scale,
                output_scale=a.output_scale)


def _cmd_analyze(a, out, err):
    from shaketable_lab.measurements import analyze_measurement

    options = _analysis_options(a)
    rec = _read_measured(a, a.file)
    res = analyze_measurement(rec, **options)
    result = res.as_dict()
    for w in res.warnings:
        err.write(f"{PROG}: warning: {w['message']}\n")
    if a.json:
        _print_json(result, out)
        return
    an = res.analysis
    out.write(f"{a.file}: {rec.format}, fs = {rec.fs_hz:g} Hz, f0 = {a.f0:g} Hz "
              f"(input at {res.f0_estimated_hz:.6g} Hz), estimator {res.estimator}\n")
    for note in rec.notes:
        out.write(f"  read: {note}\n")
    for role, sc in res.scaling.items():
        if sc["factor"] != 1.0:
            unit = f"{sc['unit']} → m, " if sc["unit"] else ""
            out.write(f"  {role} {sc['column']!r}: {unit}×{sc['factor']:g} ({sc['from']})\n")
    out.write(f"window: t = {res.t_start_s:.6g} s, {an.n_periods} periods after skipping "
              f"{a.skip_periods}, {res.samples_used} samples; η = {a.eta:g}, "
              f"threshold F = {an.threshold:.4g}\n")
    out.write(f"{'k':>3} {'amplitude':>12} {'phase °':>9} {'dBc':>8} {'|H_k|':>12} {'∠H_k °':>9} "
              f"{'SNR':>11}  sig\n")
    for row in result["harmonics"]:
        snr = "inf" if row["snr"] is None else f"{row['snr']:.4g}"
        dbc = "—" if row["dbc"] is None else f"{row['dbc']:.1f}"
        out.write(f"{row['k']:>3} {row['amplitude']:>12.5g} {row['phase_deg']:>9.2f} {dbc:>8} "
                  f"{row['H_magnitude']:>12.5g} {row['H_phase_deg']:>9.2f} {snr:>11}  "
                  f"{'yes' if row['significant'] else 'no'}\n")
    out.write(f"DC {result['dc']:.5g}, noise floor {result['noise_floor']:.3g} (output units); "
              f"input DC {res.input_dc:.4g}, drift {res.drift_m_s:.3g} m/s"
              f"{' (removed)' if res.detrended else ''}\n")
    if res.saturation_fraction is not None:
        out.write(f"current at the limit in {100 * res.saturation_fraction:.3g} % of the samples\n")
    from shaketable_lab.tuning import COST_LABELS

    ks = ",".join(map(str, res.in_cost)) or "none"
    out.write(f"cost J ({COST_LABELS[a.method]}) = {result['cost']:.6g} over {len(res.in_cost)} "
              f"harmonics (k = {ks})\n")
    for w in res.warnings:
        out.write(f"warning: {w['message']}\n")


def _cmd_sweep(a, out, err):
    from shaketable_lab.measurements import ff_from_name, read_manifest, tune_from_records

    options = _analysis_options(a)
    if a.manifest:
        if a.files:
            raise UsageError("give the files either on the command line (--ff-from-name) or in "
                             "--manifest, not both")
        pairs = read_manifest(a.manifest)
    else:
        if not a.files:
            raise UsageError("sweep needs FILES with --ff-from-name")
        pairs = [(f, ff_from_name(f, a.ff_from_name)) for f in a.files]
    records = [_read_measured(a, f) for f, _ in pairs]
    res = tune_from_records(records, [ff for _, ff in pairs], **options)
    for r in res.runs:
        for w in r.warnings:
            err.write(f"{PROG}: warning: {r.file}: {w}\n")
    if a.json:
        _print_json(res.as_dict(), out)
        return
    width = max(len(r.file) for r in res.runs)
    out.write(f"{'file':<{width}} {'FF A':>8} {'J':>11} {'N_K':>4}  significant k  warnings\n")
    for r in res.runs:
        ks = ",".join(map(str, r.significant)) or "—"
        out.write(f"{r.file:<{width}} {r.ff:>8.4g} {r.cost:>11.4g} {r.n_periods:>4}  {ks:<13}  "
                  f"{len(r.warnings)}\n")
    out.write(f"FF* = {res.ff_opt:.6g} A (bracket {res.bracket[0]:.6g} … {res.bracket[1]:.6g} A)\n")
    if res.band:
        out.write(f"zero-cost band: [{res.band[0]:.6g}, {res.band[1]:.6g}] A\n")
    else:
        out.write("zero-cost band: none (every run has a significant harmonic)\n")
    out.write("next FF to try: " + (", ".join(f"{v:.4g}" for v in res.next_ff) or "—") + " A\n")


class _ProgressBar:
    """A progress bar on standard error, shown once a run takes more than a second."""

    def __init__(self, stream):
        self.stream = stream
        self.start = time.perf_counter()
        self.shown = False

    def __call__(self, done, total):
        if not self.stream.isatty() or time.perf_counter() - self.start < 1.0:
            return
        frac = min(done / total, 1.0)
        bar = "#" * int(30 * frac)
        self.stream.write(f"\rtuning [{bar:<30}] {done}/{total} runs")
        self.stream.flush()
        self.shown = True

    def close(self):
        if self.shown:
            self.stream.write("\n")


def _cmd_tune(a, out, err):
    import numpy as np

    from shaketable_lab.tuning import tune_feedforward

    kw = _model_kwargs(a, with_ff=False)
    bar = _ProgressBar(err)
    try:
        res = tune_feedforward(ff_min=a.ff_min, ff_max=a.ff_max, method=a.method,
                               harmonics=a.harmonics, eta=a.eta, progress=bar, **kw)
    finally:
        bar.close()
    d = res.as_dict()
    d["friction"] = kw["friction"].describe()
    if a.json:
        _print_json(d, out)
        return
    out.write(f"{d['friction']}, noise ±{a.noise:g} m (seed {a.seed}), cost {a.method}, "
              f"K = {a.harmonics}, η = {a.eta:g}\n")
    j0 = (f"{res.cost_uncompensated:.4g}" if math.isfinite(res.cost_uncompensated)
          else "— (the stage does not move at FF = 0)")
    out.write(f"FF* = {res.ff_opt:.6g} A   J(FF*) = {res.cost_opt:.4g}   "
              f"J(0) = {j0}   ({res.n_runs} runs)\n")
    stuck = int(np.sum(~np.isfinite(res.cost)))
    if stuck:
        err.write(f"{PROG}: warning: the stage does not move at {stuck} of the {res.n_runs} FF "
                  "values tried (no fundamental in its position): they were left out\n")
    if res.band:
        out.write(f"no harmonic is significant for FF in [{res.band[0]:.6g}, {res.band[1]:.6g}] A: "
                  "FF* is the middle of that band\n")


def _cmd_reproduce(a, out):
    import shutil
    import tempfile

    from shaketable_lab.reproduction import ff_conventions, reproduce

    folder = None
    if a.out is not None:  # checked before the computation, as every destination
        folder = _checked_folder(a.out)
    rows, cmp = reproduce()
    conventions = ff_conventions()
    written = []
    if folder is not None:
        from shaketable_lab import figures

        # the folders this run creates (the first missing one and those below it): removed
        # again, if still empty, when the run stops before writing (an error, SIGINT, SIGTERM)
        created = []
        probe = os.path.abspath(folder)
        while not os.path.exists(probe):
            created.append(probe)
            probe = os.path.dirname(probe)
        try:
            os.makedirs(folder, exist_ok=True)
            staging = tempfile.mkdtemp(prefix=".tmp-figures-", dir=folder)
            try:  # draw into a hidden folder, then move each finished figure into place
                for path in figures.save_paper_figures(staging, cmp):
                    final = os.path.join(a.out, os.path.basename(path))
                    from shaketable_lab.io import check_output_path

                    check_output_path(final, name="--out")
                    os.replace(path, final)
                    written.append(final)
            finally:
                shutil.rmtree(staging, ignore_errors=True)
        except BaseException:
            for made in created:  # deepest first; a folder holding anything stays
                try:
                    os.rmdir(made)
                except OSError:
                    break
            raise
    if a.json:
        _print_json({"rows": rows, "conventions": [c.__dict__ for c in conventions],
                     "figures": written}, out)
        return

    def fmt(v):
        if v is None:
            return "—"
        return f"{v:.6g}" if isinstance(v, float) else str(v)

    out.write(f"{'quantity':<32} {'paper':>10} {'ours':>18}  status\n")
    for r in rows:
        out.write(f"{r['quantity']:<32} {fmt(r['paper']):>10} {fmt(r['ours']):>18}  {r['status']}"
                  f"  ({r['note']})\n")
    out.write("\nFF* under each candidate convention (paper: 21):\n")
    for c in conventions:
        sim = "—" if c.ff_simulated is None else f"{c.ff_simulated:.4g}"
        out.write(f"  predicted {c.ff_predicted:>10.4g}  simulated {sim:>10}  {c.name}\n")
    for path in written:
        out.write(f"wrote {path}\n")


def _checked_folder(path: str) -> str:
    """A folder to write into: it exists (or its nearest existing parent does) and takes files."""
    import tempfile

    from shaketable_lab.io import describe_path

    if not path.strip():
        raise UsageError("--out needs a folder name, got an empty one")
    what = describe_path(path)
    if os.path.exists(path) and not os.path.isdir(path) or what not in (None, "a folder"):
        raise UsageError(f"--out {path}: is {what or 'a file'}, not a folder")
    probe_in = os.path.abspath(path)
    while not os.path.isdir(probe_in):
        parent = os.path.dirname(probe_in)
        if os.path.exists(probe_in) or parent == probe_in:
            raise UsageError(f"--out {path}: {probe_in} is not a folder")
        probe_in = parent
    try:
        fd, probe = tempfile.mkstemp(prefix=".tmp-", suffix=".probe", dir=probe_in)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise UsageError(f"--out {path}: cannot write in {probe_in} "
                         f"({exc.strerror or exc})") from None
    return path


def _cmd_replay(a, out, err):
    import os

    from shaketable_lab import _validate
    from shaketable_lab.earthquakes import CommandLimits, replay, table_command
    from shaketable_lab.earthquakes.ground_motion import (
        el_centro_1940,
        kanai_tajimi,
        read_at2,
        read_plain,
    )

    dest = _csv_destination(a)
    if a.record is not None and a.record.lower() == "elcentro":
        motion = el_centro_1940()
    elif a.record is not None:
        if a.dt is not None:
            motion = read_plain(a.record, _validate.positive("--dt", a.dt))
        elif os.path.splitext(a.record)[1].lower() == ".at2":
            motion = read_at2(a.record)
        else:
            raise UsageError(f"--record {a.record}: give --dt for a plain file of accelerations "
                             "(or use a PEER .AT2 file)")
    else:
        duration = _validate.positive("duration_s", a.duration)
        _validate.check_memory(8.0 * 16 * duration / 0.01,  # 16 arrays at the 100 Hz record rate
                               f"a synthetic motion of {{0}} = {duration:g} s", "duration_s")
        motion = kanai_tajimi(duration_s=duration,
                              pga_g=_validate.positive("--pga", a.pga), seed=a.seed)
    kw = _model_kwargs(a, with_ff=True)
    table = kw.get("table")
    limits = CommandLimits.of(table.limits) if table is not None else CommandLimits()
    if a.stroke is not None:
        limits = CommandLimits(_validate.positive("--stroke", a.stroke), limits.velocity_m_s,
                               limits.acceleration_m_s2, limits.current_a)
    command = table_command(motion, fs_hz=kw.pop("fs_hz"), scale=a.scale, fit_stroke=a.fit_stroke,
                            time_scale=_validate.positive("--time-scale", a.time_scale),
                            limits=limits, friction=kw["friction"], plant=kw["plant"])
    res = replay(command, ilc_iterations=_validate.whole_number("--ilc-iterations",
                                                                  a.ilc_iterations),
                 damping=a.damping, **kw)
    m = res.metrics()
    lo, hi = res.ratio_range()
    result = {"record": motion.name, **command.summary(), **{k: v for k, v in m.items()},
              "controller": res.controller, "ilc_rms_error_m": list(res.ilc_rms_error_m),
              "spectrum": {"periods_s": res.target_spectrum.periods_s.tolist(),
                           "damping": a.damping,
                           "target_psa_g": res.target_spectrum.psa_g.tolist(),
                           "achieved_psa_g": res.achieved_spectrum.psa_g.tolist(),
                           "ratio_min": lo, "ratio_max": hi},
              "csv": a.csv}
    _write_csv(dest, {"t": res.t_s, "command": res.target_m, "drive": res.drive_m,
                      "x": res.x_m, "y": res.y_m, "i": res.i_a,
                      "acceleration": res.acceleration_m_s2}, out)
    if a.json:
        _print_json(result, out)
        return
    out = err if dest == "-" else out
    out.write(f"{motion.name}: scale {command.scale:.4g}, time scale {command.time_scale:g}; "
              f"command peaks {command.peak_displacement_m:.4g} m, "
              f"{command.peak_velocity_m_s:.4g} m/s, {command.peak_acceleration_g:.4g} g\n")
    out.write(f"{res.controller}: displacement error RMS {m['rms_error_m']:.4g} m, peak "
              f"{m['peak_error_m']:.4g} m; acceleration error RMS {m['rms_acceleration_error_g']:.4g} g\n")
    out.write(f"achieved/target PSA (ζ = {a.damping:g}) over 0.1–2 s: {lo:.4g} … {hi:.4g}\n")
    if res.ilc_rms_error_m:
        out.write("ILC RMS error per run (m): "
                  + ", ".join(f"{v:.3g}" for v in res.ilc_rms_error_m) + "\n")
    if dest not in (None, "-"):
        out.write(f"wrote {a.csv}\n")


def _cmd_experiment(a, out, err):
    import numpy as np

    from shaketable_lab import _validate
    from shaketable_lab.simulation.mystery import MysteryTable

    dest = _csv_destination(a)
    table = MysteryTable(_validate.whole_number("--mystery", a.mystery))
    f0 = _validate.positive("--f0", a.f0)
    per_period = _validate.samples_per_period(table.fs_hz, f0, max(a.periods, 1))
    fewest = getattr(_validate, "MIN_SAMPLES_PER_PERIOD", 2)  # the library's rule, if it has one
    if per_period is None or per_period < fewest:
        raise UsageError(f"--f0 must divide the mystery table's sample rate {table.fs_hz:g} Hz "
                         f"into a whole number of samples per period, at least {fewest} "
                         f"(e.g. 1, 2.5 or 10 Hz), got "
                         f"{_validate.show(f0)} Hz")
    try:
        record = table.run(ff_gain=a.ff, f0_hz=f0, amplitude_m=a.amplitude, periods=a.periods,
                           repeat=a.repeat)
    except _validate.ParameterError as exc:  # named by experiment's options, not simulate's
        raise UsageError(" ".join(exc.render(_EXPERIMENT_OPTION_OF).split())) from None
    _write_csv(dest, record.columns, out)
    r, y, i = record.column("r"), record.column("y"), record.column("i")
    result = {"mystery": a.mystery, "ff_gain": a.ff, "f0_hz": a.f0, "amplitude_m": a.amplitude,
              "periods": a.periods, "repeat": a.repeat, "fs_hz": record.fs_hz,
              "n_samples": int(record.t.size), "columns": list(record.columns),
              "rms_measured_error_m": float(np.sqrt(np.mean((r - y) ** 2))),
              "peak_current_a": float(np.max(np.abs(i))), "csv": a.csv}
    if a.reveal:
        result["hidden"] = table.reveal().as_dict()
    if a.json:
        _print_json(result, out)
        return
    out = err if dest == "-" else out
    out.write(f"mystery table {a.mystery}: FF = {a.ff:g} A, {a.amplitude:g} m at {a.f0:g} Hz, "
              f"{a.periods} periods (repeat {a.repeat}): {result['n_samples']} samples at "
              f"{record.fs_hz:.6g} Hz, columns {','.join(record.columns)}\n")
    out.write(f"measured error r − y: RMS {result['rms_measured_error_m']:.4g} m; "
              f"peak current {result['peak_current_a']:.4g} A\n")
    if a.reveal:
        out.write("hidden: " + ", ".join(f"{k} = {v}" for k, v in result["hidden"].items()) + "\n")
    if dest not in (None, "-"):
        out.write(f"wrote {a.csv}\n")


_OPTION_OF = {"fs_hz": "--fs", "f0_hz": "--f0", "noise_m": "--noise", "ff_gain": "--ff",
              "coulomb_a": "--friction", "amplitude_m": "--amplitude", "periods": "--periods",
              "viscous_a_s_per_m": "--viscous", "static_a": "--static",
              "stribeck_velocity_m_s": "--stribeck-velocity", "seed": "--seed",
              "derivative_cutoff_hz": "--derivative-cutoff", "ff_min": "--ff-min",
              "ff_max": "--ff-max", "harmonics": "--harmonics", "eta": "--eta",
              "skip_periods": "--skip-periods", "current_limit_a": "--current-limit",
              "delay_samples": "--delay-samples", "bristle_stiffness_a_per_m": "--sigma0",
              "bristle_damping_a_s_per_m": "--sigma1", "repeat": "--repeat",
              "ilc_iterations": "--ilc-iterations", "time_scale": "--time-scale",
              "scale": "--scale", "input_scale": "--input-scale", "output_scale": "--output-scale",
              "damping": "--damping", "dt_s": "--dt",
              "duration_s": "--duration", "pga_g": "--pga", "stroke_m": "--stroke"}

_EXPERIMENT_OPTION_OF = {**_OPTION_OF, "fs_hz": "the mystery table's sample rate"}
"""``experiment`` has no --fs: the mystery table fixes the rate, so messages name it instead."""


def _message(exc: BaseException) -> str:
    """The error as one line, the library's parameter names given as the options that set them."""
    from shaketable_lab._validate import ParameterError

    text = exc.render(_OPTION_OF) if isinstance(exc, ParameterError) else str(exc)
    return " ".join(text.split()) or type(exc).__name__


_SIGNALS = tuple(getattr(signal, name) for name in ("SIGTERM", "SIGHUP") if hasattr(signal, name))


def _raise_interrupted(signum, frame):
    raise _Interrupted(signum)


class _Quit:
    """SIGTERM/SIGHUP raise :class:`_Interrupted` while the command runs (main thread only)."""

    def __enter__(self):
        self.saved = {}
        if threading.current_thread() is threading.main_thread():
            for sig in _SIGNALS:
                self.saved[sig] = signal.signal(sig, _raise_interrupted)
        return self

    def __exit__(self, *exc):
        for sig, handler in self.saved.items():
            signal.signal(sig, handler)
        return False


def _silence(stream):
    """After a closed pipe or a failed write, point the stream's descriptor at /dev/null."""
    try:
        stream.flush()
    except (OSError, ValueError):
        pass
    try:
        fd = stream.fileno()
    except (OSError, ValueError, AttributeError):
        return
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, fd)
    os.close(null)


def _cmd_course(a, out):
    from shaketable_lab.course import CHAPTERS, kit
    from shaketable_lab.io import check_output_path

    if a.chapter not in CHAPTERS:
        raise UsageError(f"CHAPTER must be one of {', '.join(map(str, CHAPTERS))} (the chapters "
                         f"with exercises), got {a.chapter}")
    course = Path(a.course_dir)
    if course.exists() and not course.is_dir():
        raise UsageError(f"--course-dir {a.course_dir!r} exists and is not a folder")
    try:
        _course_step(a, out, kit, course, check_output_path)
    except RuntimeError as exc:  # nbgrader refused: its first line says why
        raise UsageError(str(exc).strip().splitlines()[0]) from None


def _course_step(a, out, kit, course, check_output_path):
    if a.course_command == "release":
        path = kit.release(a.chapter, course)
        out.write(f"student release of chapter {a.chapter}: {path}\n"
                  f"nbgrader source (with the solutions): {course / 'source' / kit.assignment_name(a.chapter)}\n")
        return
    if a.csv is not None:
        check_output_path(a.csv, name="--csv")
    rows = kit.grade(a.chapter, course)
    ids = [k for k in rows[0] if k not in ("student", "total", "max")]
    width = max(7, *(len(r["student"]) for r in rows))
    out.write("student".ljust(width) + "".join(f"{i:>7}" for i in ids) + f"{'total':>8}{'max':>6}\n")
    for r in rows:
        out.write(r["student"].ljust(width) + "".join(f"{r[i]:>7g}" for i in ids)
                  + f"{r['total']:>8g}{r['max']:>6g}\n")
    if a.csv is not None:
        kit.write_grades_csv(rows, a.csv)


def _run(a, out, err):
    if a.command == "simulate":
        _cmd_simulate(a, out, err)
    elif a.command == "analyze":
        _cmd_analyze(a, out, err)
    elif a.command == "sweep":
        _cmd_sweep(a, out, err)
    elif a.command == "tune":
        _cmd_tune(a, out, err)
    elif a.command == "experiment":
        _cmd_experiment(a, out, err)
    elif a.command == "replay":
        _cmd_replay(a, out, err)
    elif a.command == "course":
        _cmd_course(a, out)
    else:
        _cmd_reproduce(a, out)


def main(argv=None, out=None, err=None) -> int:
    """Run the command line; returns the exit status.

    0 success; 2 bad input, including a destination that cannot be written
    (checked before anything is computed), with one line on standard error
    and nothing written; 1 a write that failed on the way (a full disk), one
    line, nothing half-written; 130 (SIGINT, Ctrl-C), 143 (SIGTERM) or
    129 (SIGHUP): one line, the temporary file removed; 141 quietly when
    standard output is a pipe closed early (``… | head -1``), as Unix tools do.
    Warnings (library warnings, and numpy's numerical ones, which the checks
    should make impossible) are printed one line each, after the results.

    Parameters
    ----------
    argv : list of str or None
        Arguments without the program name (default: ``sys.argv[1:]``).
    out, err : file-like or None
        Where results and messages go (default: standard output and error).
    """
    out = sys.stdout if out is None else out
    err = sys.stderr if err is None else err
    _STDOUT[0] = out
    caught = []
    try:
        with _Quit(), warnings.catch_warnings(record=True) as caught:
            a = build_parser().parse_args(argv)
            _run(a, out, err)
            out.flush()
    except (UsageError, ValueError) as exc:
        err.write(f"{PROG}: error: {_message(exc)}\n")
        return 2
    except SystemExit as exc:  # --help, --version
        return int(exc.code or 0)
    except KeyboardInterrupt:
        err.write(f"{PROG}: interrupted\n")
        return 128 + int(signal.SIGINT)
    except _Interrupted as exc:
        err.write(f"{PROG}: stopped by {signal.Signals(exc.signum).name}\n")
        return 128 + int(exc.signum)
    except BrokenPipeError:
        _silence(out)
        return 128 + int(getattr(signal, "SIGPIPE", 13))
    except OSError as exc:
        where = exc.filename if exc.filename is not None else "standard output"
        if exc.filename is None:
            _silence(out)
        err.write(f"{PROG}: error: cannot write {where}: {exc.strerror or exc}\n")
        return 1
    finally:
        _STDOUT[0] = None
    seen = set()
    for w in caught:
        text = " ".join(str(w.message).split())
        if text in seen:
            continue
        seen.add(text)
        kind = "numerical problem: " if issubclass(w.category, RuntimeWarning) else ""
        err.write(f"{PROG}: warning: {kind}{text}\n")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
