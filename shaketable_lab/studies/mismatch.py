"""A wrong friction model and the error left after friction compensation.

* :func:`model_mismatch` — tune FF on the Coulomb model, then apply it to plants whose
  friction is viscous or Stribeck (:class:`MismatchCase` per plant).
* :func:`controller_comparison` — PD, PD + friction FF, and PD + friction FF +
  reference-acceleration FF :math:`K_f\\ddot r` on the same plant.

:data:`DEFAULT_NOISE_M` is the sensor noise every study runs with.
"""

from __future__ import annotations

from dataclasses import dataclass

from shaketable_lab.friction import Coulomb, Friction, Stribeck, Viscous
from shaketable_lab.hosidf import analyze_simulation
from shaketable_lab.simulation import SimulationResult, TrackingMetrics, simulate
from shaketable_lab.tuning import tune_feedforward

__all__ = ["MismatchCase", "model_mismatch", "controller_comparison"]


DEFAULT_NOISE_M = 1e-5
"""Sensor-noise amplitude of the studies, m (the book's ±10 µm, as in the reproduction)."""


@dataclass(frozen=True, eq=False)
class MismatchCase:
    """One plant friction under the Coulomb-tuned FF.

    Attributes
    ----------
    label : str
    friction : Friction
        The plant's true friction.
    ff_gain : float
        The FF applied (tuned on the Coulomb model), A.
    ff_own_optimum : float
        FF* that tuning on this plant itself would give, A.
    harmonics_off, harmonics_on : numpy.ndarray
        Harmonic amplitudes :math:`|\\bar Y(k\\omega_0)|` for k = 0…K with FF = 0 and with the applied FF, m.
    metrics_off, metrics_on : TrackingMetrics
    """

    label: str
    friction: Friction
    ff_gain: float
    ff_own_optimum: float
    harmonics_off: object
    harmonics_on: object
    metrics_off: TrackingMetrics
    metrics_on: TrackingMetrics

    def as_row(self) -> dict:
        """The case as a table row: FF, the third harmonic and the RMS error, off and on."""
        return {"plant friction": self.label, "FF applied (A)": self.ff_gain,
                "own FF* (A)": self.ff_own_optimum,
                "|Y3| FF=0 (µm)": 1e6 * self.harmonics_off[3],
                "|Y3| with FF (µm)": 1e6 * self.harmonics_on[3],
                "RMS error FF=0 (mm)": 1e3 * self.metrics_off.rms_error_m,
                "RMS error with FF (mm)": 1e3 * self.metrics_on.rms_error_m}


def model_mismatch(*, coulomb_a: float = 2.0, noise_m: float = DEFAULT_NOISE_M, seed: int = 7,
                   plants=None, harmonics: int = 10, stribeck_substeps: int = 2) -> list[MismatchCase]:
    """Apply the FF tuned on ``Coulomb(coulomb_a)`` to other friction laws.

    Parameters
    ----------
    coulomb_a : float
        Coulomb level of the design model, A.
    noise_m, seed : float, int
        Sensor noise and seed (shared by every run).
    plants : sequence of (str, Friction) or None
        The true frictions; default: the Coulomb model itself, Coulomb + viscous
        (b = 5 A·s/m) and Stribeck (F_s = 1.5 F_c, v_s = 5 mm/s).
    harmonics : int
        K of the analysis.
    stribeck_substeps : int
        RK4 sub-steps per sample for Stribeck friction (2 gives the
        harmonics of 20 to four digits, ten times faster).

    Returns
    -------
    list of MismatchCase
    """
    if plants is None:
        plants = [("Coulomb (the design model)", Coulomb(coulomb_a)),
                  ("Coulomb + viscous, b = 5 A·s/m", Viscous(coulomb_a, 5.0)),
                  ("Stribeck, F_s = 1.5 F_c, v_s = 5 mm/s", Stribeck(coulomb_a, 1.5 * coulomb_a, 5e-3))]
    kw = dict(noise_m=noise_m, seed=seed, stribeck_substeps=stribeck_substeps)
    design = tune_feedforward(friction=Coulomb(coulomb_a), ff_max=5 * coulomb_a, harmonics=harmonics, **kw)
    cases = []
    for label, friction in plants:
        own = design if friction == Coulomb(coulomb_a) else tune_feedforward(
            friction=friction, ff_max=5 * coulomb_a, harmonics=harmonics, **kw)
        off = simulate(ff_gain=0.0, friction=friction, **kw)
        on = simulate(ff_gain=design.ff_opt, friction=friction, **kw)
        cases.append(MismatchCase(label, friction, design.ff_opt, own.ff_opt,
                                  analyze_simulation(off, harmonics=harmonics).amplitude,
                                  analyze_simulation(on, harmonics=harmonics).amplitude,
                                  off.metrics(), on.metrics()))
    return cases


def controller_comparison(*, friction: Friction | None = None, noise_m: float = DEFAULT_NOISE_M,
                          seed: int = 7, ff_gain: float | None = None) -> dict[str, SimulationResult]:
    """PD, PD + friction FF, PD + friction FF + acceleration FF on one plant.

    Parameters
    ----------
    friction : Friction or None
        Default Coulomb(2).
    noise_m, seed : float, int
    ff_gain : float or None
        Friction FF; default: tuned by :func:`~shaketable_lab.tuning.tune_feedforward`.

    Returns
    -------
    dict
        ``{"PD": …, "PD + friction FF": …, "PD + friction FF + acceleration FF": …}``.
    """
    friction = Coulomb(2.0) if friction is None else friction
    kw = dict(friction=friction, noise_m=noise_m, seed=seed)
    if ff_gain is None:
        ff_gain = tune_feedforward(ff_max=5 * max(friction.coulomb_a, 1.0), **kw).ff_opt
    return {
        "PD": simulate(ff_gain=0.0, **kw),
        "PD + friction FF": simulate(ff_gain=ff_gain, **kw),
        "PD + friction FF + acceleration FF": simulate(ff_gain=ff_gain, acceleration_ff=True, **kw),
    }
