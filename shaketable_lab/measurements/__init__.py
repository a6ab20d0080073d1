"""Measured records as real tables export them: reading, timing repair, warnings, FF from runs.

:func:`read_measurement` reads what data loggers and real-time targets
write, not only the clean ``t,r,x,y,i`` of ``simulate --csv``:

* text files with ``,`` ``;`` tab or whitespace between the fields, decimal
  commas, a UTF-8 byte-order mark, CRLF line ends, trailing blank lines,
  quoted headers, leading ``#`` comment lines and a units row under the
  header (``s,m,m``);
* MATLAB files (``scipy.io.loadmat``, up to v7): Simulink *To File* (a
  matrix whose first row is time), *Array* (first column time),
  *Structure with time* and QUARC-style structs (``time``,
  ``signals.values``, ``signals.label``), or one vector per variable.

The time column is found by name (``t``, ``time``, ``Time (s)``,
``time_s``, any case; a unit in the name, ``Time (ms)`` or ``t_ms``, or the
units row is honoured), or given; without one the sample rate is given.
Signals are named by their header (or label) and by position ``1``, ``2``,
… counted without the time column, so ``input="1", output="2"`` means the
same in a CSV and a MATLAB file.

Timing as loggers produce it: stamps jittered by up to 1 % of the sample
period are accepted and the record is placed on its nominal grid; epoch
stamps are referred to the first stamp; gaps and duplicated rows are
refused with their line, or filled by linear interpolation and removed on
request (the counts are reported).

:func:`analyze_measurement` runs the HOSIDF analysis of :mod:`hosidf` on
such a record and says where the numbers would lie: a drift of the output
(it leaks into every harmonic as a saw tooth), an f0 that differs from the
input's own frequency, an input that is not a clean sinusoid (beyond its
noise; a DC offset is reported, not counted), current saturation.  When
fs/f0 is not a whole number the per-period spectra come from a
least-squares harmonic fit (:func:`harmonic_least_squares`) instead of the
DFT; the result says which estimator ran.

:func:`tune_from_records` takes one record per feedforward gain (a folder
of experiments) and returns FF*, the zero-cost band and the gains to try
next.

The package holds one submodule per step: ``record`` (:class:`Measurement`), ``reading``
(text formats; MATLAB files and the fast CSV path in two private modules beside it),
``time_columns`` (the time column by name and unit, :data:`TIME_UNITS`, ``--time none``, a
given rate beside stamps), ``numbers`` (decimal and grouping marks), ``timing`` (jitter, gaps,
duplicates, epoch stamps, the nominal grid), ``analysis`` (:func:`analyze_measurement` and its
warnings: drift, not steady, f0 mismatch, input not a sinusoid, saturation, units) and
``sweep`` (:func:`tune_from_records`, :func:`ff_from_name`, :func:`read_manifest`); the
least-squares harmonic fit and the f0 estimate come from :mod:`shaketable_lab.hosidf` and are
re-exported here with every public name of the submodules.
"""

from shaketable_lab.hosidf.least_squares import estimate_frequency, harmonic_least_squares
from shaketable_lab.measurements.analysis import MeasuredAnalysis, analyze_measurement
from shaketable_lab.measurements.reading import read_measurement
from shaketable_lab.measurements.time_columns import TIME_UNITS
from shaketable_lab.measurements.record import Measurement
from shaketable_lab.measurements.sweep import (SweepResult, SweepRun, ff_from_name, read_manifest,
                                               tune_from_records)

__all__ = ["TIME_UNITS", "Measurement", "read_measurement", "estimate_frequency",
           "harmonic_least_squares", "MeasuredAnalysis", "analyze_measurement",
           "SweepRun", "SweepResult", "tune_from_records", "ff_from_name", "read_manifest"]
