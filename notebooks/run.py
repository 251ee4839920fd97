"""Execute the notebooks in place, so that the committed files carry their outputs.

Usage, from the repository root (with oopgis and its ``test`` extras installed)::

    python notebooks/run.py                      # both notebooks
    python notebooks/run.py notebooks/case_studies.ipynb

Each notebook is run top to bottom in a fresh ``python3`` kernel whose working directory is
``notebooks/`` (as in Jupyter), then saved over itself with its outputs. The notebooks read
their data from the installed package (``oopgis.datasets``) and write their own output files to
a temporary directory (or ``$OOPGIS_NOTEBOOK_OUT``), never beside the notebook. Execution
timings are not recorded, so re-running only changes the files where outputs change.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
from pathlib import Path

import nbclient
import nbformat

HERE = Path(__file__).resolve().parent
NOTEBOOKS = ("case_studies.ipynb", "lattice_study.ipynb")


def execute(path: Path, *, timeout: int = 600) -> nbformat.NotebookNode:
    """Run the notebook at ``path`` and return it with its outputs (the file is not touched)."""
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(
        nb,
        timeout=timeout,
        kernel_name="python3",
        record_timing=False,
        resources={"metadata": {"path": str(path.parent)}},
    )
    client.execute()
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
    return nb


def save(nb: nbformat.NotebookNode, path: Path) -> None:
    """Write ``nb`` over ``path`` atomically (temporary file in the same folder, then rename)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}-", suffix=".ipynb", dir=path.parent)
    os.close(fd)
    try:
        nbformat.write(nb, tmp)
        if path.exists():
            shutil.copymode(path, tmp)
        else:
            os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("notebooks", nargs="*", type=Path, help="default: both notebooks")
    parser.add_argument("--timeout", type=int, default=600, help="seconds per cell (600)")
    args = parser.parse_args(argv)
    paths = args.notebooks or [HERE / name for name in NOTEBOOKS]
    for path in paths:
        path = path.resolve()
        print(f"executing {path.name} ...", flush=True)
        save(execute(path, timeout=args.timeout), path)
        print(f"saved {path}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
