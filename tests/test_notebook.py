"""notebooks/case_studies.ipynb: committed with its figures, and runs end to end on shipped data.

The execution test runs an in-memory copy of the notebook in a kernel whose working directory is
an empty temporary folder, so it proves that the notebook reads its data from the installed
package (not from paths relative to itself) and writes nothing there or beside itself.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest
from helpers import check_figures, data_file

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "case_studies.ipynb"

#: Code cells (by cell id) that draw figures → the fewest ``image/png`` outputs each must hold.
FIGURE_CELLS = {
    "aguascalientes-map": 1,
    "aguascalientes-compare": 1,
    "aguascalientes-reps": 1,
    "mobile-bay-map": 1,
    "mobile-bay-compare": 1,
    "mobile-bay-reps": 1,
}

#: Functions of ``oopgis.plot`` the notebook must call (one map, a compare, a distribution).
PLOT_CALLS = ("plot_traversal(", "plot_compare(", "plot_reps(")


def _text(nb) -> str:
    parts = []
    for c in nb.cells:
        for o in c.get("outputs", []) if c.cell_type == "code" else []:
            parts.append(o.get("text", ""))
            parts.append("".join(o.get("data", {}).get("text/plain", "")))
    return "\n".join(parts)


def test_case_studies_notebook_is_committed_with_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    check_figures(nb, FIGURE_CELLS, NOTEBOOK.name)
    counts = [c.execution_count for c in nb.cells if c.cell_type == "code"]
    assert counts == list(range(1, len(counts) + 1)), "not executed top to bottom"
    source = "\n".join(c.source for c in nb.cells)
    assert "%matplotlib inline" in source
    assert all(call in source for call in PLOT_CALLS)
    # every path stays inside the repository or the installed package
    assert "matplotlib.use(" not in source and '"../' not in source and "'../" not in source


@pytest.mark.slow
def test_case_studies_notebook_executes(tmp_path, monkeypatch):
    data_file("osm/aguascalientes.osm.bz2")
    data_file("rasters/mobile_bay_landmask.tif")
    committed = hashlib.sha256(NOTEBOOK.read_bytes()).hexdigest()
    beside = sorted(p.name for p in NOTEBOOK.parent.iterdir())
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    monkeypatch.setenv("OOPGIS_NOTEBOOK_OUT", str(tmp_path / "out"))
    nb = nbformat.read(NOTEBOOK, as_version=4)
    for cell in nb.cells:  # start from a stripped copy, as a fresh checkout would run it
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    client = nbclient.NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(cwd)}}
    )
    client.execute()
    check_figures(nb, FIGURE_CELLS, NOTEBOOK.name)
    text = _text(nb)
    assert "aguascalientes-downtown" in text and "mobile-bay-minefield" in text
    assert "reached" in text
    assert not list(cwd.iterdir()), "the notebook wrote into its working directory"
    assert hashlib.sha256(NOTEBOOK.read_bytes()).hexdigest() == committed
    assert sorted(p.name for p in NOTEBOOK.parent.iterdir()) == beside
