"""Packaging glue that pyproject.toml cannot express: automatic discovery of the ``lvmdo``
packages *plus* the data-only packages that map the top-level catalog folders into the package
(``components/`` -> ``lvmdo.catalog.components``, ``studies/`` -> ``lvmdo.catalog.studies``;
see lvmdo/catalog/__init__.py). Everything else is in pyproject.toml."""
from setuptools import find_namespace_packages, setup

CATALOG = {"lvmdo.catalog.components": "components", "lvmdo.catalog.studies": "studies"}

# namespace packages too: the data folder lvmdo/atmosphere/data has no __init__.py
PACKAGES = find_namespace_packages(include=["lvmdo", "lvmdo.*"], exclude=["*.__pycache__"])

setup(packages=PACKAGES + sorted(CATALOG), package_dir=CATALOG)
