"""Independent answers for the course's checked exercises.

``tests/test_course.py`` checks ``check(id, _answer(id))``, which cannot catch a wrong reference.
Here each answer is computed a second way, from first principles: the paper's plain parameters
(M_t, P_b, K_t; ζ = 0.75, f_n = 15 Hz; 10 kHz), closed forms written out in the test, numpy/scipy
numerics (quadrature, root finding, matrix exponentials, ``lfilter`` of the sampled loop built
here), and a few lines of simulation written here: an exact Coulomb stick–slip loop
(:func:`coulomb_loop`, the sampled PD with the zero-order hold, the backward difference and the
exact stop instant) and the per-period spectra, Eq. 4 and the F-test of Eq. 8 (:func:`spectra`,
:func:`eq4`, :func:`significant`).  Where an exercise says "run the simulator and read off X",
``simulate`` is called as a black box and X is read off here; the test's docstring says so.  A
few read data the library holds or makes (the El Centro record, a baseline-corrected table command,
the mystery table's run) and compute the answer from it here.  None of these tests calls the
library function that computes the reference.

Where the reference is a simulator reading and the exercise asks for a prediction (1.3, 2.6, 3.4,
3.5, 3.7, 8.3, 10.1, 11.5, 12.6, 13.7, 14.4), the prediction is what is tested, within the
exercise's tolerance: that is what a student who follows the text must be accepted with.

Each test asserts that the independent value passes ``check`` and that it agrees with
``_answer(id)`` within the exercise's own tolerance, or within a tighter one where both sides
evaluate the same closed form (then any difference beyond round-off is a defect).

Skipped (no independent route in ~25 lines, or only the library's own search would give it):

* 7.7 — the zero-cost band of the tuner's refined grid (the search itself is the answer).
* 8.1 — the suppression factor of ``compare_compensation`` at ±0.1 mm: a tuning on a noisy record
  and a compensated sum set by the noise-driven residual at the reversals; no short route.
* 8.5 — the compensated third harmonic is the simulator's switching-time residual (the exercise
  reads it off the run); only a replica of the tuned comparison would reproduce it.
* 9.5 — the median over seeds of four noisy measured-sign tunings (the jumps of Eq. 7).
* 9.7 — the same, over the chapter's whole noise grid (and ~17 s).
* 10.2 — an RMS error set by one noise realisation through the acceleration feedforward.
* 10.7 — a Stribeck tuning survey (the tuner's search on a Stribeck plant).
* 11.6 — tunings at a growing number of periods (the tuner's band).
* 12.8, 12.9, 12.10 — the earthquake controller comparison and spectrum-ratio studies (full
  replays, ILC).
* 13.9 — the mystery table's hidden optimum (a noise-free tuning of the revealed model).
* 14.6 — the V fit on the third round of the chapter's sweep (the sweep's ``next_ff`` logic
  produces the data; ~13 s).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, linalg, optimize, signal, stats

from shaketable_lab.course import _answer, check, exercises
from shaketable_lab.model.plant import PAPER_PLANT

# --------------------------------------------------------------------------- the paper's numbers

M_T = PAPER_PLANT.total_mass_kg  # 15 kg moving mass (7.26 kg load)
P_B = PAPER_PLANT.screw_pitch_m_per_rev  # 0.0127 m/rev
K_T = PAPER_PLANT.torque_constant_nm_per_a  # 0.360 N·m/A
STAGE = 7.74  # kg, the bare stage (15 − 7.26)
G0 = 9.80665  # standard gravity, m/s²

KF = M_T * P_B / K_T  # Eq. 10 as printed, A·s²/m
ZETA, FN = 0.75, 15.0
WN = 2 * math.pi * FN
KP, KD = KF * WN**2, 2 * ZETA * WN * KF  # pole placement on K_f s² + K_D s + K_P
FS = 10_000.0
A0, F0, FC = 0.1, 1.0, 2.0  # the paper's test: 10 cm at 1 Hz, 2 A of Coulomb friction
W0 = 2 * math.pi * F0

_EXERCISES = {}


def _exercise(ex_id):
    if not _EXERCISES:
        _EXERCISES.update({e.id: e for e in exercises()})
    return _EXERCISES[ex_id]


def agree(ex_id, value, rel=None):
    """``value`` passes the check and equals the reference within ``rel`` (default: its own)."""
    ex = _exercise(ex_id)
    verdict = check(ex_id, value)
    assert verdict.correct, verdict.message
    ref = _answer(ex_id)
    if ex.kind in ("number", "array"):
        if rel is not None:
            assert rel <= max(ex.rtol, 1e-12), "a test may only be tighter than the exercise"
        tol = ex.rtol if rel is None else rel
        assert np.asarray(value, dtype=float) == pytest.approx(np.asarray(ref, dtype=float),
                                                               rel=tol, abs=ex.atol)
    elif ex.kind == "set":
        assert {int(v) for v in value} == set(ref)
    elif ex.kind == "choice":
        assert str(value).lower() == str(ref).lower()
    else:
        assert bool(value) == bool(ref)


EXACT = 1e-9  # both sides evaluate the same closed form: agreement to round-off


# --------------------------------------------------------------------------- continuous loop

def Ps(f_hz, kf=KF, kp=KP, kd=KD):
    """Process sensitivity 1/(K_f s² + K_D s + K_P) at s = j2πf."""
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    return 1.0 / (kf * s**2 + kd * s + kp)


def S_c(f_hz):
    """Sensitivity 1 − T = K_f s²/(K_f s² + K_D s + K_P)."""
    s = 2j * np.pi * np.asarray(f_hz, dtype=float)
    return KF * s**2 * Ps(f_hz)


def square_wave(K):
    """Sine-series coefficients of sgn: 4/(πk) for odd k, k = 0…K."""
    k = np.arange(K + 1)
    return np.where(k % 2 == 1, 4.0 / (np.pi * np.maximum(k, 1)), 0.0)


def stick_time(fc=FC, ff=0.0, A=A0, f0=F0, kp=KP, kd=KD):
    """Positive root of ½K_P a t² + K_D a t = 2(F_c − FF) − K_f a, a = Aω0² (np.roots)."""
    a = A * (2 * math.pi * f0) ** 2
    roots = np.roots([0.5 * kp * a, kd * a, -(2 * (fc - ff) - KF * a)])
    return float(max(roots.real))


# --------------------------------------------------------------------------- sampled loop

def sampled_loop(kp=KP, kd=KD, kf=KF, fs=FS, cutoff=None):
    """Polynomials in z of C = nc/dc (PD, backward difference, optional first-order filter) and of
    the zero-order-hold plant G = bg/ag = T²(z + 1)/(2K_f (z − 1)²)."""
    alpha = 0.0 if cutoff is None else math.exp(-2 * math.pi * cutoff / fs)
    nc = np.polyadd(kp * np.array([1.0, -alpha]), kd * fs * (1 - alpha) * np.array([1.0, -1.0]))
    dc = np.array([1.0, -alpha])
    bg = np.array([1.0, 1.0]) / (2 * kf * fs**2)
    ag = np.array([1.0, -2.0, 1.0])
    return nc, dc, bg, ag


def characteristic(delay=0, **loop):
    """dc·ag·z^delay + nc·bg: the loop's characteristic polynomial, ``delay`` samples of delay."""
    nc, dc, bg, ag = sampled_loop(**loop)
    return np.polyadd(np.concatenate([np.polymul(dc, ag), np.zeros(delay)]), np.polymul(nc, bg))


