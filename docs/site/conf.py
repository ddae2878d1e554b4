# Sphinx configuration of the documentation site (scripts/docs builds it into build/docs/html).
# scripts/docs assembles the sources in build/docs/src: this folder's pages, the guides of docs/
# (Markdown, read by MyST), the notebooks of examples/notebooks/ (nbsphinx, shown as stored:
# the tests execute them) and the generated C++ header reference.
import os
import re

project = "wristlab"
author = "the wristlab authors"
with open(os.environ["WRISTLAB_SOURCE_DIR"] + "/CMakeLists.txt", encoding="utf-8") as f:
    release = version = re.search(r"project\(wristlab VERSION ([0-9.]+)", f.read()).group(1)

extensions = ["myst_parser", "nbsphinx", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "**.ipynb_checkpoints"]
# The guides link sections by their headings (model.md#parameters).
myst_heading_anchors = 4
# The notebooks are executed by the tests (tests/python/test_notebooks.py), not by the site.
nbsphinx_execute = "never"
nbsphinx_requirejs_path = ""
nbsphinx_assume_equations = False
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": False}
html_theme = "alabaster"
html_theme_options = {"description": "Dynamics and control of wrist and forearm movements", "fixed_sidebar": False}
html_title = f"wristlab {release}"
html_static_path = ["_static"]
html_copy_source = False
html_show_sourcelink = False
# Nothing from elsewhere: no web fonts, no MathJax from a CDN. The pages have no equations, so
# Sphinx adds no MathJax to any (scripts/docs checks); the path only satisfies the extension.
mathjax_path = "mathjax/MathJax.js"
