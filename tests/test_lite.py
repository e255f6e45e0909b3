"""The live book (``rgo.workbook.lite``) as a reader uses it: ``build/html/`` served from 127.0.0.1, driven by Playwright in
Debian's Chromium, every request the page makes recorded.

From the built book: the explorer runs live and a slider move redraws its plot and its margins line; an assignment's
students' version runs live and a part answered says correct; Chapter 6, and Chapter 4c, which reads
``data/synthetic/``, run to the end on Pyodide and give every claim the status ``build/ledger.csv`` gives it. No
request leaves 127.0.0.1.

A Pyodide kernel costs about half a minute to start here, so the live lab's checks share one (the explorer, a page
of JupyterLite's REPL, has its own): the assignment opens from its link and runs in the notebook as a student runs
it, and the two chapters then run cell by cell on that kernel, each from an empty namespace (``%reset -f``) in its
own folder, as ``conftest.run_in_kernel`` runs the desktop variants. JupyterLite cannot attach a second notebook to
a running kernel, so the chapters' cells go to the kernel through JupyterLab's own API (``window.jupyterapp``, which
the test's page asks for with the ``exposeAppInBrowser`` option, as ``test_browser`` does), and their claims are read
from the outputs the kernel sent. Where the live book could not be built (``build/lite-missing.txt`` says why) the tests
are skipped with that reason, and ``RGO_REQUIRE_BROWSER=1`` (``.ci/run``) makes it a failure.

At 1400 x 900 here, at 390 x 844 in ``test_lite_phone``: Chapter 6's live link, the explorer (its loading message,
its first design held still, a drag) and 06b with an unquoted answer (Run All stops there, the busy indicator idle).
"""
import csv
import functools
import hashlib
import http.server
import json
import os
import re
import threading
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
from conftest import REQUIRED
from test_browser import ALL_RUN, CHECK_TEXT, PANEL, STARTED, _explorer_js, _explorer_redraws, _poll

from rgo import data
from rgo.course import explore, grade
from rgo.workbook import lite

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
#: the assignment the live lab opens on (its live link), whose part (b) the student answers there, and whose part (d)
#: they answer unquoted
ASSIGNMENT = "exercises/06b_closed_loop_poles.ipynb"
#: the live link on a page of the book
LIVE_LINK = "▶ Run this notebook in your browser"
IDLE = """() => {
    const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
    return !!w && !!w.sessionContext && w.sessionContext.kernelDisplayStatus === 'idle';
}"""
#: whether the notebook the live book shows has changes not yet saved (its document model's dirty flag)
DIRTY = "() => window.jupyterapp.shell.currentWidget.context.model.dirty"
# the notebook's model holds ``marker`` in its first code cell
EDITED = """marker => window.jupyterapp.shell.currentWidget.content.widgets
    .some(c => c.model.type === 'code' && c.model.sharedModel.getSource().includes(marker))"""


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


#: the two screens a student reads the live book on: a laptop's and a phone's
DESKTOP = {"viewport": {"width": 1400, "height": 900}}
PHONE = {"viewport": {"width": 390, "height": 844}, "is_mobile": True, "has_touch": True}


def _context(chromium, served, size=DESKTOP):
    """A browser context on the served book, at ``size``, that records, in ``outside``, every request to another
    host."""
    ctx = chromium.new_context(**size)
    ctx.outside = []
    ctx.on("request", lambda r: ctx.outside.append(r.url)
           if not r.url.startswith((served, "data:", "blob:", "about:")) else None)
    return ctx


@pytest.fixture(scope="module")
def reader(chromium, served):
    """One browser context for the module's live checks, as one reader's browser is: its cache (Pyodide's core and
    wheels, compiled once) and its origin storage are shared by the checks, each in a page of its own. Every request
    to another host is recorded."""
    ctx = _context(chromium, served)
    yield ctx
    ctx.close()


def _record(what, **seconds):
    """Note how long the live book took (``build/lite-timings.json``, for the README and the closing note): a
    measurement, not a pass mark; the targets are judged over repeated runs, not by one test under load."""
    import fcntl
    f = BUILD / "lite-timings.json"
    with open(BUILD / "lite-timings.lock", "w") as lock:     # the phone's checks run beside these, on another worker
        fcntl.flock(lock, fcntl.LOCK_EX)
        times = json.loads(f.read_text(encoding="utf-8")) if f.is_file() else {}
        times[what] = {k: round(v, 2) for k, v in seconds.items()}
        part = f.with_suffix(f".{os.getpid()}.part")
        part.write_text(json.dumps(times, indent=1, sort_keys=True) + "\n", encoding="utf-8")
        os.replace(part, f)


