"""Friction models behind one small interface.

Every model gives the friction :math:`F(v)` in current-equivalent units
(A) at the plant's input summing junction, the junction where the PD and the
feedforward act: :math:`K_f \\ddot x = i - F(\\dot x)`.  All are members of
one family,

.. math::
    F(v) = \\operatorname{sgn}(v)\\,\\Big(F_c + (F_s - F_c)\\,
           e^{-(|v|/v_s)^2}\\Big) + b\\,v, \\qquad v \\ne 0,

with sticking at :math:`v = 0`: the stage stays at rest while the net drive
:math:`|i|` does not exceed the breakaway level :math:`F_s` (static friction
balances it exactly, so nothing chatters), and starts to slide in the
direction of :math:`i` once it does.

* :class:`Coulomb` — the paper's model, :math:`F = F_c\\,\\mathrm{sgn}(v)`
  (:math:`F_s = F_c`, :math:`b = 0`), default :math:`F_c = 2` A.
* :class:`Viscous` — Coulomb plus a viscous term :math:`b v`.
* :class:`Stribeck` — a breakaway level :math:`F_s > F_c` that decays to
  :math:`F_c` over the Stribeck velocity :math:`v_s`, plus :math:`b v`.
* :class:`LuGre` — the dynamic model of Canudas de Wit, Olsson, Åström and
  Lischinsky (IEEE TAC 40(3), 1995): an internal bristle deflection
  :math:`z` with

  .. math::
      F = \\sigma_0 z + \\sigma_1 \\dot z + \\sigma_2 v, \\qquad
      \\dot z = v - \\frac{\\sigma_0 |v|}{g(v)} z, \\qquad
      g(v) = F_c + (F_s - F_c)\\, e^{-(v/v_s)^2},

  whose steady state is the Stribeck curve above (:math:`b = \\sigma_2`)
  but which also shows presliding, frictional lag, a rate-dependent
  breakaway force and stick–slip (:mod:`shaketable_lab.friction.experiments`).
  It has no separate sticking rule: a stage "at rest" creeps on the bristle
  spring :math:`\\sigma_0`.

The simulator integrates Coulomb and viscous friction exactly (piecewise
polynomial or exponential motion); the Stribeck curve has no closed-form
solution and is integrated by fixed-step RK4 sub-steps; LuGre's stiff bristle
state by an exponential integrator (see ``shaketable_lab.simulation._kernel``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shaketable_lab import _validate

__all__ = ["Friction", "Coulomb", "Viscous", "Stribeck", "NoFriction", "LuGre",
           "sliding_friction_a", "static_friction_a", "lugre_friction_a"]


# The laws, once.  Each is one expression of numpy ufuncs, so it takes scalars or arrays here
# and compiles unchanged in the simulator's numba kernel (``shaketable_lab.simulation._kernel`` wraps these
# very functions); none calls another, which a compiled function could not do with plain ones.
# Mutation testing (``make mutation``) leaves them alone: mutmut wraps a mutated function in a
# Python trampoline that numba cannot compile, which would count as a kill without any test
# noticing.  They are guarded by tests/test_friction_reference.py (an independent solver).
# pragma: no mutate start

def sliding_friction_a(velocity_m_s, direction, coulomb_a, static_a, stribeck_velocity_m_s,
                       viscous_a_s_per_m):
    r"""Friction while sliding, A: :math:`s\,(F_c + (F_s - F_c)e^{-(|v|/v_s)^2}) + b v`.

    Parameters
    ----------
    velocity_m_s : float or array_like
        Velocity v, m/s.
    direction : float or array_like
        Direction of sliding s (+1 or -1; :math:`\mathrm{sgn}(v)` away from a zero crossing,
        0 gives the viscous term alone).  With ``direction = 1`` and ``viscous_a_s_per_m = 0``
        this is the Stribeck level :math:`g(|v|)`.
    coulomb_a, static_a, stribeck_velocity_m_s, viscous_a_s_per_m : float
        :math:`F_c` (A), :math:`F_s` (A), :math:`v_s` (m/s) and :math:`b` (A·s/m).

    Examples
    --------
    >>> float(sliding_friction_a(0.01, 1.0, 2.0, 3.0, 0.01, 5.0))  # 2 + e^-1 + 0.05
    2.417879441171442
    """
    return (direction * (coulomb_a + (static_a - coulomb_a)
                         * np.exp(-(np.abs(velocity_m_s) / stribeck_velocity_m_s) ** 2))
            + viscous_a_s_per_m * velocity_m_s)


def static_friction_a(drive_a, static_a):
    r"""Friction of a stage at rest, A: it balances the drive up to the breakaway level.

    :math:`F = \max(-F_s, \min(F_s, i))`: the stage stays at rest while :math:`|i| \le F_s`.

    Parameters
    ----------
    drive_a : float or array_like
        The net drive i on the stage, A.
    static_a : float
        The breakaway level :math:`F_s`, A.

    Examples
    --------
    >>> float(static_friction_a(-4.0, 3.0)), float(static_friction_a(1.5, 3.0))
    (-3.0, 1.5)
    """
    return np.minimum(np.maximum(drive_a, -static_a), static_a)


def lugre_friction_a(velocity_m_s, deflection_m, level_a, sigma0_a_per_m, sigma1_a_s_per_m,
                     sigma2_a_s_per_m):
    r"""LuGre friction, A: :math:`\sigma_0 z + \sigma_1 \dot z + \sigma_2 v` with
    :math:`\dot z = v - \sigma_0 |v| z / g(v)`.

    Parameters
    ----------
    velocity_m_s, deflection_m : float or array_like
        Velocity v (m/s) and bristle deflection z (m).
    level_a : float or array_like
        The Stribeck level :math:`g(v)`, A (:func:`sliding_friction_a` with direction 1, b = 0).
    sigma0_a_per_m, sigma1_a_s_per_m, sigma2_a_s_per_m : float
        Bristle stiffness, bristle damping and viscous coefficient.
    """
    return (sigma0_a_per_m * deflection_m
            + sigma1_a_s_per_m * (velocity_m_s - sigma0_a_per_m * np.abs(velocity_m_s)
                                  * deflection_m / level_a)
            + sigma2_a_s_per_m * velocity_m_s)
# pragma: no mutate end


@dataclass(frozen=True)
class Friction:
    """Base class: the general friction law and its parameters.

    Subclasses only choose which parameters a user sets; the law is the same.

    Attributes
    ----------
    coulomb_a : float
        Coulomb level :math:`F_c`, A (>= 0).
    static_a : float
        Breakaway (static) level :math:`F_s`, A (>= ``coulomb_a``).
    stribeck_velocity_m_s : float
        Stribeck velocity :math:`v_s`, m/s (> 0; unused when F_s = F_c).
    viscous_a_s_per_m : float
        Viscous coefficient :math:`b`, A·s/m (>= 0).
    """

    coulomb_a: float = 2.0
    static_a: float = 2.0
    stribeck_velocity_m_s: float = 1e-3
    viscous_a_s_per_m: float = 0.0

    def __post_init__(self):
        _validate.nonnegative("coulomb_a", self.coulomb_a)
        _validate.nonnegative("static_a", self.static_a)
        _validate.positive("stribeck_velocity_m_s", self.stribeck_velocity_m_s)
        _validate.nonnegative("viscous_a_s_per_m", self.viscous_a_s_per_m)
        if self.static_a < self.coulomb_a:
            raise _validate.ParameterError(
                f"{{0}} must be >= {{1}} = {self.coulomb_a:g} A, got "
                f"{_validate.show(self.static_a)}", "static_a", "coulomb_a")

    @property
    def has_stribeck(self) -> bool:
        """``True`` when the breakaway level exceeds the Coulomb level."""
        return self.static_a > self.coulomb_a

    @property
    def breakaway_a(self) -> float:
        """Drive, A, that must be exceeded to leave a standstill (:math:`F_s`)."""
        return self.static_a

    def force(self, velocity_m_s) -> np.ndarray:
        """Friction while sliding, A, for velocities in m/s (0 at v = 0).

        At :math:`v = 0` the friction is whatever balances the drive (up to
        :math:`\\pm F_s`); this function returns 0 there, the value of
        :math:`\\mathrm{sgn}(0)`.
        """
        v = np.asarray(velocity_m_s, dtype=float)
        return sliding_friction_a(v, np.sign(v), *self.kernel_parameters())

    def scaled(self, factor: float) -> "Friction":
        """The same law with every level (F_c, F_s, b) multiplied by ``factor`` >= 0."""
        factor = _validate.nonnegative("factor", factor)
        new = object.__new__(type(self))
        Friction.__init__(new, coulomb_a=self.coulomb_a * factor, static_a=self.static_a * factor,
                          stribeck_velocity_m_s=self.stribeck_velocity_m_s,
                          viscous_a_s_per_m=self.viscous_a_s_per_m * factor)
        return new

    def kernel_parameters(self) -> tuple[float, float, float, float]:
        """``(F_c, F_s, v_s, b)`` as the simulator's kernel takes them."""
        return (float(self.coulomb_a), float(self.static_a),
                float(self.stribeck_velocity_m_s), float(self.viscous_a_s_per_m))

    def describe(self) -> str:
        """One line naming the model and its parameters with units."""
        parts = [f"F_c = {self.coulomb_a:g} A"]
        if self.has_stribeck:
            parts.append(f"F_s = {self.static_a:g} A, v_s = {self.stribeck_velocity_m_s:g} m/s")
        if self.viscous_a_s_per_m:
            parts.append(f"b = {self.viscous_a_s_per_m:g} A·s/m")
        return f"{type(self).__name__}({', '.join(parts)})"


