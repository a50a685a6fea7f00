# Jupyter Book 1.x configuration of "Rotations".
title: "Rotations"
author: "The Rotations authors"
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [_build, .venv, .git, .ci, .pytest_cache, .ruff_cache, .hypothesis, "**.ipynb_checkpoints", README.md, tests, rotations, benchmarks]

execute:
  execute_notebooks: cache
  timeout: 300
  allow_errors: false
  stderr_output: show

parse:
  myst_enable_extensions: [amsmath, dollarmath, colon_fence, deflist, substitution]

bibtex_bibfiles:
  - references.bib

# The site's one link to its repository. Leave it empty until the repository is public: then
# no repository, issues or launch button is shown (none would point anywhere). Set it, for
# example to https://github.com/OWNER/rotations, and the repository button and the Binder
# button below appear (book/_ext/repository_buttons.py; README, "Publishing the site").
repository:
  url: ""
  branch: main

html:
  # switched on by book/_ext/repository_buttons.py once repository.url is set
  use_repository_button: false
  use_issues_button: false
  home_page_in_navbar: true
  # the icon of every page (without one, a browser asks for /favicon.ico: book/_extra has it)
  favicon: book/_static/favicon.svg
  extra_footer: >-
    <p>The code of <code>rotations</code> is under the
    <a href="https://opensource.org/license/bsd-3-clause">BSD-3-Clause licence</a>;
    the text and figures of the book are under the
    <a href="https://creativecommons.org/licenses/by/4.0/">CC BY 4.0 licence</a>.</p>

launch_buttons:
  notebook_interface: jupyterlab
  # used only once repository.url is set
  binderhub_url: https://mybinder.org
  # no Colab button: Colab opens .ipynb files only, and the chapters are MyST Markdown

sphinx:
  # merge the theme options below into Jupyter Book's, instead of replacing them
  recursive_update: true
  local_extensions:
    offline_mathjax: book/_ext
    repository_buttons: book/_ext
  extra_extensions:
    - sphinx_proof
    - sphinx_exercise
    - sphinx.ext.autodoc
    - sphinx.ext.napoleon
  config:
    # Jupyter Book's default extensions without sphinx_thebe: it declares `const THEBE_JS_URL`
    # twice on every page (a JavaScript error) and points at a CDN; live code runs in Jupyter
    extensions: [sphinx_togglebutton, sphinx_copybutton, myst_nb, jupyter_book, sphinx_comments,
                 sphinx_external_toc, sphinx.ext.intersphinx, sphinx_design, sphinx_book_theme,
                 sphinx_jupyterbook_latex, sphinx_multitoc_numbering, sphinx_proof,
                 sphinx_exercise, sphinx.ext.autodoc, sphinx.ext.napoleon, offline_mathjax,
                 repository_buttons, sphinxcontrib.bibtex]
    # widgets are live in Jupyter only; the site must not load their JavaScript from a CDN
    nb_ipywidgets_js: {}
    # an empty stored mode makes the theme log a console error on a reader's first visit
    html_context:
      default_mode: auto
    # JB1 only warns on a raising cell unless this is set (jupyter-book #2011)
    nb_execution_raise_on_error: true
    nb_execution_show_tb: true
    nb_render_markdown_format: myst
    # the site's own stylesheet and script (tables, math and figures; book/_static), not in a
    # top-level _static folder, whose every file Jupyter Book would add to every page
    html_static_path: [book/_static]
    html_css_files: [rotations.css]
    html_js_files: [rotations.js]
    # copied to the top of the site: /favicon.ico, which browsers ask for on the redirect page
    html_extra_path: [book/_extra]
    # "2.2 Properties of quaternions", as the notes number their sections
    html_secnumber_suffix: " "
    numfig: true
    # equations and figures numbered within the numbered page they are on: (2.2.3), Fig. 3.1
    numfig_secnum_depth: 2
    math_numfig: true
    math_eqref_format: "({number})"
    bibtex_reference_style: label
    bibtex_default_style: plain
    suppress_warnings: ["mystnb.unknown_mime_type"]
    napoleon_numpy_docstring: true
    napoleon_google_docstring: false
    napoleon_use_rtype: false
    autodoc_typehints: none
    # numpydoc type words are prose, not cross-references: nothing to resolve them against offline
    nitpick_ignore_regex: [["py:class", ".*"], ["py:obj", "(optional|array_like|ndarray).*"]]
