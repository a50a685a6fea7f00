"""The built site, as a reader gets it: links resolve, and in a real browser with no network,
on a desktop in light mode and on a phone in dark mode, every page loads without errors or
outside requests, math is typeset without errors, images show with alt text and stay readable in
dark mode, nothing is wider than the screen or its column, proof verdicts are in view, and the
search page finds things. A screenshot of each page in each mode is kept in
_build/test-artifacts/site-<mode>/."""

import asyncio
import collections
import functools
import http.server
import re
import shutil
import threading
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest
from conftest import CHROMIUM, CHROMIUM_ARGS, ROOT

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
def browser(chromium):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
        yield browser
        browser.close()


@pytest.fixture(scope="module")
def server(built_book):
    _, html = built_book

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

        def end_headers(self):
            # the built site does not change while it is read: the browser may keep what it got
            self.send_header("Cache-Control", "max-age=3600")
            super().end_headers()

    handler = functools.partial(Quiet, directory=str(html))
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}", html
    httpd.shutdown()


# Each page is read in two modes: as on a desktop in light mode and as on a phone in dark mode
# (the window's size, the colour scheme the browser asks for, and the theme's own mode).
MODES = {
    "desktop-light": {"width": 1280, "height": 900, "scheme": "light"},
    "phone-dark": {"width": 390, "height": 844, "scheme": "dark"},
}

_PAGE_STATE = """() => {
  const text = [...document.querySelectorAll('article p, article li, article td, article dd')]
    .filter(e => !e.closest('pre, code, .highlight'))
    .map(e => e.innerText).join('\\n');
  const imgs = [...document.querySelectorAll('img')].map(i => ({
    src: i.getAttribute('src') || '', alt: (i.getAttribute('alt') || '').trim(),
    ok: i.complete && i.naturalWidth > 0, hidden: i.closest('[hidden]') !== null}));
  return {text, imgs, math: document.querySelectorAll('mjx-container').length};
}"""

# Opens every dropdown (solutions, hidden cell inputs), so that what they hold is checked too.
_OPEN_ALL = """() => {
  document.querySelectorAll('.toggle-hidden').forEach(e => e.classList.remove('toggle-hidden'));
  document.querySelectorAll('details').forEach(d => { d.open = true; });
}"""

# The layout checks, in the page itself: see the comments at the top of the script.
_LAYOUT = (Path(__file__).parent / "site_layout.js").read_text()


# A page that loads MathJax first holds only its configuration in window.MathJax; the
# startup object, and its promise (resolved once the page is typeset), exist only after
# the script has run. Wait for that promise itself, never for a state seen before it.
_USES_MATHJAX = "() => document.querySelector('script[src*=\"mathjax\" i]') !== null"
_STARTED = "() => !!(window.MathJax && MathJax.startup && MathJax.startup.promise)"
_TYPESET = "async () => { await MathJax.startup.promise; return true; }"
# the web fonts settle the layout: wait for the browser's own promise of them
_FONTS = "async () => { await document.fonts.ready; return true; }"


async def _wait_for_typesetting(page) -> None:
    if await page.evaluate(_USES_MATHJAX):
        await page.wait_for_function(_STARTED, timeout=60000)
        await page.evaluate(_TYPESET)
    await page.evaluate(_FONTS)


async def _set_mode(page, mode) -> None:
    m = MODES[mode]
    await page.set_viewport_size({"width": m["width"], "height": m["height"]})
    await page.emulate_media(color_scheme=m["scheme"])
    # what the theme's own switch does (it also stores the choice, which the next page reads)
    await page.evaluate(_THEME, m["scheme"])


_THEME = """(scheme) => {
  try { localStorage.setItem('mode', scheme); } catch (e) {}  // none on the first, blank page
  document.documentElement.dataset.mode = scheme;
  document.documentElement.dataset.theme = scheme;
}"""


