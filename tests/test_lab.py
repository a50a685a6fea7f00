"""The chapters in JupyterLab, as `make lab` serves them: a local JupyterLab with the repository's
.jupyter/ settings, driven in a real browser with no network. A chapter opens as a notebook, its
MyST is rendered (proof boxes, typeset math), and its first cells and a slider explorer run.

The server serves a copy of book/, so that nothing the notebook does can write to the chapters.
Above the repository's settings it gets a fresh user layer of its own (no autosave, no news
prompt) instead of the home directory's, so the result does not depend on who runs it.
"""

import contextlib
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest
from conftest import CHROMIUM, CHROMIUM_ARGS, ROOT

ARTIFACTS = ROOT / "_build" / "test-artifacts"
CHAPTER = "quaternion-properties.md"
SECOND = "matrices.md"  # opened with a double-click in the file browser
TOKEN = "rotations-lab-test"
# generous: the kernel imports sympy and decides a proof on a machine that may be busy
SLOW = 240_000

CURRENT_TAB = "#jp-main-dock-panel .lm-TabBar-tab.lm-mod-current .lm-TabBar-tabLabel"

pytestmark = pytest.mark.lab

_USER_SETTINGS = {
    "@jupyterlab/docmanager-extension/plugin": {"autosave": False},
    "@jupyterlab/apputils-extension/notification": {"fetchNews": "false", "checkForUpdates": False},
}


def _get(url: str) -> int:
    try:
        with urllib.request.urlopen(url, timeout=5) as response:
            return response.status
    except OSError:
        return 0


