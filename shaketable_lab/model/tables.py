"""Real tables: named presets of a shake table's constants and limits.

The paper's model is an ideal table: unlimited stroke and current, a
perfect position sensor.  A :class:`TablePreset` adds what a real table
has — its encoder resolution, its amplifier's current limit and the stroke,
velocity and acceleration it can deliver (:class:`TableLimits`) — on top of
its :class:`~shaketable_lab.model.plant.PlantParameters`.  Pass one to
:func:`~shaketable_lab.simulation.simulate` as ``table=`` (or ``--table`` on
the command line); each effect is also available on its own there.

:data:`SHAKE_TABLE_II` is a Quanser Shake Table II–class table, the kind the
paper used.  Its constants and where each comes from:

=========================  ====================  ======================================
quantity                   value                 source
=========================  ====================  ======================================
motor torque constant K_t  0.360 N·m/A           the maker's manual (the paper uses it)
lead-screw pitch P_b       12.7 mm/rev           the maker's manual (the paper uses it)
stage mass                 7.74 kg               the maker's manual
load                       7.26 kg               the paper (Section 5)
total moving mass M_t      15 kg                 stage + load (the paper's 15 kg)
stroke                     ±76.2 mm (±3 in)      the maker's manual
amplifier peak current     15 A                  the maker's manual
encoder                    8192 counts/rev       the maker's manual (2048 lines, ×4)
encoder resolution         P_b/8192 = 1.55 µm    computed on the screw
acceleration limit         2.5 g                 the maker's manual
velocity limit             none given here       not checked (see below)
=========================  ====================  ======================================

"The maker's manual" is the Quanser *Shake Table II User Manual* and its
specification sheet (Quanser Inc., Markham, Ontario).  The velocity rating
is not among the constants collected for this preset, so the preset does
not check velocity (``velocity_m_s=None``); give ``TableLimits(velocity_m_s=…)``
to check one.

The paper's test signal, 10 cm at 1 Hz, exceeds this table's ±76.2 mm
stroke: with the preset, :func:`~shaketable_lab.simulation.simulate` refuses
it (the default ideal model runs it, as the paper did).
"""

from __future__ import annotations

import math

from scipy import constants as _scipy_constants
from dataclasses import dataclass

from shaketable_lab import _validate
from shaketable_lab.model.plant import PlantParameters

__all__ = ["STANDARD_GRAVITY_M_S2", "TableLimits", "TablePreset", "SHAKE_TABLE_II", "TABLES",
           "get_table"]

STANDARD_GRAVITY_M_S2 = _scipy_constants.g
"""Standard gravity g, m/s² (``scipy.constants.g``, 9.80665; the one definition in the package)."""


@dataclass(frozen=True)
class TableLimits:
    """What a table can deliver; ``None`` for a quantity that is not limited.

    Attributes
    ----------
    stroke_m : float or None
        Largest position magnitude, m (the stroke is ±``stroke_m``).
    velocity_m_s : float or None
        Largest velocity magnitude, m/s.
    acceleration_m_s2 : float or None
        Largest acceleration magnitude, m/s².
    current_a : float or None
        Amplifier current limit, A: the simulator clips the current to
        ±``current_a`` and reports how often it did.
    name : str
        Whose limits they are, for messages (default ``"the table"``).

    Raises
    ------
    ValueError
        If a limit is not finite and positive.

    Examples
    --------
    >>> lim = TableLimits(stroke_m=0.05)
    >>> lim.check_reference(position_peak_m=0.04)
    >>> lim.check_reference(position_peak_m=0.1)
    Traceback (most recent call last):
    ...
    ValueError: reference position peak 0.1 m exceeds the stroke ±0.05 m of the table
    """

    stroke_m: float | None = None
    velocity_m_s: float | None = None
    acceleration_m_s2: float | None = None
    current_a: float | None = None
    name: str = "the table"

    def __post_init__(self):
        for field in ("stroke_m", "velocity_m_s", "acceleration_m_s2", "current_a"):
            value = getattr(self, field)
            if value is not None:
                object.__setattr__(self, field, _validate.positive(field, value))
        if not isinstance(self.name, str):
            raise TypeError(f"name must be a str, got {type(self.name).__name__}")

    def check_reference(self, *, position_peak_m: float | None = None,
                        velocity_peak_m_s: float | None = None,
                        acceleration_peak_m_s2: float | None = None) -> None:
        """Refuse a reference whose peaks exceed the limits.

        Parameters
        ----------
        position_peak_m, velocity_peak_m_s, acceleration_peak_m_s2 : float or None
            Peak magnitudes of the reference's position (m), velocity (m/s)
            and acceleration (m/s²); ``None`` is not checked.

        Raises
        ------
        ValueError
            Naming the first quantity over its limit, its peak and the limit.
        """
        checks = (("position", position_peak_m, self.stroke_m, "stroke ±", "m"),
                  ("velocity", velocity_peak_m_s, self.velocity_m_s, "velocity limit ", "m/s"),
                  ("acceleration", acceleration_peak_m_s2, self.acceleration_m_s2,
                   "acceleration limit ", "m/s²"))
        for quantity, peak, limit, what, unit in checks:
            if peak is None or limit is None:
                continue
            if not math.isfinite(peak) or abs(peak) > limit * (1.0 + 1e-12):
                raise ValueError(f"reference {quantity} peak {abs(peak):.4g} {unit} exceeds the "
                                 f"{what}{limit:.4g} {unit} of {self.name}")

    def as_dict(self) -> dict:
        """The limits as plain numbers (``None``: not limited), for JSON summaries."""
        return {"stroke_m": self.stroke_m, "velocity_m_s": self.velocity_m_s,
                "acceleration_m_s2": self.acceleration_m_s2, "current_a": self.current_a}


