"""Sphinx configuration of the lvmdo manual.

Why Sphinx + MyST-NB (and not MkDocs Material): the tutorials are MyST-markdown notebooks that
myst-nb executes on every build (a failing cell fails the build), the API reference comes from
the docstrings through autodoc + napoleon, and the study-file reference is a small Sphinx
extension (docs/_ext/lvmdo_studyref.py) that renders the pydantic schema as docutils tables —
all in one tool whose warnings-as-errors mode (-W --keep-going) covers the executed notebooks,
the cross references and the generated pages alike. Build: see docs/README.md.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
# document (and execute) this checkout's lvmdo, also in the notebook kernels the build starts
sys.path[:0] = [str(ROOT), str(DOCS / "_ext")]
os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")]))
os.environ.setdefault("OPENMDAO_USE_MPI", "0")   # serial OpenMDAO, as lvmdo's CLI

import lvmdo  # noqa: E402  (after the path set-up above)

project = "lvmdo"
author = "the lvmdo authors"
copyright = "the lvmdo authors, Apache-2.0"
release = version = lvmdo.__version__

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "lvmdo_studyref",
]
source_suffix = {".md": "myst-nb", ".rst": "restructuredtext"}
exclude_patterns = ["_build", "README.md", "jupyter_execute", ".jupyter_cache"]
root_doc = "index"

# MyST / MyST-NB: every tutorial is executed on every build; an exception fails it
myst_enable_extensions = ["colon_fence", "dollarmath"]
myst_heading_anchors = 3
nb_execution_mode = "force"
nb_execution_timeout = 900          # per cell, a design study on a busy 2-core machine
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True

# API reference from the docstrings
autodoc_default_options = {"members": True}
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_google_docstring = True
napoleon_numpy_docstring = True

html_theme = "furo"
html_title = f"lvmdo {release}"
