"""The command line's parser: its subcommands and options, with argparse's own defaults in the help."""

from __future__ import annotations

import argparse
import copy
import re
import sys

__all__ = ["PROG", "UsageError", "build_parser"]

PROG = "shaketable-lab"


class UsageError(Exception):
    """A problem with the command line's input (exit status 2)."""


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


def _names(text: str) -> list:
    """``--columns t,r,y,i``: the names, each once."""
    names = [n.strip() for n in text.split(",")]
    if "" in names or len(set(names)) != len(names):
        raise argparse.ArgumentTypeError(f"give each column a name once, comma-separated, got {text!r}")
    return names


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
                   help="time column (default: t, time, Time (s), time_s, … in any case); "
                        "'none': no column is the time, the grid comes from --fs")
    g.add_argument("--time-unit", choices=("s", "ms", "us"), default=None,
                   help="unit of the time column (default: from its name or units row, else s)")
    g.add_argument("--fs", type=float, default=None, metavar="HZ",
                   help="sample rate, Hz: for a file without a time column; beside stamps "
                        "that count samples or lie one per grid point it sets the grid")
    g.add_argument("--fill-gaps", choices=("interpolate",), default=None,
                   help="fill missing samples by linear interpolation (default: refuse gaps)")
    g.add_argument("--max-gap", type=float, default=0.01, metavar="PERIODS",
                   help="longest gap --fill-gaps may bridge, in periods of f0 (default "
                        "%(default)s: a longer straight line replaces the harmonics)")
    g.add_argument("--dedupe", action="store_true",
                   help="remove rows that repeat a time stamp (default: refuse them)")
    g.add_argument("--columns", default=None, metavar="NAMES", type=_names,
                   help="names for the columns of a text file without a header row, "
                        "comma-separated (t,r,y,i)")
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
                   help="amplifier limit, A: the share of samples at it is reported (without it, no "
                        "saturation check: every record reaches its own largest |current|)")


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
    p.add_argument("--skip-unreadable", action="store_true",
                   help="leave out a file that cannot be read (damaged, cut short) with a "
                        "warning naming it, instead of stopping the sweep")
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


_OPTION_OF = {"fs_hz": "--fs", "f0_hz": "--f0", "noise_m": "--noise", "ff_gain": "--ff",
              "coulomb_a": "--friction", "amplitude_m": "--amplitude", "periods": "--periods",
              "viscous_a_s_per_m": "--viscous", "static_a": "--static",
              "stribeck_velocity_m_s": "--stribeck-velocity", "seed": "--seed",
              "derivative_cutoff_hz": "--derivative-cutoff", "ff_min": "--ff-min",
              "ff_max": "--ff-max", "harmonics": "--harmonics", "eta": "--eta",
              "skip_periods": "--skip-periods", "current_limit_a": "--current-limit",
              "max_gap_periods": "--max-gap",
              "delay_samples": "--delay-samples", "bristle_stiffness_a_per_m": "--sigma0",
              "bristle_damping_a_s_per_m": "--sigma1", "repeat": "--repeat",
              "ilc_iterations": "--ilc-iterations", "time_scale": "--time-scale",
              "scale": "--scale", "input_scale": "--input-scale", "output_scale": "--output-scale",
              "damping": "--damping", "dt_s": "--dt",
              "duration_s": "--duration", "pga_g": "--pga", "stroke_m": "--stroke"}


_EXPERIMENT_OPTION_OF = {**_OPTION_OF, "fs_hz": "the mystery table's sample rate"}
"""``experiment`` has no --fs: the mystery table fixes the rate, so messages name it instead."""