def spectral_radius(**loop):
    return float(np.max(np.abs(np.roots(characteristic(**loop)))))


def noise_current_std(a, **loop):
    """Stationary RMS of the current that uniform noise on (−a, a) drives: σ·‖h‖, h the impulse
    response of C·S = nc·ag/(dc·ag + nc·bg), the loop's reaction included."""
    nc, dc, bg, ag = sampled_loop(**loop)
    impulse = np.zeros(20_000)
    impulse[0] = 1.0
    h = signal.lfilter(np.polymul(nc, ag), characteristic(**loop), impulse)
    return a / math.sqrt(3) * math.sqrt(float(np.sum(h**2)))


def leakage(k, cutoff=None, P=10_000):
    """(V_k, Re c_k) per unit noise variance: the variance of one period's bin k of y = S n and its
    covariance with the next period's, from the impulse response s of S = dc·ag/χ."""
    nc, dc, bg, ag = sampled_loop(cutoff=cutoff)
    impulse = np.zeros(P)
    impulse[0] = 1.0
    s = signal.lfilter(np.polymul(dc, ag), characteristic(cutoff=cutoff), impulse)
    w = np.exp(-2j * np.pi * k * np.arange(P) / P)
    g = 2.0 / P * signal.fftconvolve(s, w[::-1])  # g[l + P − 1] = (2/P) Σ_p s[p + l] w[p]
    return float(np.sum(np.abs(g) ** 2)), float(np.sum(g[:-P] * np.conj(g[P:])).real)


def eq4_mean(V, c, N):
    """What Eq. 4 reads on average with neighbour covariance c: V/N − 2c/N²."""
    return V / N - 2 * c / N**2


def var_of_mean(V, c, N):
    """The true variance of the mean of N periods: V/N + 2(N − 1)c/N²."""
    return V / N + 2 * (N - 1) * c / N**2


# --------------------------------------------------------------------------- an exact Coulomb loop

def coulomb_loop(fc, *, ff=0.0, periods=3, A=A0, f0=F0, fs=FS, kp=KP, kd=KD, kf=KF, cutoff=None):
    """The sampled PD loop with exact Coulomb stick–slip stepping: (t, r, x, i).

    i_k = K_P e_k + K_D d_k + FF sgn(ṙ_k), d_k = α d_(k−1) + (1 − α)(e_k − e_(k−1)) f_s (no
    difference at k = 0; α = 0 without the filter), held over the sample; the stage slides with
    constant acceleration (i − s F_c)/K_f, stops exactly where its velocity reaches zero, and stays
    stuck while |i| <= F_c.
    """
    n = int(round(periods * fs / f0))
    t = np.arange(n) / fs
    r = A * np.sin(2 * np.pi * f0 * t)
    sr = np.sign(np.cos(2 * np.pi * f0 * t))
    alpha = 0.0 if cutoff is None else math.exp(-2 * math.pi * cutoff / fs)
    x = v = e_prev = d = 0.0
    stuck = True
    xs, cs = np.empty(n), np.empty(n)
    for k in range(n):
        e = r[k] - x
        d = alpha * d + (1 - alpha) * (0.0 if k == 0 else (e - e_prev) * fs)
        i = kp * e + kd * d + ff * sr[k]
        e_prev, xs[k], cs[k] = e, x, i
        rem = 1.0 / fs
        while rem > 0.0:
            if stuck:
                if abs(i) <= fc:
                    break
                s, stuck = math.copysign(1.0, i), False
            else:
                s = 1.0 if v > 0.0 else -1.0
            acc = (i - s * fc) / kf
            if s * acc < 0.0 and -v / acc <= rem:  # comes to rest inside the interval
                tz = -v / acc
                x, v, rem, stuck = x + v * tz + 0.5 * acc * tz * tz, 0.0, rem - tz, True
            else:
                x, v, rem = x + v * rem + 0.5 * acc * rem * rem, v + acc * rem, 0.0
    return t, r, xs, cs


# --------------------------------------------------------------------------- Eq. 3–8 written here

def spectra(y, P, skip=1, K=10):
    """Single-sided spectra of each whole period after ``skip``: shape (N, K + 1)."""
    y = np.asarray(y, dtype=float)
    N = y.size // P - skip
    periods = y[skip * P:(skip + N) * P].reshape(N, P)
    Y = np.fft.rfft(periods, axis=1)[:, :K + 1] / P
    Y[:, 1:] *= 2.0
    return Y


def eq4(Y):
    """(mean Ȳ (Eq. 3), variance of the mean (Eq. 4)) of per-period spectra."""
    N = Y.shape[0]
    mean = Y.mean(axis=0)
    return mean, np.sum(np.abs(Y - mean) ** 2, axis=0) / (N * N - N)


def significant(Y, eta=0.95):
    """Eq. 8: |Ȳ|²/σ² > F^η(2, 2(N − 1)), above 1e-9 of the fundamental; DC never."""
    mean, var = eq4(Y)
    with np.errstate(divide="ignore", invalid="ignore"):
        sig = (np.abs(mean) ** 2 / var > stats.f.ppf(eta, 2, 2 * (Y.shape[0] - 1))) \
            & (np.abs(mean) > 1e-9 * np.abs(mean[1]))
    sig[0] = False
    return sig


def cost_eq7(Y, eta=0.95):
    """Eq. 7: the mean of |Ȳ_k|/|Ȳ_1| over the significant k >= 2 (0 when none is)."""
    mean, _ = eq4(Y)
    sig = significant(Y, eta)[2:]
    rel = np.abs(mean[2:]) / np.abs(mean[1])
    return float(rel[sig].mean()) if sig.any() else 0.0


def significant_set(Y, eta=0.95):
    return {int(k) for k in np.flatnonzero(significant(Y, eta)) if k >= 2}


def budget_rms(ff, *, fc=FC, A=A0, f0=F0, g=None, K=10):
    """The quadrature budget: the loop's own error A K_f ω0²|P_s(jω0)|, the friction's fundamental
    and the odd harmonics |F_c b_k − FF g_k|·|P_s(jkω0)|; RMS = √(½ Σ amplitudes²)."""
    b = square_wave(K)
    g = b if g is None else g
    ps = np.abs(Ps(np.arange(K + 1) * f0))
    amp = np.abs(fc * b - ff * g) * ps
    linear = A * KF * (2 * math.pi * f0) ** 2 * ps[1]
    return math.sqrt(0.5 * (linear**2 + float(np.sum(amp[1:] ** 2))))


