"""Start-up: ``import oopgis`` and the command's help import none of the heavy libraries."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

#: Imported only when a command needs them (numba compiles, the rest take tenths of seconds).
HEAVY = ("numba", "pandas", "geopandas", "shapely", "scipy", "pyproj", "matplotlib", "osmnx",
         "statsmodels", "sklearn", "folium", "rasterio", "optuna", "dask")  # fmt: skip

PROBE = """
import json, sys
{code}
print(json.dumps(sorted(m for m in {heavy!r} if m in sys.modules)))
"""


def _loaded(code: str) -> list[str]:
    out = subprocess.run([sys.executable, "-c", PROBE.format(code=code, heavy=HEAVY)],
                         capture_output=True, text=True, check=True)  # fmt: skip
    return json.loads(out.stdout.splitlines()[-1])


@pytest.mark.parametrize(
    "code",
    [
        "import oopgis",
        "import oopgis.processes; oopgis.processes.PATTERNS['strauss'].parameter_names",
        "from oopgis.cli import build_parser; build_parser().parse_args(['route', '--json'])",
        "from oopgis.cli import main\ntry:\n    main(['--version'])\nexcept SystemExit:\n    pass",
    ],
    ids=["import", "registry", "parser", "version"],
)
def test_nothing_heavy_is_imported(code):
    assert _loaded(code) == []


def test_the_front_door_names_resolve_on_first_use():
    import oopgis

    for name in oopgis.__all__:
        assert getattr(oopgis, name) is not None, name
    assert callable(oopgis.incidence)  # the function, though oopgis.incidence is a module too
    import oopgis.incidence as inc  # noqa: F401 - binds the submodule as the attribute

    assert callable(oopgis.incidence) and oopgis.incidence.__name__ == "incidence"
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        oopgis.nope  # noqa: B018


def test_the_registry_resolves_every_process_class():
    from oopgis.processes import PATTERNS, PointProcess

    for spec in PATTERNS.values():
        assert issubclass(spec.process, PointProcess), spec.name
