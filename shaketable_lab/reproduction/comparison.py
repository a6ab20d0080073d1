"""FF = 0 against FF = FF*: the compensation comparison, the error budget and the residual harmonics.

:func:`compare_compensation` tunes FF on the model and simulates both runs
with the same noise; :func:`predicted_tracking_error` predicts their RMS
error from the harmonic formula; :func:`reversal_lag_harmonics` and
:func:`residual_harmonics` explain what FF = F_c leaves (chapter 8).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from shaketable_lab import _validate
from shaketable_lab.friction import Coulomb, Friction, Stribeck, Viscous
from shaketable_lab.hosidf import analyze_simulation
from shaketable_lab.model.control_design import PAPER_GAINS, PDGains
from shaketable_lab.model.plant import PAPER_PLANT, PlantParameters
from shaketable_lab.reproduction.paper import PAPER_NOISE_M
from shaketable_lab.simulation import simulate
from shaketable_lab.theory import process_sensitivity, sign_fourier_coefficients
from shaketable_lab.tuning import tune_feedforward

if TYPE_CHECKING:  # annotations only
    from shaketable_lab.hosidf import HarmonicAnalysis
    from shaketable_lab.simulation import SimulationResult
    from shaketable_lab.tuning import TuningResult

__all__ = ["harmonic_suppression", "CompensationComparison", "compare_compensation",
           "TrackingErrorPrediction", "predicted_tracking_error", "reversal_lag_window_s",
           "reversal_lag_harmonics", "ResidualCase", "residual_harmonics"]


def harmonic_suppression(uncompensated, compensated, k_min: int = 2) -> float:
    """Ratio of the summed higher-harmonic amplitudes k >= k_min, uncompensated over compensated.

    Parameters
    ----------
    uncompensated, compensated : HarmonicAnalysis
        The analyses of the two runs (FF = 0 and FF = FF*).
    k_min : int
        The lowest harmonic counted (default 2: every harmonic above the fundamental).

    Returns
    -------
    float
        The ratio (``inf`` when the compensated run has no higher harmonics).
    """
    a = uncompensated.amplitude[k_min:].sum()
    b = compensated.amplitude[k_min:].sum()
    return float(a / b) if b > 0 else math.inf


@dataclass(frozen=True, eq=False)
class CompensationComparison:
    """Uncompensated (FF = 0) against compensated (FF = FF*) runs and analyses.

    Attributes
    ----------
    tuning : TuningResult
    uncompensated, compensated : SimulationResult
    analysis_uncompensated, analysis_compensated : HarmonicAnalysis
    """

    tuning: TuningResult
    uncompensated: SimulationResult
    compensated: SimulationResult
    analysis_uncompensated: HarmonicAnalysis
    analysis_compensated: HarmonicAnalysis

    @property
    def suppression(self) -> float:
        """Summed harmonic amplitude k >= 2, uncompensated / compensated."""
        return harmonic_suppression(self.analysis_uncompensated, self.analysis_compensated)

    def metrics_rows(self, units=("mm", "%")) -> list[dict]:
        """Tracking metrics of both runs as table rows (r − x over the periods after the first).

        Parameters
        ----------
        units : sequence of str
            Which error rows to give: ``"mm"`` (millimetres) and/or ``"%"``
            (percent of the amplitude A).  At A = 10 cm both give the same
            numbers (1 mm = 1 % of A): choose one.  The RMS current is always given.
        """
        units = tuple(units)
        if not units or any(u not in ("mm", "%") for u in units):
            raise ValueError(f"units must be a non-empty selection of 'mm' and '%', got {units!r}")
        m0, m1 = self.uncompensated.metrics(), self.compensated.metrics()
        table = []
        if "mm" in units:
            table += [("RMS error (mm)", 1e3 * m0.rms_error_m, 1e3 * m1.rms_error_m),
                      ("peak error (mm)", 1e3 * m0.max_error_m, 1e3 * m1.max_error_m)]
        if "%" in units:
            table += [("RMS error (% of A)", m0.rms_error_percent, m1.rms_error_percent),
                      ("peak error (% of A)", m0.max_error_percent, m1.max_error_percent)]
        table.append(("RMS current (A)", m0.rms_current_a, m1.rms_current_a))
        return [{"metric": label, "FF = 0": a, f"FF* = {self.tuning.ff_opt:.3g} A": b,
                 "change (%)": 100.0 * (b - a) / a} for label, a, b in table]

    def error_budget_rows(self) -> list[dict]:
        """The RMS error of both runs, predicted by :func:`predicted_tracking_error` and simulated.

        Returns
        -------
        list of dict
            One row per run (FF = 0 and FF*): the three predicted parts (mm
            amplitudes), the predicted and simulated RMS (mm) and their
            relative difference.
        """
        settings = self.uncompensated.settings
        rows = []
        for run in (self.uncompensated, self.compensated):
            p = predicted_tracking_error(coulomb_a=run.friction.coulomb_a, ff_gain=run.ff_gain,
                                         amplitude_m=settings.amplitude_m, f0_hz=settings.f0_hz,
                                         gains=settings.gains)
            sim = run.metrics().rms_error_m
            rows.append({"FF (A)": run.ff_gain, "linear error at f0 (mm)": 1e3 * p.linear_m,
                         "friction error at f0 (mm)": 1e3 * p.fundamental_m,
                         "harmonics k >= 3, root-sum-square (mm)":
                             1e3 * float(np.sqrt(np.sum(p.harmonics_m**2))),
                         "predicted RMS (mm)": 1e3 * p.rms_m, "simulated RMS (mm)": 1e3 * sim,
                         "difference (%)": 100.0 * (p.rms_m - sim) / sim})
        return rows

    def harmonics_rows(self, harmonics: int = 9) -> list[dict]:
        """Harmonic amplitudes of both runs, the threshold of the compensated one, and the harmonic formula.

        Parameters
        ----------
        harmonics : int
            Highest k listed (<= the analysed K).

        Returns
        -------
        list of dict
            One row per k = 1…harmonics, amplitudes in µm; the formula of
            :func:`~shaketable_lab.theory.predicted_harmonics` (FF = 0, the
            run's F_c and gains) and its relative difference from the simulated
            uncompensated value, for odd k >= 3.
        """
        a0, a1 = self.analysis_uncompensated, self.analysis_compensated
        K = _validate.whole_number("harmonics", harmonics, minimum=2)
        if K > a0.k[-1]:
            raise _validate.ParameterError(f"{{0}} must be <= the analysed K = {a0.k[-1]}, got {K}", "harmonics")
        from shaketable_lab.theory import predicted_harmonics

        settings = self.uncompensated.settings
        formula = predicted_harmonics(coulomb_a=self.uncompensated.friction.coulomb_a,
                                      ff_gain=0.0, f0_hz=settings.f0_hz, harmonics=K,
                                      gains=settings.gains)
        thr = np.sqrt(a1.threshold * a1.variance)
        rows = []
        for k in range(1, K + 1):
            pred = formula[k] if k >= 2 else None
            sim = a0.amplitude[k]
            rows.append({
                "k": k, "FF = 0 (µm)": 1e6 * sim,
                "formula (µm)": None if pred is None else 1e6 * pred,
                "formula vs simulated (%)": (100.0 * (pred - sim) / sim
                                             if pred is not None and k % 2 == 1 else None),
                "FF* (µm)": 1e6 * a1.amplitude[k], "threshold at FF* (µm)": 1e6 * thr[k],
                "significant FF = 0 / FF*": f"{'yes' if a0.significant[k] else 'no'} / "
                                            f"{'yes' if a1.significant[k] else 'no'}"})
        return rows


def compare_compensation(*, friction: Friction | None = None, noise_m: float = PAPER_NOISE_M,
                         seed: int = 2019, harmonics: int = 10, eta: float = 0.95,
                         ff_max: float = 30.0, method: str = "paper",
                         **simulation) -> CompensationComparison:
    """Tune FF on the model, then simulate FF = 0 and FF = FF* with the same noise.

    Parameters
    ----------
    friction : Friction or None
        Default Coulomb(2).
    noise_m, seed : float, int
        Sensor noise amplitude (m) and its seed, shared by every run.
    harmonics, eta : int, float
        Analysis settings.
    ff_max : float
        Upper end of the FF search, A.
    method : str
        Cost (see :func:`~shaketable_lab.tuning.hosidf_cost`).
    **simulation
        Further model options of :func:`~shaketable_lab.simulation.simulate`.

    Returns
    -------
    CompensationComparison
    """
    friction = Coulomb(2.0) if friction is None else friction
    kw = dict(noise_m=noise_m, seed=seed, **simulation)
    tuning = tune_feedforward(friction=friction, harmonics=harmonics, eta=eta, ff_max=ff_max,
                              method=method, **kw)
    off = simulate(ff_gain=0.0, friction=friction, **kw)
    on = simulate(ff_gain=tuning.ff_opt, friction=friction, **kw)
    a_off = analyze_simulation(off, harmonics=harmonics, eta=eta)
    a_on = analyze_simulation(on, harmonics=harmonics, eta=eta)
    return CompensationComparison(tuning, off, on, a_off, a_on)
# --------------------------------------------------------------------------- results (chapter 8)

@dataclass(frozen=True)
class TrackingErrorPrediction:
    """The tracking error r − x of the PD loop with friction, from the closed-loop formulas.

    Attributes
    ----------
    linear_m : float
        Amplitude of the loop's own error at f0, :math:`A K_f\\omega_0^2|P_s(j\\omega_0)|`, m.
    fundamental_m : float
        Amplitude of the error at f0 caused by friction minus feedforward,
        :math:`|F_c b_1 - FF\\,g_1|\\,|P_s(j\\omega_0)|`, m (in quadrature with ``linear_m``).
    harmonics_m : numpy.ndarray
        Amplitudes :math:`|F_c b_k - FF\\,g_k|\\,|P_s(jk\\omega_0)|` for k = 0…K, m
        (entries 0 and 1 are 0).
    rms_m : float
        :math:`\\sqrt{(\\text{linear}^2 + \\text{fundamental}^2 + \\sum_k |Y_k|^2)/2}`, m.
    """

    linear_m: float
    fundamental_m: float
    harmonics_m: np.ndarray
    rms_m: float


def predicted_tracking_error(*, coulomb_a: float = 2.0, ff_gain: float = 0.0,
                             amplitude_m: float = 0.1, f0_hz: float = 1.0, harmonics: int = 10,
                             gains: PDGains = PAPER_GAINS,
                             ff_coefficients=None) -> TrackingErrorPrediction:
    """Predict the RMS tracking error from the linear error and the friction's Fourier series.

    With :math:`r = A\\sin\\omega_0 t`, the loop's error is
    :math:`r - x = K_f s^2 P_s(s)\\,r + P_s(s)\\,d` where
    :math:`d = F_c\\,\\mathrm{sgn}(\\dot x) - u_{FF}` and
    :math:`P_s = 1/(K_f s^2 + K_D s + K_P)`.  Taking the stage velocity as
    the reference's, :math:`d` has the sine-series coefficients
    :math:`F_c b_k - FF\\,g_k` in the phase of the velocity, with
    :math:`b_k` those of sgn and :math:`g_k` those of the feedforward's
    waveform per ampere (``ff_coefficients``; :math:`g_k = b_k` when the
    sign comes from the reference).  At f0 the two error terms share
    :math:`P_s(j\\omega_0)` and differ by the factor
    :math:`K_f(j\\omega_0)^2 A/(\\ldots)` between position and velocity
    phase: they are in quadrature, so their squares add.

    Parameters
    ----------
    coulomb_a : float
        F_c, A (>= 0).
    ff_gain : float
        FF, A (>= 0).
    amplitude_m, f0_hz : float
        Reference amplitude (m) and frequency (Hz).
    harmonics : int
        Highest harmonic K summed (>= 3).
    gains : PDGains
        The loop's gains (K_f, K_P, K_D).
    ff_coefficients : array_like or None
        :math:`g_k`, k = 0…K (e.g. :func:`measured_sign_fourier_coefficients`);
        ``None``: the sign of the reference, :math:`g_k = b_k`.

    Returns
    -------
    TrackingErrorPrediction

    Examples
    --------
    >>> p = predicted_tracking_error(ff_gain=2.0)
    >>> p.fundamental_m == 0.0 and round(p.rms_m * 1e3, 3)
    0.314
    """
    coulomb_a = _validate.nonnegative("coulomb_a", coulomb_a)
    ff_gain = _validate.nonnegative("ff_gain", ff_gain)
    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    K = _validate.whole_number("harmonics", harmonics, minimum=3)
    if not isinstance(gains, PDGains):
        raise ValueError(f"gains must be a PDGains, got {type(gains).__name__}")
    b = sign_fourier_coefficients(K)
    g = b if ff_coefficients is None else np.asarray(ff_coefficients, dtype=float)
    if g.shape != b.shape:
        raise ValueError(f"ff_coefficients must hold K + 1 = {K + 1} values, got shape {g.shape}")
    k = np.arange(K + 1)
    ps = np.abs(process_sensitivity(k * f0_hz, gains))
    w0 = 2.0 * math.pi * f0_hz
    linear = amplitude_m * gains.K_f * w0**2 * ps[1]
    d = np.abs(coulomb_a * b - ff_gain * g)
    fundamental = float(d[1] * ps[1])
    harm = d * ps
    harm[:2] = 0.0
    rms = math.sqrt(0.5 * (linear**2 + fundamental**2 + float(np.sum(harm**2))))
    return TrackingErrorPrediction(float(linear), fundamental, harm, rms)


def reversal_lag_window_s(*, viscous_a_s_per_m: float, coulomb_a: float = 2.0,
                          amplitude_m: float = 0.1, f0_hz: float = 1.0,
                          gains: PDGains = PAPER_GAINS) -> tuple[float, float]:
    """The stage's lag behind the reference at f0, and the window in which FF and friction disagree.

    See :func:`reversal_lag_harmonics` for the model.

    Parameters
    ----------
    viscous_a_s_per_m : float
        Viscous coefficient b of the plant, A·s/m (>= 0).
    coulomb_a : float
        F_c = FF, A.
    amplitude_m, f0_hz : float
        Reference amplitude (m) and frequency (Hz).
    gains : PDGains

    Returns
    -------
    lag_s : float
        :math:`\\Delta t`, s.
    window_s : float
        :math:`\\tau = \\Delta t\\,A\\omega_0^2/(A\\omega_0^2 + 2F_c/K_f)`, s.

    Examples
    --------
    >>> lag, window = reversal_lag_window_s(viscous_a_s_per_m=0.0)
    >>> round(lag * 1e6, 1)
    70.3
    """
    b = _validate.nonnegative("viscous_a_s_per_m", viscous_a_s_per_m)
    coulomb_a = _validate.nonnegative("coulomb_a", coulomb_a)
    amplitude_m = _validate.positive("amplitude_m", amplitude_m)
    f0_hz = _validate.positive("f0_hz", f0_hz)
    w0 = 2.0 * math.pi * f0_hz
    s = 1j * w0
    T = (gains.K_D * s + gains.K_P) / (gains.K_f * s * s + (gains.K_D + b) * s + gains.K_P)
    lag = float(-np.angle(T) / w0)
    a = amplitude_m * w0**2
    return lag, lag * a / (a + 2.0 * coulomb_a / gains.K_f)


def reversal_lag_harmonics(*, viscous_a_s_per_m: float, coulomb_a: float = 2.0,
                           amplitude_m: float = 0.1, f0_hz: float = 1.0, harmonics: int = 10,
                           gains: PDGains = PAPER_GAINS) -> np.ndarray:
    """Harmonics left by FF = F_c when the stage's reversals lag the reference's (a pulse model).

    With a viscous term b the plant is :math:`K_f s^2 + b s` and the stage
    lags the reference by :math:`\\Delta t = \\arg[T(j\\omega_0)^{-1}]/\\omega_0`,
    :math:`T = (K_D s + K_P)/(K_f s^2 + (K_D + b)s + K_P)`.  The feedforward
    flips with :math:`\\dot r`, the friction with :math:`\\dot x`; in between
    both push the same way, a current of :math:`2F_c`.  Entering that window
    the stage still moves at about :math:`A\\omega_0^2\\Delta t` and now
    decelerates at :math:`A\\omega_0^2 + 2F_c/K_f`, so the window lasts
    :math:`\\tau = \\Delta t\\,A\\omega_0^2/(A\\omega_0^2 + 2F_c/K_f)`.  Two
    such pulses of opposite sign per period have odd harmonics
    :math:`8F_c\\tau f_0\\,\\mathrm{sinc}(k f_0\\tau)`, which reach the
    position through :math:`P_{s,b} = 1/(K_f s^2 + (K_D + b)s + K_P)`.

    The model ignores the sampling: for b = 0 (the PD loop's own lag of
    about 70 µs, less than one 100 µs sample) it over-predicts the residual.

    Parameters
    ----------
    viscous_a_s_per_m : float
        The plant's viscous coefficient b, A·s/m (>= 0).
    coulomb_a : float
        F_c = FF, A (>= 0).
    amplitude_m, f0_hz : float
        Reference amplitude (m) and frequency (Hz).
    harmonics : int
        Highest harmonic K.
    gains : PDGains

    Returns
    -------
    numpy.ndarray
        :math:`|Y_k|` for k = 0…K, m (0 for even k and k = 0, 1).

    Examples
    --------
    >>> y = reversal_lag_harmonics(viscous_a_s_per_m=5.0)
    >>> round(float(y[3]) * 1e6, 2)
    1.3
    """
    K = _validate.whole_number("harmonics", harmonics, minimum=3)
    _, tau = reversal_lag_window_s(viscous_a_s_per_m=viscous_a_s_per_m, coulomb_a=coulomb_a,
                                   amplitude_m=amplitude_m, f0_hz=f0_hz, gains=gains)
    b = float(viscous_a_s_per_m)
    k = np.arange(K + 1)
    sk = 2j * math.pi * k * f0_hz
    ps = np.abs(1.0 / (gains.K_f * sk**2 + (gains.K_D + b) * sk + gains.K_P))
    out = 8.0 * coulomb_a * tau * f0_hz * np.abs(np.sinc(k * f0_hz * tau)) * ps
    out[(k % 2 == 0) | (k < 3)] = 0.0
    return out


@dataclass(frozen=True, eq=False)
class ResidualCase:
    """One plant with FF = 0 and with the applied FF: harmonics and RMS error.

    Attributes
    ----------
    label : str
    friction : Friction
    plant : PlantParameters
    ff_gain : float
        The FF applied, A.
    harmonics_off, harmonics_on : numpy.ndarray
        :math:`|\\bar Y(k\\omega_0)|`, k = 0…K, m.
    significant_on : numpy.ndarray
        The η-significant mask of the compensated record.
    rms_off_m, rms_on_m : float
        RMS of r − x, m.
    """

    label: str
    friction: Friction
    plant: PlantParameters
    ff_gain: float
    harmonics_off: np.ndarray
    harmonics_on: np.ndarray
    significant_on: np.ndarray
    rms_off_m: float
    rms_on_m: float

    def as_row(self) -> dict:
        """The case as a table row (µm, mm)."""
        return {"plant": self.label, "FF (A)": self.ff_gain,
                "|Y3| FF = 0 (µm)": 1e6 * self.harmonics_off[3],
                "|Y3| with FF (µm)": 1e6 * self.harmonics_on[3],
                "Y3 significant with FF": "yes" if self.significant_on[3] else "no",
                "Y3 reduced (×)": self.harmonics_off[3] / self.harmonics_on[3],
                "RMS error FF = 0 (mm)": 1e3 * self.rms_off_m,
                "RMS error with FF (mm)": 1e3 * self.rms_on_m}


def residual_harmonics(cases=None, *, ff_gain: float = 2.0, noise_m: float = PAPER_NOISE_M,
                       seed: int = 2019, harmonics: int = 10) -> list[ResidualCase]:
    """Apply one FF to several plants and measure what is left (third harmonic, RMS error).

    Parameters
    ----------
    cases : sequence of (str, Friction, PlantParameters) or None
        Default: the paper's Coulomb plant, the same with the lead screw's 2π,
        Coulomb + viscous (b = 5 A·s/m) and Stribeck (F_s = 1.5 F_c,
        v_s = 5 mm/s), all with F_c = 2 A.
    ff_gain : float
        The FF applied to every plant, A.
    noise_m, seed : float, int
        Sensor noise (m) and its seed, shared by every run.
    harmonics : int
        K of the analysis.

    Returns
    -------
    list of ResidualCase
    """
    if cases is None:
        cases = [("Coulomb, paper plant", Coulomb(2.0), PAPER_PLANT),
                 ("Coulomb, 2π plant", Coulomb(2.0), PlantParameters(lead_screw_2pi=True)),
                 ("Coulomb + viscous b = 5 A·s/m", Viscous(2.0, 5.0), PAPER_PLANT),
                 ("Stribeck F_s = 3 A, v_s = 5 mm/s", Stribeck(2.0, 3.0, 5e-3), PAPER_PLANT)]
    out = []
    for label, friction, plant in cases:
        kw = dict(friction=friction, plant=plant, noise_m=noise_m, seed=seed)
        off, on = simulate(ff_gain=0.0, **kw), simulate(ff_gain=ff_gain, **kw)
        a_off = analyze_simulation(off, harmonics=harmonics)
        a_on = analyze_simulation(on, harmonics=harmonics)
        out.append(ResidualCase(label, friction, plant, float(ff_gain), a_off.amplitude,
                                a_on.amplitude, a_on.significant, off.metrics().rms_error_m,
                                on.metrics().rms_error_m))
    return out
