"""Chapter 12 (replaying an earthquake): reference answers of the exercises."""

from functools import lru_cache

import numpy as np

from shaketable_lab import Viscous
from shaketable_lab.course import exercise
from shaketable_lab.earthquakes import compare_controllers, spectrum_ratio_study, table_command
from shaketable_lab.earthquakes.ground_motion import G, el_centro_1940
from shaketable_lab.earthquakes.response_spectra import response_spectrum
from shaketable_lab.model.control_design import PAPER_GAINS
from shaketable_lab.model.plant import PAPER_PLANT

__all__: list[str] = []

MISMATCH = dict(friction=Viscous(2.5, 5.0), noise_m=1e-5, derivative_cutoff_hz=200.0, seed=1)
"""The chapter's mismatched table: 2.5 A Coulomb + viscous friction that a 2 A FF underestimates, noise, filtered D."""


@lru_cache(maxsize=2)
def mismatch_results(noise_m: float = MISMATCH["noise_m"]):
    """The four controllers on the fit-stroke El Centro command, mismatched table (cached).

    Parameters
    ----------
    noise_m : float
        Sensor noise, m (the chapter's default, or 0 to see the friction spikes alone).
    """
    options = {**MISMATCH, "noise_m": noise_m}
    return compare_controllers(table_command(el_centro_1940(), fit_stroke=True), ff_gain=2.0,
                               ilc_iterations=6, **options)


STUDY = dict(pga_g=(0.05, 0.1, 0.2, 0.3), frictions_a=(1.0, 2.0, 3.0), seed=0)
"""The chapter's PGA × friction study of one synthetic motion."""


@lru_cache(maxsize=2)
def ratio_study(ff_gain: float = 0.0):
    """Worst spectrum ratios of the chapter's synthetic motion over PGA and friction (cached).

    Parameters
    ----------
    ff_gain : float
        Friction feedforward, A (0: PD alone).
    """
    return spectrum_ratio_study(ff_gain=ff_gain, **STUDY)


@exercise("12.1", title="El Centro's peak velocity at full scale", unit="m/s", rtol=0.02,
          tier="understand",
          hint="The corrected command carries its own velocity; read its largest magnitude at "
               "scale 1.",
          slips={"that is the peak velocity of the stroke-fitted command; the exercise asks for "
                 "scale 1": lambda: table_command(el_centro_1940(), fit_stroke=True).peak_velocity_m_s})
def _full_scale_velocity():
    return table_command(el_centro_1940(), scale=1.0).peak_velocity_m_s


@exercise("12.2", title="A scale with a 25 % margin", rtol=0.01, tier="design",
          hint="The displacement is linear in the scale: the allowed peak over the full-scale peak.",
          slips={"that is the text's 10 % margin; the exercise keeps 25 % of the stroke free":
                 lambda: table_command(el_centro_1940(), fit_stroke=True).scale,
                 "that uses the whole stroke, without the margin":
                 lambda: table_command(el_centro_1940(), fit_stroke=True, stroke_fraction=1.0).scale})
def _margin_scale():
    return table_command(el_centro_1940(), fit_stroke=True, stroke_fraction=0.75).scale


@exercise("12.3", title="PSA at 1 s", unit="g", rtol=0.01, tier="understand",
          hint="The spectrum at a single period: the peak of a 5 %-damped oscillator's response "
               "times ω_n², in g.")
def _psa_1s():
    return float(response_spectrum(el_centro_1940(), None, [1.0], damping=0.05).psa_g[0])


@exercise("12.4", title="Drift of a 0.001 g offset", unit="m", rtol=0.01, tier="understand",
          hint="Integrate a constant twice from rest: ε t²/2, with ε in m/s².")
def _drift():
    m = el_centro_1940()
    return 0.5 * 0.001 * G * m.duration_s ** 2


@exercise("12.5", title="The friction step at a reversal", unit="g", rtol=0.01, tier="understand",
          hint="Friction changes from +F_c to −F_c; divide the step by K_f and by g.",
          slips={"that is half the step: friction changes from +F_c to −F_c":
                 lambda: 2.0 / PAPER_GAINS.K_f / G})
def _friction_step():
    return 2 * 2.0 / PAPER_GAINS.K_f / G


def _command_peak_ratio(time_scale: float) -> float:
    """Peak command acceleration played ``time_scale`` times slower over the same at real time."""
    m = el_centro_1940()
    return (table_command(m, scale=0.5, time_scale=time_scale).peak_acceleration_g
            / table_command(m, scale=0.5).peak_acceleration_g)


@exercise("12.6", title="Similitude", rtol=0.02, tier="understand",
          hint="Playing λ times slower keeps the displacement: velocity ÷ λ, acceleration ÷ λ². "
               "The baseline filter's corner does not stretch with the record.",
          slips={"that is the velocity's factor, 1/λ; the acceleration is differentiated once more":
                 lambda: 1 / 2.0,
                 "that is the factor for a record played twice as fast":
                 lambda: 1 / _command_peak_ratio(2.0)})