@pytest.fixture(scope="module")
def lab_kernel(chromium, served):
    """One page of the live book, opened on the assignment's live link (its Notebook interface), and its Pyodide
    kernel, shared by the lab's checks (the module's docstring says why); ``used`` says whether a check has run code
    on it yet, ``dirty_at_open`` whether the notebook was marked modified once its kernel was ready. A browser
    context of its own, every request to another host recorded: in the reader's, JupyterLite's service worker,
    registered by the explorer's page, answers the lab's settings before the test's page can see them."""
    ctx = _context(chromium, served)
    page = ctx.new_page()
    page.dialogs_seen = []
    page.route("**/jupyter-lite.json", lite.expose_app)
    errors = []                          # the console's errors while the notebook opens and its kernel starts
    record = lambda m: errors.append(m.text[:300]) if m.type == "error" else None     # noqa: E731
    page.on("console", record)
    page.goto(served + ASSIGNMENT.replace(".ipynb", ".html"))
    t0 = time.monotonic()
    page.get_by_role("link", name=LIVE_LINK).click()
    _waiting_said(page, t0, "Starting Python in your browser")
    _poll(page, f"() => !!{PANEL}", timeout_ms=60_000, what=f"{ASSIGNMENT} to open in the live book")
    assert page.evaluate("() => !!window.jupyterapp"), "the live book's page has no window.jupyterapp"
    _poll(page, IDLE, timeout_ms=90_000, what=f"the Pyodide kernel of {ASSIGNMENT} to be ready")
    _poll(page, f"() => !document.getElementById('{lite.WAIT_MARK}')", timeout_ms=10_000,
          what="the live notebook's loading message to go once its kernel is idle")
    assert not page.locator(f"#{lite.STATE_MARK}").is_visible(), "the phone's kernel line shows on a desktop"
    page.remove_listener("console", record)
    state = {"page": page, "ready_s": time.monotonic() - t0, "used": False, "context": ctx,
             "dirty_at_open": page.evaluate(DIRTY), "open_errors": errors}
    yield state
    ctx.close()


@pytest.fixture
def lab(lab_kernel):
    """The shared live lab for one check; a request outside the book during it (or during the lab's start) fails
    the check."""
    outside = lab_kernel["context"].outside
    seen = 0 if not lab_kernel["used"] else len(outside)
    yield lab_kernel
    lab_kernel["used"] = True
    assert not outside[seen:], f"the live book asked another host: {outside[seen:][:5]}"


#: run code cells one after another on the live lab's kernel, from an empty namespace in ``cwd``: each cell's
#: status and the outputs the kernel sent for it (stream, display data and results, errors); stops at an error
RUN_CELLS = """async ([cells, cwd]) => {
    const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
    const run = code => new Promise(resolve => {
        const outputs = [];
        const future = kernel.requestExecute({code, stop_on_error: true, store_history: false});
        future.onIOPub = msg => {
            if (['stream', 'display_data', 'execute_result', 'error'].includes(msg.header.msg_type))
                outputs.push({type: msg.header.msg_type, content: msg.content});
        };
        future.done.then(reply => resolve({status: reply.content.status, outputs}),
                         err => resolve({status: 'error', outputs: [{type: 'error', content: {ename: String(err)}}]}));
    });
    const start = await run('%reset -f\\nimport os\\nos.chdir(' + JSON.stringify(cwd) + ')');
    if (start.status !== 'ok') return [start];
    const done = [];
    for (const code of cells) {
        const r = await run(code);
        done.push(r);
        if (r.status !== 'ok') break;
    }
    return done;
}"""
def _folder(notebook):
    """Where the live book's kernel starts for ``notebook``: its folder on JupyterLite's drive, mounted at /drive."""
    return f"/drive/{Path(notebook).parent.as_posix()}"


def _text(output):
    """An output's text as a reader sees it: a stream's text, an error's name, message and traceback, or the
    HTML and plain text of a display."""
    c = output["content"]
    if output["type"] == "stream":
        return c.get("text", "")
    if output["type"] == "error":
        return "\n".join([f"{c.get('ename', '')}: {c.get('evalue', '')}", *c.get("traceback", [])])
    data = c.get("data", {})
    return "\n".join(str(data.get(k, "")) for k in ("text/html", "text/plain"))


def _run_on_lab_kernel(lab, notebook):
    """Run the live book's copy of ``notebook`` (a path under ``lite/files``) cell by cell on the shared kernel, in
    its own folder; returns the cells' sources and what each sent back."""
    nb = json.loads((LITE / "files" / notebook).read_text(encoding="utf-8"))
    cells = ["".join(c["source"]) if isinstance(c["source"], list) else c["source"]
             for c in nb["cells"] if c["cell_type"] == "code"]
    return cells, lab["page"].evaluate(RUN_CELLS, [cells, _folder(notebook)])


