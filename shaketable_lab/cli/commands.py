"""One function per subcommand: simulate, analyze, sweep, tune, reproduce, replay, experiment, course.

Each takes the parsed arguments and the output streams, calls the library as the book does,
and raises :class:`~shaketable_lab.cli.parser.UsageError` (exit status 2) for input the
library refuses.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from shaketable_lab.cli.output import (ProgressBar, checked_folder, csv_destination, print_json,
                                       real_table_lines, write_csv_output)
from shaketable_lab.cli.parser import _EXPERIMENT_OPTION_OF, PROG, UsageError


def _model_kwargs(a, *, with_ff: bool) -> dict:
    from dataclasses import replace

    from shaketable_lab import _validate
    from shaketable_lab.friction import Coulomb, LuGre, Stribeck, Viscous
    from shaketable_lab.model.plant import PlantParameters
    from shaketable_lab.model.tables import get_table

    viscous = a.viscous
    # options the chosen friction model ignores are refused (--static -5 with Coulomb passed),
    # and the LuGre constants, which have defaults, are checked whatever the model
    used = {"coulomb": (), "viscous": ("viscous",), "stribeck": ("static", "stribeck_velocity",
            "viscous"), "lugre": ("static", "stribeck_velocity", "viscous")}[a.friction_model]
    for name in ("static", "stribeck_velocity", "viscous"):
        if getattr(a, name) is not None and name not in used:
            raise UsageError(f"--{name.replace('_', '-')} does not apply to --friction-model "
                             f"{a.friction_model}")
    if a.friction_model != "lugre":
        _validate.positive("--sigma0", a.sigma0)
        _validate.nonnegative("--sigma1", a.sigma1)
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


def _cmd_simulate(a, out, err):
    from shaketable_lab.simulation import simulate

    dest = csv_destination(a)
    res = simulate(**_model_kwargs(a, with_ff=True))
    summary = res.summary()
    write_csv_output(dest, {"t": res.t, "r": res.r, "x": res.x, "y": res.y, "i": res.i}, out)
    if dest is not None:
        summary["csv"] = a.csv
    if a.json:
        print_json(summary, out)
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
    for line in real_table_lines(summary):
        text.write(line + "\n")
    if dest not in (None, "-"):
        text.write(f"wrote {a.csv}\n")


def _read_measured(a, path):
    from shaketable_lab.measurements import read_measurement

    thousands = "auto" if a.thousands is None else (None if a.thousands == "none" else a.thousands)
    return read_measurement(path, time=a.time, time_unit=a.time_unit, fs_hz=a.fs,
                            fill_gaps=a.fill_gaps, dedupe=a.dedupe, drop=a.drop,
                            decimal=a.decimal, thousands=thousands, columns=a.columns)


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
                output_scale=a.output_scale, max_gap_periods=a.max_gap)


def _cmd_analyze(a, out, err):
    from shaketable_lab.measurements import analyze_measurement

    options = _analysis_options(a)
    rec = _read_measured(a, a.file)
    res = analyze_measurement(rec, **options)
    result = res.as_dict()
    for w in res.warnings:
        err.write(f"{PROG}: warning: {w['message']}\n")
    if a.json:
        print_json(result, out)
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
    records, gains, skipped = [], [], []
    for f, ff in pairs:
        try:
            records.append(_read_measured(a, f))
        except ValueError as exc:
            if not a.skip_unreadable:
                raise
            skipped.append({"file": str(f), "ff": ff, "reason": str(exc)})
            err.write(f"{PROG}: warning: left out (--skip-unreadable): {exc}\n")
            continue
        gains.append(ff)
    if skipped and len(records) < 2:
        raise UsageError(f"{len(skipped)} of the {len(pairs)} files could not be read: fewer than "
                         "2 records are left for a sweep")
    res = tune_from_records(records, gains, **options)
    for r in res.runs:
        for w in r.warnings:
            err.write(f"{PROG}: warning: {r.file}: {w}\n")
    if a.json:
        result = res.as_dict()
        if a.skip_unreadable:
            result["skipped"] = skipped
        print_json(result, out)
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
    for s in skipped:
        out.write(f"left out: {s['file']} (FF {s['ff']:g} A): cannot be read\n")


def _cmd_tune(a, out, err):
    import numpy as np

    from shaketable_lab.tuning import tune_feedforward

    kw = _model_kwargs(a, with_ff=False)
    bar = ProgressBar(err)
    try:
        res = tune_feedforward(ff_min=a.ff_min, ff_max=a.ff_max, method=a.method,
                               harmonics=a.harmonics, eta=a.eta, progress=bar, **kw)
    finally:
        bar.close()
    d = res.as_dict()
    d["friction"] = kw["friction"].describe()
    if a.json:
        print_json(d, out)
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
        folder = checked_folder(a.out)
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
        print_json({"rows": rows, "conventions": [c.__dict__ for c in conventions],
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


def _cmd_replay(a, out, err):
    import os

    from shaketable_lab import _validate
    from shaketable_lab.earthquakes import CommandLimits, replay, table_command
    from shaketable_lab.earthquakes.ground_motion import (el_centro_1940, kanai_tajimi, read_at2,
                                                          read_plain)

    dest = csv_destination(a)
    if a.dt is not None and not (a.record is not None and a.record.lower() != "elcentro"
                                 and os.path.splitext(a.record)[1].lower() != ".at2"):
        # an option the chosen source ignores would let a typo pass unseen
        raise UsageError("--dt is the step of a plain file of accelerations (--record FILE); "
                         "El Centro, a .AT2 file and a synthetic motion carry their own")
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
    if m["current_clipped_fraction"] > 0:
        err.write(f"{PROG}: warning: the current limit clipped the current in "
                  f"{100 * m['current_clipped_fraction']:.3g} % of the samples: the table did "
                  "not get the current the controller asked for\n")
    lo, hi = res.ratio_range()
    result = {"record": motion.name, **command.summary(), **{k: v for k, v in m.items()},
              "controller": res.controller, "ilc_rms_error_m": list(res.ilc_rms_error_m),
              "spectrum": {"periods_s": res.target_spectrum.periods_s.tolist(),
                           "damping": a.damping,
                           "target_psa_g": res.target_spectrum.psa_g.tolist(),
                           "achieved_psa_g": res.achieved_spectrum.psa_g.tolist(),
                           "ratio_min": lo, "ratio_max": hi},
              "csv": a.csv}
    write_csv_output(dest, {"t": res.t_s, "command": res.target_m, "drive": res.drive_m,
                      "x": res.x_m, "y": res.y_m, "i": res.i_a,
                      "acceleration": res.acceleration_m_s2}, out)
    if a.json:
        print_json(result, out)
        return
    out = err if dest == "-" else out
    out.write(f"{motion.name}: scale {command.scale:.4g}, time scale {command.time_scale:g}; "
              f"command peaks {command.peak_displacement_m:.4g} m, "
              f"{command.peak_velocity_m_s:.4g} m/s, {command.peak_acceleration_g:.4g} g\n")
    out.write(f"{res.controller}: displacement error RMS {m['rms_error_m']:.4g} m, peak "
              f"{m['peak_error_m']:.4g} m; acceleration error RMS {m['rms_acceleration_error_g']:.4g} g\n")
    out.write(f"achieved/target PSA (ζ = {a.damping:g}) over 0.1–2 s: {lo:.4g} … {hi:.4g}\n")
    stroke = f" (stroke ±{1e3 * res.stroke_m:.4g} mm)" if res.stroke_m is not None else ""
    out.write(f"stage peak {1e3 * m['peak_position_m']:.4g} mm{stroke}, current peak "
              f"{m['peak_current_a']:.4g} A\n")
    if res.ilc_rms_error_m:
        out.write("ILC RMS error per run (m): "
                  + ", ".join(f"{v:.3g}" for v in res.ilc_rms_error_m) + "\n")
    if dest not in (None, "-"):
        out.write(f"wrote {a.csv}\n")


def _cmd_experiment(a, out, err):
    import numpy as np

    from shaketable_lab import _validate
    from shaketable_lab.simulation.mystery import MysteryTable

    dest = csv_destination(a)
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
    except _validate.NamedParameterError as exc:  # named by experiment's options, not simulate's
        raise UsageError(" ".join(exc.render(_EXPERIMENT_OPTION_OF).split())) from None
    write_csv_output(dest, record.columns, out)
    r, y, i = record.column("r"), record.column("y"), record.column("i")
    result = {"mystery": a.mystery, "ff_gain": a.ff, "f0_hz": a.f0, "amplitude_m": a.amplitude,
              "periods": a.periods, "repeat": a.repeat, "fs_hz": record.fs_hz,
              "n_samples": int(record.t.size), "columns": list(record.columns),
              "rms_measured_error_m": float(np.sqrt(np.mean((r - y) ** 2))),
              "peak_current_a": float(np.max(np.abs(i))), "csv": a.csv}
    if a.reveal:
        result["hidden"] = table.reveal().as_dict()
    if a.json:
        print_json(result, out)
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


COMMANDS = {"simulate": _cmd_simulate, "analyze": _cmd_analyze, "sweep": _cmd_sweep,
            "tune": _cmd_tune, "experiment": _cmd_experiment, "replay": _cmd_replay,
            "course": lambda a, out, err: _cmd_course(a, out),
            "reproduce": lambda a, out, err: _cmd_reproduce(a, out)}
"""Subcommand name → its function, called with the parsed arguments and the output streams."""

__all__ = ["COMMANDS"]
