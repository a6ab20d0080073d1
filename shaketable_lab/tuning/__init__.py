"""The HOSIDF cost (Eq. 7), robust alternatives, and the feedforward search (Fig. 2).

The paper's cost averages the relative magnitudes of the η-significant
higher harmonics,

.. math:: J(FF) = \\frac{1}{N_K}\\sum_{k\\in\\mathcal K}
          \\frac{|\\bar Y(k\\omega_0)|}{|\\bar Y(\\omega_0)|}, \\qquad
          \\mathcal K = \\{2 \\le k \\le K : k \\text{ η-significant (Eq. 8)}\\},
          \\quad N_K = |\\mathcal K| ,        \\qquad \\text{(Eq. 7)}

and :math:`FF^* = \\arg\\min_{FF \\ge 0} J(FF)`.  When no harmonic is
significant, :math:`\\mathcal K` is empty and we define :math:`J = 0`: the
output is indistinguishable from a pure sinusoid at this noise level.  This
usually happens on a whole *band* of FF values around the optimum, where a
plain argmin would return the band's lower edge by accident of the grid.
:func:`tune_feedforward` therefore reports the band and returns its
midpoint (the widest contiguous zero-cost band when there are several) — the
point farthest from where harmonics reappear on either side.

Weaknesses of Eq. 7 (shown with numbers in :func:`cost_weakness_examples`
and in the book):

* dividing by :math:`N_K` rewards *more* small significant harmonics: adding
  a small significant harmonic to the same content lowers J;
* the F-test's false alarms make J jump between 0 and noise-level values
  wherever only noise is left (on a linear plant, for instance); near the
  optimum of the noisy shake table, though, what is left is mostly a
  *systematic* residual (see :func:`feedforward_residual`), so J stays
  above 0 there;
* J's level depends on the chosen K.

Where the cost's shape comes from.  By the harmonic formula
(:func:`shaketable_lab.theory.predicted_harmonics`) every odd harmonic is
proportional to :math:`|F_c - FF|`, so the fixed-set sum is a V with its
vertex at :math:`FF^* = F_c`, and harmonic k falls below the test's
threshold :math:`\\sqrt{F^\\eta}\\,\\sigma_{\\bar Y}(k\\omega_0)` within
:math:`|F_c - FF| < h_k = \\sqrt{F^\\eta}\\,\\sigma_{\\bar Y}(k\\omega_0)\\,\\pi k / (4|P_s(jk\\omega_0)|)`;
the zero-cost band is :math:`|F_c - FF| < \\min_k h_k`
(:func:`predicted_band_half_width`).

Robust alternatives (``method=``): ``"sum"``, the sum of
:math:`|\\bar Y(k\\omega_0)|/|\\bar Y(\\omega_0)|` over the fixed set k = 2…K
(no significance test, no division by N_K), and ``"distortion"``, the total
harmonic distortion :math:`\\sqrt{\\sum_{k=2}^K |\\bar Y(k\\omega_0)|^2}/|\\bar Y(\\omega_0)|`.

The search follows the paper's flowchart: start at FF = 0, evaluate J on a
coarse grid of FF >= 0 with the batch simulator (the same noise realisation
at every FF), then refine on finer grids around the best point (or around both
edges of a zero-cost band, where J leaves zero).  J jumps
wherever the set of significant harmonics changes, so a smooth scalar
minimiser is not used.

The package ``shaketable_lab.tuning`` holds one submodule per part: ``costs`` (J by each
method, the zero-cost band), ``search`` (the flowchart's steps and :func:`tune_feedforward`),
``weaknesses`` (Eq. 7's weaknesses in numbers, seed studies, the optima of the three costs)
and ``explanations`` (the V and its band from the harmonic formula, the residual at FF*);
every public name is re-exported here.
"""

from shaketable_lab.tuning.costs import COST_LABELS, COST_METHODS, hosidf_cost, zero_cost_band
from shaketable_lab.tuning.explanations import (BandPrediction, FeedforwardResidual,
                                                cost_shape_rows, feedforward_residual,
                                                predicted_band_half_width)
from shaketable_lab.tuning.search import TuningResult, tune_feedforward
from shaketable_lab.tuning.weaknesses import (SeedStudy, cost_across_seeds, cost_weakness_examples,
                                              optimum_by_method, significance_across_seeds)

__all__ = ["COST_METHODS", "COST_LABELS", "hosidf_cost", "TuningResult", "tune_feedforward",
           "zero_cost_band", "cost_weakness_examples", "cost_across_seeds", "optimum_by_method",
           "SeedStudy", "significance_across_seeds", "BandPrediction", "predicted_band_half_width",
           "FeedforwardResidual", "feedforward_residual", "cost_shape_rows"]
