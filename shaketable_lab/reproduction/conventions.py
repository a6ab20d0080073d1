"""Readings of the paper's units and wiring that move FF*: the FF* = 21 convention study.

Each :class:`Convention` names how the friction and the feedforward reach
the current junction; :func:`ff_conventions` predicts FF* in closed form
(friction factor over feedforward factor) and, optionally, tunes a model
with the mismatch built in.  None gives 21; the closest, feedforward
injected as an acceleration into the 2π plant, gives :math:`F_c/K_f = 23.7`.
"""

from __future__ import annotations

from dataclasses import dataclass

from shaketable_lab.friction import Coulomb, Friction, Viscous
from shaketable_lab.model.control_design import design_pd
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters
from shaketable_lab.tuning import tune_feedforward

__all__ = ["Convention", "ff_conventions"]


@dataclass(frozen=True)
class Convention:
    """One reading of the paper's units and loop structure.

    Attributes
    ----------
    name : str
        Short description.
    friction_to_current : float
        Multiplier from the stated friction value (2) to amperes at the current junction.
    ff_to_current : float
        Multiplier from the FF value to amperes at the current junction.
    ff_predicted : float
        FF* predicted in closed form: 2·friction_to_current/ff_to_current
        (FF cancels friction when both reach the junction as equal currents).
    ff_simulated : float or None
        FF* found by :func:`~shaketable_lab.tuning.tune_feedforward` with the
        mismatch built into the model, converted back to the convention's units.
    note : str
    rescaling : bool
        True when the simulated row only rescales the consistent model (a
        friction level or an FF unit multiplied by a constant): its simulated
        FF* equals the predicted one *by construction* and tests nothing but
        the tuning's accuracy.  False for the rows that change the loop itself
        (noise, the 2π plant, position in cm, a viscous law).
    """

    name: str
    friction_to_current: float
    ff_to_current: float
    ff_predicted: float
    ff_simulated: float | None
    note: str
    rescaling: bool = False

    def as_row(self) -> dict:
        """The convention as a table row (for :func:`markdown_table`)."""
        kind = ("rescaling (= predicted by construction)" if self.rescaling
                else "independent check" if self.ff_simulated is not None else "not simulated")
        return {"convention": self.name, "FF* predicted": self.ff_predicted,
                "FF* simulated": self.ff_simulated, "simulated row is": kind, "note": self.note}


def _tuned_ff_current(friction: Friction, plant=PAPER_PLANT, amplitude_m=0.1, noise_m=0.0,
                      ff_max=None, **kw) -> float:
    """FF* in amperes found by the tuning for a model with the given friction."""
    gains = design_pd(plant=plant)
    if ff_max is None:
        ff_max = max(3.0 * friction.coulomb_a, 1e-3)
    res = tune_feedforward(friction=friction, plant=plant, gains=gains, amplitude_m=amplitude_m,
                           noise_m=noise_m, ff_max=ff_max, coarse_points=31, refine_levels=3,
                           periods=6, **kw)
    return res.ff_opt


