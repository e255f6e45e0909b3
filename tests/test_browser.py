"""JupyterLab as students use it: started by `make lab`, driven by Playwright on Debian's Chromium.

The test starts JupyterLab exactly as ``make lab`` does (the same recipe, on a copy of ``notebooks/`` so that
nothing is written into the repository), opens a chapter notebook, runs all its cells and checks that its figures
appear; then it opens the explorer, moves a slider and checks that the plots and the margins line change; then it
opens the students' version of an assignment (``make exercises``), runs it unanswered, types an answer into one
part and runs that part's check, as a student would. All three work in one JupyterLab page of one Chromium (shared
with the book's tests), each closing its notebook after it; the first check's kernel serves the next ones, each
starting from an empty namespace (``%reset -f``) in its notebook's folder (a kernel's start and rgo's imports cost a
check about 4.5 s). Nothing is retried and nothing waits for a
fixed time: each step waits for the condition it needs (a connected, idle kernel before Run All, the explorer's line
naming the root its slider reads), so that a loaded machine makes the checks slower, not red.

Playwright comes from PyPI (``environment.txt``) and is launched on the Chromium that ``apt-get install chromium``
installs; it never downloads a browser.  Without Chromium the tests are skipped, and the skip says why.
"""
import os
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

import nbformat
import numpy as np
import pytest
from conftest import NOTEBOOK_DIR, ROOT

from rgo.course import explore, grade, release

# one worker for every browser test (make test: --dist loadgroup), so that they share one Chromium (conftest's
# ``chromium``, which skips them, saying why, where Chromium is missing) and this module one JupyterLab
pytestmark = [pytest.mark.browser, pytest.mark.xdist_group("browser")]

TOKEN = "rgo-browser-test"
RUN_TIMEOUT_MS = 120_000
STUDENT = "06b_closed_loop_poles"      # the assignment whose students' version the third test works through
STUDENT_ID = "s0001"                   # the student who works through it (their id typed in, their own variant)
# an open-loop unstable plant of the teacher's own (a pole at z = 1.85), minimal order, four closed-loop roots
#: a teacher's own second-order, open-loop unstable plant, with the notebook's five roots of §6.8 left as they are: it
#: takes four of them (issue 33)
OWN_PARAMETERS = 'model = "own"\nplant_A = [1, -2.5, 1.2]\nn_p = -1'


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _make_lab(target, make_args, work, extra_args=""):
    """Start ``make <target>`` (lab or lab-student) on a free port, wait until its server answers; yields its URL.

    The environment is `make test`'s (MPLBACKEND=Agg among it): the lab targets must not pass the batch backend on.
    """
    port = _free_port()
    args = f"--no-browser --port={port} --ServerApp.ip=127.0.0.1 --IdentityProvider.token={TOKEN} {extra_args}".strip()
    log_path = work / f"{target}.log"
    log = log_path.open("w")
    proc = subprocess.Popen(["make", "-s", "--no-print-directory", target, *make_args, f"LAB_ARGS={args}"], cwd=ROOT,
                            stdout=log, stderr=subprocess.STDOUT, start_new_session=True, env={**os.environ, "MAKEFLAGS": ""})
    base = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 90
    while True:
        try:
            urllib.request.urlopen(f"{base}/api/status?token={TOKEN}", timeout=2)
            break
        except OSError:
            if proc.poll() is not None or time.monotonic() > deadline:
                log.flush()
                pytest.fail(f"`make {target}` did not start:\n{log_path.read_text()[-3000:]}", pytrace=False)
            time.sleep(0.1)
    try:
        yield base
    finally:
        _stop_lab(proc, base)
        log.close()


