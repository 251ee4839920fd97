"""notebooks/lattice_study.ipynb runs end to end (sweep → analysis → figures) with nbclient."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "lattice_study.ipynb"


def test_lattice_study_notebook_executes(tmp_path):
    nb_path = tmp_path / NOTEBOOK.name
    shutil.copy(NOTEBOOK, nb_path)
    nb = nbformat.read(nb_path, as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    out = tmp_path / "lattice_study_out"
    report = out / "report"
    assert (report / "report.html").is_file()
    html = (report / "report.html").read_text(encoding="utf-8")
    pngs = list((report / "figures").glob("*.png"))
    assert len(pngs) >= 8 and all(f"figures/{p.name}" in html for p in pngs)
    assert (out / "route_example.png").stat().st_size > 0
    text = (report / "tables" / "findings.csv").read_text(encoding="utf-8")
    assert "true share" in text and "regular" in text
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]  # fmt: skip
    assert not errors
