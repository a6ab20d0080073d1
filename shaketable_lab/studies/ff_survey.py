"""FF* across the map: the tuned optimum at several operating points and friction laws.

:func:`ff_optimum_survey` tunes :math:`FF^*` at each point :math:`(f_0, A)` for each friction
law and sets it beside :func:`~shaketable_lab.studies.predicted_ff_optimum`
(:class:`FFOptimum` per point): does the optimum move with the operating point?
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shaketable_lab import _validate
from shaketable_lab.friction import Coulomb, Friction, Stribeck, Viscous
from shaketable_lab.studies.friction_levels import predicted_ff_optimum
from shaketable_lab.studies.runs import default_periods
from shaketable_lab.tuning import tune_feedforward

__all__ = ["FFOptimum", "ff_optimum_survey"]


@dataclass(frozen=True)
class FFOptimum:
    """FF* at one operating point for one friction law (:func:`ff_optimum_survey`).

    Attributes
    ----------
    label : str
        Name of the friction law.
    friction : Friction
    f0_hz : float
        Excitation frequency, Hz.
    amplitude_m : float
        Reference amplitude, m.
    noise_m : float
        Sensor noise of the tuning runs, m.
    ff_opt : float
        FF* found by :func:`~shaketable_lab.tuning.tune_feedforward`, A.
    ff_predicted : float
        :func:`predicted_ff_optimum` at the same point (noise-free model), A.
    peak_velocity_m_s : float
        :math:`A\\omega_0`, m/s.
    """

    label: str
    friction: Friction
    f0_hz: float
    amplitude_m: float
    noise_m: float
    ff_opt: float
    ff_predicted: float
    peak_velocity_m_s: float

    def as_row(self) -> dict:
        """The result as a table row with units."""
        return {"friction": self.label, "f0 (Hz)": self.f0_hz, "A (mm)": 1e3 * self.amplitude_m,
                "A·ω0 (mm/s)": 1e3 * self.peak_velocity_m_s, "noise ± (µm)": 1e6 * self.noise_m,
                "FF* tuned (A)": self.ff_opt, "FF predicted (A)": self.ff_predicted}


def ff_optimum_survey(points=((1.0, 0.0025), (1.0, 0.01), (4.0, 0.0025), (1.0, 0.1), (10.0, 0.01)),
                      frictions=None, *, noise_m: float = 0.0, seed: int = 7, ff_max: float = 5.0,
                      harmonics: int = 10, periods: int | None = 4, coarse_points: int = 26,
                      refine_levels: int = 2, refine_points: int = 11,
                      stribeck_substeps: int = 2) -> list[FFOptimum]:
    """Tune FF* at several operating points for several friction laws.

    Parameters
    ----------
    points : sequence of (float, float)
        Operating points ``(f0_hz, amplitude_m)``.
    frictions : sequence of (str, Friction) or None
        Default: Coulomb F_c = 2 A; Coulomb + viscous b = 5 A·s/m; Stribeck
        F_s = 3 A, v_s = 5 mm/s.
    noise_m : float
        Sensor noise of the tuning runs, m (default 0: the friction alone
        decides; every harmonic is then significant).
    seed : int
        Noise seed.
    ff_max : float
        Upper end of the search, A.
    harmonics : int
        K of the analysis.
    periods : int or None
        Periods per tuning run; ``None``: :func:`default_periods`.
    coarse_points, refine_levels, refine_points : int
        Grid of :func:`~shaketable_lab.tuning.tune_feedforward` (default
        step 0.2 A, then two refinements to about 4 mA).
    stribeck_substeps : int
        RK4 sub-steps per sample for Stribeck friction.

    Returns
    -------
    list of FFOptimum
        Ordered by friction, then by point.
    """
    if frictions is None:
        frictions = [("Coulomb, F_c = 2 A", Coulomb(2.0)),
                     ("Coulomb + viscous, b = 5 A·s/m", Viscous(2.0, 5.0)),
                     ("Stribeck, F_s = 3 A, v_s = 5 mm/s", Stribeck(2.0, 3.0, 5e-3))]
    noise_m = _validate.nonnegative("noise_m", noise_m)
    found = []
    for label, friction in frictions:
        for f0, amp in points:
            n_per = default_periods(f0) if periods is None else periods
            res = tune_feedforward(ff_max=ff_max, coarse_points=coarse_points,
                                   refine_levels=refine_levels, refine_points=refine_points,
                                   harmonics=harmonics, friction=friction, f0_hz=float(f0),
                                   amplitude_m=float(amp), periods=n_per, noise_m=noise_m, seed=seed,
                                   stribeck_substeps=stribeck_substeps)
            pred = predicted_ff_optimum(friction, amplitude_m=float(amp), f0_hz=float(f0),
                                        harmonics=harmonics, ff_max=ff_max)
            found.append(FFOptimum(label, friction, float(f0), float(amp), noise_m, res.ff_opt,
                                   pred, float(amp) * 2.0 * math.pi * float(f0)))
    return found