def mean_measured_sign(step, a):
    """E[sgn(step + n_k − n_(k−1))] for n uniform on (−a, a): 2P − 1, P = 1 − (1 − s/2a)²/2."""
    if step >= 2 * a:
        return 1.0
    return 2 * (1 - 0.5 * (1 - step / (2 * a)) ** 2) - 1


def measured_sign_coefficient(k, a, A=A0, f0=F0, fs=FS):
    """g_k = (2/π)∫_0^π ḡ(Aω0T sin θ) sin kθ dθ by adaptive quadrature."""
    peak = A * 2 * math.pi * f0 / fs
    kinks = [math.asin(2 * a / peak), math.pi - math.asin(2 * a / peak)] if 2 * a < peak else []
    def integrand(th):
        return mean_measured_sign(peak * math.sin(th), a) * math.sin(k * th)

    val, _ = integrate.quad(integrand, 0.0, math.pi, points=kinks or None, limit=200, epsabs=1e-13)
    return 2 / math.pi * val


def nigam_jennings_psa(acc, dt, period, zeta=0.05):
    """ω_n² max|u| of ü + 2ζω_n u̇ + ω_n² u = −p, p piecewise linear, exact step by expm."""
    w = 2 * math.pi / period
    M = np.zeros((4, 4))
    M[:2, :2] = [[0.0, 1.0], [-w * w, -2 * zeta * w]]
    M[1, 2] = -1.0
    M[2, 3] = 1.0 / dt
    E = linalg.expm(M * dt)
    phi, w0, w1 = E[:2, :2], E[:2, 2] - E[:2, 3], E[:2, 3]
    x, peak = np.zeros(2), 0.0
    for i in range(len(acc) - 1):
        x = phi @ x + w0 * acc[i] + w1 * acc[i + 1]
        peak = max(peak, abs(x[0]))
    return w * w * peak


# =========================================================================== chapter 1

def test_1_1():
    """Peak acceleration A(2πf0)² of 5 cm at 2 Hz."""
    agree("1.1", 0.05 * (2 * math.pi * 2.0) ** 2, rel=EXACT)


def test_1_2():
    """K_f·A(2πf0)² with K_f = M_t P_b/K_t computed from the plant's constants."""
    agree("1.2", KF * 0.05 * (4 * math.pi) ** 2, rel=EXACT)


def test_1_3():
    """√((K_f A ω0²)²/2 + F_c²), the exercise's formula (against the simulator's RMS current)."""
    agree("1.3", math.sqrt((KF * A0 * W0**2) ** 2 / 2 + FC**2))


def test_1_4():
    """Arg-max of |r − x| in the half period after t = 1.25 s, on the Coulomb loop written here."""
    t, r, x, _ = coulomb_loop(FC, periods=2)
    half = slice(12_500, 17_500)
    agree("1.4", 1e3 * float(np.argmax(np.abs(r - x)[half])) / FS)


def test_1_5():
    """FF = F_c = 2 A: feedforward and friction meet at one junction in amperes."""
    agree("1.5", FC)


def _rms_error(fc, ff, **kw):
    t, r, x, _ = coulomb_loop(fc, ff=ff, periods=10, **kw)
    P = int(FS / kw.get("f0", F0))
    return float(np.sqrt(np.mean((r - x)[P:] ** 2)))


def test_1_6():
    """100·(e_rms(FF = 0) − e_rms(FF = 2))/e_rms(FF = 0) on the exact Coulomb loop written here."""
    off, on = _rms_error(FC, 0.0), _rms_error(FC, 2.0)
    agree("1.6", 100 * (off - on) / off)


def test_1_7():
    """The stick time (root of ½K_P a t² + K_D a t = Δi) times 10 kHz."""
    agree("1.7", stick_time() * FS, rel=1e-9)


def test_1_8():
    """A = (4 A − F_c)/(K_f ω0²), in mm: inertial and friction peaks add after a reversal."""
    agree("1.8", 1e3 * (4.0 - FC) / (KF * W0**2), rel=EXACT)


def test_1_9():
    """f0 from (K_f A ω0²)²/2 + F_c² = 2.3²."""
    agree("1.9", math.sqrt(math.sqrt(2 * (2.3**2 - FC**2)) / (KF * A0)) / (2 * math.pi), rel=EXACT)


# =========================================================================== chapter 2

def test_2_1():
    """K_f = (7.74 + 3) kg · P_b/K_t."""
    agree("2.1", (STAGE + 3.0) * P_B / K_T, rel=EXACT)


def test_2_2():
    """K_f = (7.74 + 3) kg · P_b/(2π K_t)."""
    agree("2.2", (STAGE + 3.0) * P_B / (2 * math.pi * K_T), rel=EXACT)


def test_2_3():
    """Power balance of the screw: F/i = 2π K_t/P_b with P_b = 5.08 mm."""
    agree("2.3", 2 * math.pi * K_T / 0.00508, rel=EXACT)


def test_2_4():
    """2 A × 2π K_t/P_b on the paper's screw."""
    agree("2.4", 2.0 * 2 * math.pi * K_T / P_B, rel=EXACT)


def test_2_5():
    """f_n = √(K_P/K_f(22.26 kg))/(2π) with the 15 kg gains, i.e. 15 Hz·√(15/22.26)."""
    agree("2.5", math.sqrt(KP / (22.26 * P_B / K_T)) / (2 * math.pi), rel=EXACT)


def test_2_6():
    """P_s scales with 1/K_f for gains placed on K_f: 15/22.26 (against the simulator's ratio)."""
    agree("2.6", 15.0 / 22.26)


def _kf_fit(x, i):
    d2 = x[2:] - 2 * x[1:-1] + x[:-2]
    w = (i[1:-1] + i[:-2]) / (2 * FS**2)
    return d2, w


def test_2_7():
    """Least-squares 1/K_f = Σw Δ²x/Σw², on three periods of the exact Coulomb loop written here."""
    _, _, x, i = coulomb_loop(FC, periods=3)
    d2, w = _kf_fit(x, i)
    agree("2.7", (np.dot(w, w) / np.dot(w, d2)) / KF)


def test_2_8():
    """Least squares Δ²x = [w, −s]·[1/K_f, F_c/K_f] on the loop written here at F_c = 1.5 A."""
    _, _, x, i = coulomb_loop(1.5, periods=3)
    d2, w = _kf_fit(x, i)
    sigma = np.sign(np.diff(x))
    s = (sigma[1:] + sigma[:-1]) / (2 * FS**2)
    theta = np.linalg.lstsq(np.column_stack([w, -s]), d2, rcond=None)[0]
    agree("2.8", theta[1] / theta[0])


