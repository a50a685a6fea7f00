"""The site's links to its repository follow one setting, ``repository.url`` in _config.yml.

While the URL is empty, the pages show no repository, issues, edit, source or launch (Binder,
JupyterHub, Colab) button, so that no button points nowhere. Once it is set, the repository
button and the launch buttons configured under ``launch_buttons`` appear. Either way each chapter
stays downloadable as its executed notebook: sphinx-book-theme copies that notebook next to the
page sources only while a launch button is configured, so without one this extension copies it.
"""

from __future__ import annotations

import shutil
from pathlib import Path

# the theme's buttons that link into the repository
REPOSITORY_BUTTONS = (
    "use_repository_button",
    "use_issues_button",
    "use_edit_page_button",
    "use_source_button",
)
# the launch_buttons keys that each make a launch button
LAUNCH_PROVIDERS = (
    "binderhub_url",
    "jupyterhub_url",
    "colab_url",
    "deepnote_url",
    "jupyterlite_url",
    "thebe",
)


def apply(theme_options: dict) -> dict:
    """The theme options with the buttons switched by ``repository_url``.

    >>> off = apply({"repository_url": "", "launch_buttons": {"binderhub_url": "https://mybinder.org"}})
    >>> off["launch_buttons"], off["use_repository_button"]
    ({}, False)
    >>> apply({"repository_url": "https://github.com/o/r"})["use_repository_button"]
    True
    """
    options = dict(theme_options)
    if (options.get("repository_url") or "").strip():
        options["use_repository_button"] = True
        return options
    launch = options.get("launch_buttons") or {}
    options["launch_buttons"] = {k: v for k, v in launch.items() if k not in LAUNCH_PROVIDERS}
    for key in REPOSITORY_BUTTONS:
        options[key] = False
    return options


def _switch(app, config) -> None:
    config.html_theme_options = apply(config.html_theme_options or {})


def _offer_notebook(app, pagename, templatename, context, doctree) -> None:
    """Put the executed notebook of a MyST chapter in _sources, for the download menu."""
    if app.builder.format != "html" or context.get("ipynb_source"):
        return
    launch = app.config.html_theme_options.get("launch_buttons", {})
    if any(launch.get(k) for k in LAUNCH_PROVIDERS):
        return  # the theme copies it itself
    if "kernelspec" not in app.env.metadata.get(pagename, {}):
        return
    if not str(context.get("sourcename", "")).endswith(".md"):
        return
    executed = Path(app.outdir).parent / "jupyter_execute" / f"{pagename}.ipynb"
    if not executed.is_file():
        return
    target = Path(app.outdir) / "_sources" / f"{pagename}.ipynb"
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy2(executed, target)
    context["ipynb_source"] = f"{pagename}.ipynb"


def setup(app):
    app.connect("config-inited", _switch)
    # before the theme's header buttons (priority 501), which read ipynb_source
    app.connect("html-page-context", _offer_notebook, priority=500)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
