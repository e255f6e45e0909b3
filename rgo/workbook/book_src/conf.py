# The book's Sphinx configuration (make html): rgo.workbook.book copies this file into build/book/ beside the
# pages it generates (the chapters, the ledger, the gallery, the API reference).
project = "Powered RGO thesis workbook"
author = "the workbook's authors"
copyright = "the workbook's authors; the numbers it checks are the thesis's"
extensions = ["myst_nb", "sphinx.ext.autodoc", "numpydoc"]
nb_execution_mode = "off"          # the notebooks were executed by make figures
nb_output_stderr = "show"
myst_enable_extensions = ["colon_fence"]
myst_heading_anchors = 3
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
autodoc_member_order = "bysource"
html_theme = "sphinx_book_theme"
html_title = "Powered RGO thesis workbook"
html_static_path = ["_static"]
html_favicon = "_static/favicon.png"
html_css_files = ["rgo.css"]
html_js_files = ["claims.js", "ledger.js"]
html_theme_options = {"home_page_in_toc": True, "show_navbar_depth": 1, "use_download_button": False,
                      "show_toc_level": 2}
html_last_updated_fmt = None
html_context = {"default_mode": "light"}   # the theme logs an error for an unset mode
exclude_patterns = ["_build", "_extra"]
suppress_warnings = ["myst.header", "mystnb.unknown_mime_type", "toc.not_included"]
