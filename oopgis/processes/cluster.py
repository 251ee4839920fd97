"""Cluster processes: Matérn cluster and Thomas, over one shared parent/offspring path."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _validate
from ..errors import InvalidParameterError
from ..window import LineSupport, Window, measure
from .base import MAX_POINTS, Pattern, PointProcess, poisson_count, uniform_points

__all__ = ["ClusterProcess", "MaternCluster", "Thomas"]


# -- cluster processes ----------------------------------------------------------------------------
def _kappa(kappa: float | None, parents: float | None, window: Window) -> float:
    """Parent intensity per unit area from either convention (exactly one must be given)."""
    if (kappa is None) == (parents is None):
        msg = "give exactly one of kappa (parents per unit area) and parents (expected in window)"
        raise InvalidParameterError(msg)
    if kappa is not None:
        return _validate.real("kappa", kappa, minimum=0.0)
    return _validate.real("parents", parents, minimum=0.0) / measure(window)


class ClusterProcess(PointProcess):
    """Base of the Poisson cluster processes: parents, Poisson(``mu``) offspring, edge correction.

    Subclasses give the offspring displacement (:meth:`_offsets`) and how far it reaches
    (:attr:`reach`, the dilation of the window that parents are drawn on); the parent
    intensity is given in exactly one of two conventions (``kappa`` per unit area, spatstat's;
    ``parents`` expected in the window, the paper's κ).
    """

    mu: float
    kappa: float | None
    parents: float | None

    @property
    def reach(self) -> float:
        """Distance from a parent beyond which it has no offspring (the window's dilation)."""
        raise NotImplementedError

    def _offsets(self, total: int, rng: np.random.Generator) -> np.ndarray:
        raise NotImplementedError

    def _gaussian_sd(self) -> float | None:
        """Offspring sd when the displacement is Gaussian (Thomas); ``None`` for uniform."""
        return None

    def _check_cluster(self) -> None:
        """Shared validation of ``mu`` and the parent intensity."""
        object.__setattr__(self, "mu", _validate.real("mu", self.mu, minimum=0.0))
        if (self.kappa is None) == (self.parents is None):
            msg = "give exactly one of kappa (parents per unit area) and parents (in the window)"
            raise InvalidParameterError(msg)
        for name in ("kappa", "parents"):
            v = getattr(self, name)
            if v is not None:
                object.__setattr__(self, name, _validate.real(name, v, minimum=0.0))

    def intensity(self, window: Window) -> float:
        """Parent intensity per unit area (per unit length on a line support) in ``window``."""
        return _kappa(self.kappa, self.parents, window)

    def _sample(self, window: Window, rng: np.random.Generator) -> Pattern:
        kappa = self.intensity(window)
        if isinstance(window, LineSupport):
            return _cluster_on_lines(window, kappa, self.reach, self.mu, self._gaussian_sd(), rng)
        par, counts, total = _parents(window, kappa, self.reach, self.mu, rng)
        return _clustered(window, par, counts, self._offsets(total, rng), kappa)


@dataclass(frozen=True)
class MaternCluster(ClusterProcess):
    """Matérn cluster process (spatstat ``rMatClust``; ``scale`` = cluster radius ``r0``).

    Parents form a Poisson process on the window dilated by ``r0`` (edge correction); each has
    Poisson(``mu``) offspring uniform in the disk of radius ``r0`` around it; offspring outside
    the window are dropped, parents discarded. Give the parent intensity in exactly one
    convention:

    - ``kappa``: parents per unit area (spatstat's ``kappa``);
    - ``parents``: expected number of parents *in the window* (the paper's κ ∈ {2, …, 12});
      the intensity is ``parents / window.area``.

    The expected number of points in the window is ``kappa · mu · area`` (= ``parents · mu``).

    On a :class:`~oopgis.window.LineSupport` (centres on the network): parents are a Poisson
    process uniform by length on the lines of the window dilated by ``r0`` (``kappa`` per unit
    length; ``parents`` per window: ``parents / length``); each parent has Poisson(``mu``)
    offspring uniform by length on the lines within Euclidean distance ``r0`` of it; offspring
    outside the window are dropped.

    Parameters
    ----------
    r0 : float
        Cluster radius (> 0).
    mu : float
        Mean offspring per parent.
    kappa, parents : float, optional
        Parent intensity (see above).
    """

    r0: float
    mu: float
    kappa: float | None = None
    parents: float | None = None
    name = "matern"

    def __post_init__(self) -> None:
        object.__setattr__(self, "r0", _validate.real("r0", self.r0, positive=True))
        self._check_cluster()

    @property
    def reach(self) -> float:
        """The cluster radius ``r0``."""
        return self.r0

    def _offsets(self, total: int, rng: np.random.Generator) -> np.ndarray:
        # uniform in the disk of radius r0 (draw order: radii, then angles)
        rad = self.r0 * np.sqrt(rng.random(total))
        ang = 2.0 * np.pi * rng.random(total)
        return np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])