def test_2_9():
    """M_t = 3 A·K_t/(P_b A ω0²), minus the 7.74 kg stage."""
    agree("2.9", 3.0 * K_T / (P_B * A0 * W0**2) - STAGE, rel=EXACT)


def test_2_10():
    """K_P = K_f ω_n², K_D = 2ζω_n K_f with K_f of the 22.26 kg table."""
    kf = 22.26 * P_B / K_T
    agree("2.10", [kf * WN**2, 2 * ZETA * WN * kf], rel=EXACT)


# =========================================================================== chapter 3

def test_3_1():
    """Peak of the step response of K_P/(K_f s² + K_D s + K_P), ζ = 0.6, by scipy.signal.step."""
    wn = 2 * math.pi * 15.0
    kp, kd = KF * wn**2, 2 * 0.6 * wn * KF
    _, y = signal.step(([kp], [KF, kd, kp]), T=np.linspace(0.0, 0.2, 200_001))
    agree("3.1", 100 * (float(np.max(y)) - 1.0))


def test_3_2():
    """Pole placement for ζ = 0.6, f_n = 10 Hz."""
    wn = 2 * math.pi * 10.0
    agree("3.2", [KF * wn**2, 2 * 0.6 * wn * KF], rel=EXACT)


def test_3_3():
    """Maximum of |T(jω)| for ζ = 1 found numerically (bounded scalar minimisation), and its dB."""
    kp, kd = KF * WN**2, 2 * 1.0 * WN * KF

    def neg_T(f):
        s = 2j * math.pi * f
        return -abs((kd * s + kp) / (KF * s**2 + kd * s + kp))

    best = optimize.minimize_scalar(neg_T, bounds=(1.0, 50.0), method="bounded",
                                    options={"xatol": 1e-9})
    agree("3.3", [best.x, 20 * math.log10(-best.fun)], rel=1e-6)


def test_3_4():
    """|1 − T(jω0)|·A of the continuous loop at 2 Hz, 5 cm (against the simulated steady state)."""
    agree("3.4", 1e3 * abs(complex(S_c(2.0))) * 0.05)


def test_3_5():
    """σ_n·‖h‖, h the impulse response of C(z)S(z) of the sampled loop built here (a = 50 µm)."""
    agree("3.5", noise_current_std(5e-5))


def test_3_6():
    """Bisection on the spectral radius of the cubic z(z−1)² + b(z+1)(c1 z − c0), f_n = 30 Hz."""
    wn = 2 * math.pi * 30.0
    loop = dict(kp=KF * wn**2, kd=2 * ZETA * wn * KF)
    lo, hi = 10.0, 10_000.0
    assert spectral_radius(fs=lo, **loop) > 1 > spectral_radius(fs=hi, **loop)
    while hi - lo > 1e-4:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if spectral_radius(fs=mid, **loop) < 1 else (mid, hi)
    agree("3.6", hi, rel=1e-6)


def test_3_7():
    """Brent root of the closed-loop noise current (filtered D, loop's reaction in) = 1 A, 10 µm."""
    fc = optimize.brentq(lambda c: noise_current_std(1e-5, cutoff=c) - 1.0, 10.0, 4000.0)
    agree("3.7", fc)


def test_3_8():
    """Roots of K_f s² + K_P over six decades of K_P all lie on the imaginary axis: no crossing."""
    real = np.concatenate([np.roots([KF, 0.0, k]).real for k in np.logspace(0, 6, 13)])
    crosses = bool(np.any(real < -1e-9) and np.any(real > 1e-9))
    agree("3.8", crosses)


def test_3_9():
    """The four Jury margins of the cubic at its stability limit (found by bisection here)."""
    lo, hi = 10.0, 10_000.0
    while hi - lo > 1e-9 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if spectral_radius(fs=mid) < 1 else (mid, hi)
    _, a2, a1, a0 = characteristic(fs=hi)
    margins = {"p1": 1 + a2 + a1 + a0, "pm1": 1 - a2 + a1 - a0, "a0": 1 - abs(a0),
               "det": abs(a0**2 - 1) - abs(a0 * a2 - a1)}
    agree("3.9", min(margins, key=lambda k: abs(margins[k])))


# =========================================================================== chapter 4

def test_4_1():
    """½ K_f A ω0² at 4 cm, 2.5 Hz."""
    agree("4.1", 0.5 * KF * 0.04 * (2 * math.pi * 2.5) ** 2, rel=EXACT)


def test_4_2():
    """Stick time at F_c = 2.5 A: the positive root of the ramp equation (np.roots), ms."""
    agree("4.2", 1e3 * stick_time(fc=2.5), rel=1e-9)


def test_4_3():
    """i_0 = F_c − K_f A ω0² at F_c = 2.5 A."""
    agree("4.3", 2.5 - KF * A0 * W0**2, rel=EXACT)


def test_4_4():
    """FF = F_c − ½ K_f A ω0²: the drive at the stop just reaches −F_c."""
    agree("4.4", FC - 0.5 * KF * A0 * W0**2, rel=EXACT)


def test_4_5():
    """Largest |r − x| after the first period at F_c = 0.75 A, on the Coulomb loop written here."""
    t, r, x, _ = coulomb_loop(0.75, periods=10)
    agree("4.5", 1e3 * float(np.max(np.abs(r - x)[int(FS):])))


def test_4_6():
    """K_D from ½K_P a t² + K_D a t = Δi at t = 4.5 ms, then ζ = K_D/(2ω_n K_f)."""
    a, t = A0 * W0**2, 4.5e-3
    kd = (2 * FC - KF * a - 0.5 * KP * a * t * t) / (a * t)
    agree("4.6", kd / (2 * WN * KF), rel=1e-9)


def test_4_7():
    """Stick time with F_c − FF = 1.6 A (np.roots), ms."""
    agree("4.7", 1e3 * stick_time(fc=2.0, ff=0.4), rel=1e-9)


def test_4_9():
    """Intervals with Δx = 0 in one period at F_c = 3.5 A, on the Coulomb loop written here."""
    _, _, x, _ = coulomb_loop(3.5, periods=1)
    agree("4.9", int(np.sum(np.diff(x) == 0.0)))


# =========================================================================== chapter 5

def test_5_1():
    """|H_3| = (4/(3π))/0.5³, the square wave's third coefficient over U_1³ (and by FFT)."""
    theta = (np.arange(2**16) + 0.5) * 2 * np.pi / 2**16
    y3 = 2 * abs(np.fft.rfft(np.sign(0.5 * np.cos(theta)))[3]) / theta.size
    assert y3 == pytest.approx(4 / (3 * math.pi), rel=1e-6)
    agree("5.1", 4 / (3 * math.pi) / 0.5**3, rel=EXACT)


