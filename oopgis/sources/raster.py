"""Raster grids (rasterio): 8-adjacency networks of passable cells, e.g. navigable water."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

import numpy as np
import pyproj

from .._crs import as_crs, metric_target, utm_crs_for
from .._memory import check_memory
from .._optional import require
from .._validate import fold_legacy
from ..datasets import check_plain_file
from ..errors import CRSError, InputFileError, InvalidParameterError, NetworkError
from ..network import Network
from .lattice import lattice_memory
from .options import RasterOptions, ReadOptions

__all__ = [
    "MAX_CELLS",
    "network_from_raster",
    "raster_classes",
    "raster_components",
]


#: Largest raster (cells) turned into a network; larger grids should be cropped or coarsened.
MAX_CELLS = 25_000_000


def network_from_raster(
    path: str | Path,
    *,
    options: RasterOptions | None = None,
    read: ReadOptions | None = None,
    band: int = 1,
    largest_component: bool = False,
    **legacy: Any,
) -> Network:
    """Build the 8-adjacency network of the passable cells of a raster band.

    Nodes are the centres of the passable cells (id ``row · width + col``); edges join each
    passable cell to its passable horizontal, vertical and diagonal neighbours. Cells are
    passable

    - by value set: ``passable=0`` (the water of a 1 = land / 0 = water mask) or several values;
    - by threshold: ``below=z`` (value < z, e.g. bathymetry ``z < −draught``) and/or
      ``above=z`` (value > z);
    - as a cost surface (``cost=True``): every valid cell with a value > 0 (restricted further
      by ``below``/``above`` when given); an edge's length is its geometric length times the
      mean cost of its two cells. Costs below 1 would make the straight-line A* heuristic
      overestimate, so the network then uses ``heuristic="none"`` (plain Dijkstra); with all
      costs >= 1 it stays Euclidean.

    Nodata (the band's nodata value or mask) and NaN cells are never passable.

    **Diagonals and corner cutting.** A diagonal step between two cells passes the corner that
    the two other cells of the 2 × 2 block share. With ``corner_cutting=False`` (default) it is
    allowed only when at least one of those two cells is passable — a vessel does not slip
    between two land cells that touch at a corner; ``True`` allows every diagonal between
    passable cells (plain 8-adjacency).

    **Geographic rasters** (degrees) are not warped: the cell centres are projected to the
    local UTM zone of the raster's centre (or ``to_crs``), and edge lengths are the Euclidean
    distances between the projected centres (for a few degrees, within a fraction of a percent
    of the geodesic). Projected rasters keep their CRS and cell centres.

    The network's ``spacing`` is the cell size in its CRS, ``√((dx² + dy²) / 2)`` for cells of
    sides ``dx`` × ``dy`` (measured at the centre of the passable cells), so ``2·√2·spacing``
    is two cells' diagonal: the default largest endpoint snap distance
    (:func:`oopgis.sources.endpoints.default_max_snap`).

    Parameters
    ----------
    path : str or pathlib.Path
        A GeoTIFF (any raster GDAL reads).
    options : RasterOptions
        The passability rule (:class:`~oopgis.sources.options.RasterOptions`: at least one of
        ``passable``, ``below``, ``above`` or ``cost``) and ``corner_cutting``, see above.
    read : ReadOptions, optional
        The raster's CRS when the file declares none (``crs``), the network's metric CRS
        (``to_crs``; default the raster's, or its local UTM zone), its name (default the file
        name) and data attribution (:class:`~oopgis.sources.options.ReadOptions`).
    band : int
        1-based band index.
    largest_component : bool
        Keep only the largest connected component (e.g. the open sea, not inland ponds).
    **legacy
        Deprecated: the fields of ``options`` and ``read`` as keywords (a
        :class:`DeprecationWarning`).

    Returns
    -------
    Network

    Raises
    ------
    oopgis.errors.InputFileError
        Missing or unreadable file, bad band.
    oopgis.errors.NetworkError
        No passable cell.
    """
    options, read = fold_legacy(
        "network_from_raster", legacy, ("options", RasterOptions, options),
        ("read", ReadOptions, read),
    )  # fmt: skip
    passable, below, above, cost = options.passable, options.below, options.above, options.cost
    crs, to_crs = read.crs, read.to_crs
    path = Path(path)
    values, valid, mask, transform, src_crs = _cells(path, band, passable, below, above, cost, crs)
    rule = _rule_text(passable, below, above, cost)
    if not mask.any():
        msg = f"raster {str(path)!r} has no passable cell ({rule}, nodata excluded)"
        raise NetworkError(msg)

    n_cells = int(np.count_nonzero(mask))
    # a grid of water cells costs what a lattice of as many nodes does (8-adjacency)
    check_memory(
        f"the {n_cells:,} passable cells of raster {str(path)!r}", lattice_memory(n_cells, 1)
    )
    height, width = mask.shape
    rows, cols = np.nonzero(mask)
    cell_id = rows.astype(np.int64) * width + cols
    index = np.full(mask.shape, -1, dtype=np.int64)
    index[rows, cols] = np.arange(len(rows))
    pairs = _adjacency(mask, index, options.corner_cutting)
    xy, target = _centres(transform, rows, cols, src_crs, to_crs)
    spacing = _cell_size(transform, rows, cols, src_crs, target)
    length = np.hypot(*(xy[pairs[:, 1]] - xy[pairs[:, 0]]).T)
    heuristic = "euclidean"
    if cost:
        c = values[rows, cols].astype(np.float64)
        length = length * 0.5 * (c[pairs[:, 0]] + c[pairs[:, 1]])
        if c.min() < 1:
            heuristic = "none"
    if largest_component:
        xy, pairs, length, cell_id = _keep_largest(xy, pairs, length, cell_id)
    return Network.from_arrays(
        xy,
        pairs,
        length=length,
        crs=target,
        node_ids=cell_id,
        heuristic=heuristic,
        spacing=spacing,
        name=read.name or path.name,
        attribution=read.attribution,
        provenance=_provenance(path, band, passable, below, above, cost, crs),
    )


def raster_classes(
    path: str | Path,
    *,
    band: int = 1,
    passable: Iterable[float] | float | None = None,
    below: float | None = None,
    above: float | None = None,
    crs: Any = None,
) -> tuple[np.ndarray, Any, pyproj.CRS]:
    """Classify a raster's cells as :func:`network_from_raster` does: passable, not, no data.

    Every passable cell counts (every component, not only the largest), so a map drawn from
    it shows the network's water exactly.

    Parameters
    ----------
    path : str or pathlib.Path
        The raster (any file GDAL reads, not a virtual source).
    band : int
        1-based band index.
    passable, below, above
        The passability rule, as :func:`network_from_raster`'s (a cost surface has no
        impassable cells to draw).
    crs : pyproj.CRS-like, optional
        The raster's CRS when the file declares none.

    Returns
    -------
    classes : numpy.ndarray
        ``(rows, cols)`` uint8: 0 no data (or NaN), 1 not passable (land), 2 passable (water).
    transform : affine.Affine
        The raster's affine transform.
    crs : pyproj.CRS
        The raster's CRS.

    Raises
    ------
    oopgis.errors.InputFileError
        Missing or unreadable file, bad band.
    oopgis.errors.InvalidParameterError
        No passability rule.
    """
    _, valid, mask, transform, src_crs = _cells(
        Path(path), band, passable, below, above, False, crs
    )
    return np.where(valid, np.where(mask, 2, 1), 0).astype(np.uint8), transform, src_crs


def _cells(path: Path, band: int, passable, below, above, cost: bool, crs: Any):
    """Read ``band``; return its values, valid cells, passable cells, transform and CRS."""
    _check_rule(passable, below, above, cost)
    data, transform, src_crs = _read_band(path, band, crs)
    values = np.asarray(data.filled(np.nan) if data.dtype.kind == "f" else data.data)
    valid = ~np.ma.getmaskarray(data)
    if values.dtype.kind == "f":
        valid &= np.isfinite(values)
    return values, valid, _passable(values, valid, passable, below, above, cost), transform, src_crs


def _provenance(path: Path, band: int, passable, below, above, cost: bool, crs: Any) -> dict:
    """Return the raster and rule a network is built from (JSON values), for maps of it."""
    if passable is not None:
        passable = [float(v) for v in np.atleast_1d(np.asarray(passable, dtype=np.float64))]
    given = as_crs(crs)
    return {
        "kind": "raster",
        "path": str(path.resolve()),
        "band": int(band),
        "passable": passable,
        "below": None if below is None else float(below),
        "above": None if above is None else float(above),
        "cost": bool(cost),
        "crs": None if given is None else given.to_wkt(),
    }


def _check_rule(passable: Any, below: float | None, above: float | None, cost: bool) -> None:
    """Refuse a missing passability rule, and passable values with a cost surface."""
    if passable is None and below is None and above is None and not cost:
        msg = "give a passability rule: passable values, below/above thresholds, or cost=True"
        raise InvalidParameterError(msg)
    if passable is not None and cost:
        msg = "passable values and cost=True exclude each other (a cost surface has values)"
        raise InvalidParameterError(msg)


def _read_band(path: Path, band: int, crs: Any) -> tuple[np.ma.MaskedArray, Any, pyproj.CRS]:
    """Read one band as a masked array; return it, the affine transform and the raster's CRS."""
    rasterio = require("rasterio", extra="raster", feature="a raster network (--raster)")

    if not path.is_file():
        msg = f"raster file {str(path)!r} does not exist"
        raise InputFileError(msg)
    check_plain_file(path, what="raster file")  # a VRT could make GDAL read any file
    try:
        with rasterio.open(path) as src:
            if not 1 <= int(band) <= src.count:
                msg = f"raster {str(path)!r} has bands 1..{src.count}, not {band!r}"
                raise InputFileError(msg)
            if src.width * src.height > MAX_CELLS:
                msg = (
                    f"raster {str(path)!r} has {src.width * src.height} cells, over {MAX_CELLS}; "
                    "crop or coarsen it first"
                )
                raise InputFileError(msg)
            data = src.read(int(band), masked=True)
            transform = src.transform
            src_crs = as_crs(src.crs) if src.crs is not None else as_crs(crs)
    except InputFileError:
        raise
    except Exception as exc:  # rasterio raises RasterioIOError and friends
        text = str(exc).strip().splitlines()
        msg = f"cannot read raster {str(path)!r}: {text[0] if text else type(exc).__name__}"
        raise InputFileError(msg) from None
    if src_crs is None:
        msg = f"raster {str(path)!r} declares no CRS; give its CRS (crs=...)"
        raise CRSError(msg)
    return data, transform, src_crs