def _server_info(path: Path) -> dict | None:
    """The server's info file, or None while it is being written (it is truncated, then
    filled: a read in between finds it empty or cut short)."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


@pytest.fixture(scope="module")
def lab(tmp_path_factory, chromium):
    """``jupyter lab`` on 127.0.0.1, a port the system picks, a token; stopped at the end."""
    tmp = tmp_path_factory.mktemp("lab")
    root = tmp / "book"
    shutil.copytree(ROOT / "book", root, ignore=shutil.ignore_patterns("__pycache__"))
    settings = tmp / "user-settings"
    for name, values in _USER_SETTINGS.items():
        path = settings / f"{name}.jupyterlab-settings"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(values))
    runtime = tmp / "runtime"
    env = {
        **os.environ,
        # as `make lab`: the repository's .jupyter/ first on the config path
        "JUPYTER_CONFIG_PATH": str(ROOT / ".jupyter"),
        "JUPYTER_CONFIG_DIR": str(tmp / "config"),
        "JUPYTERLAB_SETTINGS_DIR": str(settings),
        "JUPYTERLAB_WORKSPACES_DIR": str(tmp / "workspaces"),
        "JUPYTER_RUNTIME_DIR": str(runtime),
        "IPYTHONDIR": str(tmp / "ipython"),
    }
    cmd = [str(Path(sys.executable).with_name("jupyter")), "lab", "--no-browser",
           "--ip=127.0.0.1", "--port=0", "--ServerApp.port_retries=0",
           f"--IdentityProvider.token={TOKEN}", f"--ServerApp.root_dir={root}"]  # fmt: skip
    if os.geteuid() == 0:
        cmd.append("--allow-root")  # as `make lab` does for root
    log = tmp / "jupyter.log"
    with log.open("w") as out:
        server = subprocess.Popen(
            cmd, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True
        )

    def stop():
        if server.poll() is None:
            os.killpg(server.pid, signal.SIGTERM)  # the server shuts its kernels down
            with contextlib.suppress(subprocess.TimeoutExpired):
                server.wait(timeout=30)
        with contextlib.suppress(ProcessLookupError):
            os.killpg(server.pid, signal.SIGKILL)  # whatever of its group is left
        server.wait(timeout=30)

    try:
        # the server writes its port into the runtime folder once it listens
        deadline, base = time.monotonic() + 180, None
        while time.monotonic() < deadline and server.poll() is None:
            info = [_server_info(p) for p in runtime.glob("jpserver-*.json")]
            info = [i for i in info if i]
            if info and info[0].get("port"):
                base = f"http://127.0.0.1:{info[0]['port']}"
                if _get(f"{base}/api/status?token={TOKEN}") == 200:
                    break
            time.sleep(0.2)
        else:
            pytest.fail(f"jupyter lab did not start:\n{log.read_text()[-3000:]}")
        yield base, root, log
    finally:
        stop()


@pytest.fixture(scope="module")
def page(lab):
    from playwright.sync_api import sync_playwright

    base, _, _ = lab
    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=CHROMIUM,
            args=CHROMIUM_ARGS,
        )
        context = browser.new_context(viewport={"width": 1400, "height": 1000})
        outside = []

        def only_local(route):
            if route.request.url.startswith("http://127.0.0.1:"):
                route.continue_()
            else:
                outside.append(route.request.url)
                route.abort()

        context.route("**/*", only_local)
        page = context.new_page()
        page.set_default_timeout(SLOW)
        yield page, outside
        context.close()
        browser.close()


def _cells(path: Path):
    import jupytext

    return jupytext.read(path).cells


def _index(cells, needle: str) -> int:
    found = [i for i, c in enumerate(cells) if c.cell_type == "code" and needle in c.source]
    assert found, f"{CHAPTER} has no code cell with {needle!r}; the test needs one"
    return found[0]


def test_chapter_opens_renders_and_runs_as_a_notebook(lab, page):
    base, root, log = lab
    page, outside = page
    cells = _cells(root / CHAPTER)
    first_code = _index(cells, "import")
    first_check = _index(cells, "check(")
    explorer = _index(cells, "_explorer(")
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    (ARTIFACTS / "lab-failure.png").unlink(missing_ok=True)
    try:
        page.goto(f"{base}/lab/tree/{CHAPTER}?token={TOKEN}")
        # a notebook, every cell of the chapter in it, and no text editor
        page.locator(".jp-NotebookPanel .jp-Notebook, .jp-FileEditor").first.wait_for()
        assert page.locator(".jp-FileEditor").count() == 0, "the chapter opened as text"
        page.wait_for_function(
            "n => document.querySelectorAll('.jp-NotebookPanel .jp-Cell').length === n",
            arg=len(cells),
        )
        assert page.locator(".jp-FileEditor").count() == 0
        assert page.locator(CURRENT_TAB).inner_text() == CHAPTER

        # MyST rendered: a proof box with its title, math typeset by KaTeX, no raw fences
        boxes = page.locator(".jp-MarkdownCell .myst .myst-proof")
        title = page.locator(".myst-proof-title")
        boxes.filter(has=title.filter(has_text="Proof")).first.wait_for()
        boxes.filter(has=title.filter(has_text="Property 1")).first.wait_for()
        page.locator(".jp-MarkdownCell .myst .katex").first.wait_for()
        assert page.locator(".jp-MarkdownCell .katex-error").count() == 0
        assert page.locator(".jp-MarkdownCell .myst .myst-exercise").count() > 0

        # once the kernel is up, run the first cells, from the imports to the first check
        page.locator("#jp-main-statusbar", has_text="| Idle").wait_for()
        page.locator(".jp-Cell").nth(first_code).locator(".jp-InputArea-editor").click()
        for _ in range(first_check - first_code + 1):
            page.keyboard.press("Shift+Enter")
        verdict = page.locator(".jp-Cell").nth(first_check).locator(".jp-OutputArea-output")
        verdict.filter(has_text="proven").first.wait_for()
        assert "✔ proven" in verdict.first.inner_text()
        verdict.first.scroll_into_view_if_needed()
        page.screenshot(path=str(ARTIFACTS / "lab-check.png"))

        # the slider explorer: four sliders, and the frame and text they drive
        cell = page.locator(".jp-Cell").nth(explorer)
        cell.scroll_into_view_if_needed()
        cell.locator(".jp-InputArea-editor").click()
        page.keyboard.press("Control+Enter")
        output = cell.locator(".jp-OutputArea-output")
        output.locator(".widget-slider").nth(3).wait_for()
        output.filter(has_text="|q| = 1.000").first.wait_for()
        output.locator("img").first.wait_for()
        assert output.locator(".widget-slider").count() == 4
        # live: a step of the slider b goes to the kernel and comes back as a new frame
        text = output.first
        assert "angle 0.0°" in text.inner_text()
        output.locator(".widget-slider").nth(1).locator(".noUi-handle").focus()
        page.keyboard.press("ArrowRight")
        output.locator(".widget-slider").nth(1).locator(
            ".widget-readout", has_text="0.01"
        ).wait_for()
        text.filter(has_text="|q| = 1.000").filter(has_not_text="angle 0.0°").wait_for()
        output.first.scroll_into_view_if_needed()
        page.screenshot(path=str(ARTIFACTS / "lab.png"))

        # a double-click in the file browser opens another chapter as a notebook too
        listing = page.locator(".jp-DirListing-content")
        listing.get_by_text(SECOND, exact=True).dblclick()
        page.wait_for_function(
            "n => document.querySelectorAll('.jp-NotebookPanel').length === n", arg=2
        )
        assert page.locator(CURRENT_TAB).inner_text() == SECOND
        assert page.locator(".jp-FileEditor").count() == 0
        assert outside == []
    except Exception:
        page.screenshot(path=str(ARTIFACTS / "lab-failure.png"))
        print(log.read_text()[-5000:])
        raise
