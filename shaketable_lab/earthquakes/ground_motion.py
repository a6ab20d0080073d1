"""Ground motions: the El Centro 1940 record, PEER ``.AT2`` files, and synthetic motions.

A :class:`GroundMotion` is a ground-acceleration history in g at a uniform
time step.  Three sources:

* :func:`el_centro_1940` — the Imperial Valley earthquake of 18 May 1940,
  El Centro, north–south component (Chopra's tabulation; shipped with the
  package, see ``shaketable_lab/data/README.md``);
* :func:`read_at2` — a PEER NGA ``.AT2`` file (both header dialects), and
  :func:`read_plain` — one value per line with a given time step;
* :func:`kanai_tajimi` — seeded Kanai–Tajimi filtered white noise with a
  Clough–Penzien high-pass (so the displacement does not drift) and a
  build-up / strong-phase / decay envelope, scaled to a chosen PGA.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.model.tables import STANDARD_GRAVITY_M_S2
from shaketable_lab.simulation.signals import as_generator

__all__ = ["G", "GroundMotion", "el_centro_1940", "read_at2", "read_plain", "kanai_tajimi",
           "MAX_PGA_G"]

G = STANDARD_GRAVITY_M_S2
"""Standard gravity, m/s² (the unit g of every acceleration here; ``model.tables``' constant)."""

MAX_PGA_G = 100.0
"""Largest PGA a synthetic motion may be given, g (over 20 times the largest recorded, about 4 g)."""


@dataclass(frozen=True, eq=False)
class GroundMotion:
    """A ground-acceleration history at a uniform step.

    Attributes
    ----------
    acceleration_g : numpy.ndarray
        Ground acceleration, g, at instants ``k * dt_s`` (read-only).
    dt_s : float
        Time step, s.
    name : str
        What it is (shown in tables and figures).
    """

    acceleration_g: np.ndarray
    dt_s: float
    name: str = "ground motion"

    def __post_init__(self):
        a = np.array(_validate.real_array("acceleration_g", self.acceleration_g, finite=False))
        if a.ndim != 1 or a.size < 4:
            raise ValueError(f"acceleration_g must be 1-D with at least 4 values, got shape {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("acceleration_g must contain only finite values")
        a.setflags(write=False)
        object.__setattr__(self, "acceleration_g", a)
        object.__setattr__(self, "dt_s", _validate.positive("dt_s", self.dt_s))
        if not isinstance(self.name, str):
            raise TypeError(f"name must be a str, got {type(self.name).__name__}")

    @property
    def time_s(self) -> np.ndarray:
        """Sample instants, s."""
        return np.arange(self.acceleration_g.size) * self.dt_s

    @property
    def duration_s(self) -> float:
        """Length of the record, s."""
        return (self.acceleration_g.size - 1) * self.dt_s

    @property
    def pga_g(self) -> float:
        """Peak ground acceleration (largest magnitude), g."""
        return float(np.max(np.abs(self.acceleration_g)))

    def scaled(self, factor: float) -> "GroundMotion":
        """The same motion with every acceleration multiplied by ``factor`` (> 0).

        Parameters
        ----------
        factor : float
            Amplitude scale factor.
        """
        factor = _validate.positive("factor", factor)
        return GroundMotion(self.acceleration_g * factor, self.dt_s, self.name)


def el_centro_1940() -> GroundMotion:
    """The El Centro 1940 north–south record: 1560 values at 0.02 s, g (peak −0.319 g).

    Examples
    --------
    >>> m = el_centro_1940()
    >>> m.acceleration_g.size, m.dt_s, round(m.pga_g, 3)
    (1560, 0.02, 0.319)
    """
    text = resources.files("shaketable_lab").joinpath("data/elcentro_1940_ns_g.txt").read_text()
    return GroundMotion(np.array(text.split(), dtype=float), 0.02, "El Centro 1940 NS")


_NPTS_DT = [
    # NGA-West2 dialect: "NPTS=  3000, DT=   .0100 SEC"
    re.compile(r"NPTS\s*=\s*(?P<n>\d+)\s*,?\s*DT\s*=\s*(?P<dt>[0-9.Ee+-]+)", re.I),
    # older dialect: "4164 0.0100 NPTS, DT"
    re.compile(r"^\s*(?P<n>\d+)\s+(?P<dt>[0-9.Ee+-]+)\s+NPTS\s*,\s*DT", re.I),
]


def _read_text(path) -> tuple[str, str]:
    from shaketable_lab.io import check_input_file

    path = check_input_file(str(path), "a ground-motion record (a PEER .AT2 or a text file)")
    size = os.path.getsize(path)
    # the text, its lines and a float per number: about 4 bytes of memory per byte of file
    # (a 2 GiB .AT2 peaked at 4.2 GB), checked before anything is read
    _validate.check_memory(4.0 * size, f"the record {_validate.literal(path)} "
                           f"({_validate.format_bytes(size)} of text)", "path")
    try:
        return path, Path(path).read_text(encoding="utf-8-sig", errors="strict")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: cannot be read as text ({exc})") from None


def _numbers(path, lines, first_line_no) -> np.ndarray:
    values = []
    for n, line in enumerate(lines, start=first_line_no):
        for field in line.replace(",", " ").split():
            try:
                values.append(float(field))
            except ValueError:
                raise ValueError(f"{path}: line {n}: {field!r} is not a number") from None
    out = np.array(values, dtype=float)
    if not np.all(np.isfinite(out)):
        raise ValueError(f"{path}: NaN or infinite values are not allowed")
    return out


def read_at2(path) -> GroundMotion:
    """Read a PEER NGA ``.AT2`` acceleration file (g).

    Four header lines — database name, event, units, and the size line in
    either dialect (``NPTS=  3000, DT=   .0100 SEC`` or
    ``4164 0.0100 NPTS, DT``) — then the values, any number per row
    (five or eight in PEER's files).

    Parameters
    ----------
    path : str or pathlib.Path

    Returns
    -------
    GroundMotion

    Raises
    ------
    ValueError
        Missing file, no NPTS/DT line among the four header lines, a
        non-numeric value (with its line), or a value count other than NPTS.
    """
    path, text = _read_text(path)
    lines = text.splitlines()
    if len(lines) < 5:
        raise ValueError(f"{path}: an AT2 file has 4 header lines and then values; "
                         f"this one has {len(lines)} lines")
    match = None
    for line in lines[:4]:
        for rx in _NPTS_DT:
            match = match or rx.search(line)
    if match is None:
        raise ValueError(f"{path}: no 'NPTS=…, DT=…' (or '… … NPTS, DT') size line among the "
                         "first 4 lines")
    npts = int(match.group("n"))
    try:
        dt = float(match.group("dt"))
    except ValueError:
        raise ValueError(f"{path}: DT {match.group('dt')!r} is not a number") from None
    if not math.isfinite(dt) or dt <= 0:
        raise ValueError(f"{path}: DT must be > 0, got {dt!r}")
    values = _numbers(path, lines[4:], 5)
    if values.size != npts:
        raise ValueError(f"{path}: the header says NPTS = {npts} but the file holds "
                         f"{values.size} values")
    header = lines[1].strip() or Path(path).stem
    return GroundMotion(values, dt, header[:80])


def read_plain(path, dt_s: float) -> GroundMotion:
    """Read accelerations in g, whitespace- or comma-separated, at step ``dt_s``.

    Parameters
    ----------
    path : str or pathlib.Path
    dt_s : float
        Time step, s (> 0).

    Returns
    -------
    GroundMotion
    """
    dt_s = _validate.positive("dt_s", dt_s)
    path, text = _read_text(path)
    lines = [ln for ln in text.splitlines()]
    values = _numbers(path, [ln for ln in lines if not ln.lstrip().startswith("#")], 1)
    if values.size < 4:
        raise ValueError(f"{path}: at least 4 values are needed, got {values.size}")
    return GroundMotion(values, dt_s, Path(path).stem)


def _envelope(t, build_up_s, strong_end_s, decay_per_s):
    env = np.ones_like(t)
    rise = t < build_up_s
    env[rise] = (t[rise] / build_up_s) ** 2
    tail = t > strong_end_s
    env[tail] = np.exp(-decay_per_s * (t[tail] - strong_end_s))
    return env


def kanai_tajimi(*, duration_s: float = 20.0, dt_s: float = 0.01, pga_g: float = 0.3,
                 omega_g: float = 5.0 * math.pi, zeta_g: float = 0.6,
                 omega_f: float = 0.5 * math.pi, zeta_f: float = 0.6,
                 build_up_s: float = 2.0, strong_end_s: float = 10.0, decay_per_s: float = 0.5,
                 seed=0) -> GroundMotion:
    """Synthetic ground motion: Kanai–Tajimi filtered white noise with a Clough–Penzien high-pass.

    White noise w(t) passes the soil filter (Kanai–Tajimi) and a second
    high-pass filter (Clough–Penzien), which removes the very low
    frequencies that would make the displacement drift:

    .. math:: H(s) = \\frac{2\\zeta_g\\omega_g s + \\omega_g^2}{s^2 + 2\\zeta_g\\omega_g s + \\omega_g^2}
              \\cdot \\frac{s^2}{s^2 + 2\\zeta_f\\omega_f s + \\omega_f^2},

    discretised exactly for a zero-order-held input
    (:func:`scipy.signal.cont2discrete`); the result is multiplied by the
    envelope :math:`(t/t_1)^2` (build-up), 1 (strong phase up to
    :math:`t_2`), :math:`e^{-c(t - t_2)}` (decay) and scaled so that its
    peak is ``pga_g``.

    Parameters
    ----------
    duration_s : float
        Length, s (> 0).
    dt_s : float
        Time step, s (> 0).
    pga_g : float
        Peak ground acceleration of the result, g (> 0).
    omega_g, zeta_g : float
        Ground (soil) frequency, rad/s, and damping (defaults: firm soil, 5π rad/s, 0.6).
    omega_f, zeta_f : float
        Clough–Penzien high-pass frequency, rad/s, and damping (default 0.5π rad/s, 0.6).
    build_up_s, strong_end_s, decay_per_s : float
        Envelope: end of the build-up t₁, end of the strong phase t₂ (s),
        decay rate c (1/s).
    seed : int or numpy.random.Generator
        Seed of the white noise; the same seed gives the same motion.

    Returns
    -------
    GroundMotion

    Examples
    --------
    >>> m = kanai_tajimi(seed=1)
    >>> round(m.pga_g, 6), bool(np.array_equal(m.acceleration_g, kanai_tajimi(seed=1).acceleration_g))
    (0.3, True)
    """
    from scipy import signal

    duration_s = _validate.positive("duration_s", duration_s)
    dt_s = _validate.positive("dt_s", dt_s)
    n = int(round(duration_s / dt_s)) + 1
    if n < 16:
        raise ValueError(f"duration_s / dt_s must give at least 16 samples, got {n}")
    if n > 10_000_000:
        raise ValueError(f"duration_s / dt_s gives {n} samples; at most 10 000 000 are allowed")
    pga_g = _validate.at_most("pga_g", _validate.positive("pga_g", pga_g), MAX_PGA_G, "g",
                              "over 20 times the largest ground acceleration recorded, about 4 g")
    omega_g = _validate.positive("omega_g", omega_g)
    zeta_g = _validate.positive("zeta_g", zeta_g)
    omega_f = _validate.positive("omega_f", omega_f)
    zeta_f = _validate.positive("zeta_f", zeta_f)
    build_up_s = _validate.positive("build_up_s", build_up_s)
    strong_end_s = _validate.positive("strong_end_s", strong_end_s)
    if strong_end_s <= build_up_s:
        raise ValueError(f"strong_end_s must exceed build_up_s = {build_up_s:g} s, got {strong_end_s!r}")
    decay_per_s = _validate.positive("decay_per_s", decay_per_s)
    if omega_g >= math.pi / dt_s:
        raise ValueError(f"omega_g must be below the Nyquist frequency π/dt = {math.pi / dt_s:.4g} rad/s")
    rng = as_generator(seed)
    num = np.polymul([2 * zeta_g * omega_g, omega_g**2], [1.0, 0.0, 0.0])
    den = np.polymul([1.0, 2 * zeta_g * omega_g, omega_g**2], [1.0, 2 * zeta_f * omega_f, omega_f**2])
    b, a, _ = signal.cont2discrete((num, den), dt_s, method="zoh")
    w = rng.standard_normal(n)
    filtered = signal.lfilter(np.ravel(b), a, w)
    t = np.arange(n) * dt_s
    acc = filtered * _envelope(t, build_up_s, strong_end_s, decay_per_s)
    peak = np.max(np.abs(acc))
    if peak == 0.0:  # pragma: no cover - needs an all-zero noise draw
        raise ValueError("the filtered noise is zero; choose another seed")
    return GroundMotion(acc * (pga_g / peak), dt_s,
                        f"Kanai–Tajimi (ω_g = {omega_g:.3g} rad/s, ζ_g = {zeta_g:g}, seed {seed})")