def _waiting_said(page, t0, words):
    """Within 3 s of the click on a live link, the page says in a box of its own what it is loading and how long
    that takes (rgo.workbook.lite.WAITING), not only in the notebook's status bar."""
    box = page.locator(f"#{lite.WAIT_MARK}")
    box.wait_for(state="visible", timeout=30_000)
    seen = time.monotonic() - t0
    text = box.inner_text()
    assert words in text and " s " in text.replace(",", " "), f"the loading message says {text!r}"
    assert seen <= 3.0, f"the loading message showed {seen:.1f} s after the click"
    _record(f"loading message {page.viewport_size['width']} px", shown_s=seen)


def test_the_book_links_each_page_to_its_live_notebook():
    """Every chapter, assignment and the explorer: its page links its notebook in the live book, which has it (a
    chapter's second run on other data, 08_your_recording-exchanger, links its chapter)."""
    for page in sorted((BUILD / "html" / "chapters").glob("*.html")) + sorted((BUILD / "html" / "exercises").glob("*.html")):
        folder, stem = page.parent.name, page.stem.split("-")[0]
        link = f'href="../lite/notebooks/index.html?path={folder}/{stem}.ipynb"'
        assert link in page.read_text(encoding="utf-8"), f"{page.name}: no live link"
        assert (LITE / "files" / folder / f"{stem}.ipynb").is_file(), f"the live book lacks {folder}/{stem}"


def test_the_live_kernel_starts_on_the_sites_own_start_and_matplotlib_has_its_font_list():
    """Every settings file of the live book points the kernel at the site's start of Pyodide (rgo-boot.js), which
    the site serves; and matplotlib's wheel holds a font list of the version its own ``FontManager`` reads (read
    from the wheel's ``font_manager.py``), so that no kernel builds it before its first figure."""
    plugin = "@jupyterlite/pyodide-kernel-extension:kernel"
    settings = [json.loads(p.read_text(encoding="utf-8")) for p in LITE.rglob("jupyter-lite.json")]
    urls = {s["jupyter-config-data"]["litePluginSettings"][plugin]["pyodideUrl"] for s in settings
            if plugin in s.get("jupyter-config-data", {}).get("litePluginSettings", {})}
    assert urls == {"./static/pyodide/rgo-boot.js"}, urls
    boot = (LITE / "static" / "pyodide" / "rgo-boot.js").read_text(encoding="utf-8")
    assert "importScripts(options.indexURL + \"pyodide.js\")" in boot
    # once loaded, the stack a chapter's first cell imports is imported too (that cell took 3.7-8.9 s after the
    # load), in a namespace of its own (the notebook's stays empty)
    options = [s["jupyter-config-data"]["litePluginSettings"][plugin]["loadPyodideOptions"] for s in settings
               if plugin in s.get("jupyter-config-data", {}).get("litePluginSettings", {})]
    assert options and all(o["backgroundImports"] == lite.BACKGROUND_IMPORTS for o in options)
    assert "{ globals: pyodide.toPy({}) }" in boot and "backgroundImports = []" in boot
    lock = json.loads((LITE / "static" / "pyodide" / "pyodide-lock.json").read_text(encoding="utf-8"))
    wheel = LITE / "static" / "pyodide" / lock["packages"]["matplotlib"]["file_name"]
    with zipfile.ZipFile(wheel) as z:
        version = int(re.search(r"^    __version__ = (\d+)$", z.read("matplotlib/font_manager.py").decode(), re.M).group(1))
        fonts = json.loads(z.read("matplotlib/fontlist.json"))
        record = z.read(next(n for n in z.namelist() if n.endswith(".dist-info/RECORD"))).decode()
    assert fonts["_version"] == version, (fonts["_version"], version)
    assert all((n := f"matplotlib/mpl-data/{f['fname']}") in record for f in fonts["ttflist"]), n
    assert record.count("matplotlib/fontlist.json,") == 1
    for kind in ("ttflist", "afmlist"):                       # the same list at every build
        assert [f["fname"] for f in fonts[kind]] == sorted(f["fname"] for f in fonts[kind]), kind
    assert hashlib.sha256(wheel.read_bytes()).hexdigest() == lock["packages"]["matplotlib"]["sha256"]


CONSOLE = "document.querySelector('.jp-CodeConsole')"