def _stop_lab(proc, base):
    """Stop the server as its own shutdown button does (``POST /api/shutdown``), then its process group.

    A server stopped a few milliseconds after answering a request (the students' lab, right after the notebook
    opened) closes its port and then never exits: its main thread waits at exit for an anyio worker thread that
    ran the request's file reads and that nothing stops once the event loop has ended (a race in the server, not
    in the workbook; a student who stops it meets it too, and a second Ctrl-C does not help). So once the port is
    closed the server has shut down everything it owns, and what is left of the process is killed."""
    try:
        urllib.request.urlopen(urllib.request.Request(f"{base}/api/shutdown?token={TOKEN}", method="POST"), timeout=10)
    except OSError:
        os.killpg(proc.pid, signal.SIGTERM)           # not answering: the signal does what the request would
    port = int(base.rsplit(":", 1)[1])
    deadline = time.monotonic() + 30
    while proc.poll() is None and time.monotonic() < deadline:
        with socket.socket() as s:
            closed = s.connect_ex(("127.0.0.1", port)) != 0
        if closed:
            try:
                proc.wait(timeout=1)                      # a clean exit follows the closed port within a second
            except subprocess.TimeoutExpired:
                break                                     # the hang at exit
        else:
            time.sleep(0.1)
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """`make lab` on a copy of the notebooks; yields the base URL and the folder it serves."""
    work = tmp_path_factory.mktemp("lab")
    shutil.copytree(NOTEBOOK_DIR, work / "notebooks")
    nb = release.student_version(nbformat.read(NOTEBOOK_DIR / "exercises" / f"{STUDENT}.ipynb", as_version=4))
    cell = next(c for c in nb.cells if c.metadata.get("nbgrader", {}).get("grade_id") == "student")
    cell.source = cell.source.replace("student_id = None", f"student_id = {STUDENT_ID!r}")   # as the student types it
    nbformat.write(nb, work / "notebooks" / "exercises" / f"student_{STUDENT}.ipynb")
    # the explorer with a teacher's own plant, its parameters cell edited and saved as a teacher would
    nb = nbformat.read(NOTEBOOK_DIR / "exercises" / "06d_explorer.ipynb", as_version=4)
    cell = next(c for c in nb.cells if "parameters" in c.metadata.get("tags", []))
    cell.source = "\n".join(line for line in cell.source.splitlines()
                             if not line.startswith(("model", "plant_A", "n_p"))) + "\n" + OWN_PARAMETERS
    nbformat.write(nb, work / "notebooks" / "exercises" / "06d_explorer_own.ipynb")
    # expose_app_in_browser: window.jupyterapp, through which the test sees when the notebook's kernel is connected
    for base in _make_lab("lab", [f"LAB_DIR={work / 'notebooks'}"], work, "--LabApp.expose_app_in_browser=True"):
        yield base, work / "notebooks"


@pytest.fixture(scope="module")
def lab_session(chromium, lab):
    """One JupyterLab page for every check (each opens its notebook in it and closes it after; they share a
    kernel, :func:`lab_page`)."""
    page = chromium.new_page(viewport={"width": 1400, "height": 1000})
    # JupyterLab may put up a dialog at any moment while it loads, most often to ask which kernel to start: note
    # what it said (failures report it) and take its default answer (for the kernel: the one proposed, python3)
    base, page.lab_dir = lab
    page.dialogs_seen = []
    page.kernel = None                  # the kernel the checks share, once the first has started it
    page.console_errors = []
    page.on("console", lambda m: page.console_errors.append(m.text) if m.type == "error" else None)
    page.add_locator_handler(page.locator(".jp-Dialog"), lambda dialog: _answer(page, dialog))
    # a fresh workspace, so that no tab of an earlier run is restored
    page.goto(f"{base}/lab/workspaces/rgo-test?reset&token={TOKEN}")
    _poll(page, "() => !!window.jupyterapp && window.jupyterapp.started !== undefined", timeout_ms=90_000,
          what="JupyterLab to start")
    yield page
    page.close()


@pytest.fixture
def lab_page(lab_session, request):
    """The JupyterLab page; the notebook a check opened is closed after it, pass or fail. Its kernel serves the next
    check (``lab_session.kernel``): each opens its notebook on it and starts from an empty namespace in the
    notebook's folder, as ``conftest.run_in_kernel`` runs the variants; after a failure it is shut down and the next
    check starts a kernel of its own, as the first one does."""
    yield lab_session
    failed = getattr(request.node, "rep_call", None) is None or request.node.rep_call.failed
    if failed:
        lab_session.kernel = None
    elif lab_session.kernel is None:
        lab_session.kernel = lab_session.evaluate(KERNEL_ID)
    lab_session.evaluate(CLOSE, failed)


def _answer(page, dialog):
    """Note a JupyterLab dialog's text in ``page.dialogs_seen`` and press its default button."""
    page.dialogs_seen.append(" ".join(dialog.inner_text().split()))
    dialog.locator(".jp-Dialog-button.jp-mod-accept").first.click()


