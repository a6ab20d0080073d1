"""Higher Order Sinusoidal Input Describing Functions from sampled data (Eq. 1–6, 8).

Excite a system with :math:`u(t) = \\gamma\\cos(\\omega_0 t + \\varphi_0)`
(Eq. 1).  A stable nonlinear system with a harmonic response answers, in
steady state, with

.. math:: y(t) = \\sum_{k=0}^{K} |H_k(\\omega_0,\\gamma)|\\,\\gamma^k
          \\cos\\big(k(\\omega_0 t + \\varphi_0) + \\angle H_k(\\omega_0,\\gamma)\\big)
          \\qquad \\text{(Eq. 2, standard form)}

where :math:`H_k = Y(k\\omega_0)/U(\\omega_0)^k` is the *k*-th HOSIDF and
:math:`U, Y` are single-sided spectra (twice the two-sided DFT bin for
:math:`\\omega > 0`, equal at :math:`\\omega = 0`), so that
:math:`a\\cos(k\\omega_0 t + \\varphi)` has bin :math:`a e^{j\\varphi}`.
The paper's printed Eq. 2 puts :math:`\\mathcal H_k` outside the cosine; this
module implements the standard form above (Nuij et al., 2006).

Noise statistics over :math:`N` whole periods, each analysed on its own:

* Eq. 3, the mean :math:`\\bar Y(k\\omega_0) = \\frac1N\\sum_n Y_n(k\\omega_0)`;
* Eq. 4, the variance of that mean
  :math:`\\sigma^2_{\\bar Y}(k\\omega_0) = \\frac{1}{N^2-N}\\sum_n |Y_n - \\bar Y|^2`;
* Eq. 5, the average variance over the higher harmonics, read as
  :math:`\\bar\\sigma^2 = \\frac{1}{K-1}\\sum_{k=2}^{K}\\sigma^2_{\\bar Y}(k\\omega_0)`
  (the printed sum starts at k = 1 but divides by K − 1; we read it as the
  K − 1 harmonics k = 2…K, which excludes the fundamental, whose variance is
  dominated by the signal's own period-to-period drift).  It is a noise-floor
  level: the figures draw it as the floor of the harmonic plot;
* Eq. 6, the spread of the standard deviations over those harmonics,
  :math:`\\delta^2 = \\frac{1}{K-1}\\sum_{k=2}^{K}(\\sigma_{\\bar Y}(k\\omega_0) - \\bar\\sigma)^2`
  with :math:`\\bar\\sigma = \\sqrt{\\bar\\sigma^2}`.  A small spread means
  white measurement noise (a flat floor).  Neither Eq. 5 nor Eq. 6 enters
  the cost (Eq. 7) or the test (Eq. 8); both describe the measurement.

Eq. 8, the η-significance test: a harmonic is η-significant when

.. math:: \\frac{|\\bar Y(k\\omega_0)|^2}{\\sigma^2_{\\bar Y}(k\\omega_0)} > F^{\\eta}_{2,\\,2(N-1)} ,

the η-quantile of the F distribution with 2 and 2(N − 1) degrees of freedom
(for complex Gaussian noise the ratio follows exactly that law when the true
harmonic is zero).  It needs N ≥ 2 and applies to the complex bins
1 ≤ k < f_s/(2 f_0); the real DC bin follows another law and is never
flagged.  Noise-free data make the ratio 0/0 and would flag round-off: a
harmonic with :math:`|\\bar Y(k\\omega_0)| \\le \\varepsilon |\\bar Y(\\omega_0)|`
(``floor_ratio``, default :math:`10^{-9}`) is never significant.

The test in closed loop.  Inside the PD loop the measured position is
:math:`y = T r + S n` with :math:`S = 1 - T` the sensitivity, so the
noise floor is shaped by :math:`|S(jk\\omega_0)|`; and because the loop's
noise-driven motion is not periodic, cutting it into periods leaks part of
it into every bin, a part that neighbouring periods share with opposite
signs.  :func:`closed_loop_noise_floor` predicts both exactly for the
linear sampled loop; :func:`closed_loop_noise_analysis` and
:func:`closed_loop_calibration` measure the test on simulated closed-loop
records, one noise seed per record.  Eq. 4 assumes independent periods,
so at the low harmonics, where the shared leakage dominates, it
overestimates the variance of the mean and the test flags fewer than
1 − η of the pure-noise bins.

The package ``shaketable_lab.hosidf`` holds one submodule per part: ``spectra`` (period
cutting, single-sided spectra), ``analysis`` (H_k, Eq. 3–6 and the F-test), ``static``
(static nonlinearities), ``noise_calibration`` (the test on pure noise) and ``closed_loop``
(the noise floor and calibration in closed loop); every public name is re-exported here.
"""

from shaketable_lab.hosidf.analysis import (DEFAULT_FLOOR_RATIO, MIN_MOTION_RATIO, HarmonicAnalysis,
                                            NotASinusoidWarning, analyze_harmonics,
                                            analyze_simulation, check_fundamental, f_critical)
from shaketable_lab.hosidf.closed_loop import (NoiseFloorPrediction, calibration_rows,
                                               closed_loop_calibration, closed_loop_noise_analysis,
                                               closed_loop_noise_floor, noise_floor_rows)
from shaketable_lab.hosidf.noise_calibration import (calibration, flagged_fraction,
                                                     noise_only_analysis, with_eta)
from shaketable_lab.hosidf.spectra import cut_periods, single_sided_spectra
from shaketable_lab.hosidf.static import static_hosidf

__all__ = ["HarmonicAnalysis", "cut_periods", "single_sided_spectra", "f_critical",
           "analyze_harmonics", "analyze_simulation", "static_hosidf", "NotASinusoidWarning",
           "DEFAULT_FLOOR_RATIO", "MIN_MOTION_RATIO", "check_fundamental", "noise_only_analysis", "flagged_fraction", "calibration",
           "with_eta", "closed_loop_noise_analysis", "closed_loop_calibration",
           "NoiseFloorPrediction", "closed_loop_noise_floor", "noise_floor_rows",
           "calibration_rows"]