async def _read_page(page, base, rel) -> list[str]:
    """Everything wrong with one page, in both modes; a screenshot in each mode is kept."""
    await _set_mode(page, "desktop-light")
    await page.goto(f"{base}/{rel}", wait_until="load")
    if rel == "index.html":  # a redirect to the first page, which is read on its own
        await page.wait_for_url(f"{base}/book/intro.html", wait_until="load")
        return []
    await _wait_for_typesetting(page)
    problems = []
    state = await page.evaluate(_PAGE_STATE)
    for tex in ("\\(", "\\[", "$$", "\\begin{", "\\frac", "\\mathrm"):
        if tex in state["text"]:
            problems.append(f"raw TeX {tex!r} left in the text")
    for img in state["imgs"]:
        if not img["ok"] and not img["hidden"]:
            problems.append(f"image does not load: {img['src'][:80]}")
        if not img["alt"]:
            problems.append(f"image without alt text: {img['src'][:80]}")
    if rel == "book/quaternion-properties.html" and state["math"] <= 50:
        problems.append(f"only {state['math']} formulas typeset")  # by the local MathJax
    name = rel.replace("/", "__").removesuffix(".html") + ".png"
    # the first screen on the desktop; the whole page on the phone, where dark mode and the
    # narrow column are looked at (a whole desktop page takes seconds to capture)
    await page.screenshot(path=str(ARTIFACTS / "site-desktop-light" / name))
    await _set_mode(page, "phone-dark")
    await page.screenshot(path=str(ARTIFACTS / "site-phone-dark" / name), full_page=True)
    # then with every dropdown open, the layout in each mode
    await page.evaluate(_OPEN_ALL)
    for mode in ("phone-dark", "desktop-light"):
        await _set_mode(page, mode)
        await page.evaluate(_FONTS)  # a face first used inside an opened dropdown
        found = await page.evaluate(
            _LAYOUT, [MODES[mode]["width"], mode == "desktop-light", mode == "phone-dark"]
        )
        problems += [f"{mode}: {p}" for p in found]
    return problems


async def _read_site(base, rels) -> tuple[list[str], list[str]]:
    """Every page in both modes: one browser, two pages reading side by side."""
    from playwright.async_api import async_playwright

    for mode in MODES:
        shutil.rmtree(ARTIFACTS / f"site-{mode}", ignore_errors=True)
        (ARTIFACTS / f"site-{mode}").mkdir(parents=True)
    outside, problems = [], []
    queue = list(rels)

    def note(request):
        if not request.url.startswith((base, "data:")):
            outside.append(request.url)

    async def reader(browser):
        context = await browser.new_context()
        # two pages at once on two loaded cores: long pages take long to load and capture
        context.set_default_timeout(180_000)
        context.on("request", note)
        page = await context.new_page()
        errors = []
        page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
        page.on("pageerror", lambda exc: errors.append(str(exc)))
        while queue:
            rel = queue.pop(0)
            found = await _read_page(page, base, rel)
            # leave the page first: an error it raises late is its own, not the next page's
            await page.goto("about:blank")
            found += [f"console error: {e}" for e in errors]
            errors.clear()
            problems.extend(f"{rel}: {p}" for p in found)
        await context.close()

    async with async_playwright() as p:
        # Nothing leaves the machine: every request goes to a proxy that does not exist (port 9,
        # discard), except those to the local server, and each one is noted as it starts.
        # (Intercepting the requests instead would switch off the browser's cache, and every
        # page would load and compile MathJax again.)
        nowhere = {"server": "http://127.0.0.1:9", "bypass": "127.0.0.1"}
        browser = await p.chromium.launch(
            executable_path=CHROMIUM, args=CHROMIUM_ARGS, proxy=nowhere
        )
        await asyncio.gather(reader(browser), reader(browser))
        await browser.close()
    counts = collections.Counter(problems)  # one line per problem, with how often it occurs
    return [p if n == 1 else f"{p} (x{n})" for p, n in sorted(counts.items())], outside


@pytest.mark.book
def test_every_page_in_a_real_browser(chromium, server):
    """Each page on a desktop in light mode and on a phone in dark mode: no error, no request
    outside the machine, math typeset, images with alt text, a layout that fits (site_layout.js).
    """
    base, html = server
    rels = [path.relative_to(html).as_posix() for path in pages(html)]
    # Playwright's asyncio API in a thread of its own, apart from the synchronous one of the
    # other browser tests
    result = {}
    thread = threading.Thread(target=lambda: result.update(r=asyncio.run(_read_site(base, rels))))
    thread.start()
    thread.join()
    problems, outside = result["r"]
    (ARTIFACTS / "browser-problems.txt").write_text("\n".join(problems + outside) + "\n")
    assert outside == [], f"requests to outside the machine: {sorted(set(outside))[:10]}"
    assert problems == []


@pytest.mark.book
def test_search_page_finds_quaternions(browser, server):
    base, _ = server
    page = browser.new_page()
    page.set_default_timeout(180_000)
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