def _centres(
    t: Any, rows: np.ndarray, cols: np.ndarray, src_crs: pyproj.CRS, to_crs: Any
) -> tuple[np.ndarray, pyproj.CRS]:
    """Return the ``(n, 2)`` cell centres in the target CRS (projected if geographic), and it."""
    cc, rr = cols + 0.5, rows + 0.5
    x = t.a * cc + t.b * rr + t.c
    y = t.d * cc + t.e * rr + t.f
    target = _target(src_crs, to_crs, x, y)
    if not target.equals(src_crs):
        tr = pyproj.Transformer.from_crs(src_crs, target, always_xy=True)
        x, y = tr.transform(x, y)
    return np.column_stack([x, y]), target


def _cell_size(
    t: Any, rows: np.ndarray, cols: np.ndarray, src_crs: pyproj.CRS, target: pyproj.CRS
) -> float:
    """Return ``√((dx² + dy²) / 2)`` of the cell at the middle of the passable cells, projected."""
    r = 0.5 * (float(rows.min()) + float(rows.max()))
    c = 0.5 * (float(cols.min()) + float(cols.max()))
    cc = np.array([c + 0.5, c + 1.5, c + 0.5])
    rr = np.array([r + 0.5, r + 0.5, r + 1.5])
    x = t.a * cc + t.b * rr + t.c
    y = t.d * cc + t.e * rr + t.f
    if not target.equals(src_crs):
        x, y = pyproj.Transformer.from_crs(src_crs, target, always_xy=True).transform(x, y)
    dx = float(np.hypot(x[1] - x[0], y[1] - y[0]))
    dy = float(np.hypot(x[2] - x[0], y[2] - y[0]))
    return float(np.sqrt(0.5 * (dx * dx + dy * dy)))


