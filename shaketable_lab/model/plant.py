"""The shake-table plant: parameters, open-loop gain (Eq. 10) and X/I_m (Eq. 9).

The table is a stage of total moving mass :math:`M_t` driven through a lead
screw of pitch :math:`P_b` by a motor with current-to-torque constant
:math:`K_t`.  The paper writes the current-to-position dynamics as

.. math::  X(s) = \\frac{I_m(s)}{K_f s^2}, \\qquad K_f = \\frac{M_t P_b}{K_t}
           \\qquad \\text{(Eq. 9, Eq. 10)}

A lead screw turns a torque :math:`\\tau` into a force :math:`2\\pi\\tau/P_b`
(one revolution, :math:`2\\pi` rad, advances the stage by :math:`P_b`), so the
physically exact gain is :math:`K_f = M_t P_b / (2\\pi K_t)`.  Eq. 10 omits the
:math:`2\\pi`.  This module follows the paper by default and offers the
physical variant through ``lead_screw_2pi=True``.

Sampling.  The controller holds the current constant over each sample
(zero-order hold), so between samples the stage moves with constant
acceleration and the samples obey exactly

.. math:: x_{k+1} - 2x_k + x_{k-1} = \\frac{T^2}{2K_f}\\,(i_k + i_{k-1}),

the time-domain form of the ZOH equivalent :math:`T^2(z+1)/(2K_f(z-1)^2)`
(:func:`zoh_second_difference`).  :func:`identify_open_loop_gain` inverts it:
it estimates :math:`K_f` from recorded position and current by least squares.

Units.  The model's equation of motion is written at the current summing
junction, :math:`K_f \\ddot x = i - F(\\dot x)`, with the current :math:`i`
and the friction :math:`F` both in amperes (current-equivalent units).  Under
the :math:`2\\pi` option the friction level stays fixed *in amperes*: the
same ``coulomb_a`` then corresponds to a friction force
``coulomb_a * force_per_ampere_n`` that is :math:`2\\pi` times larger in
newtons.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shaketable_lab import _validate

__all__ = ["PlantParameters", "PAPER_PLANT", "open_loop_gain", "plant_transfer_function",
           "zoh_second_difference", "identify_open_loop_gain"]


@dataclass(frozen=True)
class PlantParameters:
    """Physical parameters of the shake table (paper, Section 5).

    Parameters
    ----------
    total_mass_kg : float
        Total moving mass :math:`M_t` in kg, stage plus load (paper: 15 kg).
    load_mass_kg : float
        The added load in kg (paper: 7.26 kg); informative only, it is
        already part of ``total_mass_kg``.
    screw_pitch_m_per_rev : float
        Lead-screw pitch :math:`P_b` in m/rev (paper: 0.0127 m/rev).
    torque_constant_nm_per_a : float
        Motor current-to-torque constant :math:`K_t` in N·m/A (paper: 0.360).
    lead_screw_2pi : bool
        ``False`` (default) uses Eq. 10 as printed, :math:`K_f = M_t P_b/K_t`;
        ``True`` uses the physical conversion :math:`K_f = M_t P_b/(2\\pi K_t)`.

    Raises
    ------
    ValueError
        If a mass, the pitch or the torque constant is not finite and
        positive, or the load exceeds the total mass.

    Examples
    --------
    >>> round(PlantParameters().K_f, 6)
    0.529167
    >>> round(PlantParameters(lead_screw_2pi=True).K_f, 6)
    0.084219
    """

    total_mass_kg: float = 15.0
    load_mass_kg: float = 7.26
    screw_pitch_m_per_rev: float = 0.0127
    torque_constant_nm_per_a: float = 0.360
    lead_screw_2pi: bool = False

    def __post_init__(self):
        _validate.positive("total_mass_kg", self.total_mass_kg)
        _validate.nonnegative("load_mass_kg", self.load_mass_kg)
        if self.load_mass_kg > self.total_mass_kg:
            raise ValueError(
                f"load_mass_kg must not exceed total_mass_kg ({self.total_mass_kg:g} kg), "
                f"got {self.load_mass_kg!r}"
            )
        _validate.positive("screw_pitch_m_per_rev", self.screw_pitch_m_per_rev)
        _validate.positive("torque_constant_nm_per_a", self.torque_constant_nm_per_a)
        if not isinstance(self.lead_screw_2pi, bool):
            raise ValueError(f"lead_screw_2pi must be True or False, got {self.lead_screw_2pi!r}")

    @property
    def K_f(self) -> float:
        """Open-loop gain :math:`K_f` in A·s²/m (Eq. 10, or its 2π variant)."""
        return open_loop_gain(
            self.total_mass_kg,
            self.screw_pitch_m_per_rev,
            self.torque_constant_nm_per_a,
            lead_screw_2pi=self.lead_screw_2pi,
        )

    @property
    def stage_mass_kg(self) -> float:
        """Mass of the bare stage in kg, :math:`M_t` minus the load (paper: 15 − 7.26 = 7.74 kg)."""
        return self.total_mass_kg - self.load_mass_kg

    @property
    def force_per_ampere_n(self) -> float:
        """Stage force per ampere of motor current in N/A, equal to :math:`M_t / K_f`."""
        return self.total_mass_kg / self.K_f

    def transfer_function(self):
        """X(s)/I_m(s) = 1/(K_f s²) as a :class:`control.TransferFunction` (Eq. 9)."""
        return plant_transfer_function(self)


PAPER_PLANT = PlantParameters()
"""The paper's table — 15 kg in all (7.26 kg load), 0.0127 m/rev, 0.360 N·m/A."""