def _similitude():
    # the command's peak acceleration (what the table is asked for, after the 0.1 Hz baseline
    # correction, whose corner stays fixed in played time): 1/λ² within about 1 %
    return _command_peak_ratio(2.0)


@exercise("12.7", title="The largest |1 − T(jω)|", rtol=0.01, tier="understand",
          hint="1 − T = K_f s²/(K_f s² + K_D s + K_P); evaluate on a fine grid of frequencies.")
def _sup_sensitivity():
    f = np.geomspace(0.01, 1e4, 20001)
    s = 2j * np.pi * f
    g = PAPER_GAINS
    return float(np.max(np.abs(g.K_f * s**2 / (g.K_f * s**2 + g.K_D * s + g.K_P))))


@exercise("12.8", title="Which controller meets the target spectrum best", kind="choice",
          choices=("pd", "friction-ff", "friction-ff+acceleration", "ilc"), tier="understand",
          hint="Compare the ratio ranges in the table: the one closest to 1 on both sides.")
def _best_controller():
    res = mismatch_results()
    return min(res, key=lambda k: max(abs(np.log(v)) for v in res[k].ratio_range()))


@lru_cache(maxsize=2)
def beyond_study(frictions_a=(4.0,), pga_g=(0.05,)):
    """The chapter's study at friction levels and PGAs outside its table (cached).

    Parameters
    ----------
    frictions_a, pga_g : tuple of float
        Coulomb levels, A, and PGAs, g.
    """
    return spectrum_ratio_study(pga_g=pga_g, frictions_a=frictions_a, seed=STUDY["seed"])


@exercise("12.9", title="More friction than the table shows", rtol=0.02, tier="understand",
          hint="Play the same synthetic motion (seed 0) at 0.05 g on a table with 4 A of Coulomb "
               "friction, PD alone, and take the worst ratio in 0.1–2 s.",
          slips={"that is the 3 A table of the study; the exercise asks for 4 A":
                 lambda: float(ratio_study().ratio_max[list(STUDY["frictions_a"]).index(3.0),
                                                       list(STUDY["pga_g"]).index(0.05)])})
def _worst_case():
    return float(beyond_study().ratio_max[0, 0])


@exercise("12.10", title="Where compensation overshoots", rtol=0.02, tier="understand",
          hint="The same study with the 2 A feedforward: the row of F_c = 1 A at PGA 0.05 g.")
def _overcompensated():
    st = ratio_study(2.0)
    return float(st.ratio_max[list(st.frictions_a).index(1.0), list(st.pga_g).index(0.05)])


@exercise("12.11", title="The Nigam–Jennings step, written once", unit="g", rtol=0.005,
          tier="implement",
          hint="One matrix exponential of the state matrix augmented by the input and its slope "
               "gives Φ and the two load vectors; step the state through the record and keep the "
               "largest |u|.",
          slips={"that is the 2 %-damped value; the exercise asks for 5 %":
                 lambda: float(response_spectrum(el_centro_1940(), None, [1.5],
                                                 damping=0.02).psa_g[0])})
def _psa_1p5s():
    return float(response_spectrum(el_centro_1940(), None, [1.5], damping=0.05).psa_g[0])


PAYLOAD_PLAY = dict(scale=0.36, time_scale=0.6)
"""El Centro at its full intensity by similitude: scale λ², time compressed by λ = 0.6."""


def _heaviest_specimen(current_a: float) -> float:
    """Heaviest specimen, kg, whose K_f|a| + F_c stays within ``current_a`` on the payload command.

    K_f = M_t P_b / K_t (Eq. 10) is proportional to the moving mass M_t; the friction is the
    command check's Coulomb 2 A.
    """
    a = table_command(el_centro_1940(), **PAYLOAD_PLAY).peak_acceleration_g * G
    kf_per_kg = PAPER_PLANT.K_f / PAPER_PLANT.total_mass_kg
    return (current_a - 2.0) / (kf_per_kg * a) - PAPER_PLANT.total_mass_kg


@exercise("12.12", title="The heaviest specimen at full intensity", unit="kg", rtol=0.02,
          tier="design",
          hint="K_f grows in proportion to the moving mass (Eq. 10); the current must cover K_f|a| "
               "plus the 2 A of friction.",
          slips={"that is the whole moving mass; the exercise asks for the specimen alone":
                 lambda: _heaviest_specimen(15.0) + PAPER_PLANT.total_mass_kg,
                 "that leaves no current for friction: K_f|a| + F_s must stay within 15 A":
                 lambda: _heaviest_specimen(17.0)})
def _payload():
    return _heaviest_specimen(15.0)
