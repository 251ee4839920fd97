"""notebooks/case_studies.ipynb: committed with its figures, and runs end to end on shipped data.

The execution test runs an in-memory copy of the notebook in a kernel whose working directory is
an empty temporary folder, so it proves that the notebook reads its data from the installed
package (not from paths relative to itself) and writes nothing there or beside itself. Its
fresh outputs must then match the committed ones cell by cell (``helpers.assert_outputs_match``):

* per code cell (matched by id), the same outputs in the same order;
* stream outputs merged per stream (the kernel splits them where it flushed) and compared line by
  line; an error by its exception name;
* figures by their number of ``image/png`` outputs (not their pixels);
* ``text/html`` tables by their header rows, number of body rows and row labels (other HTML by its
  text); ``text/markdown`` by its text; ``text/plain`` only where it is the sole text;
* all text normalised first (``helpers.normalise_text``): absolute paths become ``<path>``,
  ``0x...`` addresses ``<addr>``, dates ``<date>``, clock times and numbers with a unit of time
  ``<time>``, floating-point numbers ``<num>`` (their last digits may move with the numerical
  libraries); integers stay, being counts a seeded run reproduces (trials, rows, reached runs);
  runs of blanks collapse to one space and empty lines drop.

A notebook committed with stale outputs fails with the cell's id and both sides' counts. The
comparison itself is tested on small synthetic notebooks below, so it cannot pass by accident.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest
from helpers import assert_outputs_match, check_figures, data_file, execute_stripped, normalise_text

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
    nb = execute_stripped(NOTEBOOK, cwd, FIGURE_CELLS)
    text = _text(nb)
    assert "aguascalientes-downtown" in text and "mobile-bay-minefield" in text
    assert "reached" in text
    assert not list(cwd.iterdir()), "the notebook wrote into its working directory"
    assert hashlib.sha256(NOTEBOOK.read_bytes()).hexdigest() == committed
    assert sorted(p.name for p in NOTEBOOK.parent.iterdir()) == beside


# -- the comparison of committed and fresh outputs, on synthetic notebooks -----------------------
def _synthetic(*, tmp="/tmp/run-abc123", mean=2721.1, reached=198, rows=3, figures=2,
               header="verdict", chunks=2, warning=False):  # fmt: skip
    """A small executed notebook: printed lines, a table, figures, a caption."""
    v4 = nbformat.v4
    lines = [f"outputs in {tmp}\n", f"{reached} of 200 reached; mean C {mean} m, took 1.3 s\n"]
    text = "".join(lines)
    cut = len(lines[0]) if chunks == 2 else len(text)
    streams = [
        v4.new_output("stream", name="stdout", text=t) for t in (text[:cut], text[cut:]) if t
    ]
    if warning:
        streams.append(v4.new_output("stream", name="stderr", text="UserWarning: hard core\n"))
    body = "".join(f"<tr><th>{i}</th><td>{mean + i}</td><td>agrees</td></tr>" for i in range(rows))
    html = (f"<table><thead><tr><th></th><th>claim</th><th>{header}</th></tr></thead>"
            f"<tbody>{body}</tbody></table>")  # fmt: skip
    table = v4.new_output("execute_result", data={"text/html": html, "text/plain": "df"},
                          execution_count=2)  # fmt: skip
    pngs = [
        v4.new_output("display_data", data={
            "image/png": "iVBO", "text/plain": f"<Figure size 640x{480 + k}.{k} with 1 Axes>"
        })
        for k in range(figures)
    ]  # fmt: skip
    caption = v4.new_output("display_data", data={
        "text/markdown": f"**C̄** at d = {mean / 100}", "text/plain": "<Markdown at 0x7f3a2c>"
    })  # fmt: skip
    nb = v4.new_notebook()
    nb.cells = [
        v4.new_markdown_cell("# study"),
        v4.new_code_cell("run()", id="run", outputs=streams, execution_count=1),
        v4.new_code_cell("table()", id="table", outputs=[table], execution_count=2),
        v4.new_code_cell("figures()", id="figures", outputs=[*pngs, caption], execution_count=3),
    ]
    return nb


def test_outputs_that_legitimately_vary_still_match():
    committed = _synthetic()
    fresh = _synthetic(tmp="/tmp/pytest-of-ci/run-9z", mean=2721.3, chunks=1)
    assert_outputs_match(committed, fresh, "synthetic.ipynb")


@pytest.mark.parametrize(
    ("change", "cell", "says"),
    [
        ({"figures": 1}, "figures", "committed 2 image/png"),
        ({"rows": 2}, "table", "table (3 rows)"),
        ({"header": "outcome"}, "table", "outcome"),
        ({"reached": 197}, "run", "197 of 200 reached"),
        ({"warning": True}, "run", "hard core"),
    ],
    ids=["figure-removed", "row-removed", "header-renamed", "count-changed", "new-warning"],
)
def test_stale_outputs_fail_naming_the_cell(change, cell, says):
    with pytest.raises(AssertionError) as err:
        assert_outputs_match(_synthetic(), _synthetic(**change), "synthetic.ipynb")
    message = str(err.value)
    assert f"cell {cell!r}" in message and says in message, message
    assert message.count("cell '") == 1, message


def test_a_cell_without_its_outputs_is_stale():
    stale = _synthetic()
    stale.cells[3].outputs = []
    with pytest.raises(AssertionError, match=r"cell 'figures': committed no output"):
        assert_outputs_match(stale, _synthetic(), "synthetic.ipynb")


def test_the_normalisation():
    assert normalise_text("saved /tmp/oopgis-lattice-qopvz3x5/report.html in 0.8 s\n\n") == [
        "saved <path> in <time>"
    ]
    assert normalise_text("nodes=978,  edges=1371, crs=EPSG:32613  q05-q95 [2587.4, 3052.9] m") == [
        "nodes=978, edges=1371, crs=EPSG:32613 q05-q95 [<num>, <num>] m"
    ]
    assert normalise_text("<Obj at 0x7f3a2c> 2026-12-15 10:02:03 took 12 ms, 1:05 1e-05 m/s") == [
        "<Obj at <addr>> <date> took <time>, <time> <num> m/s"
    ]
    assert normalise_text("<Figure size 1017.6x529.306 with 1 Axes> python3.11 960x819") == [
        "<Figure size <num>x<num> with 1 Axes> python3.11 960x819"
    ]
