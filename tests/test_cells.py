"""Per-cell summaries of sweeps (``oopgis sweep --cells``): compact results for the repository."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from oopgis.analysis.cells import QUANTILES, cell_summaries, export_cells
from oopgis.cli import main
from oopgis.errors import AnalysisError
from oopgis.experiment import read_sweep

DESIGN = """
name = "cells-test"
pattern = "strauss"
composition = "mixed"
replications = 30
seed = 5
[grid]
d = [3.0, 9.0]
gamma = [0.0, 1.0]
[parameters]
n = 12
n_true = 6
[network]
kind = "lattice"
size = 21
source = [10.0, 20.0]
target = [10.0, 1.0]
window = [2.0, 2.0, 18.0, 18.0]
"""


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    base = tmp_path_factory.mktemp("cells")
    design = base / "d.toml"
    design.write_text(DESIGN)
    argv = ["sweep", str(design), "--out", str(base / "s"), "--backend", "serial",
            "--chunk-size", "17", "--cells", str(base / "results"), "--json"]  # fmt: skip
    assert main(argv) == 0
    return base


def test_one_row_per_cell_matching_the_raw_rows(swept, capsys):
    cells = pd.read_parquet(swept / "results" / "cells-test" / "cells.parquet")
    raw = read_sweep(swept / "s")
    assert list(cells["cell"]) == [0, 1, 2, 3]
    assert list(zip(cells["d"], cells["gamma"], strict=True)) == [
        (3.0, 0.0), (3.0, 1.0), (9.0, 0.0), (9.0, 1.0)
    ]  # fmt: skip
    for _, row in cells.iterrows():
        g = raw[raw["cell"] == row["cell"]]
        ok = g[g["status"] == "reached"]
        assert row["trials"] == 30 and row["reached"] == len(ok)
        assert row["unreachable"] == 30 - len(ok)
        for stat in ("cost", "length", "disambiguation_cost", "n_disambiguations"):
            x = ok[stat].to_numpy(dtype=float)
            assert row[f"{stat}_mean"] == pytest.approx(x.mean())
            if len(x) > 1:
                assert row[f"{stat}_sd"] == pytest.approx(x.std(ddof=1))
            else:  # one reached run has no spread
                assert np.isnan(row[f"{stat}_sd"])
            assert row[f"{stat}_q50"] == pytest.approx(np.median(x))
            assert row[f"{stat}_q95"] == pytest.approx(np.quantile(x, 0.95))
        assert row["realised_n_true_mean"] == pytest.approx(g["realised_n_true"].mean())
        assert row["reached_lo"] <= row["reached_share"] <= row["reached_hi"]
    assert {f"cost_q{int(round(100 * q)):02d}" for q in QUANTILES} <= set(cells.columns)
    assert cells["unreachable"].sum() > 0  # the small lattice blocks some runs: counted apart


def test_the_manifest_names_the_design_and_its_run(swept):
    meta = json.loads((swept / "results" / "cells-test" / "manifest.json").read_text())
    sweep = json.loads((swept / "s" / "manifest.json").read_text())
    assert meta["fingerprint"] == sweep["fingerprint"] and meta["seed"] == 5
    assert meta["n_trials"] == 120 and meta["n_cells"] == 4
    assert meta["sweep_versions"]["oopgis"] and meta["wall_seconds"] > 0
    assert meta["over"].startswith("cost, length")


def test_the_summary_is_the_same_for_any_chunking(swept, tmp_path):
    design = swept / "d.toml"
    assert main(["sweep", str(design), "--out", str(tmp_path / "s"), "--backend", "serial",
                 "--chunk-size", "50"]) == 0  # fmt: skip
    pd.testing.assert_frame_equal(cell_summaries(tmp_path / "s"), cell_summaries(swept / "s"))


def test_an_incomplete_sweep_is_refused(swept, tmp_path):
    import shutil

    broken = tmp_path / "s"
    shutil.copytree(swept / "s", broken)
    sorted((broken / "trials").glob("part-*.parquet"))[0].unlink()
    with pytest.raises(AnalysisError, match="rerun `oopgis sweep`"):
        export_cells(broken, tmp_path / "results")
    assert not (tmp_path / "results").exists()
    with pytest.raises(AnalysisError, match="not an oopgis sweep"):
        cell_summaries(tmp_path)