def test_5_2():
    """Half-wave symmetry y(t + T/2) = −y(t) cancels every even bin, DC included: {0, 2, …, 10}."""
    agree("5.2", set(range(0, 11, 2)))


def test_5_3():
    """4|F_c − FF|/(5π)·|P_s(j5ω0)| with F_c = 2 A, FF = 1.2 A."""
    agree("5.3", 4 * 0.8 / (5 * math.pi) * abs(complex(Ps(5.0))), rel=EXACT)


def test_5_4():
    """(5/3)·|P_s(j3ω0)|/|P_s(j5ω0)|."""
    agree("5.4", 5 / 3 * abs(complex(Ps(3.0))) / abs(complex(Ps(5.0))), rel=EXACT)


def test_5_5():
    """b_eq = 4F_c/(πV) with V = Aω0 at 0.5 Hz."""
    agree("5.5", 4 * FC / (math.pi * A0 * 2 * math.pi * 0.5), rel=EXACT)


def test_5_6():
    """The F_c at which |Y_9| of the loop written here falls 1 % below the formula, interpolated."""
    levels = np.linspace(2.0, 2.6, 25)
    err = []
    for fc in levels:
        _, _, x, _ = coulomb_loop(fc, periods=2)  # steady state after one period
        y9 = abs(spectra(x, int(FS), skip=1)[0, 9])
        err.append(y9 / (fc * 4 / (9 * math.pi) * abs(complex(Ps(9.0)))) - 1.0)
    agree("5.6", float(np.interp(0.01, -np.array(err), levels)))


def test_5_7():
    """Harmonic balance iterated: X1 = ((K_D s + K_P)R + 4FF/π)/(K_f s² + (K_D + b_eq)s + K_P)."""
    s, R, x1 = 1j * W0, -1j * A0, -1j * A0
    for _ in range(200):
        b_eq = 4 * FC / (math.pi * abs(s * x1))
        x1 = ((KD * s + KP) * R + 4 * 1.0 / math.pi) / (KF * s**2 + (KD + b_eq) * s + KP)
    agree("5.7", 1e3 * abs(R - x1), rel=1e-6)


def test_5_9():
    """FF = F_c − 10 µm/((4/(3π))|P_s(j3ω0)|): the under-compensating side of the V."""
    agree("5.9", FC - 1e-5 / (4 / (3 * math.pi) * abs(complex(Ps(3.0)))), rel=EXACT)


# =========================================================================== chapter 6

def test_6_1():
    """F^0.99(2, 8) = 4[(0.01)^(−1/4) − 1], confirmed by scipy.stats.f.ppf."""
    closed = 4 * (0.01 ** (-1 / 4) - 1)
    assert closed == pytest.approx(stats.f.ppf(0.99, 2, 8), rel=1e-9)
    agree("6.1", closed, rel=1e-9)


def test_6_2():
    """Flags of Eq. 8 (written here) at η = 0.85 over seeds 0…99 of y = T r + S n, both by lfilter
    of the sampled loop built here; the noise drawn as simulate draws it (uniform on (−a, a), one
    draw per sample, numpy's default_rng(seed)); 10 periods, the first skipped."""
    nc, dc, bg, ag = sampled_loop()
    chi = characteristic()
    r = A0 * np.sin(2 * np.pi * np.arange(100_000) / FS)
    motion = signal.lfilter(np.polymul(nc, bg), chi, r)
    flagged = 0
    for seed in range(100):
        n = np.random.default_rng(seed).uniform(-1e-4, 1e-4, 100_000)
        y = motion + signal.lfilter(np.polymul(dc, ag), chi, n)
        flagged += int(np.sum(significant(spectra(y, int(FS)), 0.85)[2:]))
    agree("6.2", flagged / (100 * 9))


def test_6_3():
    """√(E[Eq. 4]_10/E[Eq. 4]_2), N = 9, from the leakage covariance; D filtered at 400 Hz."""
    ratio = math.sqrt(eq4_mean(*leakage(10, 400.0), 9) / eq4_mean(*leakage(2, 400.0), 9))
    agree("6.3", ratio)


def test_6_4():
    """|S(j2π·12)|·2σ_n/√(PN), σ_n = a/√3, continuous S, a = 50 µm, P = 10⁴, N = 9."""
    agree("6.4", abs(complex(S_c(12.0))) * 2 * (5e-5 / math.sqrt(3)) / math.sqrt(10_000 * 9),
          rel=EXACT)


def test_6_5():
    """Black box: simulate(ff_gain=2.0, f0_hz=1.6) read by the Eq. 8 test written here."""
    from shaketable_lab.simulation import simulate

    res = simulate(ff_gain=2.0, f0_hz=1.6)
    agree("6.5", significant_set(spectra(res.y, 6250)))


def test_6_6():
    """λ_6 = E[Eq. 4]/Var(mean) at N = 9 from the leakage covariance: > 1 means conservative."""
    V, c = leakage(6)
    lam = eq4_mean(V, c, 9) / var_of_mean(V, c, 9)
    agree("6.6", "conservative" if lam > 1.1 else ("liberal" if lam < 0.9 else "calibrated"))


def test_6_7():
    """The η with 1 − η <= 2 % and √(F^η/F^0.95) <= 1.35 for F(2, 16), by scipy.stats.f."""
    ok = [e for e in ("0.9", "0.95", "0.99", "0.999")
          if 1 - float(e) <= 0.02 + 1e-12
          and math.sqrt(stats.f.ppf(float(e), 2, 16) / stats.f.ppf(0.95, 2, 16)) <= 1.35]
    assert len(ok) == 1
    agree("6.7", ok[0])


def test_6_8():
    """√(E[Eq. 4](N = 4)/E[Eq. 4](N = 19)) at k = 2 from the leakage covariance."""
    V, c = leakage(2)
    agree("6.8", math.sqrt(eq4_mean(V, c, 4) / eq4_mean(V, c, 19)))


def test_6_9():
    """λ_2 = E[Eq. 4]/Var(mean), N = 5, from V_2, c_2 built here from S's impulse response."""
    V, c = leakage(2)
    agree("6.9", eq4_mean(V, c, 5) / var_of_mean(V, c, 5))


def test_6_10():
    """Smallest N with √(F^0.95(2, 2(N−1))·σ_n² E[Eq. 4]_3(N)) < 1.2e-7 m, ±0.1 mm of noise."""
    V, c = leakage(3)
    sigma2 = 1e-4**2 / 3
    n = next(N for N in range(2, 101)
             if math.sqrt(stats.f.ppf(0.95, 2, 2 * (N - 1)) * sigma2 * eq4_mean(V, c, N)) < 1.2e-7)
    agree("6.10", n)


# =========================================================================== chapter 7

