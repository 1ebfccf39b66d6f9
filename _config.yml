# Jupyter Book 1.x configuration of the fruitarm companion book (`make book` builds _build/html).
# The book must build offline: no CDN, MathJax served from a local copy (see the Makefile's
# mathjax target), every script and style sheet from the build itself.
title: "fruitarm — Kinematics and Dynamics of a Fruit Picking Robotic Manipulator, re-executed"
author: "fruitarm contributors, after J. Zhang (2014)"
copyright: "2014 (thesis), fruitarm (companion)"
logo: book/images/fruitarm.svg
only_build_toc_files: true
exclude_patterns:
  - README.md
  - .venv
  - .git
  - .hypothesis
  - _build
  - node_modules
  - tests
  - benchmarks
  - data
  - fruitarm
  - "**.ipynb_checkpoints"

# The bibliography (book/bibliography.md) and every {cite} of the chapters.
bibtex_bibfiles:
  - references.bib

execute:
  execute_notebooks: force     # `make book` runs every notebook; the browser test overrides to off
  timeout: 300
  allow_errors: false
  raise_on_error: true
  stderr_output: warn

parse:
  myst_enable_extensions:
    - colon_fence
    - dollarmath
    - substitution

html:
  favicon: book/images/fruitarm.svg
  use_repository_button: false
  use_issues_button: false
  use_edit_page_button: false
  use_multitoc_numbering: false
  home_page_in_navbar: true
  extra_footer: "Re-executed from the fruitarm library; every number is computed at build time."

latex:
  use_jupyterbook_latex: false   # it forces numfig on, also for HTML

launch_buttons:
  notebook_interface: jupyterlab
  binderhub_url: ""
  jupyterhub_url: ""
  colab_url: ""
  deepnote_url: ""
  thebe: false

repository:
  url: ""
  path_to_book: ""

sphinx:
  recursive_update: true         # merge html_theme_options below into jupyter-book's own
  config:
    # jupyter-book's default extensions without sphinx_thebe: thebe would load its code from a CDN
    # (unpkg.com) and its inline configuration script is emitted twice (a console SyntaxError).
    extensions:
      - sphinx_togglebutton
      - sphinx_copybutton
      - myst_nb
      - jupyter_book
      - sphinx_comments
      - sphinx_external_toc
      - sphinx.ext.intersphinx
      - sphinx_design
      - sphinx_book_theme
      - sphinx_exercise
      - sphinxcontrib.bibtex
    # Figures and tables carry the thesis's own numbers in their captions ("Figure 3-5."),
    # so Sphinx's automatic numbering is off.
    numfig: false
    # sphinx-exercise switches numfig on (to number the exercises); "%.0s" prints no number, so
    # figures and tables keep only the thesis's (or the book's "B-") number of their captions.
    numfig_format:
      figure: "%.0s"
      table: "%.0s"
      code-block: "%.0s"
      section: "%.0s"
    # MathJax 3 from the npm package, copied by `make mathjax` into .venv/mathjax/extra/_mathjax
    # (kept out of every _static folder: jupyter-book adds every .js there to every page).
    mathjax_path: ../_mathjax/tex-chtml.js
    # Extra files copied to the root of _build/html: the MathJax copy, and the meshcat animation
    # pages the notebooks write to book/_extra/_animations (served as _build/html/_animations).
    html_extra_path:
      - .venv/mathjax/extra
      - book/_extra
    html_show_sourcelink: false
    html_theme_options:
      use_download_button: true
      # One search box: the sidebar's field (the article header's button on a phone, where the
      # sidebar is folded away; _static/fruitarm.css hides that button on a wide screen). Without
      # this, pydata-sphinx-theme adds a second field to a header bar above the page.
      navbar_persistent: []
    html_context:
      default_mode: light          # without it the theme logs "Got invalid theme mode" as an error
    nb_merge_streams: true
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    # Exercises and solutions (sphinx-exercise); the student edition (`make book-student`)
    # overrides this to true, which drops every solution from its HTML.
    hide_solutions: false
