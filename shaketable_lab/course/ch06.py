"""Chapter 6 (harmonics in noise): reference answers of the exercises."""

import numpy as np

from shaketable_lab import hosidf
from shaketable_lab.course import exercise
from shaketable_lab.model.control_design import PAPER_GAINS
from shaketable_lab.simulation import simulate

__all__: list[str] = []

_ETA_CHOICES = ("0.9", "0.95", "0.99", "0.999")
"""The confidence levels Exercise 6.7 chooses from."""

_DETECT_M = 1.2e-7
"""Exercise 6.10: the third harmonic, m, that a record of ±0.1 mm noise must detect."""


@exercise("6.1", title="The F threshold for five periods at η = 0.99", unit="", rtol=0.005,
          tier="understand",
          hint="Eq. 8 uses the η-quantile of F with 2 and 2(N − 1) degrees of freedom; "
               "for 2 numerator degrees of freedom it has a closed form.")
def _f_critical():
    return hosidf.f_critical(0.99, 5)


@exercise("6.2", title="False alarms on the linear plant at η = 0.85", unit="", rtol=0.05,
          tier="understand",
          hint="Every flagged bin k = 2…10 of the linear plant is a false alarm: count them over the "
               "100 records of seeds 0…99 (one seed a record) and divide by the number of bins.",
          slips={"that is 1 − η, what a calibrated test would flag; count the flags in the records":
                 lambda: 0.15})
def _flagged_linear_plant():
    return hosidf.closed_loop_calibration((0.85,), seeds=range(100))[0][1]


@exercise("6.3", title="How much the floor rises with a filtered derivative", unit="", rtol=0.01,
          tier="understand",
          hint="Predict what Eq. 4 reads on average at k = 10 and at k = 2 for the loop whose "
               "derivative is filtered at 400 Hz, leakage across the period edges included.",
          slips={"that is the ratio of the unfiltered loop; the exercise filters the derivative":
                 lambda: float(hosidf.closed_loop_noise_floor(10, noise_m=1e-4, n_periods=9)
                               .eq4_sigma_m[10]
                               / hosidf.closed_loop_noise_floor(10, noise_m=1e-4, n_periods=9)
                               .eq4_sigma_m[2])})
def _floor_ratio():
    p = hosidf.closed_loop_noise_floor(10, noise_m=1e-4, n_periods=9, derivative_cutoff_hz=400.0)
    return float(p.eq4_sigma_m[10] / p.eq4_sigma_m[2])


@exercise("6.4", title="The floor at k = 12 from the sensitivity alone", unit="m", rtol=0.02,
          tier="understand",
          hint="A white noise of variance a²/3 gives single-sided bins of variance 4σ_n²/P per "
               "period; the loop multiplies them by |S(jkω0)|, and averaging N periods divides "
               "the variance by N.")
def _floor_k12():
    g = PAPER_GAINS
    s = 2j * np.pi * 12.0
    sensitivity = abs(g.K_f * s**2 / (g.K_f * s**2 + g.K_D * s + g.K_P))  # the continuous loop's S
    return float(sensitivity * 2.0 * (5e-5 / np.sqrt(3.0)) / np.sqrt(10_000 * 9))


@exercise("6.5", title="Significant without noise at 1.6 Hz", kind="set", tier="understand",
          hint="Run FF = F_c = 2 A at f0 = 1.6 Hz with no noise and look at which harmonics k >= 2 "
               "pass Eq. 8; ask where the reversal falls relative to the samples, and what the "
               "scatter of a period-to-period identical residual is.")
def _noise_free_set():
    a = hosidf.analyze_simulation(simulate(ff_gain=2.0, f0_hz=1.6, noise_m=0.0))
    return {int(k) for k in np.nonzero(a.significant[2:])[0] + 2}


@exercise("6.6", title="Conservative or liberal at k = 6?", kind="choice", tier="understand",
          choices=("conservative", "calibrated", "liberal"),
          hint="Compare what Eq. 4 reads at k = 6 with the true variance of the mean over many "
               "seeds: which is larger, and what does that do to the ratio of Eq. 8?")
