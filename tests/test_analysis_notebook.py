"""notebooks/lattice_study.ipynb: committed with its figures, and runs end to end (sweep → analysis
→ figures) with nbclient to the very outputs it is committed with.

The execution test runs an in-memory copy of the notebook in a kernel whose working directory is
an empty temporary folder, with ``OOPGIS_NOTEBOOK_OUT`` pointing at another one: every output
file must land there, nothing in the working directory or beside the committed notebook. The
fresh outputs must then match the committed ones cell by cell (``helpers.assert_outputs_match``):
the same outputs in the same order, streams merged per stream and compared line by line, the
same number of ``image/png`` figures, tables with the same header rows, number of rows and row
labels, the same Markdown captions. Before comparing, text is normalised
(``helpers.normalise_text``): absolute paths become ``<path>``, ``0x...`` addresses ``<addr>``,
dates ``<date>``, clock times and numbers with a unit of time ``<time>``, floating-point numbers
``<num>``; integers stay (counts a seeded run reproduces); blanks collapse and empty lines drop.
A stale committed notebook fails, naming the cell and both sides' counts.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path

import pytest
from helpers import assert_outputs_match, check_figures, code_cells, execute_stripped, png_count

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "lattice_study.ipynb"

#: Code cells (by cell id) that show figures → the fewest ``image/png`` outputs each must hold.
FIGURE_CELLS = {"report-figures": 8, "route-example": 1}


def test_lattice_study_notebook_is_committed_with_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    check_figures(nb, FIGURE_CELLS, NOTEBOOK.name)
    counts = [c.execution_count for c in nb.cells if c.cell_type == "code"]
    assert counts == list(range(1, len(counts) + 1)), "not executed top to bottom"
    source = "\n".join(c.source for c in nb.cells)
    assert "%matplotlib inline" in source
    # every path stays inside the repository or the installed package
    assert "matplotlib.use(" not in source and '"../' not in source and "'../" not in source


@pytest.mark.slow
def test_lattice_study_notebook_executes(tmp_path, monkeypatch):
    committed = hashlib.sha256(NOTEBOOK.read_bytes()).hexdigest()
    beside = sorted(p.name for p in NOTEBOOK.parent.iterdir())
    cwd, out = tmp_path / "cwd", tmp_path / "out"
    cwd.mkdir()
    monkeypatch.setenv("OOPGIS_NOTEBOOK_OUT", str(out))
    nb = execute_stripped(NOTEBOOK, cwd, FIGURE_CELLS)

    report = out / "report"
    html = (report / "report.html").read_text(encoding="utf-8")
    pngs = list((report / "figures").glob("*.png"))
    assert len(pngs) >= 8 and all(f"figures/{p.name}" in html for p in pngs)
    # every figure of the report is shown in the notebook
    assert png_count(code_cells(nb)["report-figures"]) == len(pngs)
    assert (out / "route_example.png").stat().st_size > 0
    text = (report / "tables" / "findings.csv").read_text(encoding="utf-8")
    assert "true share" in text and "regular" in text

    assert not list(cwd.iterdir()), "the notebook wrote into its working directory"
    assert hashlib.sha256(NOTEBOOK.read_bytes()).hexdigest() == committed
    assert sorted(p.name for p in NOTEBOOK.parent.iterdir()) == beside


def test_a_committed_notebook_missing_a_figure_is_stale():
    """The comparison on the real notebook: one figure fewer, one findings row fewer, fails."""
    committed = nbformat.read(NOTEBOOK, as_version=4)
    assert_outputs_match(committed, nbformat.read(NOTEBOOK, as_version=4), NOTEBOOK.name)

    stale = nbformat.read(NOTEBOOK, as_version=4)
    outputs = code_cells(stale)["report-figures"].outputs
    last_png = max(i for i, o in enumerate(outputs) if "image/png" in o.get("data", {}))
    del outputs[last_png]
    with pytest.raises(AssertionError, match=r"cell 'report-figures'") as err:
        assert_outputs_match(stale, committed, NOTEBOOK.name)
    n = png_count(code_cells(committed)["report-figures"])
    assert re.search(rf"committed [^;]*\b{n - 1} image/png[^;]*; fresh run .*\b{n} image/png",
                     str(err.value))  # fmt: skip

    stale = nbformat.read(NOTEBOOK, as_version=4)
    (table,) = [o for o in code_cells(stale)["report"].outputs if "text/html" in o.get("data", {})]
    html = table.data["text/html"]
    start = html.rindex("<tr>", 0, html.index("</tbody>"))
    table.data["text/html"] = html[:start] + html[html.index("</tr>", start) + 5 :]
    with pytest.raises(AssertionError, match=r"cell 'report'.*rows\)"):
        assert_outputs_match(stale, committed, NOTEBOOK.name)
