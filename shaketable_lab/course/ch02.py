"""Chapter 2 (the shake table and its model): reference answers of the exercises."""

from __future__ import annotations

import math

import numpy as np

from shaketable_lab.course import exercise
from shaketable_lab.friction import Coulomb, NoFriction
from shaketable_lab.model.control_design import PAPER_GAINS, design_pd
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters, identify_open_loop_gain
from shaketable_lab.simulation import simulate

__all__: list[str] = []

_EXACT = PlantParameters(lead_screw_2pi=True)
_LIGHT = dict(total_mass_kg=PAPER_PLANT.stage_mass_kg + 3.0, load_mass_kg=3.0)  # 2.1-2.2: 3 kg load
_FINE_PITCH = 0.00508  # 2.3: a finer lead screw, m/rev
_HEAVY = PlantParameters(total_mass_kg=22.26, load_mass_kg=14.52)  # 2.5, 2.6, 2.10: doubled load
_FC_ID = 1.5  # 2.8: the Coulomb level of the identification run, A
_BUDGET_A = 3.0  # 2.9: peak inertial current allowed, A


@exercise("2.1", title="K_f for a lighter load", unit="A·s²/m", rtol=0.005, tier="understand",
          hint="Eq. 10 as printed, K_f = M_t·P_b/K_t, with the stage's mass plus the new load.")
def _k_f():
    return PlantParameters(**_LIGHT).K_f


@exercise("2.2", title="K_f with the lead screw's 2π", unit="A·s²/m", rtol=0.005,
          tier="understand",
          hint="One revolution is 2π rad: the physical law divides Eq. 10 by 2π.")
def _k_f_2pi():
    return PlantParameters(**_LIGHT, lead_screw_2pi=True).K_f


@exercise("2.3", title="Force per ampere of a finer screw", unit="N/A", rtol=0.005,
          tier="understand",
          hint="Power balance of the screw: τ·θ̇ = F·ẋ with ẋ = P_b·θ̇/(2π); a finer pitch is a "
               "larger transmission ratio.")
def _force_per_ampere():
    return PlantParameters(screw_pitch_m_per_rev=_FINE_PITCH, lead_screw_2pi=True).force_per_ampere_n


@exercise("2.4", title="The 2 A of friction as a force", unit="N", rtol=0.005, tier="understand",
          hint="The friction level is held in amperes; multiply by the physical force per ampere "
               "of the paper's screw.")
def _friction_force():
    return 2.0 * _EXACT.force_per_ampere_n


@exercise("2.5", title="A heavier load detunes the loop", unit="Hz", rtol=0.01, tier="understand",
          hint="Keep K_P and K_D of the 15 kg design; K_f grows with the mass, and ω_n² = K_P/K_f.")
def _heavier_f_n():
    return math.sqrt(PAPER_GAINS.K_P / _HEAVY.K_f) / (2.0 * math.pi)


def _friction_error(plant, gains=None):
    gains = design_pd(plant=plant) if gains is None else gains
    with_f = simulate(plant=plant, gains=gains)
    without = simulate(plant=plant, gains=gains, friction=NoFriction())
    start = int(with_f.fs_hz / with_f.f0_hz)  # skip the first period
    return np.max(np.abs(without.x[start:] - with_f.x[start:]))


@exercise("2.6", title="Friction error of the redesigned heavy table", unit="", rtol=0.02,
          tier="understand",
          hint="Gains designed by pole placement scale with K_f, so the process sensitivity "
               "1/(K_f s² + K_D s + K_P) scales with 1/K_f.")
def _error_ratio():
    return _friction_error(_HEAVY) / _friction_error(PAPER_PLANT)


@exercise("2.7", title="Identifying K_f with friction on", unit="", rtol=0.01, tier="understand",
          hint="The fit of the chapter on a run with the default Coulomb friction, divided by the "
               "true K_f.")
def _biased_estimate():
    res = simulate(periods=3)
    return identify_open_loop_gain(res.x, res.i, res.fs_hz) / PAPER_PLANT.K_f


@exercise("2.8", title="Identifying the friction too", unit="A", rtol=0.02, tier="implement",
          hint="Over one sample the friction current is constant as well: it enters the "
               "second difference like the motor current, with the sign of the velocity.")
def _identified_friction():
    inv_k_f, minus_fc_over_k_f = _friction_fit()
    return minus_fc_over_k_f / inv_k_f


def _friction_fit():
    """Least squares of Δ²x_k = [w_k, −s_k]·[1/K_f, F_c/K_f] on three periods with friction."""
    res = simulate(periods=3, friction=Coulomb(_FC_ID))
    T = 1.0 / res.fs_hz
    d2 = res.x[2:] - 2.0 * res.x[1:-1] + res.x[:-2]
    w = (res.i[1:-1] + res.i[:-2]) * T**2 / 2.0
    direction = np.sign(np.diff(res.x))  # the sign of the velocity over each sample
    s = (direction[1:] + direction[:-1]) * T**2 / 2.0
    theta = np.linalg.lstsq(np.column_stack([w, -s]), d2, rcond=None)[0]
    return float(theta[0]), float(theta[1])


@exercise("2.9", title="A payload for a current budget", unit="kg", rtol=0.01, tier="design",
          hint="The inertial current's peak K_f·A·ω² grows with the moving mass; the load is what "
               "the moving mass holds beyond the stage.",
          slips={"that is the whole moving mass; the load sits on top of the stage":
                 lambda: _payload() + PAPER_PLANT.stage_mass_kg,
                 "that uses the physical K_f with the 2π; the exercise asks for Eq. 10":
                 lambda: 2.0 * math.pi * (_payload() + PAPER_PLANT.stage_mass_kg)
                 - PAPER_PLANT.stage_mass_kg})
def _payload():
    k_f_max = _BUDGET_A / (0.1 * (2.0 * math.pi) ** 2)  # A·s²/m for 10 cm at 1 Hz
    m_t = k_f_max * PAPER_PLANT.torque_constant_nm_per_a / PAPER_PLANT.screw_pitch_m_per_rev
    return m_t - PAPER_PLANT.stage_mass_kg


@exercise("2.10", title="Restore the specification for the heavier load", kind="array",
          unit="[A/m, A·s/m]", rtol=0.005, tier="design",
          hint="The specification is ζ and f_n; the rule that meets it has K_f as its only "
               "plant parameter.")
def _heavy_gains():
    g = design_pd(plant=_HEAVY)
    return np.array([g.K_P, g.K_D])
