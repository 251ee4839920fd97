"""Hypothesis strategies shared by the tests (import them: ``from strategies import windows``)."""

from __future__ import annotations

import math

import numpy as np
import shapely
from hypothesis import strategies as st

import oopgis as og

__all__ = ["windows"]


@st.composite
def windows(draw, min_side: float = 1.0):
    """A (Window, inside(xy) -> bool mask) pair: box with a box hole, annulus or two boxes.

    ``inside`` is an independent membership test (plain coordinate arithmetic), so samplers
    can be checked against it; ``min_side`` bounds the box sides from below.
    """
    kind = draw(st.sampled_from(["holed", "annulus", "multi"]))
    x0 = draw(st.floats(-1e3, 1e3))
    y0 = draw(st.floats(-1e3, 1e3))
    w = draw(st.floats(min_side, 200.0))
    h = draw(st.floats(min_side, 200.0))
    if kind == "holed":
        fx0, fx1 = sorted(draw(st.lists(st.floats(0.05, 0.95), min_size=2, max_size=2)))
        fy0, fy1 = sorted(draw(st.lists(st.floats(0.05, 0.95), min_size=2, max_size=2)))
        fx1, fy1 = max(fx1, fx0 + 0.02), max(fy1, fy0 + 0.02)
        hx0, hx1 = x0 + fx0 * w, x0 + fx1 * w
        hy0, hy1 = y0 + fy0 * h, y0 + fy1 * h
        outer = shapely.box(x0, y0, x0 + w, y0 + h)
        hole = shapely.box(hx0, hy0, hx1, hy1)
        win = og.Window.from_geometry(
            shapely.Polygon(outer.exterior.coords, [hole.exterior.coords])
        )

        def inside(xy):
            x, y = xy[:, 0], xy[:, 1]
            in_outer = (x >= x0) & (x <= x0 + w) & (y >= y0) & (y <= y0 + h)
            in_hole = (x > hx0) & (x < hx1) & (y > hy0) & (y < hy1)
            return in_outer & ~in_hole

    elif kind == "annulus":
        r_out = w
        r_in = draw(st.one_of(st.just(0.0), st.floats(0.05, 0.9))) * r_out
        quad = 32
        win = og.Window.annulus((x0, y0), r_in, r_out, quad_segs=quad)
        # the polygons are inscribed in the circles: the outer one lies inside r_out, the hole
        # contains the disk of the inner polygon's apothem
        apothem = r_in * math.cos(math.pi / (4 * quad))

        def inside(xy):
            d = np.hypot(xy[:, 0] - x0, xy[:, 1] - y0)
            return (d <= r_out * (1 + 1e-12)) & (d >= apothem * (1 - 1e-12))

    else:
        gap = draw(st.floats(0.5, 100.0))  # disjoint parts (touching ones would be invalid)
        w2 = draw(st.floats(1.0, 50.0))
        bx0 = x0 + w + gap
        a = shapely.box(x0, y0, x0 + w, y0 + h)
        b = shapely.box(bx0, y0, bx0 + w2, y0 + w2)
        win = og.Window.from_geometry(shapely.MultiPolygon([a, b]))

        def inside(xy):
            x, y = xy[:, 0], xy[:, 1]
            in_a = (x >= x0) & (x <= x0 + w) & (y >= y0) & (y <= y0 + h)
            in_b = (x >= bx0) & (x <= bx0 + w2) & (y >= y0) & (y <= y0 + w2)
            return in_a | in_b

    return win, inside
