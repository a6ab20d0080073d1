"""A mystery table for practice: a simulated real table whose parameters are hidden.

:class:`MysteryTable` ``(seed)`` is a Shake Table II–class table
(:data:`~shaketable_lab.model.tables.SHAKE_TABLE_II`: its encoder, its 15 A
amplifier, its stroke and acceleration limits) whose moving mass, LuGre
friction and sensor noise are drawn from a seeded
:class:`numpy.random.Generator`.  Its :meth:`~MysteryTable.run` gives only
what a real table gives — a record of ``t, r, y, i`` (time, reference,
measured position, current), the columns a real export has — so a student
can practise the paper's procedure (excite, analyse the HOSIDFs, tune FF) on
data whose truth they do not know; :meth:`~MysteryTable.reveal` shows the
truth to the instructor.

The hidden parameters and their ranges (uniform draws, in this order):

* total moving mass: the preset's 15 kg times a factor in [0.9, 1.1];
* LuGre friction: F_c in [1, 3] A, F_s/F_c in [1.2, 1.8], viscous σ2 in
  [0.2, 1.0] A·s/m; v_s = 1e-3 m/s, σ0 = 2e5 A/m, σ1 = 300 A·s/m (the
  :class:`~shaketable_lab.friction.LuGre` defaults);
* sensor noise: uniform on ±a with a in [0.5, 2] encoder counts, added
  before the encoder rounds the position (the maker publishes no noise
  figure; a real encoder's reading jitters by a count or so).

The controller is the paper's PD, designed for the *nominal* 15 kg table
(the student's model), at 10 kHz.  The same seed gives the same table, and
the same arguments (with the same ``repeat``) the same record, in every
session, from the library or from
``shaketable-lab experiment --mystery SEED``.  The noise realisation depends
on the table and on ``repeat`` only, so runs that differ in FF differ in FF
alone (as the rows of :func:`~shaketable_lab.simulation.simulate_batch` do);
a new ``repeat`` gives a fresh realisation.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.friction import LuGre
from shaketable_lab.io import Record
from shaketable_lab.model.control_design import PDGains, design_pd
from shaketable_lab.model.tables import SHAKE_TABLE_II

__all__ = ["MysteryParameters", "MysteryTable", "MASS_FACTOR_RANGE", "COULOMB_RANGE_A",
           "STATIC_RATIO_RANGE", "VISCOUS_RANGE_A_S_PER_M", "NOISE_RANGE_COUNTS"]

MASS_FACTOR_RANGE = (0.9, 1.1)
"""Range of the factor on the preset's total moving mass."""
COULOMB_RANGE_A = (1.0, 3.0)
"""Range of the Coulomb level F_c, A."""
STATIC_RATIO_RANGE = (1.2, 1.8)
"""Range of F_s / F_c."""
VISCOUS_RANGE_A_S_PER_M = (0.2, 1.0)
"""Range of the viscous coefficient σ2, A·s/m."""
NOISE_RANGE_COUNTS = (0.5, 2.0)
"""Range of the noise amplitude, in encoder counts."""

_FS_HZ = 10_000.0


@dataclass(frozen=True)
class MysteryParameters:
    """The hidden truth of a :class:`MysteryTable`.

    Attributes
    ----------
    seed : int
        The table's seed.
    total_mass_kg : float
        True moving mass, kg.
    K_f : float
        True open-loop gain, A·s²/m.
    friction : LuGre
        True friction.
    noise_m : float
        Sensor-noise amplitude a, m (uniform on ±a, before the rounding).
    encoder_resolution_m : float
        Encoder resolution, m.
    current_limit_a : float
        Amplifier current limit, A.
    """

    seed: int
    total_mass_kg: float
    K_f: float
    friction: LuGre
    noise_m: float
    encoder_resolution_m: float
    current_limit_a: float

    def as_dict(self) -> dict:
        """The parameters as plain numbers, for JSON."""
        f = self.friction
        return {"seed": self.seed, "total_mass_kg": self.total_mass_kg, "K_f": self.K_f,
                "coulomb_a": f.coulomb_a, "static_a": f.static_a,
                "stribeck_velocity_m_s": f.stribeck_velocity_m_s,
                "bristle_stiffness_a_per_m": f.bristle_stiffness_a_per_m,
                "bristle_damping_a_s_per_m": f.bristle_damping_a_s_per_m,
                "viscous_a_s_per_m": f.viscous_a_s_per_m, "noise_m": self.noise_m,
                "encoder_resolution_m": self.encoder_resolution_m,
                "current_limit_a": self.current_limit_a}