def _open_live_explorer(page, base):
    """One click on the explorer's page opens the live explorer (the live book's console runs it as it opens), which
    says it is loading until it comes up on the given design exactly. Returns its console, its margins line and
    the time it took."""
    page.goto(base + "exercises/06d_explorer.html")
    t0 = time.monotonic()
    page.get_by_role("link", name="▶ Open the live explorer").click()
    _waiting_said(page, t0, "then the explorer")
    # the explorer, or an error: a traceback in the console's output ends the wait at once (matplotlib's note
    # that it builds its font cache comes on stderr too, and is no error)
    failed = f"[...{CONSOLE}.querySelectorAll('.jp-OutputArea-output')].some(e => /Traceback|Error:/.test(e.innerText))"
    _poll(page, f"() => !!{CONSOLE} && (!!{CONSOLE}.querySelector('.rgo-explorer img') || {failed})",
          timeout_ms=RUN_MS, what="the live explorer to open from its page")
    assert not page.evaluate(f"() => {failed}"), "the live explorer failed: " + \
        page.locator(".jp-CodeConsole .jp-OutputArea").last.inner_text()[-1500:]
    ready = time.monotonic() - t0
    _poll(page, f"() => !document.getElementById('{lite.WAIT_MARK}')", timeout_ms=10_000,
          what="the live explorer's loading message to go once the explorer is drawn")
    console = page.locator(".jp-CodeConsole")
    line = console.locator(".rgo-explorer .widget-html").first
    _poll(page, _explorer_js(CONSOLE)["line"], "margins:", what="the live explorer's margins line")
    _poll(page, _explorer_js(CONSOLE)["plot"], timeout_ms=30_000, what="the live explorer's first picture")
    given = explore.margins_line(explore.draw(data.closed_loop_roots(), 6, 1)[1], 6, 1)
    assert given in line.inner_text(), f"the live explorer's first design is not the given one: {line.inner_text()!r}"
    return console, line, ready


def _explorer_state(console):
    """What the explorer shows of its design: its margins line, its coefficients and its picture."""
    return (console.locator(".rgo-explorer .widget-html").first.inner_text(),
            console.locator(".rgo-explorer .rgo-coefficients").inner_text(),
            [i.get_attribute("src") for i in console.locator(".rgo-explorer img").all()])


#: each of the explorer's plots as the page lays it out: [left, top, width, its picture's own width] (px), and the
#: right edge of its row's box
PANEL_BOXES = f"""() => [...{CONSOLE}.querySelectorAll('.rgo-explorer img')].map(i => {{
    const r = i.getBoundingClientRect(), row = i.parentElement.getBoundingClientRect();
    return [r.left, r.top, r.width, i.naturalWidth, row.right]; }})"""


def _laid_out(page, width):
    """The explorer's plots, each at its own size (none shrunk): at a desktop's ``width`` a row of the picture
    side by side, on a phone's one below another within the screen, the sensitivities' (the picture's width) in a
    box that scrolls sideways within the screen; the page never scrolls sideways."""
    boxes = page.evaluate(PANEL_BOXES)
    assert len(boxes) == sum(map(len, explore.PANELS)) and all(abs(w - n) <= 1 for _, _, w, n, _ in boxes), boxes
    assert page.evaluate("() => document.documentElement.scrollWidth") <= width, "the page scrolls sideways"
    if width < 700:
        small = boxes[:-1]
        assert all(0 <= left and left + w <= width for left, _, w, _, _ in small), small
        assert all(b[1] >= a[1] + a[2] * 0.5 for a, b in zip(small, small[1:])), f"the plots are not stacked: {small}"
        assert boxes[-1][4] <= width, f"the sensitivities' box reaches {boxes[-1][4]:.0f} px"
    else:
        for row in ((0, 1, 2), (3, 4, 5)):
            tops, lefts = [boxes[i][1] for i in row], [boxes[i][0] for i in row]
            assert max(tops) - min(tops) < 1 and lefts == sorted(lefts), f"a row of plots is not side by side: {boxes}"


#: how long the explorer's design must hold still with nothing touched (issue 46: its digits moved within 4 s)
STILL_S = 10.0


def _holds_still(page, console, first, since):
    """The explorer still shows ``first`` at least :data:`STILL_S` after ``since``, nothing touched on its page (the
    browser's sliders sent their values back rounded to their steps, which redrew a design a digit off the given
    one: F = [1, 0.3867, ...] became [1, 0.3866, ...] while the line kept the given roots)."""
    page.wait_for_timeout(max(0.0, STILL_S - (time.monotonic() - since)) * 1000)
    assert _explorer_state(console) == first, "the explorer's design changed by itself after its first picture"


