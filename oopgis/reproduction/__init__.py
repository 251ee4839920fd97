"""The paper's reproduction: its reference numbers, its claims held against ours, its document.

Above :mod:`oopgis.analysis`, whose generic statistics never import the paper: :mod:`.paper`
holds the paper's fitted models, forests, ZINB and headline claims; :mod:`.findings` gives each
quantitative claim a verdict (:func:`findings_table`, and :func:`radius_pairs` for §4.3), which
``oopgis analyze`` hands to :func:`oopgis.analysis.build_report`; :mod:`.variants` fits the RD
variants to the paper's models; :mod:`.document` writes the reproduction document.
"""

from __future__ import annotations

from .document import write_reproduction
from .findings import findings_table, radius_pairs
from .variants import variant_fit

__all__ = ["findings_table", "radius_pairs", "variant_fit", "write_reproduction"]