def _poll(page, condition, arg=None, timeout_ms=RUN_TIMEOUT_MS, what="the condition", fail=True):
    """Wait until the JavaScript ``condition`` holds, answering JupyterLab's kernel dialog if it comes up.

    JupyterLab asks which kernel to start when its kernel list arrives after the notebook (it can, on a fresh
    server); the kernel it proposes is the workbook's python3, so the test takes it, as a student would. Any
    dialog is answered with its default button and its text kept in ``page.dialogs_seen`` for the failure message.
    """
    dialog = page.locator(".jp-Dialog")
    deadline = time.monotonic() + timeout_ms / 1000
    while True:
        if dialog.count() and dialog.first.is_visible():
            _answer(page, dialog.first)
        if page.evaluate(condition, arg):
            return True
        if time.monotonic() > deadline:
            if not fail:
                return False
            shot = Path(tempfile.gettempdir()) / "rgo-browser-failure.png"
            page.screenshot(path=str(shot))
            pytest.fail(f"timed out after {timeout_ms / 1000:g} s waiting for {what} (screenshot: {shot}; dialogs "
                        f"answered: {getattr(page, 'dialogs_seen', [])})", pytrace=False)
        page.wait_for_timeout(100)


PANEL = "document.querySelector('.jp-NotebookPanel:not(.lm-mod-hidden)')"
# the notebook's session has a kernel, connected and idle: before that, JupyterLab's Run All clears the prompts and
# runs nothing, without a word (NotebookActions.runCell when sessionContext.hasNoKernel); seen under load, where
# the execution indicator already said idle
READY = """() => {
    const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
    const ctx = w && w.sessionContext;
    const k = ctx && !ctx.hasNoKernel && ctx.session && ctx.session.kernel;
    return !!k && ctx.isReady && k.connectionStatus === 'connected' && k.status === 'idle' && w.context.isReady;
}"""
KERNEL_STATE = """() => {
    const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;
    const ctx = w && w.sessionContext;
    const k = ctx && ctx.session && ctx.session.kernel;
    return {widget: !!w, hasNoKernel: ctx ? ctx.hasNoKernel : null, isReady: ctx ? ctx.isReady : null,
            connection: k ? k.connectionStatus : null, status: k ? k.status : null};
}"""
# every code cell has run when none shows the busy prompt [*] or the empty one [ ]
# Run All has started once some code cell shows [*] or a number
STARTED = f"""() => {{
    const p = {PANEL};
    return !!p && [...p.querySelectorAll('.jp-CodeCell .jp-InputPrompt')].some(e => /\\[(\\*|\\d+)\\]/.test(e.textContent));
}}"""
ALL_RUN = f"""() => {{
    const p = {PANEL};
    if (!p) return false;
    const prompts = [...p.querySelectorAll('.jp-CodeCell .jp-InputPrompt')].map(e => e.textContent);
    return prompts.length > 0 && prompts.every(t => /\\[\\d+\\]/.test(t));
}}"""

# the figures (image/png outputs) in the notebook's model, and whether the page shows as many, each loaded
FIGURES_IN_MODEL = """() => window.jupyterapp.shell.currentWidget.content.widgets
    .filter(c => c.model.type === 'code')
    .map(c => c.model.outputs.toJSON().filter(o => o.data && o.data['image/png']).length)
    .reduce((a, b) => a + b, 0)"""
FIGURES_DRAWN = f"""() => {{
    const p = {PANEL};
    const shown = p ? [...p.querySelectorAll('.jp-OutputArea-output img')].filter(i => i.complete) : [];
    return shown.length > 0 && shown.length === ({FIGURES_IN_MODEL})();
}}"""

OPEN = """async path => {
    await window.jupyterapp.started;
    await window.jupyterapp.commands.execute('docmanager:open', {path, factory: 'Notebook'});
}"""
# the notebook in front is ``path``
SHOWN = """path => { const w = window.jupyterapp.shell.currentWidget; return !!w && !!w.context && w.context.path === path; }"""
# open ``path`` on the running kernel ``id`` (a kernel's start and rgo's imports cost each check about 4.5 s)
OPEN_ON = """async ([path, id]) => {
    await window.jupyterapp.started;
    await window.jupyterapp.commands.execute('docmanager:open', {path, factory: 'Notebook', kernel: {id}});
}"""
# the kernel of the notebook in front
KERNEL_ID = """() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel.id"""
# on the notebook in front's kernel, run ``code`` and wait for its reply (its status, "ok" or "error")
EXECUTE = """async code => {
    const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
    const reply = await kernel.requestExecute({code, store_history: false}).done;
    return reply.content.status;
}"""
# close the notebook in front, its kernel left running for the next check (which starts it from an empty namespace);
# a check that failed shuts it down, so that the next one starts a kernel of its own
CLOSE = """async shutdown => {
    const w = window.jupyterapp.shell.currentWidget;
    if (w && w.sessionContext) { if (shutdown) await w.sessionContext.shutdown(); w.dispose(); }
}"""