@pytest.fixture(scope="module")
def desktop_explorer(reader, served):
    """The live explorer at 1400 x 900, opened by the module's first desktop check and left untouched while the
    lab's checks run (so that it holds still for :data:`STILL_S` with no test waiting for it): its page, console,
    line, the time it took to open, what it showed first and when. A request outside the book fails its last
    check."""
    seen = len(reader.outside)
    page = reader.new_page()
    page.dialogs_seen = []
    state = {"page": page, "seen": seen}
    yield state
    page.close()


def test_a_student_at_a_desktop_opens_chapter_6_and_the_explorer_live(desktop_explorer, served):
    """At 1400 x 900: one click on the explorer's page opens the live explorer, which says it is loading until its
    plots (side by side, as the picture has them), margins line and coefficients come up on the given design
    exactly; and Chapter 6's live link says within 3 s what it is loading. (The explorer is left as it is until
    :func:`test_the_live_explorer_held_still_and_takes_a_plant_of_ones_own_and_a_drag`.)"""
    page = desktop_explorer["page"]
    console, line, ready = _open_live_explorer(page, served)
    first = _explorer_state(console)
    desktop_explorer.update(console=console, line=line, ready=ready, first=first, since=time.monotonic())
    assert "F = [1, " in first[1], first[1]
    _laid_out(page, DESKTOP["viewport"]["width"])
    chapter = page.context.new_page()
    try:
        chapter.goto(served + "chapters/06_pole_placement.html")
        t0 = time.monotonic()
        chapter.get_by_role("link", name="▶ Run this chapter in your browser").click()
        _waiting_said(chapter, t0, "Starting Python in your browser")
    finally:
        chapter.close()


def test_a_live_assignment_grades_in_the_browser(lab):
    """The assignment's live link opens its students' version on a Pyodide kernel; Run All runs it unanswered, and
    part (b) answered in its cell with roots that meet the standard variant's specification says correct, as the
    desktop's grader does."""
    page = lab["page"]
    if lab["used"]:                     # a check ran before this one on the shared kernel: start from where it began
        page.evaluate(RUN_CELLS, [[], _folder(ASSIGNMENT)])
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.get_by_role("menuitem", name="Run All Cells", exact=True).click()
    _poll(page, STARTED, timeout_ms=30_000, what=f"Run All to start {ASSIGNMENT}")
    panel = page.locator(".jp-NotebookPanel:not(.lm-mod-hidden)")
    _poll(page, ALL_RUN, timeout_ms=RUN_MS, what="the live assignment to run")
    assert "no answer yet" in page.evaluate(CHECK_TEXT, "b")
    name = Path(ASSIGNMENT).stem
    typed = [f"[{r}, {r - 0.05:.2f}, -0.5, 0.6 * np.exp({th}j), 0.6 * np.exp(-{th}j)]"
             for r in (0.85, 0.8, 0.75, 0.7, 0.65, 0.6, 0.55) for th in (0.3, 0.4, 0.5)]
    right = next(t for t in typed if grade.check(name, "b", eval(t, {"np": np})).ok)
    editor = panel.locator(".jp-CodeCell", has_text="answer_b = None").locator(".cm-content")
    editor.click()
    page.keyboard.press("Control+a")
    page.keyboard.type(f"answer_b = {right}")
    page.keyboard.press("Shift+Enter")
    page.keyboard.press("Shift+Enter")
    _poll(page, f"() => ({CHECK_TEXT})('b').includes(': correct')", timeout_ms=60_000, what="part (b)'s live check")
    _record("lab", kernel_ready_s=lab["ready_s"])


#: the notebook's busy indicator (its toolbar's progress circle) says idle
INDICATOR_IDLE = ("() => document.querySelector('.jp-Notebook-ExecutionIndicator').getAttribute('data-status') "
                  "=== 'idle'")
#: the code cells' prompts ("[3]:", "[*]:", "[ ]:") and sources, in order
PROMPTS = f"""() => [...{PANEL}.querySelectorAll('.jp-CodeCell')].map(c => [
    c.querySelector('.jp-InputPrompt').textContent.trim(), c.querySelector('.jp-InputArea-editor').textContent])"""