@dataclass(frozen=True)
class Thomas(ClusterProcess):
    """Thomas cluster process (spatstat ``rThomas``): isotropic Gaussian offspring.

    Like :class:`MaternCluster` with offspring displaced by N(0, σ²) in each coordinate; parents
    on the window dilated by ``4σ`` (spatstat's default expansion).

    On a :class:`~oopgis.window.LineSupport`: parents uniform by length on the lines of the
    window dilated by ``4σ``; each has Poisson(``mu``) offspring on the lines with density
    ∝ exp(−|x − parent|² / 2σ²) per unit length, truncated at 4σ (drawn by rejection from
    uniform spots on the lines within 4σ); offspring outside the window are dropped.

    Parameters
    ----------
    sigma : float
        Offspring displacement standard deviation (> 0).
    mu : float
        Mean offspring per parent.
    kappa, parents : float, optional
        Parents per unit area, or expected parents in the window (exactly one).
    """

    sigma: float
    mu: float
    kappa: float | None = None
    parents: float | None = None
    name = "thomas"

    def __post_init__(self) -> None:
        object.__setattr__(self, "sigma", _validate.real("sigma", self.sigma, positive=True))
        self._check_cluster()

    @property
    def reach(self) -> float:
        """``4σ``, spatstat's default expansion for Thomas parents."""
        return 4.0 * self.sigma

    def _offsets(self, total: int, rng: np.random.Generator) -> np.ndarray:
        return rng.normal(0.0, self.sigma, size=(total, 2))

    def _gaussian_sd(self) -> float | None:
        return self.sigma


def _cluster_on_lines(
    support: LineSupport,
    kappa: float,
    reach: float,
    mu: float,
    sigma: float | None,
    rng: np.random.Generator,
) -> Pattern:
    """Cluster process on a line support (Matérn when ``sigma`` is None, else Thomas)."""
    big = support.dilate(reach)
    n_par = poisson_count(kappa * big.length, rng, "parents")
    par = big.sample_uniform(n_par, rng)
    counts = rng.poisson(mu, size=n_par)
    total = int(counts.sum())
    if total > MAX_POINTS:
        msg = f"the pattern would hold {total} points, over the maximum of {MAX_POINTS}"
        raise InvalidParameterError(msg)
    out = []
    for j in range(n_par):
        c = int(counts[j])
        if c == 0:
            continue
        start, vec, ll = big.pieces_in_disk(par[j], reach)
        if not len(ll) or not ll.sum() > 0:
            continue
        cum = np.cumsum(ll)

        def spots(m, start=start, vec=vec, ll=ll, cum=cum):
            s = rng.random(m) * cum[-1]
            k = np.minimum(np.searchsorted(cum, s, side="right"), len(cum) - 1)
            f = np.clip((s - (cum[k] - ll[k])) / ll[k], 0.0, 1.0)
            return start[k] + f[:, None] * vec[k]

        if sigma is None:
            out.append(spots(c))
            continue
        got, need = [], c
        while need > 0:  # rejection: Gaussian weight on uniform spots within 4σ
            xy = spots(2 * need + 4)
            r2 = ((xy - par[j]) ** 2).sum(axis=1)
            xy = xy[rng.random(len(xy)) < np.exp(-0.5 * r2 / (sigma * sigma))][:need]
            got.append(xy)
            need -= len(xy)
        out.append(np.concatenate(got))
    xy = np.concatenate(out) if out else np.zeros((0, 2))
    keep = Window.contains(support, xy)
    info = {"parents": n_par, "offspring": total, "n": int(keep.sum()), "intensity": kappa,
            "support": "lines"}  # fmt: skip
    return Pattern(xy[keep], info)


def _parents(window: Window, kappa: float, reach: float, mu: float, rng: np.random.Generator):
    """Draw Poisson parents on the window dilated by ``reach`` and their offspring counts.

    Offspring counts are Poisson(mu); the draw order is: parent count, parent positions,
    offspring counts.
    """
    big = window.dilate(reach)
    n_par = poisson_count(kappa * big.area, rng, "parents")
    par = uniform_points(big, n_par, rng)
    counts = rng.poisson(mu, size=n_par)
    total = int(counts.sum())
    if total > MAX_POINTS:
        msg = f"the pattern would hold {total} points, over the maximum of {MAX_POINTS}"
        raise InvalidParameterError(msg)
    return par, counts, total


def _clustered(window: Window, par: np.ndarray, counts: np.ndarray, offset: np.ndarray,
               kappa: float) -> Pattern:  # fmt: skip
    """Offspring = parents repeated by their counts + offsets, those in the window kept."""
    xy = np.repeat(par, counts, axis=0) + offset
    keep = window.contains(xy)
    info = {"parents": len(par), "offspring": len(xy), "n": int(keep.sum()), "intensity": kappa}
    return Pattern(xy[keep], info)
