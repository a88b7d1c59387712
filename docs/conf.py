"""Sphinx configuration of the pfdem documentation.

Why Sphinx (and not MkDocs): the docstrings are reStructuredText (``:func:`` roles, simple
tables of symbols) and autodoc with napoleon renders them as written; sphinx-gallery executes
the examples at build time; a small local extension (``_ext/pfdem_docs.py``) renders the
parameter tables, the run-file variables and the campaigns from the code itself; MyST lets the
prose pages (and ``adding_a_case.md``) stay Markdown. Build with warnings as errors::

    sphinx-build -W --keep-going -b html docs docs/_build/html
"""

import sys
from pathlib import Path

import pfdem

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

project = "pfdem"
author = "pfdem contributors"
copyright = "pfdem contributors, MIT licence"
release = pfdem.__version__
extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax served from the build: the pages read offline too
    "sphinx.ext.viewcode",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "pfdem_docs",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "gallery", "case_notes"]
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_numpy_docstring = True
napoleon_google_docstring = False
html_theme = "furo"
html_title = f"pfdem {release}"
sphinx_gallery_conf = {
    "examples_dirs": "gallery",
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
}