def _unquoted_answer(page):
    """In the live 06b on ``page`` (its kernel ready), part (d) answered unquoted, ``answer_d = falls``, and Run All:
    the run stops at that cell with Python's NameError, the cells after it not run, as Jupyter does on the
    desktop, and the busy indicator is idle at once (JupyterLite dropped the requests it cancelled without a
    word, and the indicator waited for them: ``rgo.workbook.lite.CANCELLED``)."""
    panel = page.locator(".jp-NotebookPanel:not(.lm-mod-hidden)")
    editor = panel.locator(".jp-CodeCell", has_text="answer_d = None").locator(".cm-content")
    editor.scroll_into_view_if_needed()
    editor.click()
    page.keyboard.press("Control+a")
    page.keyboard.type("answer_d = falls")
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.get_by_role("menuitem", name="Run All Cells", exact=True).click()
    shown = f"""() => [...{PANEL}.querySelectorAll('.jp-CodeCell')].some(c => c.innerText.includes('answer_d = falls')
        && /NameError: name 'falls' is not defined/.test(c.querySelector('.jp-OutputArea').innerText))"""
    _poll(page, shown, timeout_ms=RUN_MS, what="Run All to reach the unquoted answer and show its NameError")
    _poll(page, INDICATOR_IDLE, timeout_ms=30_000, what="the busy indicator to be idle after the error")
    cells = page.evaluate(PROMPTS)
    at = next(i for i, (_, source) in enumerate(cells) if "answer_d = falls" in source)
    prompts = [p for p, _ in cells]
    assert prompts[at] not in ("[*]:", "[ ]:") and prompts[at + 1:] and all(p == "[ ]:" for p in prompts[at + 1:]), \
        f"the prompts after Run All stopped at the unquoted answer (cell {at}): {prompts}"


def test_an_error_in_an_answer_stops_run_all_and_leaves_the_kernel_idle(lab):
    """At 1400 x 900: an unquoted answer in 06b stops Run All at its cell and the busy indicator goes idle
    (:func:`_unquoted_answer`)."""
    _unquoted_answer(lab["page"])


#: a claim's row in a chapter's output: its id and its status (the row's second cell)
CLAIM_ROW = re.compile(r'<tr id="claim-([^"]+)"[^>]*>\s*<td>.*?</td>\s*<td>([^<]*)</td>', re.S)


@pytest.mark.parametrize("stem", ["06_pole_placement", "04c_leg_pendulum"])
def test_a_live_chapter_gives_every_claim_the_builds_status(lab, stem):
    """Run to the end on Pyodide with the thesis's values, a chapter is a thesis run there too: it enforces every
    claim, and each claim's status equals the desktop build's (``build/ledger.csv``); and its figures come without
    matplotlib building its font list (the live book's matplotlib carries one)."""
    t0 = time.monotonic()
    cells, done = _run_on_lab_kernel(lab, f"chapters/{stem}.ipynb")
    _record(stem, run_all_s=time.monotonic() - t0)
    failed = [r for r in done if r["status"] != "ok"]
    assert not failed and len(done) == len(cells), f"{stem} failed live at cell {len(done)} of {len(cells)}:\n" + \
        "\n".join(_text(o) for o in (failed or done[-1:])[0]["outputs"])[-1500:]
    errors = [_text(o) for r in done for o in r["outputs"] if o["type"] == "stream" and o["content"]["name"] == "stderr"]
    failed = [e for e in errors if "Error" in e or "Traceback" in e]
    assert not failed, f"{stem} wrote an error live:\n{failed[0][-1500:]}"
    assert not [e for e in errors if "font cache" in e], f"{stem}: matplotlib built its font list live"
    start = next(i for i, c in enumerate(cells) if "notebook.start(" in c)
    assert "thesis run" in "".join(_text(o) for o in done[start]["outputs"])
    with open(BUILD / "ledger.d" / f"{stem}.csv", newline="", encoding="utf-8") as fh:
        want = {r["id"]: r["status"] for r in csv.DictReader(fh)}
    got = dict(m for r in done for o in r["outputs"] if o["type"] in ("display_data", "execute_result")
               for m in CLAIM_ROW.findall(o["content"].get("data", {}).get("text/html", "")))
    assert got.keys() == want.keys(), f"claims live but not in the build: {sorted(set(got) - set(want))[:5]}, " \
                                      f"in the build but not live: {sorted(set(want) - set(got))[:5]}"
    differ = {k: (got[k], want[k]) for k in want if got[k] != want[k]}
    assert not differ, f"{len(differ)} claims have another status live: {dict(list(differ.items())[:5])}"


#: what the live book's Upload button does with a student's file: JupyterLite's contents service saves it on the
#: browser's drive, in the folder the file browser shows
UPLOAD = """async ([path, text]) => {
    await window.jupyterapp.serviceManager.contents.save(path, {type: 'file', format: 'text', content: text});
    return (await window.jupyterapp.serviceManager.contents.get(path, {content: false})).size;
}"""


