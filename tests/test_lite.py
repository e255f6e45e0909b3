"""The live book (``rgo.workbook.lite``) as a reader uses it: ``build/html/`` served from 127.0.0.1, driven by Playwright in
Debian's Chromium, every request the page makes recorded.

From the built book: the explorer runs live and a slider move redraws its plot and its margins line; an assignment's
students' version runs live and a part answered says correct; Chapter 6, and Chapter 4c, which reads
``data/synthetic/``, run to the end on Pyodide and give every claim the status ``build/ledger.csv`` gives it. No
request leaves 127.0.0.1. Where the live book could not be built (``build/lite-missing.txt`` says why) the tests
are skipped with that reason, and ``RGO_REQUIRE_BROWSER=1`` (``.ci/run``) makes it a failure.
"""
import csv
import functools
import http.server
import os
import threading
import time
from pathlib import Path

import pytest
from conftest import REQUIRED
from test_browser import ALL_RUN, CHECK_TEXT, PANEL, STARTED, _explorer_redraws, _poll

BUILD = Path(os.environ["RGO_BUILD"]) if os.environ.get("RGO_BUILD") else None
LITE = BUILD / "html" / "lite" if BUILD else None
MISSING = BUILD / "lite-missing.txt" if BUILD else None
BUILT = bool(LITE and (LITE / "static" / "pyodide" / "pyodide-lock.json").is_file())
if REQUIRED and BUILD and (BUILD / "html" / "index.html").is_file() and not BUILT:
    why = MISSING.read_text(encoding="utf-8").strip() if MISSING.is_file() else "no build/html/lite"
    raise RuntimeError(f"RGO_REQUIRE_BROWSER=1 but the live book is missing: {why}")
pytestmark = [pytest.mark.skipif(not BUILT, reason="live book tests skipped: " + (
                  MISSING.read_text(encoding="utf-8").strip() if MISSING and MISSING.is_file()
                  else "no $RGO_BUILD/html/lite (make test builds it with make html)")),
              pytest.mark.book, pytest.mark.browser, pytest.mark.xdist_group("lite")]
#: how long a live notebook may take to run to the end here (Pyodide on a 2-core machine; Chapter 6 takes about 40 s)
RUN_MS = 300_000
#: the kernel is idle (the notebook's status bar says so)
IDLE = """() => [...document.querySelectorAll('.jp-StatusBar-Widget')].some(e => /Pyodide\\)? \\| Idle/.test(e.innerText))"""


@pytest.fixture(scope="module")
def served():
    """``build/html`` on 127.0.0.1, as a reader serves it (``python -m http.server -d build/html``)."""
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(BUILD / "html")))
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()


@pytest.fixture(scope="module")
def reader(chromium, served):
    """One browser context for the module's live checks, as one reader's browser is: its cache (Pyodide's core and
    wheels, compiled once) and its origin storage are shared by the checks, each in a page of its own. Every request
    to another host is recorded."""
    ctx = chromium.new_context(viewport={"width": 1300, "height": 950})
    ctx.outside = []
    ctx.on("request", lambda r: ctx.outside.append(r.url)
           if not r.url.startswith((served, "data:", "blob:", "about:")) else None)
    yield ctx
    ctx.close()


@pytest.fixture
def live(reader, served):
    """A new page of the reader's browser on the served book; a request outside it during the test fails the
    test."""
    seen = len(reader.outside)
    page = reader.new_page()
    page.dialogs_seen = []
    yield page, served
    page.close()
    assert not reader.outside[seen:], f"the live book asked another host: {reader.outside[seen:][:5]}"


def _record(what, **seconds):
    """Note how long the live book took (``build/lite-timings.json``, for the README and the closing note): a
    measurement, not a pass mark; the targets are judged over repeated runs, not by one test under load."""
    import json
    f = BUILD / "lite-timings.json"
    times = json.loads(f.read_text(encoding="utf-8")) if f.is_file() else {}
    times[what] = {k: round(v, 2) for k, v in seconds.items()}
    f.write_text(json.dumps(times, indent=1, sort_keys=True) + "\n", encoding="utf-8")


def _open_live(page, base, path):
    """Open the live notebook ``path`` (a page's link), wait for its Pyodide kernel, Run All; returns its panel, the
    seconds to a ready kernel and when Run All began. One at a time: three Pyodide kernels started at once on two
    cores took 53 s each to be ready under make test's load (13 s alone), and gained no time overall."""
    t0 = time.monotonic()
    page.goto(base + f"lite/lab/index.html?path={path}")
    _poll(page, f"() => !!{PANEL}", timeout_ms=60_000, what=f"{path} to open in the live book")
    _poll(page, IDLE, timeout_ms=90_000, what=f"the Pyodide kernel of {path} to be ready")
    ready = time.monotonic() - t0
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.get_by_role("menuitem", name="Run All Cells", exact=True).click()
    _poll(page, STARTED, timeout_ms=30_000, what=f"Run All to start {path}")
    return page.locator(".jp-NotebookPanel:not(.lm-mod-hidden)"), ready, time.monotonic()


