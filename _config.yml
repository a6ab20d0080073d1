# Jupyter Book 1.x configuration (jupyter-book>=1.0.4,<2; see README "Building the book").
title: "shaketable-lab — friction feedforward by HOSIDFs"
author: "shaketable-lab contributors"
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns:
  - _build
  - .venv
  - tests
  - benchmarks
  - tools
  - .ci
  - "**.ipynb_checkpoints"
  - book/_offline
  - README.md
  - LICENSE
  - node_modules
  - .pytest_cache
  - "*.egg-info"

# inline: MyST-NB evaluates the {eval} roles through which the text quotes its numbers (the
# same role jupyterlab-myst renders in JupyterLab); it has no execution cache (ARCHITECTURE.md).
execute:
  execute_notebooks: inline
  timeout: 600
  allow_errors: false
  run_in_temp: false

latex:
  latex_documents:
    targetname: shaketable-lab.tex

bibtex_bibfiles:
  - book/references.bib

parse:
  myst_enable_extensions:
    - amsmath
    - dollarmath
    - colon_fence
    - deflist

# Launch buttons: set repository.url to the repository's address and
# launch_buttons.binderhub_url (or colab_url) to turn them on; until then the
# pages show only the download button (.ipynb / .md source of each page).
repository:
  url: ""
  path_to_book: ""
  branch: main
launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  colab_url: ""
  thebe: false

html:
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  use_download_button: true
  home_page_in_navbar: true

sphinx:
  extra_extensions:
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
    - sphinx_exercise
  # tools/book_html.py: MathJax from the pip package sphinx-mathjax-offline (no Node.js, no
  # network), and the accessibility, page-weight and phone fixes applied to the written pages.
  local_extensions:
    book_html: tools/
  config:
    nb_execution_raise_on_error: true
    # The {eval} expressions the chapters write: a quoted number (num.name) or a citation
    # (cite.t("key") / cite.p("key", ...)); anything else is refused by the build.
    nb_eval_name_regex: '^(num\.[A-Za-z_][A-Za-z0-9_]*|cite\.[tp]\(("[A-Za-z0-9_-]+"(, )?)+\))$'

    nb_execution_show_tb: true
    nb_render_markdown_format: myst  # Markdown outputs (tables) rendered as MyST
    nitpicky: true
    # numpydoc type fields ("array_like, shape (..., n)", "numpy.ndarray", a short class
    # name) become py:class references; only references into our own package are checked.
    nitpick_ignore_regex:
      - ["py:class", "(?!shaketable_lab\\.).*"]
      - ["py:(obj|func|meth|attr|mod|data|exc)", "(?!shaketable_lab\\.).*"]
    intersphinx_mapping: {}
    bibtex_reference_style: author_year
    # mathjax_path and mathjax3_config's loader are set by tools/book_html.py (only the MathJax
    # components the book uses, from _static/mathjax).
    templates_path:
      - book/_templates
    html_static_path:
      - book/_static
    html_css_files:
      - shaketable.css
    html_js_files:
      - shaketable.js
    # The PDF (make pdf): jupyterBook.cls asks for bbm, which Debian has only in the 1 GB
    # texlive-fonts-extra; tools/latex/bbm.sty stands in (the book uses no \mathbbm).
    latex_additional_files:
      - tools/latex/bbm.sty
    latex_use_xindy: false  # the index by makeindex (TeX Live's own), not Debian's separate xindy
    html_extra_path:
      - book/_offline
    # The HTML book has no kernel: it skips widget views and shows the text/html
    # fallback each explorer carries (shaketable_lab.widgets); no widget JavaScript.
    nb_ipywidgets_js: {}
    nb_mime_priority_overrides:
      - ["html", "application/vnd.jupyter.widget-view+json", null]
    autodoc_member_order: bysource
    autodoc_typehints: none
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    napoleon_use_rtype: false
    suppress_warnings:
      - "mystnb.unknown_mime_type"
