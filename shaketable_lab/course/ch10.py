"""Chapter 10 (beyond the paper): reference answers of the exercises.

Every reference is computed by the library — the simulator for measured
quantities, :mod:`shaketable_lab.theory` for the stick threshold — with the
settings the exercise states.
"""

from __future__ import annotations

import numpy as np

from shaketable_lab import studies, theory
from shaketable_lab.course import exercise
from shaketable_lab.friction import Coulomb, NoFriction, Stribeck, Viscous
from shaketable_lab.hosidf import analyze_simulation
from shaketable_lab.simulation import simulate, simulate_batch
from shaketable_lab.tuning import hosidf_cost

__all__: list[str] = []

NOISE_M = 1e-5
SEED = 7
STRIBECK = Stribeck(2.0, 3.0, 5e-3)


def _linear_run(f0_hz, amplitude_m=0.05):
    return simulate(friction=NoFriction(), f0_hz=f0_hz, amplitude_m=amplitude_m, periods=10)


@exercise("10.1", title="The linear error at 2 Hz, 5 cm", unit="mm", rtol=0.02, tier="understand",
          hint="Without friction the error is the reference through the loop's sensitivity "
               "S(s); the RMS of a sinusoid is its amplitude over √2.",
          slips={"that is the error's amplitude; the exercise asks for its RMS":
                 lambda: np.sqrt(2.0) * 1e3 * _linear_run(2.0).metrics().rms_error_m})
def _linear_error_2hz():
    return 1e3 * _linear_run(2.0).metrics().rms_error_m


@exercise("10.2", title="What the acceleration feedforward leaves at ±20 µm", unit="µm",
          rtol=0.05, tier="understand",
          hint="The parts of the chapter's remainder scale differently with the noise: one is "
               "proportional to it, one does not depend on it; they add roughly in quadrature.",
          slips={"that is the chapter's ±10 µm case; the exercise asks for ±20 µm":
                 lambda: 1e6 * simulate(ff_gain=2.0, acceleration_ff=True, noise_m=NOISE_M,
                                        seed=SEED).metrics().rms_error_m})
def _acceleration_ff_rms():
    run = simulate(ff_gain=2.0, acceleration_ff=True, noise_m=2 * NOISE_M, seed=SEED)
    return 1e6 * run.metrics().rms_error_m


@exercise("10.3", title="Stick threshold amplitude at 2 Hz", unit="cm", rtol=0.02, tier="understand",
          hint="The PD-only stage sticks while F_c > K_f·A·ω0²/2; solve for A at f0 = 2 Hz.")
def _stick_threshold_amplitude():
    return 100.0 * 2.0 / theory.stick_threshold_a(amplitude_m=1.0, f0_hz=2.0)


@exercise("10.4", title="J at 0.25 Hz and 1 cm", unit="", rtol=0.05, tier="understand",
          hint="Eq. 7 on the harmonic analysis of one run with the map's settings: 4 periods, "
               "±10 µm of noise, seed 7.")
def _cost_low_frequency():
    run = simulate(ff_gain=2.0, f0_hz=0.25, amplitude_m=0.01, periods=4, noise_m=NOISE_M, seed=SEED)
    return hosidf_cost(analyze_simulation(run))


def _viscous_changes():
    """|ΔY_k|, m, k = 0…10, between Viscous(2, 5) and Coulomb(2) at FF = 2 A (1 Hz, 10 cm, noise-free)."""
    batch = simulate_batch([2.0, 2.0], [Coulomb(2.0), Viscous(2.0, 5.0)], store=("y",))
    amp = analyze_simulation(batch).amplitude
    return np.abs(amp[1] - amp[0])


@exercise("10.5", title="Why the viscous term stays in Y1", kind="choice",
          choices=("sinusoidal", "odd", "cancelled"), tier="understand",
          hint="Compare |Y_k| of Coulomb(2) and Viscous(2, 5) at FF = 2 A: which k changes, and by "
               "how many micrometres?")
def _viscous_reason():
    d = _viscous_changes()
    if d[1] > 10.0 * d[2:].max():
        return "sinusoidal"
    if d[3::2].max() > d[2::2].max():
        return "odd"
    return "cancelled"


@exercise("10.6", title="Which harmonics the Stribeck dip raises", kind="set", tier="understand",
          hint="Compare |Y_k|, k = 2…10, of Stribeck(2, 3, 5e-3) and Coulomb(2) at FF = 2 A, "
               "1 Hz, 1 cm, noise-free; keep the k where Stribeck's is more than 10 times larger.")
def _stribeck_harmonics():
    batch = simulate_batch([2.0, 2.0], [Coulomb(2.0), STRIBECK], amplitude_m=0.01, periods=4,
                           stribeck_substeps=2, store=("y",))
    amp = analyze_simulation(batch).amplitude
    k = np.arange(amp.shape[-1])
    raised = (amp[1] > 10.0 * amp[0]) & (k >= 2)
    return {int(v) for v in k[raised]}


@exercise("10.7", title="FF* under Stribeck friction at 2 Hz, 5 mm", unit="A", rtol=0.03,
          tier="design",
          hint="The Stribeck levels depend on the peak velocity A·ω0 only: find the survey's "
               "points with the same A·ω0 — then confirm with a noise-free tuning.")
def _stribeck_optimum():
    from shaketable_lab.studies import ff_optimum_survey

    found = ff_optimum_survey(points=((2.0, 0.005),), frictions=[("Stribeck", STRIBECK)])
    return found[0].ff_opt


def _structure_runs():
    """RMS error, m, of the three feedforward structures at 10 Hz, 1 cm (±10 µm, seed 7)."""
    kw = dict(f0_hz=10.0, amplitude_m=0.01, noise_m=NOISE_M, seed=SEED)
    return {"friction": simulate(ff_gain=2.0, **kw).metrics().rms_error_m,
            "acceleration": simulate(ff_gain=0.0, acceleration_ff=True, **kw).metrics().rms_error_m,
            "both": simulate(ff_gain=2.0, acceleration_ff=True, **kw).metrics().rms_error_m}


@exercise("10.8", title="A 10 Hz test", kind="choice", choices=("friction", "acceleration", "both"),
          tier="design",
          hint="At 10 Hz the loop lags: ask which part of the error equation each feedforward "
               "removes, and what each leaves.")
def _structure_10hz():
    runs = _structure_runs()
    return min(runs, key=runs.get)


@exercise("10.9", title="The effective level by quadrature", unit="A", rtol=0.01,
          tier="implement",
          hint="The ratio of two Fourier coefficients at k = 3 over one period: the friction law "
               "evaluated along the reference velocity, and the square wave sgn(cos θ).",
          slips={"that is the Coulomb level; at this peak velocity the Stribeck dip raises it":
                 lambda: 2.0})
def _effective_level_5mm():
    return float(studies.effective_friction_levels(STRIBECK, amplitude_m=0.005,
                                                   follow_loop=False)[3].real)


@exercise("10.10", title="A test amplitude above the dither", unit="mm", rtol=0.01, tier="design",
          hint="The noise through the D term dithers the velocity by ±W = K_D a/K_f; set the "
               "peak velocity A·ω0 to ten times that.",
          slips={"that is the velocity's standard deviation W/√6, not its bound W":
                 lambda: 1e3 * 10.0 * studies.velocity_dither_m_s(NOISE_M) / np.sqrt(6.0)
                 / (2 * np.pi * 0.5)})
def _amplitude_above_dither():
    return 1e3 * 10.0 * studies.velocity_dither_m_s(NOISE_M) / (2 * np.pi * 0.5)
