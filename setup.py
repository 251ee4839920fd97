"""Package list: the packages under oopgis/, and data/ installed as the package oopgis.data."""

from setuptools import find_packages, setup

#: Data-only subfolders of data/ (no __init__.py); their files are in pyproject's package-data.
DATA_FOLDERS = ("boundaries", "designs", "osm", "rasters", "scenarios")

setup(
    packages=[
        *find_packages(include=["oopgis", "oopgis.*"]),
        "oopgis.data",
        *(f"oopgis.data.{name}" for name in DATA_FOLDERS),
    ]
)