def test_7_1():
    """Grid arithmetic: the 0.2 A grid misses 3.07 A by 70 mA, one refinement (20 mA steps around
    the best coarse point) by 10 mA, within 0.5 % of F_c."""
    fc, tol = 3.07, 0.005 * 3.07
    coarse = np.arange(0.0, 6.0 + 1e-9, 0.2)
    best = coarse[np.argmin(np.abs(coarse - fc))]
    fine = best + np.arange(-10, 11) * 0.02
    levels = [np.min(np.abs(coarse - fc)), np.min(np.abs(fine - fc))]
    agree("7.1", str(next(i for i, miss in enumerate(levels) if miss <= tol)))


def _run(**kw):
    from shaketable_lab.simulation import simulate

    return simulate(**kw)


def test_7_2():
    """Black box: simulate(ff_gain=4.5, ±10 µm, seed 2019); N_K counted by the Eq. 8 here."""
    res = _run(ff_gain=4.5, noise_m=1e-5, seed=2019)
    agree("7.2", len(significant_set(spectra(res.y, int(FS)))))


def test_7_3():
    """Black box: simulate(ff_gain=1.25, ±10 µm, seed 2019); J_Σ = Σ_(k=2..10)|Ȳ_k|/|Ȳ_1| here."""
    mean, _ = eq4(spectra(_run(ff_gain=1.25, noise_m=1e-5, seed=2019).y, int(FS)))
    agree("7.3", float(np.sum(np.abs(mean[2:])) / abs(mean[1])))


def test_7_4():
    """Black box: the FF = F_c run; h = min over k = 3,5,7,9 of √(F^0.99 σ²_k)·πk/(4|P_s(jkω0)|)."""
    Y = spectra(_run(ff_gain=2.0, noise_m=1e-5, seed=2019).y, int(FS))
    _, var = eq4(Y)
    k = np.array([3, 5, 7, 9])
    h = np.sqrt(stats.f.ppf(0.99, 2, 2 * (Y.shape[0] - 1)) * var[k]) * np.pi * k \
        / (4 * np.abs(Ps(k * 1.0)))
    agree("7.4", float(h.min()))


def test_7_5():
    """Black box: FF = 2 A, ±0.1 mm, seed 2019, D filtered at 2 kHz; Eq. 8 written here."""
    res = _run(ff_gain=2.0, noise_m=1e-4, seed=2019, derivative_cutoff_hz=2000.0)
    agree("7.5", significant_set(spectra(res.y, int(FS))))


def test_7_6():
    """Σ_(k=3,5,7,9) 4|P_s(jk·2 Hz)|/(πk) over |Ȳ_1| of the black-box FF = 0 run at 2 Hz."""
    mean, _ = eq4(spectra(_run(ff_gain=0.0, f0_hz=2.0, noise_m=1e-5, seed=2019).y, 5000))
    k = np.array([3, 5, 7, 9])
    agree("7.6", float(np.sum(4 * np.abs(Ps(2.0 * k)) / (np.pi * k))) / abs(mean[1]))


def test_7_8():
    """FF* = F_c: the viscous pulse's harmonics are in quadrature with (F_c − FF) sgn, so they add
    in power and leave the minimum at F_c."""
    agree("7.8", FC)


# =========================================================================== chapter 8

def test_8_2():
    """RMS of r − x in % of 5 cm without feedforward, on the noise-free Coulomb loop here."""
    agree("8.2", 100 * _rms_error(FC, 0.0, A=0.05) / 0.05)


def test_8_3():
    """Peak error in % of 5 cm at FF = 0 minus at FF = F_c, on the noise-free loop written here."""
    def peak(ff):
        t, r, x, _ = coulomb_loop(FC, ff=ff, periods=10, A=0.05)
        return 100 * float(np.max(np.abs(r - x)[int(FS):])) / 0.05

    agree("8.3", peak(0.0) - peak(FC))


def test_8_4():
    """4F_c/(3π)·|P_s(j6·2π)| in µm (2 Hz reference)."""
    agree("8.4", 1e6 * 4 * FC / (3 * math.pi) * abs(complex(Ps(6.0))), rel=EXACT)


def test_8_6():
    """'same': friction and FF meet at one current junction in amperes, FF = F_c on any K_f."""
    agree("8.6", "same")


def test_8_7():
    """The quadrature budget written here at FF = 1 A, mm."""
    agree("8.7", 1e3 * budget_rms(1.0), rel=1e-9)


def test_8_9():
    """Brent root of the budget written here = 0.40 mm on FF in [0, F_c]."""
    agree("8.9", optimize.brentq(lambda ff: 1e3 * budget_rms(ff) - 0.40, 0.0, FC, xtol=1e-12),
          rel=1e-6)


def test_8_10():
    """Brent root of the budget written here at FF = F_c = 0.50 mm on f0."""
    agree("8.10", optimize.brentq(lambda f: 1e3 * budget_rms(FC, f0=f) - 0.50, 0.1, 10.0,
                                  xtol=1e-12), rel=1e-6)


# =========================================================================== chapter 9

def test_9_1():
    """F_c/K_f of the 2π plant for the 7.74 kg stage alone, m/s²."""
    agree("9.1", FC / (STAGE * P_B / (2 * math.pi * K_T)), rel=EXACT)


def test_9_2():
    """η' = F.cdf(F.ppf(0.95, 2, 6)·3/4, 2, 6) by scipy.stats.f."""
    agree("9.2", stats.f.cdf(stats.f.ppf(0.95, 2, 6) * 3 / 4, 2, 6), rel=1e-9)


def test_9_3():
    """P = 1 − (1 − s/2a)²/2 for the triangular noise difference, s = Aω0T, a = 70 µm."""
    s, a = A0 * W0 / FS, 7e-5
    agree("9.3", 1 - 0.5 * (1 - s / (2 * a)) ** 2, rel=EXACT)


def test_9_4():
    """β = Aω0T/(2a) <= 1, then FF* = F_c b_3/g_3 = 10 F_c (a/(Aω0T))² at 45 µm."""
    step, a = A0 * W0 / FS, 4.5e-5
    assert step / (2 * a) <= 1
    agree("9.4", 10 * FC * (a / step) ** 2, rel=1e-9)


def test_9_6():
    """√((K_P/2)/K_f)/(2π), the paper's printed K_P = 4700.4 A/m: P-only loop at half the gain."""
    agree("9.6", math.sqrt(4700.4 / 2 / KF) / (2 * math.pi), rel=1e-9)


def test_9_9():
    """The budget written here with g_k of the measured sign by quadrature (±70 µm), FF = 21 A."""
    g = np.array([measured_sign_coefficient(k, 7e-5) for k in range(11)])
    agree("9.9", 1e3 * budget_rms(21.0, g=g))


def test_9_10():
    """g_3/b_3 by adaptive quadrature of the mean measured sign at ±20 µm."""
    agree("9.10", measured_sign_coefficient(3, 2e-5) / (4 / (3 * math.pi)))


