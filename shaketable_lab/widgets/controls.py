"""The lab's controls, declared once: each ``Control`` row is one slider with its text box.

A row names the setting it sets, its label, the unit it shows and the scale from the setting's
SI value to that unit, and its range.  The explorer (:mod:`shaketable_lab.widgets.explorer`)
builds its widgets, reads the settings back and writes settings into them from ``CONTROLS``
alone, and the static lab (:mod:`shaketable_lab.widgets.static`) takes its labels and units from
it: a unit conversion lives in one row and a new row is a new control.  No ipywidgets here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from shaketable_lab.widgets.model import LabSettings, allowed_f0

__all__ = ["Control", "CONTROLS", "ETA_CHOICES", "FILTER_CHOICES", "FF_FIELD"]

ETA_CHOICES = (0.8, 0.9, 0.95, 0.99, 0.999)
"""Confidence levels offered by the η slider."""


FILTER_CHOICES = (("off (paper)", 0.0), ("500 Hz", 500.0), ("200 Hz", 200.0), ("100 Hz", 100.0))
"""Derivative filter choices of the dropdown, ``(label, cutoff Hz)``; 0 stands for off (None in the model)."""


FF_FIELD = "ff_gain"
"""The field of the FF control: an argument of :meth:`LabModel.evaluate`, not a :class:`LabSettings` attribute."""


_KINDS = ("number", "selection", "dropdown")


_SETTING_FIELDS = tuple(f.name for f in fields(LabSettings))


@dataclass(frozen=True)
class Control:
    """One row of the lab's table of controls: a widget bound to one setting, in the unit it shows.

    The explorer builds, reads and writes its controls from these rows only, so
    each unit conversion is written once, as ``scale``.

    Parameters
    ----------
    name : str
        The explorer's attribute holding the widget (``lab.<name>``; for a number
        control the slider, with the slider-and-text-box pair at ``lab._<name>``).
    field : str
        The ``LabSettings`` attribute the control sets, or ``"ff_gain"`` for the FF gain.
    label : str
        The control's name on screen and for screen readers.
    unit : str
        Unit of the shown value ("" for none).
    scale : float
        Shown value = ``scale`` × the setting's SI value (1e3 for metres shown in mm).
    lo, hi : float
        Usual range of the shown value (number controls); a setting beyond it widens
        it.  ``hi`` may name a setting in the same SI unit as ``field`` instead (the FF
        slider ends at ``ff_max``).
    step : float
        Step of the shown value (number controls).
    decimals : int
        Decimals of the shown value (number controls).
    integer : bool
        A whole-number control.
    kind : {"number", "selection", "dropdown"}
        A slider with a text box, a selection slider over ``options``, or a dropdown
        over ``options``.
    options : tuple
        Shown values of a selection slider; ``(label, shown value)`` pairs of a dropdown.
    optional : bool
        The setting may be None ("off"), shown as 0.
    continuous : bool
        Follow a number slider while it is dragged.
    unit_in_label : bool
        Write the unit after the label, ``"label (unit)"`` (the form the lab's
        accessibility script reads the unit from).

    Examples
    --------
    >>> noise = Control("noise", "noise_m", "noise ±", "mm", scale=1e3, lo=0.0, hi=0.2, step=0.005)
    >>> noise.shown(1e-5), noise.setting(0.05), noise.description
    (0.01, 5e-05, 'noise ± (mm)')
    """

    name: str
    field: str
    label: str
    unit: str
    scale: float = 1.0
    lo: float = 0.0
    hi: float | str = 1.0
    step: float = 1.0
    decimals: int = 2
    integer: bool = False
    kind: str = "number"
    options: tuple = ()
    optional: bool = False
    continuous: bool = False
    unit_in_label: bool = True

    def __post_init__(self):
        if not (isinstance(self.name, str) and self.name.isidentifier() and not self.name.startswith("_")):
            raise ValueError(f"name must be a public Python identifier, got {self.name!r}")
        if self.field != FF_FIELD and self.field not in _SETTING_FIELDS:
            raise ValueError(f"field must be {FF_FIELD!r} or a LabSettings field "
                             f"({', '.join(_SETTING_FIELDS)}), got {self.field!r}")
        if self.kind not in _KINDS:
            raise ValueError(f"kind must be one of {', '.join(_KINDS)}, got {self.kind!r}")
        if not (isinstance(self.scale, (int, float)) and math.isfinite(self.scale) and self.scale > 0):
            raise ValueError(f"scale must be a finite number > 0, got {self.scale!r}")
        if self.kind == "number":
            if isinstance(self.hi, str):
                if self.hi not in _SETTING_FIELDS:
                    raise ValueError(f"hi must be a number or a LabSettings field, got {self.hi!r}")
            elif not self.hi > self.lo:
                raise ValueError(f"hi must exceed lo ({self.lo!r}), got {self.hi!r}")
            if not self.step > 0:
                raise ValueError(f"step must be > 0, got {self.step!r}")
        elif not self.options:
            raise ValueError(f"options must list the choices of a {self.kind} control ({self.name})")

    @property
    def description(self) -> str:
        """The widget's description: ``"label (unit)"``, or the label alone."""
        return f"{self.label} ({self.unit})" if self.unit and self.unit_in_label else self.label

    def shown(self, setting):
        """The widget value for a setting's SI value (None, "off", is shown as 0)."""
        if setting is None:
            if not self.optional:
                raise ValueError(f"{self.field} cannot be None (off) in the {self.name} control")
            return 0.0
        value = self.scale * setting
        return int(round(value)) if self.integer else round(float(value), 6)  # no 10.000000000000002

    def setting(self, shown):
        """The setting's SI value for a widget value (0 is None, "off", for an optional setting)."""
        if self.optional and not shown:
            return None
        if self.integer:
            return int(round(shown / self.scale))
        return round(float(shown) / self.scale, 12)

    def bounds(self, shown, values: dict) -> tuple:
        """The number slider's range for a shown value: the usual range, widened to hold it.

        Parameters
        ----------
        shown : float
            The value to show.
        values : dict
            Setting values by field (``hi`` may name one).
        """
        hi = self.shown(values[self.hi]) if isinstance(self.hi, str) else self.hi
        return min(self.lo, shown), max(hi, shown)


CONTROLS = (
    Control("ff", FF_FIELD, "FF gain", "A", lo=0.0, hi="ff_max", step=0.05, continuous=True),
    Control("coulomb", "coulomb_a", "friction F_c", "A", lo=0.0, hi=5.0, step=0.1, decimals=1),
    Control("noise", "noise_m", "noise ±", "mm", scale=1e3, lo=0.0, hi=0.2, step=0.005, decimals=3),
    Control("f0", "f0_hz", "f0", "Hz", kind="selection", options=allowed_f0()),
    Control("amplitude", "amplitude_m", "amplitude", "cm", scale=100.0, lo=1.0, hi=15.0, step=0.5, decimals=1),
    Control("eta", "eta", "η, Eq. 8", "", kind="selection", options=ETA_CHOICES),
    Control("periods", "periods", "periods N + 1", "periods", lo=3, hi=20, step=1, integer=True,
            unit_in_label=False),
    Control("filter", "derivative_cutoff_hz", "derivative filter", "Hz", kind="dropdown",
            options=FILTER_CHOICES, optional=True, unit_in_label=False),
)
"""The lab's controls, in the order shown: the FF gain, then the model settings."""