def _conservative():
    p = hosidf.closed_loop_noise_floor(10, noise_m=1e-4, n_periods=9)
    inflation = float(p.variance_inflation[6])
    if inflation > 1.1:
        return "conservative"
    return "liberal" if inflation < 0.9 else "calibrated"


def _eta_meets_spec(eta: float) -> bool:
    """Exercise 6.7's specification: nominal false alarms <= 2 %, amplitude threshold <= 1.35× η = 0.95's."""
    price = np.sqrt(hosidf.f_critical(eta, 9) / hosidf.f_critical(0.95, 9))
    return (1.0 - eta) <= 0.02 + 1e-12 and price <= 1.35


@exercise("6.7", title="Choose the confidence level", kind="choice", tier="design",
          choices=_ETA_CHOICES,
          hint="For each η the nominal false-alarm rate is 1 − η, and a harmonic must exceed "
               "√F^η times its floor: compare √F^η with its value at η = 0.95 for N = 9.")
def _eta_choice():
    ok = [c for c in _ETA_CHOICES if _eta_meets_spec(float(c))]
    if len(ok) != 1:
        raise RuntimeError(f"Exercise 6.7 needs exactly one admissible η, found {ok}")
    return ok[0]


@exercise("6.8", title="More periods at k = 2", unit="", rtol=0.02, tier="understand",
          hint="Write what Eq. 4 reads on average with the neighbours' covariance, V/N − 2 Re c/N², "
               "for N = 4 and N = 19 at k = 2, and take the ratio of the square roots.",
          slips={"that is √(19/4), the ratio of independent periods; at k = 2 the neighbours "
                 "share the leakage": lambda: float(np.sqrt(19 / 4)),
                 "that is σ(N = 19)/σ(N = 4); the exercise asks for σ(N = 4)/σ(N = 19)":
                 lambda: 1.0 / _more_periods()})
def _more_periods():
    f4 = hosidf.closed_loop_noise_floor(10, n_periods=4)
    f19 = hosidf.closed_loop_noise_floor(10, n_periods=19)
    return float(f4.eq4_sigma_m[2] / f19.eq4_sigma_m[2])


@exercise("6.9", title="The leakage covariance, built yourself", unit="", rtol=0.02,
          tier="implement",
          hint="From the sampled loop's impulse response s[l], form g_k[m] for one period, then "
               "V_k = σ_n² Σ|g_k|² and c_k = σ_n² Σ g_k[m] conj(g_k[m − P]); the inflation is "
               "what Eq. 4 reads on average divided by the true variance of the mean, for N = 5.",
          slips={"that is the inflation for N = 9, the chapter's record; the exercise asks N = 5":
                 lambda: float(hosidf.closed_loop_noise_floor(10, n_periods=9).variance_inflation[2])})
def _inflation_n5():
    return float(hosidf.closed_loop_noise_floor(10, n_periods=5).variance_inflation[2])


def _threshold_k3_m(n_periods: int, which: str = "eq4_sigma_m") -> float:
    p = hosidf.closed_loop_noise_floor(3, noise_m=1e-4, n_periods=n_periods)
    return float(np.sqrt(hosidf.f_critical(0.95, n_periods)) * getattr(p, which)[3])


def _shortest_record(which: str = "eq4_sigma_m") -> int:
    for n in range(2, 101):
        if _threshold_k3_m(n, which) < _DETECT_M:
            return n
    raise RuntimeError("no record length up to 100 periods meets Exercise 6.10's specification")


@exercise("6.10", title="Choose the record length", unit="periods", rtol=0.0, atol=0.01,
          tier="design",
          hint="The detection threshold of Eq. 8 is √F^η times what Eq. 4 reads, and both change "
               "with N; at k = 3 what Eq. 4 reads is set by the leakage, not by |S| alone.",
          slips={"that is the record length by the loop-shaped white-noise floor (or by the true "
                 "spread of the mean); Eq. 8 divides by what Eq. 4 reads, leakage included":
                 lambda: _shortest_record("periodic_sigma_m")})
def _record_length():
    return _shortest_record()