def test_9_11():
    """Brent root of b_3/g_3(a) = 1.1 with g_3 by quadrature, µm."""
    b3 = 4 / (3 * math.pi)
    a = optimize.brentq(lambda a: b3 / measured_sign_coefficient(3, a) - 1.1, 1e-7, 4e-5,
                        xtol=1e-13)
    agree("9.11", 1e6 * a)


def test_9_12():
    """Smallest N whose no-Bessel false-alarm rate 1 − F.cdf(F.ppf(.95)·(N−1)/N) is <= 7 %."""
    def false_alarms(N):
        d = 2 * (N - 1)
        return 1 - stats.f.cdf(stats.f.ppf(0.95, 2, d) * (N - 1) / N, 2, d)

    agree("9.12", next(N for N in range(2, 200) if false_alarms(N) <= 0.07))


# =========================================================================== chapter 10

def test_10_1():
    """|S(jω0)|·A/√2 of the continuous loop at 2 Hz, 5 cm (against the simulator's RMS)."""
    agree("10.1", 1e3 * abs(complex(S_c(2.0))) * 0.05 / math.sqrt(2))


def test_10_3():
    """A* = 2F_c/(K_f ω0²) at 2 Hz, cm."""
    agree("10.3", 100 * 2 * FC / (KF * (4 * math.pi) ** 2), rel=EXACT)


def test_10_4():
    """Black box: simulate(FF = 2, 0.25 Hz, 1 cm, 4 periods, ±10 µm, seed 7); Eq. 7 written here."""
    res = _run(ff_gain=2.0, f0_hz=0.25, amplitude_m=0.01, periods=4, noise_m=1e-5, seed=7)
    agree("10.4", cost_eq7(spectra(res.y, 40_000)))


def test_10_5():
    """Black box: Coulomb(2) and Viscous(2, 5) at FF = 2 A; only |Y_1| changes much (DFT here)."""
    from shaketable_lab.friction import Coulomb, Viscous

    amp = [np.abs(eq4(spectra(_run(ff_gain=2.0, friction=f).y, int(FS)))[0])
           for f in (Coulomb(2.0), Viscous(2.0, 5.0))]
    d = np.abs(amp[1] - amp[0])
    agree("10.5", "sinusoidal" if d[1] > 10 * d[2:].max() else "odd")


def test_10_6():
    """Black box: Stribeck(2, 3, 5e-3) and Coulomb(2) at FF = 2 A, 1 Hz, 1 cm, noise-free; the
    k >= 2 whose |Y_k| (DFT here) is over ten times the Coulomb plant's."""
    from shaketable_lab.friction import Coulomb, Stribeck

    amp = [np.abs(eq4(spectra(_run(ff_gain=2.0, friction=f, amplitude_m=0.01, periods=4).y,
                              int(FS)))[0]) for f in (Coulomb(2.0), Stribeck(2.0, 3.0, 5e-3))]
    agree("10.6", {k for k in range(2, 11) if amp[1][k] > 10 * amp[0][k]})


def test_10_8():
    """Black box: the three structures at 10 Hz, 1 cm (±10 µm, seed 7); RMS of r − x read here."""
    kw = dict(f0_hz=10.0, amplitude_m=0.01, noise_m=1e-5, seed=7)
    runs = {"friction": _run(ff_gain=2.0, **kw), "acceleration": _run(acceleration_ff=True, **kw),
            "both": _run(ff_gain=2.0, acceleration_ff=True, **kw)}
    rms = {k: float(np.sqrt(np.mean((r.r - r.x)[1000:] ** 2))) for k, r in runs.items()}
    agree("10.8", min(rms, key=rms.get))


def test_10_9():
    """k = 3 Fourier coefficient of the Stribeck law along v = Aω0 cos θ over that of sgn(cos θ)."""
    theta = (np.arange(2**16) + 0.5) * 2 * np.pi / 2**16
    v = 0.005 * W0 * np.cos(theta)
    law = np.sign(v) * (2.0 + (3.0 - 2.0) * np.exp(-(v / 5e-3) ** 2))
    c3 = np.fft.rfft(law)[3] / np.fft.rfft(np.sign(np.cos(theta)))[3]
    assert abs(c3.imag) < 1e-9
    agree("10.9", c3.real)


def test_10_10():
    """A = 10 W/ω0 with W = K_D a/K_f (= 2ζω_n a), a = 10 µm, 0.5 Hz; mm."""
    agree("10.10", 1e3 * 10 * (KD * 1e-5 / KF) / (2 * math.pi * 0.5), rel=EXACT)


# =========================================================================== chapter 11

def test_11_7():
    """Black box: simulate(FF = 1.3 A, the lab's opening settings); Eq. 3, 4, 8, 7 written here."""
    from shaketable_lab.widgets.model import LabSettings

    res = _run(ff_gain=1.3, **LabSettings().simulation_kwargs())
    agree("11.7", cost_eq7(spectra(res.y, int(FS))))


def test_11_5():
    """Brent root of √(i_clean² + i_noise²) = 5 A on the cutoff: i_clean the RMS current of the
    noise-free loop written here (FF = 2 A, the lab's 10 cm at 1 Hz), i_noise the stationary noise
    current of the filtered sampled loop built here at ±0.1 mm (independent: they add in power)."""
    def rms_current(cutoff):
        _, _, _, i = coulomb_loop(FC, ff=FC, periods=10, cutoff=cutoff)
        return math.hypot(float(np.sqrt(np.mean(i[int(FS):] ** 2))),
                          noise_current_std(1e-4, cutoff=cutoff))

    agree("11.5", optimize.brentq(lambda c: rms_current(c) - 5.0, 50.0, 500.0, xtol=0.01))


# =========================================================================== chapter 12

def _el_centro():
    from shaketable_lab.earthquakes.ground_motion import el_centro_1940

    return el_centro_1940()


def test_12_1():
    """The largest |dd/dt| of the scale-1 command's displacement, differentiated here (central
    differences), against the command's own velocity: the same record integrated once."""
    from shaketable_lab.earthquakes import table_command

    c = table_command(_el_centro(), scale=1.0)
    agree("12.1", float(np.max(np.abs(np.gradient(c.displacement_m, c.t_s)))))


def test_12_2():
    """0.75 × 76.2 mm over the full-scale command's peak displacement (the text's number, read
    from table_command at scale 1): the command is linear in the scale."""
    from shaketable_lab.earthquakes import table_command

    agree("12.2", 0.75 * 0.0762 / table_command(_el_centro(), scale=1.0).peak_displacement_m)


def test_12_3():
    """Nigam–Jennings recursion by expm written here, T_n = 1 s, ζ = 0.05, the record's samples."""
    m = _el_centro()
    agree("12.3", nigam_jennings_psa(m.acceleration_g, m.dt_s, 1.0))


def test_12_4():
    """ε t²/2 with ε = 0.001 g over the record's duration."""
    agree("12.4", 0.5 * 0.001 * G0 * _el_centro().duration_s ** 2, rel=EXACT)


