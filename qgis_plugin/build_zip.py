"""Build the installable QGIS plugin zip: ``python qgis_plugin/build_zip.py [--out FILE]``.

Writes ``dist/oopgis_qgis.zip`` (one top-level folder ``oopgis_qgis/``, as QGIS's
Plugins > Manage and Install Plugins > Install from ZIP expects) and prints its path.
"""

from __future__ import annotations

import argparse
import configparser
import sys
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
PLUGIN = HERE / "oopgis_qgis"
SKIP_DIRS = {"__pycache__"}
SKIP_SUFFIXES = {".pyc", ".pyo"}


def build(out: Path) -> Path:
    meta = configparser.ConfigParser()
    meta.read(PLUGIN / "metadata.txt", encoding="utf-8")
    for key in ("name", "qgisMinimumVersion", "description", "version", "author"):
        if not meta.get("general", key, fallback=""):
            raise SystemExit(f"metadata.txt: [general] {key} is missing")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".part")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
        for path in sorted(PLUGIN.rglob("*")):
            rel = path.relative_to(PLUGIN)
            if path.is_dir() or SKIP_DIRS & set(rel.parts) or path.suffix in SKIP_SUFFIXES:
                continue
            zf.write(path, f"oopgis_qgis/{rel.as_posix()}")
    tmp.replace(out)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=HERE.parent / "dist" / "oopgis_qgis.zip")
    args = parser.parse_args(argv)
    print(build(args.out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