def test_the_book_links_each_page_to_its_live_notebook():
    """Every chapter, assignment and the explorer: its page links its notebook in the live book, which has it."""
    for page in sorted((BUILD / "html" / "chapters").glob("*.html")) + sorted((BUILD / "html" / "exercises").glob("*.html")):
        folder = page.parent.name
        link = f'href="../lite/lab/index.html?path={folder}/{page.stem}.ipynb"'
        assert link in page.read_text(encoding="utf-8"), f"{page.name}: no live link"
        assert (LITE / "files" / folder / f"{page.stem}.ipynb").is_file(), f"the live book lacks {folder}/{page.stem}"


CONSOLE = "document.querySelector('.jp-CodeConsole')"


def test_the_live_explorer_opens_from_its_page_and_redraws_on_a_slider_move(live):
    """One click on the explorer's page opens the live explorer (the live book's console runs it as it opens): its
    plots, margins line and coefficients come up, and a slider dragged by the mouse redraws the plot and the line."""
    page, base = live
    page.goto(base + "exercises/06d_explorer.html")
    t0 = time.monotonic()
    page.get_by_role("link", name="▶ Open the live explorer").click()
    # the explorer, or an error: a traceback in the console's output ends the wait at once (matplotlib's note
    # that it builds its font cache comes on stderr too, and is no error)
    failed = f"[...{CONSOLE}.querySelectorAll('.jp-OutputArea-output')].some(e => /Traceback|Error:/.test(e.innerText))"
    _poll(page, f"() => !!{CONSOLE} && (!!{CONSOLE}.querySelector('.rgo-explorer img') || {failed})",
          timeout_ms=RUN_MS, what="the live explorer to open from its page")
    assert not page.evaluate(f"() => {failed}"), "the live explorer failed: " + \
        page.locator(".jp-CodeConsole .jp-OutputArea").last.inner_text()[-1500:]
    ready = time.monotonic() - t0
    redraw = _explorer_redraws(page, page.locator(".jp-CodeConsole"), 0.86, "model 1, n_p = 6", drag=True,
                               root=CONSOLE)
    _record("explorer", open_s=ready, slider_redraw_s=redraw)


def test_a_live_assignment_grades_in_the_browser(live):
    page, base = live
    panel, _, _ = _open_live(page, base, "exercises/06a_sylvester_by_hand.ipynb")
    _poll(page, ALL_RUN, timeout_ms=RUN_MS, what="the live assignment to run")
    assert "no answer yet" in page.evaluate(CHECK_TEXT, "c")
    editor = panel.locator(".jp-CodeCell", has_text="answer_c = None").locator(".cm-content")
    editor.click()
    page.keyboard.press("Control+a")
    page.keyboard.type("answer_c = (9, 9)")      # the standard variant's model 2 with its integrator: 9 x 9
    page.keyboard.press("Shift+Enter")
    page.keyboard.press("Shift+Enter")
    _poll(page, f"() => ({CHECK_TEXT})('c').includes(': correct')", timeout_ms=60_000, what="part (c)'s live check")


CLAIMS = """() => [...document.querySelectorAll('tr[id^="claim-"]')].map(r => [r.id.slice(6), r.cells[1].textContent.trim()])"""


@pytest.mark.parametrize("stem", ["06_pole_placement", "04c_leg_pendulum"])
def test_a_live_chapter_gives_every_claim_the_builds_status(live, stem):
    """Run to the end on Pyodide with the thesis's values, a chapter is a thesis run there too: it enforces every
    claim, and each claim's status equals the desktop build's (``build/ledger.csv``)."""
    page, base = live
    panel, ready, t0 = _open_live(page, base, f"chapters/{stem}.ipynb")
    _poll(page, ALL_RUN, timeout_ms=RUN_MS, what=f"{stem} to run to the end live")
    _record(stem, kernel_ready_s=ready, run_all_s=time.monotonic() - t0)
    errors = panel.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']").all_inner_texts()
    failed = [e for e in errors if "Error" in e or "Traceback" in e]
    assert not failed, f"{stem} failed live:\n{failed[0][-1500:]}"
    assert "thesis run" in panel.locator(".jp-CodeCell", has_text="notebook.start(").first.inner_text()
    with open(BUILD / "ledger.d" / f"{stem}.csv", newline="", encoding="utf-8") as fh:
        want = {r["id"]: r["status"] for r in csv.DictReader(fh)}
    got = dict(page.evaluate(CLAIMS))
    assert got.keys() == want.keys(), f"claims live but not in the build: {sorted(set(got) - set(want))[:5]}, " \
                                      f"in the build but not live: {sorted(set(want) - set(got))[:5]}"
    differ = {k: (got[k], want[k]) for k in want if got[k] != want[k]}
    assert not differ, f"{len(differ)} claims have another status live: {dict(list(differ.items())[:5])}"
