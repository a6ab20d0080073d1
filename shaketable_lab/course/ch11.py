"""Chapter 11 (the interactive lab): reference answers of the exercises.

The lab's defaults are :class:`~shaketable_lab.widgets.model.LabSettings`; every reference
is computed with the same model the lab runs, so a student who reads the lab's controls and
one who writes the loop with ``simulate`` reach the same number.
"""

from scipy.optimize import brentq

from shaketable_lab.course import exercise
from shaketable_lab.simulation import simulate
from shaketable_lab.widgets.model import LabModel, LabSettings

__all__: list[str] = []

CURRENT_BUDGET_A = 5.0
"""Exercise 11.5: the RMS current the derivative filter must keep within, A."""

BAND_WIDTH_A = 0.01
"""Exercise 11.6: the widest zero-cost band accepted, A."""


def _rms_current(cutoff_hz: float) -> float:
    s = LabSettings(noise_m=1e-4, derivative_cutoff_hz=float(cutoff_hz))
    return simulate(ff_gain=2.0, **s.simulation_kwargs()).metrics().rms_current_a


@exercise("11.5", title="A derivative filter for a current budget", unit="Hz", rtol=0.03,
          tier="design",
          hint="The filtered D term passes less noise the lower its cutoff; find where the RMS "
               "current crosses the budget, not a value on the lab's default list.")
def _cutoff_for_budget():
    return brentq(lambda fc: _rms_current(fc) - CURRENT_BUDGET_A, 50.0, 500.0, xtol=0.5)


@exercise("11.6", title="Enough periods for a sharp optimum", rtol=0.0, atol=1e-9, tier="design",
          hint="With a strict test few periods leave a wide band of J = 0 around the optimum; "
               "tune at a growing number of periods and read the band's width each time.")
def _periods_for_band():
    for periods in range(3, 21):
        band = LabModel(LabSettings(periods=periods, eta=0.999)).tune().band
        if band is None or band[1] - band[0] < BAND_WIDTH_A:
            return float(periods)
    raise RuntimeError("no number of periods up to 20 gives the band")


@exercise("11.7", title="J(FF) written yourself", rtol=1e-3, tier="implement",
          hint="Run the loop, cut the output into periods after the first, take one spectrum "
               "per period, test each harmonic with Eq. 8 and sum the significant ones as Eq. 7 "
               "does, divided by the fundamental.")
def _cost_at_1_3():
    return LabModel(LabSettings()).evaluate(1.3, with_curve=False).cost