def _open(page, notebook):
    """Open ``notebook`` (a path under the lab's folder) and wait for its kernel, connected and idle: the checks'
    shared kernel, emptied (``%reset -f``) and moved to the notebook's folder, or, for the first check, a kernel of
    its own as a student's is."""
    if page.kernel is None:
        page.evaluate(OPEN, notebook)
    else:
        page.evaluate(OPEN_ON, [notebook, page.kernel])
    _poll(page, SHOWN, notebook, timeout_ms=60_000, what=f"{notebook} to open")
    _poll(page, READY, timeout_ms=90_000, what=f"a connected, idle kernel for {notebook}")
    if page.kernel is not None:
        assert page.evaluate(KERNEL_ID) == page.kernel, f"{notebook} did not open on the shared kernel"
        folder = (page.lab_dir / notebook).parent
        assert page.evaluate(EXECUTE, f"%reset -f\nimport os\nos.chdir({str(folder)!r})") == "ok"


def _open_and_run_all(page, notebook):
    _open(page, notebook)
    page.get_by_role("menuitem", name="Run", exact=True).click()
    page.get_by_role("menuitem", name="Run All Cells", exact=True).click()
    if not _poll(page, STARTED, timeout_ms=30_000, fail=False):
        _poll(page, STARTED, timeout_ms=1, what=f"Run All to start {notebook} (kernel: {page.evaluate(KERNEL_STATE)})")
    return page, page.locator(".jp-NotebookPanel:not(.lm-mod-hidden)")


def test_chapter_notebook_shows_its_figures(lab_page):
    page, panel = _open_and_run_all(lab_page, "03_mechanics.ipynb")
    _poll(page, ALL_RUN, what="every cell of 03_mechanics.ipynb to run")
    errors = panel.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']")
    tracebacks = [t for t in errors.all_inner_texts() if "Traceback" in t or "Error" in t]
    assert not tracebacks, f"the notebook failed in JupyterLab:\n{tracebacks[0][-2000:]}"
    # a cell's prompt is numbered once its reply is in, its outputs in the notebook's model by then; the page draws
    # them after (seen under load: one of two figures on the page when the last prompt was numbered)
    _poll(page, FIGURES_DRAWN, what="the page to draw every figure in 03_mechanics.ipynb's outputs")
    images = panel.locator(".jp-OutputArea-output img")
    figures_in_model = page.evaluate(FIGURES_IN_MODEL)
    # Chapter 3 draws Fig 3.7 and Fig 3.x1; with MPLBACKEND=Agg inherited by the kernel, none would appear
    assert figures_in_model >= 2, f"{figures_in_model} figures in 03_mechanics.ipynb's outputs, expected Figs 3.7 and 3.x1"
    assert images.count() == figures_in_model, f"{images.count()} of {figures_in_model} figures shown"
    for i in range(images.count()):
        assert images.nth(i).get_attribute("src").startswith("data:image/png;base64,")


# the explorer's line (``margins: ... (roots ...)``), once it holds ``text``
_EXPLORER_LINE = """text => {
    const p = ROOT;
    const line = p && p.querySelector('.rgo-explorer .widget-html');
    return !!line && line.innerText.includes(text);
}"""


# the first slider has moved below its start and the line names the root it reads now (read afresh at every poll:
# a line that passed through an earlier value of the slider does not count)
_SETTLED = """start => {
    const e = ROOT.querySelector('.rgo-explorer');
    const readout = parseFloat(e.querySelector('.widget-readout').innerText);
    const m = e.querySelector('.widget-html').innerText.match(/\\(roots ([-0-9.e]+),/);
    return readout < start && !!m && Math.abs(parseFloat(m[1]) - readout) < 1e-9;
}"""