def open_loop_gain(total_mass_kg=15.0, screw_pitch_m_per_rev=0.0127,
                   torque_constant_nm_per_a=0.360, *, lead_screw_2pi=False) -> float:
    """Open-loop gain :math:`K_f` of Eq. 10 in A·s²/m.

    Parameters
    ----------
    total_mass_kg : float
        Total moving mass :math:`M_t`, kg.
    screw_pitch_m_per_rev : float
        Lead-screw pitch :math:`P_b`, m/rev.
    torque_constant_nm_per_a : float
        Current-to-torque constant :math:`K_t`, N·m/A.
    lead_screw_2pi : bool
        Divide by :math:`2\\pi` (the physically exact lead-screw conversion)
        instead of following Eq. 10 as printed.

    Returns
    -------
    float
        :math:`M_t P_b / K_t` (paper) or :math:`M_t P_b / (2\\pi K_t)`.

    Raises
    ------
    ValueError
        If any parameter is not finite and positive.

    Examples
    --------
    >>> round(open_loop_gain(), 4)
    0.5292
    """
    m = _validate.positive("total_mass_kg", total_mass_kg)
    p = _validate.positive("screw_pitch_m_per_rev", screw_pitch_m_per_rev)
    k = _validate.positive("torque_constant_nm_per_a", torque_constant_nm_per_a)
    gain = m * p / k
    return gain / (2.0 * math.pi) if lead_screw_2pi else gain


def plant_transfer_function(plant: PlantParameters = PAPER_PLANT):
    """Current-to-position transfer function :math:`1/(K_f s^2)` (Eq. 9).

    Parameters
    ----------
    plant : PlantParameters
        The table's parameters (default: the paper's).

    Returns
    -------
    control.TransferFunction
        Input: motor current in A; output: stage position in m.

    Examples
    --------
    >>> G = plant_transfer_function()
    >>> [round(float(c), 6) for c in G.den[0][0]]
    [0.529167, 0.0, 0.0]
    """
    import control

    if not isinstance(plant, PlantParameters):
        raise ValueError(f"plant must be a PlantParameters, got {type(plant).__name__}")
    return control.tf([1.0], [plant.K_f, 0.0, 0.0], inputs="i_m", outputs="x")


def zoh_second_difference(i, fs_hz: float, K_f: float) -> np.ndarray:
    """Second differences of the sampled position that a held current produces, m.

    Under a zero-order hold and without friction,
    :math:`x_{k+1} - 2x_k + x_{k-1} = T^2 (i_k + i_{k-1}) / (2K_f)` exactly.

    Parameters
    ----------
    i : array_like
        Current held over each sample, A, shape (n,).
    fs_hz : float
        Sample rate, Hz.
    K_f : float
        Open-loop gain, A·s²/m.

    Returns
    -------
    numpy.ndarray
        Shape (n − 2,): the predicted :math:`x_{k+1} - 2x_k + x_{k-1}` for k = 1 … n − 2.

    Examples
    --------
    >>> d = zoh_second_difference([1.0, 1.0, 1.0], fs_hz=1.0, K_f=1.0)
    >>> d.tolist()
    [1.0]
    """
    fs_hz = _validate.positive("fs_hz", fs_hz)
    K_f = _validate.positive("K_f", K_f)
    cur = np.asarray(i, dtype=float)
    if cur.ndim != 1 or cur.size < 3:
        raise ValueError(f"i must be a 1-D array of at least 3 samples, got shape {cur.shape}")
    return (cur[1:-1] + cur[:-2]) / (2.0 * K_f * fs_hz * fs_hz)


def identify_open_loop_gain(x, i, fs_hz: float) -> float:
    """Least-squares estimate of :math:`K_f`, A·s²/m, from sampled position and held current.

    Fits :math:`\\Delta^2 x_k = (i_k + i_{k-1}) T^2/(2K_f)` (see
    :func:`zoh_second_difference`) over all samples: with
    :math:`w_k = (i_k + i_{k-1})T^2/2`,
    :math:`1/\\hat K_f = \\sum w_k \\Delta^2 x_k / \\sum w_k^2`.  Exact for a
    friction-free double integrator; friction biases it (it is current the
    model does not see).

    Parameters
    ----------
    x : array_like
        Position at the sample instants, m, shape (n,), n >= 3.
    i : array_like
        Current held over each sample, A, shape (n,).
    fs_hz : float
        Sample rate, Hz.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        For mismatched or too short records, or a current that is zero throughout.

    Examples
    --------
    >>> t = np.arange(50)
    >>> i = np.ones(50)
    >>> x = t**2 / (2 * 0.5)       # K_f = 0.5, fs = 1 Hz, constant current 1 A
    >>> round(identify_open_loop_gain(x, i, fs_hz=1.0), 12)
    0.5
    """
    fs_hz = _validate.positive("fs_hz", fs_hz)
    pos = np.asarray(x, dtype=float)
    cur = np.asarray(i, dtype=float)
    if pos.ndim != 1 or pos.shape != cur.shape or pos.size < 3:
        raise ValueError(f"x and i must be 1-D arrays of the same length >= 3, "
                         f"got shapes {pos.shape} and {cur.shape}")
    if not (np.all(np.isfinite(pos)) and np.all(np.isfinite(cur))):
        raise ValueError("x and i must be finite")
    d2 = pos[2:] - 2.0 * pos[1:-1] + pos[:-2]
    w = (cur[1:-1] + cur[:-2]) / (2.0 * fs_hz * fs_hz)
    ww = float(np.dot(w, w))
    if ww == 0.0:
        raise ValueError("i must not be zero throughout: the gain is not identifiable")
    inv = float(np.dot(w, d2)) / ww
    if inv <= 0.0:
        raise ValueError("the records do not fit a positive K_f (is the current's sign reversed?)")
    return 1.0 / inv