def test_12_5():
    """2F_c/(K_f g): friction flips from +F_c to −F_c."""
    agree("12.5", 2 * FC / (KF * G0), rel=EXACT)


def test_12_6():
    """Similitude: played λ = 2 times slower, accelerations scale by 1/λ² (the check's 2 % covers
    the baseline filter's fixed corner)."""
    agree("12.6", 1 / 2.0**2)


def test_12_7():
    """sup |1 − T| = 1: |S|² = u⁴/((1 − u²)² + 4ζ²u²) rises monotonically to 1 when 4ζ² >= 2."""
    u = np.geomspace(1e-3, 1e4, 100_001)
    mag = u**2 / np.sqrt((1 - u**2) ** 2 + 4 * ZETA**2 * u**2)
    assert 4 * ZETA**2 >= 2 and np.all(np.diff(mag) > 0) and mag[-1] < 1
    agree("12.7", 1.0)


def test_12_11():
    """Nigam–Jennings recursion by expm written here, T_n = 1.5 s, ζ = 0.05."""
    m = _el_centro()
    agree("12.11", nigam_jennings_psa(m.acceleration_g, m.dt_s, 1.5))


def test_12_12():
    """(15 A − 2 A)/((K_f/M_t)|a|) − 15 kg, |a| the similitude command's peak acceleration (read
    from table_command(scale=0.36, time_scale=0.6))."""
    from shaketable_lab.earthquakes import table_command

    a = table_command(_el_centro(), scale=0.36, time_scale=0.6).peak_acceleration_g * G0
    agree("12.12", (15.0 - FC) / (KF / M_T * a) - M_T)


# =========================================================================== chapter 13

Q_PRESET = P_B / 8192  # the preset's 2048-line encoder read in quadrature


def test_13_1():
    """P_b/(4 × 1000) in µm."""
    agree("13.1", 1e6 * P_B / 4000, rel=EXACT)


def test_13_2():
    """q/√12 of the 1000-line encoder, µm."""
    agree("13.2", 1e6 * P_B / 4000 / math.sqrt(12), rel=EXACT)


def test_13_3():
    """A = 2.5 g/ω0² at 5 Hz, mm."""
    agree("13.3", 1e3 * 2.5 * G0 / (2 * math.pi * 5.0) ** 2, rel=EXACT)


def test_13_4():
    """K_D·q·f_s at 2 kHz, q = P_b/8192."""
    agree("13.4", KD * Q_PRESET * 2000.0, rel=EXACT)


def test_13_5():
    """f_c = −(f_s/2π) ln(1 − 0.05/(K_D q f_s))."""
    agree("13.5", -FS / (2 * math.pi) * math.log(1 - 0.05 / (KD * Q_PRESET * FS)), rel=EXACT)


def test_13_6():
    """Largest N for which z^N·z(z − 1)² + b(z + 1)(c1 z − c0) keeps its roots inside |z| = 1."""
    def stable(N):
        return np.max(np.abs(np.roots(characteristic(delay=N)))) < 1

    first_unstable = next(N for N in range(0, 1000) if not stable(N))
    assert not any(stable(N) for N in range(first_unstable, first_unstable + 10))
    agree("13.6", first_unstable - 1)


def test_13_7():
    """Quasi-static presliding x = −(F_s/σ0) ln(1 − F/F_s) at 1 A, the default LuGre's F_s, σ0."""
    from shaketable_lab.friction import LuGre

    lu = LuGre()
    fs_, s0 = lu.static_a, lu.bristle_stiffness_a_per_m
    agree("13.7", -1e6 * fs_ / s0 * math.log(1 - 1.0 / fs_))


def test_13_8():
    """Black box: the preset at 4 Hz, 3.8 cm, FF = 2 A; the share of samples at ±15 A, here."""
    res = _run(table="stii", ff_gain=2.0, f0_hz=4.0, amplitude_m=0.038)
    agree("13.8", 100 * float(np.mean(np.abs(res.i) >= 15.0 * (1 - 1e-12))))


def test_13_10():
    """d_k = α d_(k−1) + (1 − α)(e_k − e_(k−1)) f_s run as a loop on a one-count step, K_D d_10."""
    alpha = math.exp(-2 * math.pi * 300.0 / FS)
    d, e_prev = 0.0, 0.0
    for _ in range(11):  # k = 0 … 10
        d = alpha * d + (1 - alpha) * (Q_PRESET - e_prev) * FS
        e_prev = Q_PRESET
    agree("13.10", KD * d, rel=1e-9)


def test_13_11():
    """The coarsest catalogue encoder with K_D f_s P_b/(4L) <= 1 A."""
    ok = [L for L in (500, 1000, 2048, 4096, 8192) if KD * FS * P_B / (4 * L) <= 1.0]
    agree("13.11", str(min(ok)))


# =========================================================================== chapter 14

def test_14_1():
    """f_s/⌊f_s/7⌋: the smallest f0 >= 7 Hz with a whole number of samples per period."""
    agree("14.1", FS / math.floor(FS / 7.0), rel=EXACT)


def _mystery_floor_10():
    """√(Eq. 5) over 10 periods (after one skipped) of the mystery table's 81-period FF = 0 run,
    Eq. 4 and Eq. 5 written here (the table's run is the black box)."""
    from shaketable_lab.simulation.mystery import MysteryTable

    rec = MysteryTable(13).run(ff_gain=0.0, f0_hz=1.0, amplitude_m=0.05, periods=81)
    y = np.asarray(rec.column("y"))[:11 * int(FS)]
    _, var = eq4(spectra(y, int(FS)))
    return math.sqrt(float(np.mean(var[2:])))


def test_14_2():
    """The 10-period floor (computed here) divided by √(160/10) = 4."""
    agree("14.2", _mystery_floor_10() / 4)


def test_14_3():
    """N = 10·3² periods."""
    agree("14.3", 10 * 3**2)


def test_14_4():
    """Saw-tooth series of a ramp: |Y_6| = s T0/(6π), s = 0.2 mm/s (against the drift file's)."""
    agree("14.4", 2e-4 * 1.0 / (6 * math.pi))


def test_14_5():
    """Black box: the mystery table's saturation run; |i| at 15 A after the first period, here."""
    from shaketable_lab.simulation.mystery import MysteryTable

    rec = MysteryTable(13).run(f0_hz=4.0, amplitude_m=0.034, ff_gain=2.0, periods=6)
    i = np.asarray(rec.column("i"))[2500:]
    agree("14.5", float(np.mean(np.abs(i) >= 15.0 * (1 - 1e-6))))


def test_14_7():
    """s = 2π f/T0, f the 10-period floor computed here: the saw tooth's leak sT0/(2π) into H_2."""
    agree("14.7", 2 * math.pi * _mystery_floor_10() / 1.0)
