"""Line supports: obstacle centres on the network's edges inside a window."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from .._crs import crs_name, same_crs
from ..errors import WindowError
from .polygon import Window

__all__ = ["LineSupport", "measure"]


@dataclass(frozen=True, eq=False)
class LineSupport(Window):
    """The network's lines inside a window: the support of obstacle centres "on the network".

    A :class:`Window` (its polygon is still the insertion window, written to output files) that
    also carries the network lines clipped to it. Every point process of
    :mod:`oopgis.processes` accepts one in place of a plain window and then places its points
    *on the lines*, length-weighted, keeping Euclidean distances for interactions (the paper's
    Auburn study puts disruption zones "directly on the street network"): uniform spots are
    uniform by length on ``lines``; intensities are per unit *length*; see each process for its
    rule. Build one with :meth:`from_network`.

    Attributes
    ----------
    geometry : shapely.Polygon or shapely.MultiPolygon
        The insertion window.
    crs : pyproj.CRS or None
        CRS of the window and the lines (the network's).
    lines : shapely.MultiLineString
        The network's edge geometries clipped to the window (positive-length pieces).
    source_lines : numpy.ndarray or None
        The unclipped edge geometries, kept so that :meth:`dilate` can clip them again
        (cluster processes place parents on the dilated support).
    """

    lines: BaseGeometry | None = None
    source_lines: np.ndarray | None = None

    def __post_init__(self) -> None:
        super().__post_init__()
        # straight pieces a + t·d of the lines, set once here (frozen)
        self._a: np.ndarray
        self._d: np.ndarray
        self._seglen: np.ndarray
        self._cum: np.ndarray
        lines = self.lines
        if lines is None or not isinstance(lines, (shapely.LineString, shapely.MultiLineString)):
            kind = getattr(lines, "geom_type", type(lines).__name__)
            msg = f"line support needs a LineString or MultiLineString, got {kind}"
            raise WindowError(msg)
        parts = shapely.get_parts(lines)
        coords, index = shapely.get_coordinates(parts, return_index=True)
        same = index[1:] == index[:-1]
        a = coords[:-1][same]
        b = coords[1:][same]
        seglen = np.hypot(*(b - a).T)
        keep = seglen > 0
        a, b, seglen = a[keep], b[keep], seglen[keep]
        if not len(seglen) or not seglen.sum() > 0:
            msg = "the window does not meet the network: no line of positive length inside it"
            raise WindowError(msg)
        cum = np.cumsum(seglen)
        for name, value in (
            ("_a", np.ascontiguousarray(a)),
            ("_d", np.ascontiguousarray(b - a)),
            ("_seglen", seglen),
            ("_cum", cum),
        ):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        shapely.prepare(lines)

    @classmethod
    def from_network(cls, network: Any, window: Window | None = None) -> LineSupport:
        """Clip the edges of ``network`` (their real geometry) to ``window``.

        Parameters
        ----------
        network : Network
            The network; its CRS must be the window's.
        window : Window, optional
            The insertion window; default the network's bounding box (grown by 1 mm).

        Returns
        -------
        LineSupport

        Raises
        ------
        oopgis.errors.WindowError
            When the window does not meet the network, or is in another CRS.
        """
        if window is None:
            xmin, ymin, xmax, ymax = network.bounds()
            window = Window.rectangle(xmin - 1e-3, ymin - 1e-3, xmax + 1e-3, ymax + 1e-3,
                                      crs=network.crs)  # fmt: skip
        if not same_crs(window.crs, network.crs):
            msg = (
                f"window CRS ({crs_name(window.crs)}) differs from the network's "
                f"({crs_name(network.crs)}); reproject the window first"
            )
            raise WindowError(msg)
        return cls._clip(window, network.edge_geometries())

    @classmethod
    def _clip(cls, window: Window, source: np.ndarray) -> LineSupport:
        tree = shapely.STRtree(source)
        hits = tree.query(window.geometry, predicate="intersects")
        pieces = shapely.intersection(source[np.sort(hits)], window.geometry)
        parts = shapely.get_parts(pieces)
        parts = parts[np.isin(shapely.get_type_id(parts), (1, 2))]  # LineString, LinearRing
        parts = parts[shapely.length(parts) > 0]
        if not len(parts):
            msg = (
                f"the window (bounds {tuple(round(v, 3) for v in window.bounds)}) does not meet "
                "the network"
            )
            raise WindowError(msg)
        lines = shapely.MultiLineString(list(shapely.linestrings(shapely.get_coordinates(p))
                                             for p in parts))  # fmt: skip
        return cls(window.geometry, crs=window.crs, lines=lines, source_lines=source)

    # -- queries ------------------------------------------------------------------------------
    @property
    def length(self) -> float:
        """Total length of the lines inside the window (the support's measure)."""
        return float(self._cum[-1])

    @property
    def pieces(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The straight pieces ``a + t·d`` of the lines: ``(cum, a, d, seglen)`` arrays.

        ``cum`` is the cumulative length at each piece's end; compiled samplers take these.
        """
        return self._cum, self._a, self._d, self._seglen

    @property
    def is_rectangle(self) -> bool:
        """Always False: spots are drawn on the lines, never in the rectangle."""
        return False

    def window(self) -> Window:
        """Return the insertion window alone, as a plain :class:`Window`.

        Returns
        -------
        Window
            The polygon and CRS, without the lines.
        """
        return Window(self.geometry, crs=self.crs)

    def sample_uniform(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """Draw ``n`` independent points uniform by length on the lines.

        One ``rng.random(n)`` draw: point ``i`` sits at arc length ``u_i · length`` along the
        concatenated pieces.

        Parameters
        ----------
        n : int
            Number of points.
        rng : numpy.random.Generator
            The source of randomness.

        Returns
        -------
        numpy.ndarray
            ``(n, 2)`` points.
        """
        if n == 0:
            return np.zeros((0, 2))
        return self._at(rng.random(n) * self.length)

    def _at(self, s: np.ndarray) -> np.ndarray:
        k = np.minimum(np.searchsorted(self._cum, s, side="right"), len(self._cum) - 1)
        start = self._cum[k] - self._seglen[k]
        frac = np.clip((s - start) / self._seglen[k], 0.0, 1.0)
        return self._a[k] + frac[:, None] * self._d[k]

    def contains(self, xy: np.ndarray, *, tolerance: float = 1e-6) -> np.ndarray:
        """Return the boolean mask of the points ``xy`` lying on the lines.

        Parameters
        ----------
        xy : numpy.ndarray
            ``(k, 2)`` points.
        tolerance : float
            Largest distance to the lines (CRS units).

        Returns
        -------
        numpy.ndarray
            ``(k,)`` bool: within ``tolerance`` of the lines and inside the window.
        """
        xy = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
        pts = shapely.points(xy)
        return shapely.dwithin(self.lines, pts, tolerance) & super().contains(xy)

    def dilate(self, distance: float) -> LineSupport:
        """Grow the window by ``distance`` and clip the source lines to it again.

        Parameters
        ----------
        distance : float
            Buffer distance in CRS units.

        Returns
        -------
        LineSupport
            Cached per distance.

        Raises
        ------
        oopgis.errors.WindowError
            When the support keeps no source lines.
        """
        if self.source_lines is None:
            msg = "this line support keeps no source lines, so it cannot be dilated"
            raise WindowError(msg)
        cache = self.__dict__.setdefault("_dilated", {})
        key = float(distance)
        if key not in cache:  # cluster processes dilate at every draw: clip once
            cache[key] = LineSupport._clip(Window(self.geometry.buffer(key), crs=self.crs),
                                           self.source_lines)  # fmt: skip
        return cache[key]

    def pieces_in_disk(
        self, center: tuple[float, float], radius: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Return the parts of the lines inside the closed disk.

        Each straight piece meets a disk in at most one sub-segment (the disk is convex).

        Parameters
        ----------
        center : tuple of float
            ``(x, y)`` centre of the disk.
        radius : float
            Its radius.

        Returns
        -------
        start, vector, length : numpy.ndarray
            ``(m, 2)`` starts and ``(m, 2)`` vectors of the sub-segments, and their ``(m,)``
            lengths.
        """
        a, d, ll = self._a, self._d, self._seglen
        f = a - np.asarray(center, dtype=np.float64)
        A = ll * ll
        B = 2.0 * (f * d).sum(axis=1)
        C = (f * f).sum(axis=1) - radius * radius
        disc = B * B - 4 * A * C
        ok = disc >= 0
        root = np.sqrt(np.where(ok, disc, 0.0))
        t0 = np.clip((-B - root) / (2 * A), 0.0, 1.0)
        t1 = np.clip((-B + root) / (2 * A), 0.0, 1.0)
        ok &= t1 > t0
        start = a[ok] + t0[ok, None] * d[ok]
        vec = (t1[ok] - t0[ok])[:, None] * d[ok]
        return start, vec, np.hypot(*vec.T)

    def __repr__(self) -> str:
        crs = self.crs.to_string() if self.crs is not None else "local"
        return f"LineSupport(length={self.length:.6g}, area={self.area:.6g}, crs={crs})"


def measure(window: Window) -> float:
    """Return the sampling measure of a support: length for a :class:`LineSupport`, else area.

    Parameters
    ----------
    window : Window
        A window or a line support.

    Returns
    -------
    float
    """
    return window.length if isinstance(window, LineSupport) else window.area