def _keep_largest(
    xy: np.ndarray, pairs: np.ndarray, length: np.ndarray, cell_id: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Restrict the nodes and edges to the largest connected component (renumbered)."""
    if not len(pairs):
        return xy[:1], pairs, length, cell_id[:1]
    keep = _largest(len(xy), pairs)
    remap = np.full(len(xy), -1, dtype=np.int64)
    remap[keep] = np.arange(len(keep))
    ok = (remap[pairs[:, 0]] >= 0) & (remap[pairs[:, 1]] >= 0)
    return xy[keep], remap[pairs[ok]], length[ok], cell_id[keep]


def raster_components(network: Network) -> np.ndarray:
    """Return the sizes of the connected components of a network, largest first.

    Parameters
    ----------
    network : Network
        Any network (e.g. from :func:`network_from_raster`, before ``largest_component``).

    Returns
    -------
    numpy.ndarray
        Component sizes (node counts), in decreasing order.
    """
    from scipy.sparse.csgraph import connected_components

    _, labels = connected_components(
        _adjacency_matrix(network.n_nodes, network.edges), directed=False
    )
    return np.sort(np.bincount(labels))[::-1]


def _passable(values, valid, passable, below, above, cost) -> np.ndarray:
    mask = valid.copy()
    with np.errstate(invalid="ignore"):
        if passable is not None:
            vals = np.atleast_1d(np.asarray(passable, dtype=np.float64))
            mask &= np.isin(values, vals)
        if below is not None:
            mask &= values < float(below)
        if above is not None:
            mask &= values > float(above)
        if cost:
            mask &= values > 0
    return mask


def _rule_text(passable, below, above, cost) -> str:
    parts = []
    if passable is not None:
        parts.append(f"passable values {list(np.atleast_1d(passable))}")
    if below is not None:
        parts.append(f"value < {below}")
    if above is not None:
        parts.append(f"value > {above}")
    if cost:
        parts.append("cost > 0")
    return ", ".join(parts)


def _adjacency(mask: np.ndarray, index: np.ndarray, corner_cutting: bool) -> np.ndarray:
    """``(E, 2)`` node pairs of the 8-adjacency among passable cells."""
    m = mask
    parts = []

    def add(sel, a, b):
        parts.append(np.column_stack([a[sel], b[sel]]))

    add(m[:, :-1] & m[:, 1:], index[:, :-1], index[:, 1:])  # east
    add(m[:-1, :] & m[1:, :], index[:-1, :], index[1:, :])  # south
    d1 = m[:-1, :-1] & m[1:, 1:]  # south-east
    d2 = m[:-1, 1:] & m[1:, :-1]  # south-west
    if not corner_cutting:
        d1 &= m[:-1, 1:] | m[1:, :-1]
        d2 &= m[:-1, :-1] | m[1:, 1:]
    add(d1, index[:-1, :-1], index[1:, 1:])
    add(d2, index[:-1, 1:], index[1:, :-1])
    return np.concatenate(parts).astype(np.int64)


def _adjacency_matrix(n: int, pairs: np.ndarray):
    from scipy.sparse import coo_matrix

    return coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))


def _largest(n: int, pairs: np.ndarray) -> np.ndarray:
    from scipy.sparse.csgraph import connected_components

    _, labels = connected_components(_adjacency_matrix(n, pairs), directed=False)
    big = np.argmax(np.bincount(labels))
    return np.flatnonzero(labels == big)


def _target(src: pyproj.CRS, to_crs: Any, x: np.ndarray, y: np.ndarray) -> pyproj.CRS:
    target = metric_target(src, to_crs)
    if target is not None:
        return target
    tr = pyproj.Transformer.from_crs(src, "EPSG:4326", always_xy=True)
    lon, lat = tr.transform(0.5 * (x.min() + x.max()), 0.5 * (y.min() + y.max()))
    return utm_crs_for(lon, lat)
