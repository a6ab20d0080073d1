"""Chapter 13 (a real table): the reference answers of its exercises.

The chapter's studies live in :mod:`shaketable_lab.studies.real_table`; the answers here are
computed from them, so the chapter, the hidden checks and the worked solutions share one
computation.  The tolerances admit the hand formula the chapter derives where it is a good
approximation.
"""

from __future__ import annotations

import math

from shaketable_lab.course import exercise
from shaketable_lab.friction.experiments import presliding
from shaketable_lab.model.control_design import PAPER_GAINS, derivative_filter_coefficient
from shaketable_lab.model.sampled_loop import largest_stable_delay
from shaketable_lab.simulation import simulate
from shaketable_lab.studies.real_table import (_F_C, _FS, EDGE, FILTER_TARGET_A, PRESET, _q,
                                               envelope, filter_cutoff_for_kick, hidden_optimum)

__all__ = []


# --------------------------------------------------------------------------- exercises

CATALOGUE_LINES = (500, 1000, 2048, 4096, 8192)
"""Encoder line counts of exercise 13.11 (read in quadrature on the preset's lead screw)."""


def _count_m(lines: int) -> float:
    """One quadrature count of a ``lines``-line encoder on the preset's screw, m."""
    return PRESET.plant.screw_pitch_m_per_rev / (4 * lines)


@exercise("13.1", title="One count of a coarser encoder", unit="µm", rtol=0.005,
          tier="understand",
          hint="Lines read in quadrature give 4 counts per line; the screw advances P_b per "
               "revolution.",
          slips={"that counts lines; quadrature decoding gives four counts per line":
                 lambda: 1e6 * 4 * _count_m(1000)})
def _count():
    return 1e6 * _count_m(1000)


@exercise("13.2", title="The quantisation noise", unit="µm", rtol=0.01, tier="understand",
          hint="An error spread uniformly over one count, from −q/2 to q/2: its variance is "
               "∫e² de / q over that interval.",
          slips={"that is the 2048-line encoder of the text; the exercise asks for 1000 lines":
                 lambda: 1e6 * PRESET.encoder_resolution_m / math.sqrt(12.0),
                 "that is the largest error, q/2, not its RMS": lambda: 1e6 * _count_m(1000) / 2})
def _quantisation_rms():
    return 1e6 * _count_m(1000) / math.sqrt(12.0)


@exercise("13.3", title="The largest amplitude at 5 Hz", unit="mm", rtol=0.01, tier="understand",
          hint="The acceleration of A·sin(ωt) peaks at A·ω²; the limit is 2.5 g with "
               "g = 9.80665 m/s².")
def _amplitude_5hz():
    return 1e3 * float(envelope([5.0])["acceleration"][0])


@exercise("13.4", title="One count through the D term at 2 kHz", unit="A", rtol=0.02,
          tier="understand",
          hint="One count steps the error by q; the backward difference divides by the sample "
               "time; the current is K_D times that.",
          slips={"that is the 10 kHz controller of the text; the exercise runs at 2 kHz":
                 lambda: PAPER_GAINS.K_D * PRESET.encoder_resolution_m * _FS})
def _kick_per_count():
    return PAPER_GAINS.K_D * PRESET.encoder_resolution_m * 2_000.0


@exercise("13.5", title="A cutoff for a tighter kick", unit="Hz", rtol=0.05, tier="design",
          hint="With the filter the jump is K_D(1 − α)q·f_s, α = exp(−2π f_c/f_s); set it equal "
               "to the allowed kick and solve for f_c.",
          slips={"that is the text's 0.1 A design; the exercise allows 0.05 A":
                 lambda: filter_cutoff_for_kick(FILTER_TARGET_A)})
def _cutoff():
    return filter_cutoff_for_kick(0.05)


@exercise("13.6", title="The largest stable delay", unit="samples", rtol=0.02, tier="understand",
          hint="Estimate it from the phase margin and the crossover frequency of "
               "(K_D s + K_P)/(K_f s²), then check it on the sampled loop.")
def _largest_delay():
    return largest_stable_delay()


@exercise("13.7", title="Presliding at 1 A", unit="µm", rtol=0.03, tier="understand",
          hint="Integrate dz/dx = 1 − σ0 z/F_s from z = 0 (v ≪ v_s, so g ≈ F_s) and set σ0 z = F; "
               "the linear spring x = F/σ0 is too crude here.")
def _presliding_1a():
    run = presliding(peak_force_a=1.0, reverse=False)
    return 1e6 * float(run.displacement_m.max())


@exercise("13.8", title="Clipped at the edge", unit="%", rtol=0.05, tier="understand",
          hint="Run the preset at the edge point and count the samples at ±15 A, in percent.")
def _clipped_edge():
    return 100.0 * simulate(table="stii", ff_gain=_F_C, **EDGE).current_clipped_fraction


@exercise("13.9", title="FF* of mystery table 13", unit="A", rtol=0.04, tier="design",
          hint="Bracket the minimum of J first (raise FF from 0 until J rises), then narrow the "
               "bracket; a coarse grid point alone is not close enough.")
def _mystery_ff():
    return hidden_optimum()["ff_opt"]


@exercise("13.10", title="The filtered derivative, written once", unit="A", rtol=0.01,
          tier="implement",
          hint="Run d_k = α d_(k−1) + (1 − α)(e_k − e_(k−1)) f_s on an error that steps by one count "
               "at k = 0; the current is K_D d_k.",
          slips={"that is the jump at the count itself (k = 0); the exercise asks 1 ms later":
                 lambda: PAPER_GAINS.K_D * (1 - derivative_filter_coefficient(_FS, 300.0))
                 * _q() * _FS})
def _filtered_count():
    alpha = derivative_filter_coefficient(_FS, 300.0)
    return PAPER_GAINS.K_D * (1 - alpha) * alpha ** 10 * _q() * _FS


@exercise("13.11", title="An encoder for a 1 A kick", kind="choice",
          choices=tuple(str(n) for n in CATALOGUE_LINES), tier="design",
          hint="The unfiltered kick K_D q f_s is inversely proportional to the line count.")
def _encoder_choice():
    ok = [n for n in CATALOGUE_LINES if PAPER_GAINS.K_D * _count_m(n) * _FS <= 1.0]
    return str(min(ok))
