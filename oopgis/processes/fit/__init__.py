"""Fitting point processes to an observed pattern: Strauss MPLE, cluster minimum contrast, tests.

Three questions about one pattern in its window, each answered as spatstat does:

- **Is it random?** :func:`csr_test`: a global envelope test of ``L(r) − r`` (spatstat's
  ``mad.test`` / ``dclf.test`` with ``envelope(..., global=TRUE)``), patterns simulated with the
  observed count (the test is then exact under both the Poisson and the binomial null).
- **Regular?** :func:`fit_strauss`: the Strauss model by maximum pseudo-likelihood with the
  Berman–Turner quadrature and the border correction (``ppm(X ~ 1, Strauss(r))``), the
  interaction radius profiled over a grid (``profilepl``), standard errors by the
  Coeurjolly–Rubak sandwich (``vcov.ppm``), intervals for ``r`` and ``γ`` by parametric
  bootstrap (:func:`bootstrap_interval`, the construction per parameter in
  :data:`INTERVALS`).
- **Clustered?** :func:`fit_cluster`: Matérn cluster or Thomas by minimum contrast on ``K``
  (``kppm(X ~ 1, "MatClust", method = "mincon")``), κ reported both per unit area (spatstat)
  and as the expected number of parents in the window (the paper's κ).

:func:`compare_models` puts them side by side with goodness-of-fit envelope tests of each
fitted model. One module per question: :mod:`.strauss` (on the quadrature of
:mod:`._quadrature`), :mod:`.cluster`, :mod:`.envelopes`, :mod:`.compare`, with the intervals
of :mod:`.bootstrap`.
"""

from __future__ import annotations

from ...summaries import k_isotropic
from ._checks import duplicated_points
from .bootstrap import INTERVAL_METHODS, INTERVALS, bootstrap_interval
from .cluster import ClusterFit, fit_cluster
from .compare import compare_models
from .envelopes import EnvelopeTest, csr_test, envelope_test
from .strauss import (
    MAX_R_GRID,
    STRAUSS_FORM,
    StraussFit,
    StraussProfile,
    fit_strauss,
    hard_core_interval,
    strauss_mple,
)

__all__ = [
    "INTERVALS",
    "INTERVAL_METHODS",
    "MAX_R_GRID",
    "STRAUSS_FORM",
    "ClusterFit",
    "EnvelopeTest",
    "StraussFit",
    "StraussProfile",
    "bootstrap_interval",
    "compare_models",
    "csr_test",
    "duplicated_points",
    "envelope_test",
    "fit_cluster",
    "fit_strauss",
    "hard_core_interval",
    "k_isotropic",
    "strauss_mple",
]
