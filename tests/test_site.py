"""The built site, as a reader gets it: links resolve, and in a real browser with no network
every page loads without errors or outside requests, math is typeset, images show with alt text,
and the search page finds things."""

import functools
import http.server
import os
import re
import shutil
import threading
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest
from conftest import ROOT

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
ARTIFACTS = ROOT / "_build" / "test-artifacts"


class _Refs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.ids, self.refs = set(), []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in ("id", "name"):
            if a.get(key):
                self.ids.add(a[key])
        for key in ("href", "src"):
            if a.get(key) and not (tag == "a" and key == "src"):
                self.refs.append(a[key])


@functools.cache
def _parse(path: Path) -> _Refs:
    parser = _Refs()
    parser.feed(path.read_text(errors="replace"))
    return parser


def pages(html: Path) -> list[Path]:
    return sorted(p for p in html.rglob("*.html") if "_static" not in p.parts)


@pytest.mark.book
def test_internal_links_and_anchors_resolve(built_book):
    _, html = built_book
    broken = []
    for page in pages(html):
        for ref in _parse(page).refs:
            url = urlsplit(ref)
            if url.scheme or ref.startswith(("//", "mailto:", "javascript:")):
                continue
            target = (page.parent / unquote(url.path)).resolve() if url.path else page
            if target.is_dir():
                target = target / "index.html"
            if not target.exists():
                broken.append(f"{page.relative_to(html)} -> {ref}")
            elif (
                url.fragment
                and target.suffix == ".html"
                and unquote(url.fragment) not in _parse(target).ids
            ):
                broken.append(f"{page.relative_to(html)} -> {ref} (no such anchor)")
    assert broken == []


@pytest.fixture(scope="module")
def browser():
    if not Path(CHROMIUM).exists():
        if os.environ.get("CI"):
            pytest.fail("chromium is missing; .ci/run installs Debian's chromium package")
        pytest.skip("no chromium on this machine (apt-get install chromium)")
    sync_api = pytest.importorskip("playwright.sync_api")
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=CHROMIUM,
            args=[
                "--no-sandbox",
                "--disable-gpu",
                "--disable-quic",
                "--no-first-run",
                "--disable-background-networking",
                "--disable-component-update",
                "--disable-sync",
            ],  # fmt: skip
        )
        yield browser
        browser.close()


@pytest.fixture(scope="module")
def server(built_book):
    _, html = built_book

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    handler = functools.partial(Quiet, directory=str(html))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}", html
    httpd.shutdown()


_PAGE_STATE = """() => {
  const text = [...document.querySelectorAll('article p, article li, article td, article dd')]
    .filter(e => !e.closest('pre, code, .highlight'))
    .map(e => e.innerText).join('\\n');
  const imgs = [...document.querySelectorAll('img')].map(i => ({
    src: i.getAttribute('src') || '', alt: (i.getAttribute('alt') || '').trim(),
    ok: i.complete && i.naturalWidth > 0, hidden: i.closest('[hidden]') !== null}));
  return {text, imgs, math: document.querySelectorAll('mjx-container').length};
}"""


# A page that loads MathJax first holds only its configuration in window.MathJax; the
# startup object, and its promise (resolved once the page is typeset), exist only after
# the script has run. Wait for that promise itself, never for a state seen before it.
_USES_MATHJAX = "() => document.querySelector('script[src*=\"mathjax\" i]') !== null"
_STARTED = "() => !!(window.MathJax && MathJax.startup && MathJax.startup.promise)"
_TYPESET = "async () => { await MathJax.startup.promise; return true; }"


def _wait_for_typesetting(page) -> None:
    if page.evaluate(_USES_MATHJAX):
        page.wait_for_function(_STARTED, timeout=60000)
        page.evaluate(_TYPESET)


@pytest.mark.book
def test_every_page_in_a_real_browser(browser, server):
    base, html = server
    problems = []
    outside = []
    context = browser.new_context()

    def route(r):
        if r.request.url.startswith(base) or r.request.url.startswith("data:"):
            r.continue_()
        else:
            outside.append(r.request.url)
            r.abort()

    context.route("**/*", route)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    for path in pages(html):
        rel = path.relative_to(html).as_posix()
        page = context.new_page()
        errors = []
        page.on("console", lambda m, e=errors: e.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda exc, e=errors: e.append(str(exc)))
        page.goto(f"{base}/{rel}", wait_until="load")
        _wait_for_typesetting(page)
        state = page.evaluate(_PAGE_STATE)
        for tex in ("\\(", "\\[", "$$", "\\begin{", "\\frac", "\\mathrm"):
            if tex in state["text"]:
                problems.append(f"{rel}: raw TeX {tex!r} left in the text")
        for img in state["imgs"]:
            if not img["ok"] and not img["hidden"]:
                problems.append(f"{rel}: image does not load: {img['src'][:80]}")
            if not img["alt"]:
                problems.append(f"{rel}: image without alt text: {img['src'][:80]}")
        problems += [f"{rel}: console error: {e}" for e in errors]
        if rel == "book/quaternion-properties.html":
            page.screenshot(path=str(ARTIFACTS / "quaternion-properties.png"), full_page=False)
            assert state["math"] > 50  # typeset by the local MathJax
        page.close()
    context.close()
    (ARTIFACTS / "browser-problems.txt").write_text("\n".join(problems + outside) + "\n")
    assert outside == [], f"requests to outside the machine: {sorted(set(outside))[:10]}"
    assert problems == []


@pytest.mark.book
def test_search_page_finds_quaternions(browser, server):
    base, _ = server
    page = browser.new_page()
    page.goto(f"{base}/search.html?q=quaternion", wait_until="load")
    # Sphinx adds one hit every few milliseconds and writes the summary line last
    page.wait_for_function(
        "() => /Search finished|did not match/.test("
        "(document.querySelector('#search-results .search-summary') || {}).innerText || '')",
        timeout=60000,
    )
    summary = page.inner_text("#search-results .search-summary")
    hits = page.eval_on_selector_all("#search-results li a", "els => els.map(e => e.href)")
    found = int(re.search(r"found (\d+) page", summary).group(1))
    assert page.locator("#search-results ul.search > li").count() == found
    page.close()
    assert any(re.search(r"quaternion-(basics|properties)\.html", h) for h in hits), hits