class Coulomb(Friction):
    """The paper's Coulomb friction :math:`F = F_c\\,\\mathrm{sgn}(v)` with sticking.

    Parameters
    ----------
    coulomb_a : float
        :math:`F_c` in A (paper: 2).

    Examples
    --------
    >>> Coulomb(2.0).force([-0.1, 0.0, 0.1]).tolist()
    [-2.0, 0.0, 2.0]
    """

    def __init__(self, coulomb_a: float = 2.0):
        super().__init__(coulomb_a=coulomb_a, static_a=coulomb_a)


class NoFriction(Coulomb):
    """No friction at all (the linear PD loop)."""

    def __init__(self):
        super().__init__(0.0)


class Viscous(Friction):
    """Coulomb plus viscous friction, :math:`F = F_c\\,\\mathrm{sgn}(v) + b v`.

    Parameters
    ----------
    coulomb_a : float
        :math:`F_c`, A.
    viscous_a_s_per_m : float
        :math:`b`, A·s/m.
    """

    def __init__(self, coulomb_a: float = 2.0, viscous_a_s_per_m: float = 5.0):
        super().__init__(coulomb_a=coulomb_a, static_a=coulomb_a,
                         viscous_a_s_per_m=viscous_a_s_per_m)


class Stribeck(Friction):
    """Stribeck friction: breakaway level decaying to the Coulomb level, plus viscous.

    Parameters
    ----------
    coulomb_a : float
        :math:`F_c`, A.
    static_a : float
        :math:`F_s \\ge F_c`, A.
    stribeck_velocity_m_s : float
        :math:`v_s`, m/s.
    viscous_a_s_per_m : float
        :math:`b`, A·s/m.
    """

    def __init__(self, coulomb_a: float = 2.0, static_a: float = 3.0,
                 stribeck_velocity_m_s: float = 5e-3, viscous_a_s_per_m: float = 0.0):
        super().__init__(coulomb_a=coulomb_a, static_a=static_a,
                         stribeck_velocity_m_s=stribeck_velocity_m_s,
                         viscous_a_s_per_m=viscous_a_s_per_m)