def test_the_live_chapter_8_runs_on_a_recording_a_student_uploads(lab):
    """Chapter 8 in the live book, on a CSV a student uploads beside it (t, u, y of a plant of their own, made
    here: an ARX(2, 2, 1) plant under a ±1 input, with noise) and names in its parameters cell: every cell runs on
    Pyodide, the chapter reads the upload (its sample count and Ts, from the time column, in the recording's table),
    identifies the plant's structure and says its verdict, and writes no error."""
    from scipy import signal
    rng = np.random.default_rng(5)
    u = rng.choice([-1.0, 1.0], 400)
    y = signal.lfilter([0, 0.4, 0.2], [1, -1.2, 0.5], u) + signal.lfilter([1], [1, -1.2, 0.5], 0.02 * rng.standard_normal(400))
    text = "t,u,y\n" + "".join(f"{0.05 * k:.2f},{a:g},{b:.6f}\n" for k, (a, b) in enumerate(zip(u, y)))
    assert lab["page"].evaluate(UPLOAD, ["chapters/my_rig.csv", text]) > 0
    nb = json.loads((LITE / "files" / "chapters" / "08_your_recording.ipynb").read_text(encoding="utf-8"))
    cells = ["".join(c["source"]) if isinstance(c["source"], list) else c["source"]
             for c in nb["cells"] if c["cell_type"] == "code"]
    ours = {"recording": '"my_rig.csv"', "t_column": '"t"', "scan": "[[1, 3], [1, 3], [1, 2]]",
            "monte_carlo_plants": "200"}
    k = next(i for i, c in enumerate(cells) if c.lstrip().startswith("output_dir"))
    cells[k] += "\n" + "\n".join(f"{name} = {value}" for name, value in ours.items())
    t0 = time.monotonic()
    done = lab["page"].evaluate(RUN_CELLS, [cells, _folder("chapters/08_your_recording.ipynb")])
    _record("08_your_recording upload", run_all_s=time.monotonic() - t0)
    failed = [r for r in done if r["status"] != "ok"]
    assert not failed and len(done) == len(cells), f"Chapter 8 failed live at cell {len(done)} of {len(cells)}:\n" + \
        "\n".join(_text(o) for o in (failed or done[-1:])[0]["outputs"])[-1500:]
    shown = "\n".join(_text(o) for r in done for o in r["outputs"])
    assert "my_rig.csv" in shown and ">400<" in shown.replace(" ", "") and ">0.05<" in shown.replace(" ", "")
    assert "ARX(2, 2, 1) is validated" in shown or "ARX(2, 2, 1) is NOT validated" in shown, shown[-2000:]
    errors = [_text(o) for r in done for o in r["outputs"] if o["type"] == "stream" and o["content"]["name"] == "stderr"]
    assert not [e for e in errors if "Error" in e or "Traceback" in e], errors[:1]


def test_the_live_explorer_held_still_and_takes_a_plant_of_ones_own_and_a_drag(desktop_explorer, reader):
    """The desktop's live explorer (:func:`desktop_explorer`), untouched since its first picture while the lab's
    checks ran, still shows that design; a second-order plant typed in is drawn with the roots it can place; and a
    slider dragged by the mouse redraws the plot, its line naming the slider's value."""
    if "console" not in desktop_explorer:
        pytest.fail("the desktop's live explorer did not open (test_a_student_at_a_desktop_opens_chapter_6_and_the_"
                    "explorer_live failed)", pytrace=False)
    page, console, line = desktop_explorer["page"], desktop_explorer["console"], desktop_explorer["line"]
    page.bring_to_front()
    _holds_still(page, console, desktop_explorer["first"], desktop_explorer["since"])
    before = console.locator(".rgo-explorer img").first.get_attribute("src")
    box = console.locator(".rgo-explorer .widget-text input")
    # the box takes typing once it is laid out and enabled: waited for in the test's budget, not Playwright's 30 s
    # (seen under heavy load: the explorer drawn, its box not yet editable within 30 s)
    _poll(page, f"""() => {{ const i = {CONSOLE}.querySelector('.rgo-explorer .widget-text input');
        return !!i && !i.disabled && !i.readOnly && i.getBoundingClientRect().height > 0; }}""",
          timeout_ms=RUN_MS, what="the live explorer's plant box to take typing")
    box.fill("A=[1, -2.5, 1.2]; B=[0, 1, 0.5]; Ts=0.1")
    box.press("Enter")
    _poll(page, _explorer_js(CONSOLE)["line"], "places at most 4 roots", timeout_ms=60_000,
          what="the live explorer to draw the plant typed in")
    typed = explore.parse_plant("A=[1, -2.5, 1.2]; B=[0, 1, 0.5]; Ts=0.1")
    first = explore.margins_line(explore.draw(data.closed_loop_roots(), 6, typed)[1], 6, typed)
    assert f"margins: {first}" in line.inner_text(), f"not the given design on the typed plant: {line.inner_text()!r}"
    assert "-0.5 left at the origin" in first
    assert console.locator(".rgo-explorer img").first.get_attribute("src") != before, "the plot stayed model 1's"
    redraw = _explorer_redraws(page, console, 0.86, "A=[1, -2.5, 1.2]", drag=True, root=CONSOLE)
    _record("explorer", open_s=desktop_explorer["ready"], slider_redraw_s=redraw)
    outside = reader.outside[desktop_explorer["seen"]:]
    assert not outside, f"the live book asked another host: {outside[:5]}"