# the explorer's images each hold their plot (an ipywidgets Image: a blob URL, loaded, of non-zero size)
_PLOT_SHOWN = """() => {
    const imgs = [...ROOT.querySelectorAll('.rgo-explorer img')];
    return imgs.length === PANELS && imgs.every(img => !!img.getAttribute('src') && img.complete && img.naturalWidth > 0);
}""".replace("PANELS", str(sum(map(len, explore.PANELS))))


# the first slider's handle, brought to the middle of the screen: its centre on the page
HANDLE = """() => { const h = document.querySelector('.rgo-explorer .noUi-handle'); h.scrollIntoView({block: 'center'});
    const r = h.getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; }"""


def _explorer_js(root):
    """The explorer's page-side checks, for the explorer inside ``root`` (a JavaScript expression: the notebook's
    panel, or the live book's console)."""
    return {k: v.replace("ROOT", root) for k, v in (("line", _EXPLORER_LINE), ("settled", _SETTLED),
                                                    ("plot", _PLOT_SHOWN))}


def _explorer_redraws(page, panel, start, says, drag=False, root=PANEL):
    """The explorer shows its plots and its line (naming ``says``) right after Run All, and a slider move redraws
    both, ending on the design the sliders show. The slider moves by its arrow keys, or with ``drag`` by the mouse
    (the live book's JupyterLab takes the arrow keys for the notebook). Returns the seconds from the move to the
    redrawn line and plot."""
    js = _explorer_js(root)
    explorer = panel.locator(".rgo-explorer")
    line = explorer.locator(".widget-html").first
    _poll(page, js["line"], "margins:", what="the explorer's margins line")
    assert says in line.inner_text(), f"the explorer's line {line.inner_text()!r} does not name {says!r}"
    plot = explorer.locator("img")
    assert plot.count() == sum(map(len, explore.PANELS)), "the explorer does not show its plots right after Run All"
    _poll(page, js["plot"], timeout_ms=30_000, what="the explorer's plot to load (right after Run All, no slider moved)")
    assert "F = [1, " in explorer.locator(".rgo-coefficients").inner_text(), "no controller coefficients shown"
    before_text, before_img = line.inner_text(), plot.first.get_attribute("src")
    t0 = time.monotonic()
    if drag:
        x, y = page.evaluate(HANDLE)                          # the first real root's slider, dragged left
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x - 30, y, steps=6)
        page.mouse.up()
    else:
        handle = explorer.locator(".noUi-handle").first      # the first real root's slider
        handle.scroll_into_view_if_needed()
        handle.focus()
        for _ in range(5):
            page.keyboard.press("ArrowLeft")
    # polled every 50 ms in the page (not _poll's 300 ms): the time it returns is a measurement
    settled = (f"([start, before]) => ({js['settled']})(start) && ({js['plot']})() && "
               f"{root}.querySelector('.rgo-explorer img').src !== before")
    try:
        page.wait_for_function(settled, arg=[start, before_img], polling=50, timeout=60_000)
    except Exception:
        pytest.fail("timed out waiting for the margins line to name the root the slider reads, and the plot to change "
                    f"(readout {explorer.locator('.widget-readout').first.inner_text()!r}, line "
                    f"{line.inner_text()!r})", pytrace=False)
    seconds = time.monotonic() - t0
    after_text = line.inner_text()
    assert after_text != before_text and "gain margin" in after_text and "||G||_2" in after_text and says in after_text
    assert after_text.count("gain margin") == 1, "the margins are said more than once"
    assert plot.count() == sum(map(len, explore.PANELS)), "the explorer lost a plot when the slider moved"
    return seconds


def test_explorer_slider_redraws_plots_and_margins(lab_page):
    """A slider move redraws the plot and the margins line, and both end on the design the sliders show.

    Under load the kernel handled two slider moves at once (JupyterLab 4.6 sends widget messages to a comm
    subshell, ipykernel 7 runs a subshell in a thread of its own): the explorer then showed the margins of one
    design and no plot (rgo.course.explore's docstring). The test waits for the line to name the root the slider reads,
    then checks that the plot is there and changed.
    """
    page, panel = _open_and_run_all(lab_page, "exercises/06d_explorer.ipynb")
    # that its design holds still with nothing touched is checked in the live book at both screen sizes
    # (test_lite, test_lite_phone), on the same widget code
    _explorer_redraws(page, panel, 0.86, "model 1, n_p = 6")