@dataclass(frozen=True)
class TablePreset:
    """A named real table: plant constants, sensor and limits.

    Attributes
    ----------
    name : str
        Short name (the command line's ``--table`` value).
    description : str
        One line for summaries.
    plant : PlantParameters
        Mass, lead screw and motor constant.
    limits : TableLimits
        Stroke, velocity, acceleration and current limits.
    encoder_counts_per_rev : int
        Encoder counts per motor (screw) revolution.
    stage_mass_kg : float
        Mass of the bare stage, kg (the rest of ``plant.total_mass_kg`` is the load).

    Examples
    --------
    >>> round(SHAKE_TABLE_II.encoder_resolution_m * 1e6, 3)
    1.55
    >>> SHAKE_TABLE_II.current_limit_a
    15.0
    """

    name: str
    description: str
    plant: PlantParameters
    limits: TableLimits
    encoder_counts_per_rev: int
    stage_mass_kg: float

    def __post_init__(self):
        if not isinstance(self.plant, PlantParameters):
            raise TypeError(f"plant must be a PlantParameters, got {type(self.plant).__name__}")
        if not isinstance(self.limits, TableLimits):
            raise TypeError(f"limits must be a TableLimits, got {type(self.limits).__name__}")
        _validate.whole_number("encoder_counts_per_rev", self.encoder_counts_per_rev, minimum=1)
        _validate.positive("stage_mass_kg", self.stage_mass_kg)

    @property
    def encoder_resolution_m(self) -> float:
        """Position per encoder count on the screw, m: :math:`P_b / N`."""
        return self.plant.screw_pitch_m_per_rev / self.encoder_counts_per_rev

    @property
    def current_limit_a(self) -> float | None:
        """The amplifier's current limit, A (``limits.current_a``)."""
        return self.limits.current_a

    def as_dict(self) -> dict:
        """Name, sensor and limits as plain numbers, for JSON summaries."""
        return {"name": self.name, "description": self.description,
                "encoder_counts_per_rev": self.encoder_counts_per_rev,
                "encoder_resolution_m": self.encoder_resolution_m,
                "stage_mass_kg": self.stage_mass_kg, **self.limits.as_dict()}


SHAKE_TABLE_II = TablePreset(
    name="stii",
    description="Quanser Shake Table II-class table (maker's manual; 7.26 kg load of the paper)",
    plant=PlantParameters(total_mass_kg=15.0, load_mass_kg=7.26, screw_pitch_m_per_rev=0.0127,
                          torque_constant_nm_per_a=0.360),
    limits=TableLimits(stroke_m=0.0762, velocity_m_s=None,
                       acceleration_m_s2=2.5 * STANDARD_GRAVITY_M_S2, current_a=15.0,
                       name="Shake Table II"),
    encoder_counts_per_rev=8192,
    stage_mass_kg=7.74,
)
"""A Shake Table II–class table; the constants and their sources are in the module notes.

The plant is the paper's (M_t = 15 kg = 7.74 kg stage + 7.26 kg load,
P_b = 12.7 mm/rev, K_t = 0.360 N·m/A, Eq. 10 as printed), so the PD gains
are the paper's too; the preset adds the 1.55 µm encoder, the 15 A
amplifier limit, the ±76.2 mm stroke and the 2.5 g acceleration limit.
The paper's 10 cm test amplitude exceeds that stroke, so the preset refuses it.
"""

TABLES = {SHAKE_TABLE_II.name: SHAKE_TABLE_II}
"""The presets by name."""


def get_table(table) -> TablePreset:
    """A preset by name (or the preset itself).

    Parameters
    ----------
    table : str or TablePreset
        A name of :data:`TABLES` (``"stii"``) or a :class:`TablePreset`.

    Returns
    -------
    TablePreset

    Raises
    ------
    ValueError
        For an unknown name.
    TypeError
        For anything else.

    Examples
    --------
    >>> get_table("stii") is SHAKE_TABLE_II
    True
    """
    if isinstance(table, TablePreset):
        return table
    if isinstance(table, str):
        if table not in TABLES:
            raise ValueError(f"table must be one of {', '.join(map(repr, TABLES))}, got {table!r}")
        return TABLES[table]
    raise TypeError(f"table must be a TablePreset or one of {', '.join(map(repr, TABLES))}, "
                    f"got {type(table).__name__}")