def test_work_in_a_live_notebook_is_kept_across_a_reload_and_goes_home_by_download(lab, tmp_path):
    """The notebook the book opened was unmodified when its kernel was ready; an edit is saved into the browser within
    seconds (no "leave site?" on a reload), a reload comes back to the same notebook with the edit, and File ▸
    Download hands over the notebook with the edit in it. (Last of the module: the reload leaves the kernel
    starting again, which no later check waits for.)"""
    page = lab["page"]
    assert not lab["dirty_at_open"], "the live notebook was marked modified before anyone typed in it"
    assert not lab["open_errors"], f"the live notebook's open logged errors: {lab['open_errors'][:3]}"
    marker = f"# kept {time.monotonic_ns()}"
    editor = page.locator(".jp-NotebookPanel:not(.lm-mod-hidden) .jp-CodeCell").first.locator(".cm-content")
    editor.click()
    page.keyboard.press("Control+End")
    page.keyboard.type(f"\n{marker}")
    # the edit is in the notebook's model (a state that lasts: "modified" lasts only until the next autosave, two
    # seconds at most, which a poll on a loaded machine can miss), then saved: the model no longer modified
    _poll(page, EDITED, marker, what="the edit to reach the notebook's model")
    t0 = time.monotonic()
    _poll(page, f"() => !({DIRTY})()", timeout_ms=15_000, what="the edit to be saved in the browser (autosave)")
    saved_s = time.monotonic() - t0
    url = page.url
    assert f"path={ASSIGNMENT}" in url, f"the address lost the notebook's path: {url}"
    asked = []
    page.on("dialog", lambda d: (asked.append(d.type), d.accept()))
    page.reload()
    assert page.url == url, f"a reload left the notebook: {page.url}"
    assert not asked, f"a reload asked {asked} (a leave-page question means unsaved work)"
    # the edit in the reloaded notebook's first code cell, on screen (its text, not the page's innerText, which
    # missed it once under load with the cell in view)
    shown = f"""() => [...document.querySelectorAll('.jp-NotebookPanel .jp-CodeCell .cm-content')]
        .some(e => e.textContent.includes({json.dumps(marker)}) && e.getBoundingClientRect().height > 0)"""
    _poll(page, shown, timeout_ms=60_000, what="the reloaded notebook to show the edit")
    page.get_by_role("menuitem", name="File", exact=True).click()
    with page.expect_download(timeout=30_000) as download:
        page.get_by_role("menuitem", name="Download", exact=True).click()
    path = tmp_path / download.value.suggested_filename
    download.value.save_as(path)
    assert path.name.endswith(Path(ASSIGNMENT).name), path.name          # the browser may prefix the folder
    nb = json.loads(path.read_text(encoding="utf-8"))
    assert any(marker in "".join(c["source"]) for c in nb["cells"]), "the downloaded notebook lacks the edit"
    _record("kept", saved_s=saved_s)



def test_the_live_notebooks_show_no_trust_button_and_no_checkpoint_line():
    """Every settings file of the live book switches off Notebook's "Not Trusted" button and its "Last Checkpoint"
    line (the build's time, kept after every autosave, read by a student as "not saved"), and the plugins it names
    are the live book's own (a renamed plugin would leave them on without a word)."""
    names = ("@jupyter-notebook/notebook-extension:trusted", "@jupyter-notebook/notebook-extension:checkpoints")
    for p in LITE.rglob("jupyter-lite.json"):
        disabled = json.loads(p.read_text(encoding="utf-8")).get("jupyter-config-data", {}).get("disabledExtensions")
        if disabled is not None:
            assert set(names) <= set(disabled), p
    bundles = " ".join(f.read_text(encoding="utf-8", errors="replace") for f in (LITE / "build").glob("*.js"))
    assert all(f'"{n}"' in bundles for n in names)