def own_first_line():
    """The margins line the explorer must start on for the teacher's own plant: the given design, computed here."""
    plant = explore.Plant([1, -2.5, 1.2], [0, 1, 0.5], 0.1)
    roots = [0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j]
    return explore.margins_line(explore.draw(roots, -1, plant)[1], -1, plant)


def test_explorer_with_a_plant_of_ones_own(lab_page):
    """A teacher's own second-order, open-loop unstable plant with the notebook's five roots: plots at once after
    Run All with the four roots it can place (the fifth said to be at the origin, its slider greyed), the Nyquist
    verdict in the line, the given design exactly, and a redraw on a slider move."""
    page, panel = _open_and_run_all(lab_page, "exercises/06d_explorer_own.ipynb")
    line = panel.locator(".rgo-explorer .widget-html").first
    _poll(page, _explorer_js(PANEL)["line"], "margins:", what="the explorer's margins line")
    assert own_first_line() in line.inner_text(), f"the first design is not the given one: {line.inner_text()!r}"
    assert "-0.5 left at the origin" in line.inner_text()
    greyed = page.evaluate(f"""() => [...{PANEL}.querySelectorAll('.rgo-explorer .widget-slider')]
        .map(s => s.querySelector('[disabled]') !== null)""")
    assert greyed[:4] == [False, False, True, False], f"the third real root's slider is not the one greyed: {greyed}"
    _explorer_redraws(page, panel, 0.86, "your plant, minimal order")
    assert "open-loop unstable (1 pole outside the unit circle" in line.inner_text()


# the printed self-check of the check cell that follows the answer cell of part ``label``
CHECK_TEXT = f"""label => {{
    const p = {PANEL};
    const out = p && [...p.querySelectorAll('.jp-CodeCell')].find(c => c.innerText.includes(`"${{label}}", answer_${{label}}`));
    return out ? out.querySelector('.jp-OutputArea') ?.innerText || '' : '';
}}"""


def test_student_answers_an_assignment_part(lab_page):
    page, panel = _open_and_run_all(lab_page, f"exercises/student_{STUDENT}.ipynb")
    _poll(page, ALL_RUN, what="every cell of the students' version to run")
    errors = panel.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']")
    tracebacks = [t for t in errors.all_inner_texts() if "Traceback" in t or "Error" in t]
    assert not tracebacks, f"the unanswered students' version failed in JupyterLab:\n{tracebacks[0][-2000:]}"
    for label, says in (("a", "no answer yet"), ("b", "no answer yet"), ("c", "answer part (b) first"),
                        ("d", "no answer yet")):
        assert says in page.evaluate(CHECK_TEXT, label), f"part ({label}) of an unanswered run"
    assert f"the variant of student {STUDENT_ID!r}" in panel.inner_text(), "the setup cell names whose variant"
    # the student answers part (b) with roots that meet their own specification, then runs its check
    variant = grade.variant(STUDENT, STUDENT_ID)
    typed = [f"[{r}, {r - 0.05:.2f}, -0.5, 0.6 * np.exp({th}j), 0.6 * np.exp(-{th}j)]"
             for r in (0.85, 0.8, 0.75, 0.7, 0.65, 0.6, 0.55) for th in (0.3, 0.4, 0.5)]
    # roots right for this student's specification and wrong for the standard one: the check reads their variant
    mine = next(t for t in typed if grade.check(STUDENT, "b", eval(t, {"np": np}), **variant).ok
                and not grade.check(STUDENT, "b", eval(t, {"np": np})).ok)
    editor = panel.locator(".jp-CodeCell", has_text="answer_b = None").locator(".cm-content")
    editor.click()
    page.keyboard.press("Control+a")
    page.keyboard.type(f"answer_b = {mine}")
    page.keyboard.press("Shift+Enter")       # runs the answer cell and moves to the check cell
    page.keyboard.press("Shift+Enter")       # runs the check
    _poll(page, f"() => ({CHECK_TEXT})('b').includes(': correct')", what="part (b)'s check to say correct")
    lo, hi = variant["bandwidth_Hz"]
    assert f"bandwidth in the {lo:g}-{hi:g} Hz band" in page.evaluate(CHECK_TEXT, "b")