def ff_conventions(coulomb: float = 2.0, simulate_each: bool = True) -> list[Convention]:
    """Tabulate candidate conventions for the paper's friction and feedforward units.

    Parameters
    ----------
    coulomb : float
        The stated friction value (paper: 2).
    simulate_each : bool
        Also run the tuning with each mismatch built in (about 0.3 s each).

    Returns
    -------
    list of Convention

    Examples
    --------
    >>> rows = ff_conventions(simulate_each=False)
    >>> any(abs(r.ff_predicted - 21.0) < 0.5 for r in rows)
    False
    """
    p = PAPER_PLANT
    p2 = PlantParameters(lead_screw_2pi=True)
    cm = PlantParameters(total_mass_kg=p.total_mass_kg / 100, load_mass_kg=p.load_mass_kg / 100)
    n_per_a, n_per_a_2pi = p.force_per_ampere_n, p2.force_per_ampere_n
    K_P = design_pd().K_P
    rows = [
        # name, friction->A, FF->A, note, simulation recipe (friction model, plant, amplitude, noise)
        ("consistent: friction and FF in A at the current junction (ours)", 1.0, 1.0,
         "the default model", (Coulomb(coulomb), p, 0.1, 0.0)),
        ("as above, sensor noise ±0.1 mm through the unfiltered D term", 1.0, 1.0,
         "noise adds ~150 A of current noise but no bias", (Coulomb(coulomb), p, 0.1, 1e-4)),
        ("lead-screw 2π in K_f (physical plant), both in A", 1.0, 1.0,
         "a plant change moves both paths alike", (Coulomb(coulomb), p2, 0.1, 0.0)),
        ("position in cm (K_f, K_P, K_D, r in cm units), both in A", 1.0, 1.0,
         "a position unit scales the loop, not the current junction",
         (Coulomb(coulomb), cm, 10.0, 0.0)),
        ("friction a force in N, FF in A (Eq. 10 conversion K_t/P_b)", 1.0 / n_per_a, 1.0,
         f"{n_per_a:.2f} N per A", (Coulomb(coulomb / n_per_a), p, 0.1, 0.0)),
        ("friction a force in N, FF in A (2π conversion)", 1.0 / n_per_a_2pi, 1.0,
         f"{n_per_a_2pi:.1f} N per A", (Coulomb(coulomb / n_per_a_2pi), p2, 0.1, 0.0)),
        ("friction in A, FF a force in N (Eq. 10 conversion)", 1.0, 1.0 / n_per_a,
         "FF reaches the junction divided by K_t/P_b", (Coulomb(coulomb), p, 0.1, 0.0)),
        ("friction in A, FF a force in N (2π conversion)", 1.0, 1.0 / n_per_a_2pi,
         "", (Coulomb(coulomb), p2, 0.1, 0.0)),
        ("friction a motor torque in N·m, FF in A", 1.0 / p.torque_constant_nm_per_a, 1.0,
         "torque/K_t", (Coulomb(coulomb / p.torque_constant_nm_per_a), p, 0.1, 0.0)),
        ("friction an acceleration in m/s² (after 1/K_f), FF in A", p.K_f, 1.0,
         "friction block between 1/K_f and the integrators", (Coulomb(coulomb * p.K_f), p, 0.1, 0.0)),
        ("friction in A, FF an acceleration in m/s² (after 1/K_f)", 1.0, p.K_f,
         "FF block between 1/K_f and the integrators", (Coulomb(coulomb), p, 0.1, 0.0)),
        ("friction in A, FF an acceleration, 2π plant", 1.0, p2.K_f,
         "the closest to 21 (13 % off)", (Coulomb(coulomb), p2, 0.1, 0.0)),
        ("friction in A, FF added to the error before the PD", 1.0, K_P,
         "FF·sgn passes K_P (and D impulses at reversals)", None),
        ("friction block read as viscous: F = 2·v (A·s/m), FF in A", 0.0, 1.0,
         "a linear friction makes no harmonics: any FF > 0 adds them",
         (Viscous(0.0, coulomb), p, 0.1, 0.0)),
    ]
    out = []
    for name, c_fr, c_ff, note, recipe in rows:
        predicted = coulomb * c_fr / c_ff
        simulated = None
        if simulate_each and recipe is not None:
            friction, plant, amp, noise = recipe
            level = max(friction.coulomb_a, 1e-3)
            ff_a = _tuned_ff_current(friction, plant=plant, amplitude_m=amp, noise_m=noise,
                                     ff_max=3.0 * level, seed=1)
            simulated = ff_a / c_ff
        # a row whose factors are not both 1 only rescales the consistent model
        rescaling = recipe is not None and (c_fr != 1.0 or c_ff != 1.0) and c_fr != 0.0
        out.append(Convention(name, c_fr, c_ff, predicted, simulated, note, rescaling))
    return out
