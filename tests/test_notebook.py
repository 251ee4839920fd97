"""The case-study notebook runs end to end on the offline data (executed, not just parsed)."""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers import data_file

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "case_studies.ipynb"


def test_case_studies_notebook_executes():
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    data_file("osm/aguascalientes.osm.bz2")
    data_file("rasters/mobile_bay_landmask.tif")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(
        nb,
        timeout=600,
        kernel_name="python3",
        resources={"metadata": {"path": str(NOTEBOOK.parent)}},
    )
    client.execute()
    text = "".join(
        o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", [])
    )
    assert "aguascalientes-downtown" in text and "mobile-bay-minefield" in text
    assert "reached" in text