class MysteryTable:
    """A Shake Table II–class table with hidden, seeded mass, friction and noise.

    Parameters
    ----------
    seed : int
        Which table (>= 0); the same seed is the same table everywhere.

    Raises
    ------
    ValueError
        If ``seed`` is not a whole number >= 0.

    Examples
    --------
    >>> table = MysteryTable(7)
    >>> rec = table.run(ff_gain=1.0, f0_hz=1.0, amplitude_m=0.05, periods=2)
    >>> list(rec.columns), rec.t.size
    (['t', 'r', 'y', 'i'], 20000)
    >>> 1.0 <= table.reveal().friction.coulomb_a <= 3.0
    True
    """

    def __init__(self, seed: int):
        self._seed = _validate.whole_number("seed", seed, maximum=2**128)
        rng = np.random.default_rng(self._seed)
        preset = SHAKE_TABLE_II
        mass = preset.plant.total_mass_kg * rng.uniform(*MASS_FACTOR_RANGE)
        F_c = rng.uniform(*COULOMB_RANGE_A)
        F_s = F_c * rng.uniform(*STATIC_RATIO_RANGE)
        viscous = rng.uniform(*VISCOUS_RANGE_A_S_PER_M)
        noise_counts = rng.uniform(*NOISE_RANGE_COUNTS)
        self._plant = replace(preset.plant, total_mass_kg=mass,
                              load_mass_kg=min(preset.plant.load_mass_kg, mass))
        self._friction = LuGre(F_c, F_s, viscous_a_s_per_m=viscous)
        self._noise_m = noise_counts * preset.encoder_resolution_m
        self._gains = design_pd(plant=preset.plant)  # the nominal model's PD

    @property
    def seed(self) -> int:
        """The table's seed."""
        return self._seed

    @property
    def gains(self) -> PDGains:
        """The controller: the paper's PD designed for the nominal 15 kg table."""
        return self._gains

    @property
    def fs_hz(self) -> float:
        """The controller's sample rate, Hz."""
        return _FS_HZ

    def run(self, *, ff_gain: float = 0.0, f0_hz: float = 1.0, amplitude_m: float = 0.05,
            periods: int = 10, repeat: int = 0) -> Record:
        """Run one experiment: a sine reference, the PD loop and the friction feedforward.

        Parameters
        ----------
        ff_gain : float
            Friction feedforward gain FF >= 0, A.
        f0_hz : float
            Reference frequency, Hz (10 kHz must be a whole multiple of it).
        amplitude_m : float
            Reference amplitude, m (within the stroke ±0.0762 m and the 2.5 g
            acceleration limit).
        periods : int
            Reference periods to run (>= 1).
        repeat : int
            Repetition number >= 0: each gives its own noise realisation.

        Returns
        -------
        Record
            Columns ``t`` (s), ``r`` (m), ``y`` (measured position, m) and
            ``i`` (current delivered by the amplifier, A); nothing else.

        Raises
        ------
        ValueError
            For a bad value, or a reference beyond the table's limits.
        """
        from shaketable_lab.simulation import simulate

        repeat = _validate.whole_number("repeat", repeat)
        noise_rng = np.random.default_rng([self._seed, repeat])
        res = simulate(ff_gain=ff_gain, friction=self._friction, f0_hz=f0_hz,
                       amplitude_m=amplitude_m, periods=periods, fs_hz=_FS_HZ,
                       noise_m=self._noise_m, seed=noise_rng, table=SHAKE_TABLE_II,
                       plant=self._plant, gains=self._gains)
        columns = {"t": res.t.copy(), "r": res.r.copy(), "y": res.y, "i": res.i}
        return Record(columns, _FS_HZ, f"mystery table {self._seed} (repeat {repeat})")

    def reveal(self) -> MysteryParameters:
        """The hidden parameters (for the instructor)."""
        return MysteryParameters(self._seed, self._plant.total_mass_kg, self._plant.K_f,
                                 self._friction, self._noise_m,
                                 SHAKE_TABLE_II.encoder_resolution_m,
                                 SHAKE_TABLE_II.current_limit_a)

    def __repr__(self) -> str:
        return f"MysteryTable({self._seed})"