@dataclass(frozen=True, init=False)
class LuGre(Friction):
    """LuGre dynamic friction (Canudas de Wit et al., IEEE TAC 1995), in current units.

    .. math::
        F = \\sigma_0 z + \\sigma_1 \\dot z + \\sigma_2 v, \\qquad
        \\dot z = v - \\frac{\\sigma_0 |v|}{g(v)}\\, z, \\qquad
        g(v) = F_c + (F_s - F_c)\\, e^{-(v/v_s)^2}

    with forces in A at the plant input (as every model here), the bristle
    deflection :math:`z` in m and :math:`v` in m/s.  In steady sliding
    :math:`z = \\mathrm{sgn}(v)\\, g(v)/\\sigma_0` and :math:`F` is the
    Stribeck curve :meth:`force` (with :math:`b = \\sigma_2`); below
    breakaway the bristles act as a spring :math:`\\sigma_0` damped by
    :math:`\\sigma_1` (presliding).

    Parameters
    ----------
    coulomb_a : float
        :math:`F_c`, A (> 0; default 2, the paper's level).
    static_a : float or None
        :math:`F_s \\ge F_c`, A (default ``None``: 1.5·F_c, the 1995 paper's ratio).
    stribeck_velocity_m_s : float
        :math:`v_s`, m/s (default 1e-3, as in the 1995 paper).
    bristle_stiffness_a_per_m : float
        :math:`\\sigma_0`, A/m (> 0; default 2e5: 10 µm of bristle deflection at F_c).
    bristle_damping_a_s_per_m : float
        :math:`\\sigma_1`, A·s/m (>= 0; default 300, a presliding damping
        ratio :math:`\\sigma_1/(2\\sqrt{\\sigma_0 K_f})` of about 0.46 on the
        paper's table).
    viscous_a_s_per_m : float
        :math:`\\sigma_2`, the viscous coefficient, A·s/m (>= 0; default 0.5).

    Raises
    ------
    ValueError
        For a non-finite or out-of-range parameter, or F_s < F_c.

    Examples
    --------
    >>> f = LuGre()
    >>> f.static_a, f.bristle_deflection_m
    (3.0, 1e-05)
    >>> round(float(f.force(0.1)), 6)  # steady sliding: F_c + sigma_2 v
    2.05
    """

    bristle_stiffness_a_per_m: float = 2e5
    bristle_damping_a_s_per_m: float = 300.0

    def __init__(self, coulomb_a: float = 2.0, static_a: float | None = None,
                 stribeck_velocity_m_s: float = 1e-3, bristle_stiffness_a_per_m: float = 2e5,
                 bristle_damping_a_s_per_m: float = 300.0, viscous_a_s_per_m: float = 0.5):
        coulomb_a = _validate.positive("coulomb_a", coulomb_a)
        if static_a is None:
            static_a = 1.5 * coulomb_a
        object.__setattr__(self, "bristle_stiffness_a_per_m", bristle_stiffness_a_per_m)
        object.__setattr__(self, "bristle_damping_a_s_per_m", bristle_damping_a_s_per_m)
        Friction.__init__(self, coulomb_a=coulomb_a, static_a=static_a,
                          stribeck_velocity_m_s=stribeck_velocity_m_s,
                          viscous_a_s_per_m=viscous_a_s_per_m)

    def __post_init__(self):
        super().__post_init__()
        _validate.positive("coulomb_a", self.coulomb_a)
        _validate.positive("bristle_stiffness_a_per_m", self.bristle_stiffness_a_per_m)
        _validate.nonnegative("bristle_damping_a_s_per_m", self.bristle_damping_a_s_per_m)

    @property
    def bristle_deflection_m(self) -> float:
        """Bristle deflection in steady sliding well above v_s, m: :math:`F_c/\\sigma_0`."""
        return self.coulomb_a / self.bristle_stiffness_a_per_m

    def level(self, velocity_m_s) -> np.ndarray:
        """:math:`g(v) = F_c + (F_s - F_c) e^{-(v/v_s)^2}`, A."""
        v = np.asarray(velocity_m_s, dtype=float)
        return sliding_friction_a(v, 1.0, self.coulomb_a, self.static_a,
                                  self.stribeck_velocity_m_s, 0.0)

    def bristle_rate(self, velocity_m_s, deflection_m) -> np.ndarray:
        """:math:`\\dot z = v - \\sigma_0 |v| z / g(v)`, m/s.

        Parameters
        ----------
        velocity_m_s : array_like
            Sliding velocity v, m/s.
        deflection_m : array_like
            Bristle deflection z, m.
        """
        v = np.asarray(velocity_m_s, dtype=float)
        return v - self.bristle_stiffness_a_per_m * np.abs(v) * np.asarray(deflection_m) / self.level(v)

    def dynamic_force(self, velocity_m_s, deflection_m) -> np.ndarray:
        """The friction :math:`\\sigma_0 z + \\sigma_1 \\dot z + \\sigma_2 v`, A, at a state (v, z).

        Parameters
        ----------
        velocity_m_s : array_like
            Sliding velocity v, m/s.
        deflection_m : array_like
            Bristle deflection z, m.
        """
        v = np.asarray(velocity_m_s, dtype=float)
        return lugre_friction_a(v, np.asarray(deflection_m, dtype=float), self.level(v),
                                self.bristle_stiffness_a_per_m, self.bristle_damping_a_s_per_m,
                                self.viscous_a_s_per_m)

    def scaled(self, factor: float) -> "LuGre":
        """The same law with every force coefficient (F_c, F_s, σ0, σ1, σ2) times ``factor`` > 0.

        The bristle dynamics (and so the presliding displacement) are unchanged;
        the friction force is ``factor`` times larger at every instant.
        """
        factor = _validate.positive("factor", factor)
        return LuGre(self.coulomb_a * factor, self.static_a * factor, self.stribeck_velocity_m_s,
                     self.bristle_stiffness_a_per_m * factor, self.bristle_damping_a_s_per_m * factor,
                     self.viscous_a_s_per_m * factor)

    def describe(self) -> str:
        """One line naming the model and its parameters with units."""
        return (f"LuGre(F_c = {self.coulomb_a:g} A, F_s = {self.static_a:g} A, "
                f"v_s = {self.stribeck_velocity_m_s:g} m/s, σ0 = {self.bristle_stiffness_a_per_m:g} A/m, "
                f"σ1 = {self.bristle_damping_a_s_per_m:g} A·s/m, σ2 = {self.viscous_a_s_per_m:g} A·s/m)")
