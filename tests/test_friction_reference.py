"""Every friction law of the simulator against an independent solution of the same sampled loop.

``reference_solver.sampled_loop`` writes the law out itself and integrates each sliding phase
with solve_ivp (DOP853, an event at every velocity zero); it shares no code with the kernel or
with :mod:`shaketable_lab.friction`.  The kernel integrates Coulomb and viscous friction in
closed form, so positions agree to round-off; Stribeck friction by RK4 sub-steps with the
zero crossing interpolated, so to the sub-step's truncation error.

These tests guard the code mutation testing cannot reach (the numba kernel and the law functions
it compiles; see ``[tool.mutmut]`` in pyproject.toml).  Checked by hand on 2026-12-14, each of
these mutations fails at least one test here: the viscous term's sign in the exact integrator
(``v_inf = (i - s F_c)/(-b)``), the viscous sign of the stored friction force, the Stribeck
exponent 2 → 1, the RK4 position update replaced by Euler's (``x += dt v``).  Breakaway at F_c
instead of F_s in the Stribeck integrator is equivalent: the law itself gives F_s at v = 0, so a
stage released early decelerates to rest within the first sub-step and never moves.

The cases run at 2 kHz (well above the loop's stability limit of about 120 Hz) for two periods
of 1 Hz, so each reference solution takes about a second.
"""

from __future__ import annotations

import numpy as np
import pytest
from reference_solver import sampled_loop

from shaketable_lab import PAPER_GAINS, Coulomb, Stribeck, Viscous, simulate

FS, F0, PERIODS = 2000.0, 1.0, 2

# Tolerances, from the integration methods and what was observed when they were set:
# * closed-form laws: the kernel is exact, DOP853 runs at rtol 1e-11 (observed 3e-16 m and
#   3e-13 A): 1e-12 m and 1e-9 A leave three orders of margin and still catch any change of a
#   coefficient (a wrong viscous sign moves x by millimetres);
# * Stribeck: RK4 with 20 sub-steps of 25 µs and a linear interpolation of the stop instant
#   (observed 6.3e-9 m and 1.5e-5 A at v_s = 1 mm/s): 5e-8 m and 1e-4 A; an Euler position
#   update or a wrong exponent moves x by micrometres.
EXACT_M, EXACT_A = 1e-12, 1e-9
RK4_M, RK4_A = 5e-8, 1e-4

CASES = [
    (Coulomb(2.0), EXACT_M, EXACT_A),
    (Viscous(2.0, 5.0), EXACT_M, EXACT_A),
    (Viscous(0.5, 20.0), EXACT_M, EXACT_A),
    (Stribeck(2.0, 3.0, 1e-3), RK4_M, RK4_A),
    (Stribeck(2.0, 3.0, 5e-3, 2.0), RK4_M, RK4_A),
    (Stribeck(1.0, 4.0, 2e-3, 0.0), RK4_M, RK4_A),
]


def _reference(friction, ff, n):
    F_c, F_s, v_s, b = friction.kernel_parameters()
    g = PAPER_GAINS
    return sampled_loop(n, fs=FS, F_c=F_c, F_s=F_s, v_s=v_s, b=b, FF=ff, f0=F0, A=0.1,
                        K_f=g.K_f, K_P=g.K_P, K_D=g.K_D)


def _harmonics(x, per_period, K=9):
    n = x.size // per_period
    Y = np.fft.rfft(x[: n * per_period].reshape(n, per_period), axis=1)[:, : K + 1] * 2 / per_period
    return np.abs(Y.mean(axis=0))


@pytest.fixture(scope="module", params=[(c, ff) for c in CASES for ff in (0.0, 2.0)],
                ids=lambda p: f"{p[0][0].describe()}-FF{p[1]:g}")
def pair(request):
    (friction, tol_m, tol_a), ff = request.param
    res = simulate(ff_gain=ff, friction=friction, f0_hz=F0, fs_hz=FS, periods=PERIODS)
    return friction, ff, res, _reference(friction, ff, res.x.size), tol_m, tol_a


def test_positions_match_the_independent_solution_sample_by_sample(pair):
    friction, ff, res, (x, _, _), tol_m, _ = pair
    assert np.max(np.abs(res.x - x)) <= tol_m


def test_harmonics_match_the_independent_solution(pair):
    """As the Coulomb test does: harmonics 1…9 within 1 % or 1e-4 of the fundamental."""
    _, _, res, (x, _, _), _, _ = pair
    P = res.samples_per_period()
    ours, theirs = _harmonics(res.x[P:], P), _harmonics(x[P:], P)
    tol = np.maximum(0.01 * theirs, 1e-4 * theirs[1])
    assert np.all(np.abs(ours - theirs)[1:] <= tol[1:])


def test_stored_friction_force_is_friction_force_of_the_velocity(pair):
    """The kernel's friction per sample equals Friction.force(v) while sliding, the clipped
    drive while at rest — against the reference's velocity and rest instants."""
    friction, ff, res, (_, v, F), _, tol_a = pair
    sliding = v != 0.0
    assert sliding.sum() > 0.5 * v.size  # both regimes are exercised
    if ff == 0.0 and friction.coulomb_a >= 1.0:
        assert (~sliding).sum() > 10  # uncompensated: the stage sticks at every reversal
    np.testing.assert_allclose(res.friction_force[sliding], friction.force(v[sliding]),
                               rtol=0, atol=tol_a)
    F_s = friction.breakaway_a
    np.testing.assert_allclose(res.friction_force[~sliding], np.clip(res.i[~sliding], -F_s, F_s),
                               rtol=0, atol=tol_a)
    np.testing.assert_allclose(F, res.friction_force, rtol=0, atol=tol_a)


def test_viscous_friction_opposes_the_motion():
    """The viscous term's direction in numbers: more b, more tracking error, and the force's
    viscous part has the sign of v (a sign error here halves the RMS error)."""
    rms = []
    for b in (0.0, 5.0, 20.0):
        res = simulate(friction=Viscous(2.0, b), f0_hz=F0, fs_hz=FS, periods=PERIODS)
        rms.append(res.metrics().rms_error_m)
    assert rms[0] < rms[1] < rms[2]
    v = np.array([-0.2, -0.01, 0.01, 0.2])
    np.testing.assert_allclose(Viscous(2.0, 5.0).force(v) - Coulomb(2.0).force(v), 5.0 * v)