def test_a_misspelt_parameter_is_refused_in_jupyterlab_as_under_papermill(lab_page):
    """A student types ``max_n_p = 3`` for ``max_np`` into Chapter 6's parameters cell, after a run that left
    ``max_np`` in the kernel, and runs it and the cell after it: the run stops with papermill's own message, "did
    you mean 'max_np'", in one line, not a traceback through rgo, and the kernel's old max_np is not used."""
    page = lab_page
    _open(page, "06_pole_placement.ipynb")
    panel = page.locator(".jp-NotebookPanel:not(.lm-mod-hidden)")
    cell = panel.locator(".jp-CodeCell", has_text="max_np = 7").first
    source = cell.locator(".cm-content").inner_text()
    cell.locator(".cm-content").click()
    page.keyboard.press("Shift+Enter")       # the parameters cell as it is: max_np = 7 is now in the kernel
    page.keyboard.press("Shift+Enter")       # and the start cell: a thesis run
    _poll(page, "() => document.body.innerText.includes('thesis run')", what="the thesis run to start")
    cell.locator(".cm-content").click()
    page.keyboard.press("Control+a")
    page.keyboard.type(source.replace("max_np = 7", "max_n_p = 3"))
    page.keyboard.press("Shift+Enter")
    page.keyboard.press("Shift+Enter")
    said = "() => document.body.innerText.includes(\"unknown notebook parameter 'max_n_p' (did you mean 'max_np'?)\")"
    _poll(page, said, what="the misspelt parameter to be refused")
    error = panel.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']").last
    text = error.inner_text()
    assert "ParameterError: unknown notebook parameter 'max_n_p'" in text
    assert "Traceback" not in text and "rgo/" not in text and len(text.strip().splitlines()) == 1, text


@pytest.fixture(scope="module")
def student_lab(tmp_path_factory):
    """`make lab-student`, its build folder a temporary one; yields (base URL, the folder it serves)."""
    build = tmp_path_factory.mktemp("student-build")
    for base in _make_lab("lab-student", [f"BUILD={build}"], build):
        yield base, build / "student"


def test_the_students_lab_has_no_solutions_and_no_teacher_menus(chromium, student_lab):
    """`make lab-student` serves the students' versions only (no source with solutions in reach) in a JupyterLab
    without nbgrader's menus or its formgrader."""
    base, served = student_lab
    top = sorted(p.name for p in served.iterdir() if not p.name.startswith("."))
    assert top == ["exercises"], f"the students' JupyterLab serves {top}"
    for nb in (served / "exercises").glob("*.ipynb"):
        text = nb.read_text()
        assert "BEGIN SOLUTION" not in text and "BEGIN HIDDEN TESTS" not in text, f"{nb.name} holds solutions"
    with pytest.raises(urllib.error.HTTPError):
        urllib.request.urlopen(f"{base}/formgrader?token={TOKEN}", timeout=10)
    page = chromium.new_page(viewport={"width": 1400, "height": 1000})
    try:
        page.goto(f"{base}/lab/tree/exercises/06b_closed_loop_poles.ipynb?reset&token={TOKEN}")
        _poll(page, "() => !!document.querySelector('.jp-NotebookPanel') && "
                    "[...document.querySelectorAll('.lm-MenuBar-itemLabel')].some(e => e.textContent === 'Kernel')",
              timeout_ms=90_000, what="the students' JupyterLab to open an assignment")
        menus = page.evaluate("() => [...document.querySelectorAll('.lm-MenuBar-itemLabel')].map(e => e.textContent)")
        assert "Nbgrader" not in menus, f"nbgrader's teacher menu in the students' JupyterLab: {menus}"
        assert page.locator(".nbgrader-CreateAssignmentWidget, [data-command='nbgrader:open-formgrader']").count() == 0
    finally:
        page.close()


def test_jupyterlab_loads_without_the_live_books_extension(lab_session):
    """``make lab``'s JupyterLab does not load the live book's kernel extension (installed in the venv to build the
    live book; loaded, it logged "Shared module @jupyterlite/server doesn't exist in shared scope default")."""
    _poll(lab_session, "() => !!window.jupyterapp && !!window.jupyterapp.shell", timeout_ms=60_000,
          what="JupyterLab's shell")
    assert not [e for e in lab_session.console_errors if "jupyterlite" in e.lower() or "Shared module" in e], \
        lab_session.console_errors[:3]
    plugins = lab_session.evaluate("() => window.jupyterapp.hasPlugin('@jupyterlite/pyodide-kernel-extension:kernel')")
    assert plugins is False, "the live book's kernel extension is loaded in the desktop JupyterLab"
