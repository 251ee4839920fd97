"""Closed-form K functions: Poisson, Matérn cluster, Thomas."""

from __future__ import annotations

import numpy as np

from .. import _validate
from ._common import _distances, _scalar_or_array

__all__ = ["k_matern_cluster", "k_poisson", "k_thomas", "matern_h"]


def k_poisson(r: float | np.ndarray) -> float | np.ndarray:
    """K function of the homogeneous Poisson process, ``K(r) = π r²``.

    Parameters
    ----------
    r : float or array_like
        Distances (>= 0).

    Returns
    -------
    float or numpy.ndarray
        ``π r²``, a float for scalar ``r``.
    """
    rr = _distances("r", r)
    return _scalar_or_array(np.pi * rr**2)


def matern_h(z: np.ndarray) -> np.ndarray:
    """Distribution function of the distance between two uniform points in a disk of radius 1/2.

    ``h(z) = P(|U - V| <= 2 R z)`` for ``U, V`` uniform in a disk of radius ``R``; it rises from
    ``h(0) = 0`` to ``h(1) = 1`` and stays 1 beyond (spatstat's ``Hfun`` of the Matérn cluster
    model). Unchecked and mask-free: the cluster fit evaluates it hundreds of times per fit.

    Parameters
    ----------
    z : numpy.ndarray
        Distances over the cluster diameter (``r / (2 r0)``), any shape.

    Returns
    -------
    numpy.ndarray
        ``h(z)``, the shape of ``z``.
    """
    z = np.minimum(np.asarray(z, dtype=np.float64), 1.0)
    s = np.sqrt(1.0 - z * z)
    return 2.0 + ((8.0 * z * z - 4.0) * np.arccos(z) - 2.0 * np.arcsin(z) + (4.0 * z * s) * (s * s)
                  - 6.0 * z * s) / np.pi  # fmt: skip


def k_matern_cluster(r: float | np.ndarray, *, kappa: float, r0: float) -> float | np.ndarray:
    """K function of the Matérn cluster process.

    ``K(r) = π r² + h(r / (2 r0)) / κ`` with, for ``z < 1``,
    ``h(z) = 2 + [(8z² − 4) arccos z − 2 arcsin z + 4z √((1 − z²)³) − 6z √(1 − z²)] / π``
    and ``h(z) = 1`` for ``z >= 1``: ``h`` is the distribution function of the distance between
    two offspring of one parent, so ``K(r) → π r² + 1/κ`` once ``r >= 2 r0``. This is spatstat's
    ``MatClust`` K function (``Hfun`` in ``clusterinfo.R``); the number of offspring per cluster
    does not enter.

    Parameters
    ----------
    r : float or array_like
        Distances (>= 0).
    kappa : float
        Intensity of the parents, per unit area (spatstat's ``kappa``; not the expected number
        of parents in the window).
    r0 : float
        Cluster radius (spatstat's ``scale``): offspring are uniform in a disk of this radius.

    Returns
    -------
    float or numpy.ndarray
        ``K(r)``, a float for scalar ``r``.
    """
    kappa = _validate.real("kappa", kappa, positive=True)
    r0 = _validate.real("r0", r0, positive=True)
    rr = _distances("r", r)
    return _scalar_or_array(np.pi * rr**2 + matern_h(rr / (2.0 * r0)) / kappa)


def k_thomas(r: float | np.ndarray, *, kappa: float, sigma: float) -> float | np.ndarray:
    """K function of the (modified) Thomas process.

    ``K(r) = π r² + (1 − exp(−r² / (4 σ²))) / κ`` (spatstat's ``Thomas`` K function): offspring
    are isotropic Gaussian with standard deviation ``σ`` per coordinate around the parents.

    Parameters
    ----------
    r : float or array_like
        Distances (>= 0).
    kappa : float
        Intensity of the parents, per unit area.
    sigma : float
        Standard deviation of the offspring displacement in each coordinate (spatstat's
        ``scale``).

    Returns
    -------
    float or numpy.ndarray
        ``K(r)``, a float for scalar ``r``.
    """
    kappa = _validate.real("kappa", kappa, positive=True)
    sigma = _validate.real("sigma", sigma, positive=True)
    rr = _distances("r", r)
    return _scalar_or_array(np.pi * rr**2 - np.expm1(-(rr**2) / (4.0 * sigma**2)) / kappa)
