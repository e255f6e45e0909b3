"""The live book on a phone (390 x 844, touch), as ``test_lite`` drives it on a desktop (its docstring says how):
Chapter 6's live link, the explorer and 06b with an unquoted answer. A module of its own, in a group of its own
(its browser context and kernels share nothing with the desktop's), which pytest may give to either worker.

Chapter 6's notebook on a phone is checked only for its loading message; the checks of a notebook a phone reads
(no file browser, no sideways scrolling, its name and kernel state on screen) run on 06b's, whose kernel the test
waits for anyway."""
import time
from pathlib import Path

import pytest
from test_browser import PANEL, _explorer_redraws, _poll
from test_lite import (
    ASSIGNMENT,
    BUILT,
    CONSOLE,
    LIVE_LINK,
    MISSING,
    PHONE,
    RUN_MS,
    _context,
    _explorer_state,
    _holds_still,
    _laid_out,
    _open_live_explorer,
    _record,
    _unquoted_answer,
    _waiting_said,
    served,
)

from rgo.workbook import lite

__all__ = ["served"]                    # the served book, the fixture test_lite's checks use
pytestmark = [pytest.mark.skipif(not BUILT, reason="live book tests skipped: " + (
                  MISSING.read_text(encoding="utf-8").strip() if MISSING and MISSING.is_file()
                  else "no $RGO_BUILD/html/lite (make test builds it with make html)")),
              pytest.mark.book, pytest.mark.browser, pytest.mark.xdist_group("lite-phone")]


@pytest.fixture(scope="module")
def phone(chromium, served):
    """One phone's browser (390 x 844, touch) for the module's phone checks, its cache shared by them as
    :func:`reader`'s is; every request to another host recorded."""
    ctx = _context(chromium, served, PHONE)
    yield ctx
    ctx.close()


def test_a_student_on_a_phone_opens_the_explorer_and_06b_live(phone, served):
    """At 390 x 844 (touch): the explorer's page opens the live explorer, which says it is loading until it comes
    up on the given design, its plots stacked at their own size, and holds still; meanwhile 06b's live link says
    within 3 s what it is loading and opens a notebook a phone can read (:func:`_readable`), and an unquoted
    answer stops Run All with the busy indicator idle and the state line saying so (:func:`_unquoted_answer`);
    then a finger's drag on the explorer's first slider redraws it, its line naming the slider's value."""
    seen = len(phone.outside)
    page = phone.new_page()
    try:
        console, line, ready = _open_live_explorer(page, served)
        first, since = _explorer_state(console), time.monotonic()
        _laid_out(page, PHONE["viewport"]["width"])
        notebook = phone.new_page()
        try:
            notebook.goto(served + ASSIGNMENT.replace(".ipynb", ".html"))
            t0 = time.monotonic()
            notebook.get_by_role("link", name=LIVE_LINK).click()
            _waiting_said(notebook, t0, "Starting Python in your browser")
            _poll(notebook, f"() => !document.getElementById('{lite.WAIT_MARK}')", timeout_ms=RUN_MS,
                  what="06b's kernel to be ready on the phone")
            _readable(notebook, ASSIGNMENT)
            _unquoted_answer(notebook)
            state = notebook.locator(f"#{lite.STATE_MARK}")
            _poll(notebook, f"() => document.getElementById('{lite.STATE_MARK}').textContent.endsWith('Python idle')",
                  timeout_ms=5_000, what="the phone's state line to say idle after the error")
            assert state.is_visible() and state.inner_text() == f"{Path(ASSIGNMENT).stem} · Python idle"
        finally:
            notebook.close()
        page.bring_to_front()
        _holds_still(page, console, first, since)
        redraw = _explorer_redraws(page, console, 0.86, "model 1, n_p = 6", drag=True, root=CONSOLE)
        _record("explorer on a phone", open_s=ready, slider_redraw_s=redraw)
    finally:
        page.close()
    assert not phone.outside[seen:], f"the live book asked another host: {phone.outside[seen:][:5]}"


def _readable(page, path):
    """The live notebook ``path`` (under the site's files) on a phone: the Notebook interface at its address, no
    file browser beside the notebook, the page not scrolling sideways, the notebook's name and its kernel's state
    on screen (Notebook's toolbar folds them away on a phone), and the cells the screen's width."""
    width, height = PHONE["viewport"]["width"], PHONE["viewport"]["height"]
    page.wait_for_url(f"**/lite/notebooks/index.html?path={path}")
    _poll(page, f"() => !!{PANEL} && {PANEL}.querySelectorAll('.jp-Cell').length > 10", timeout_ms=60_000,
          what="the live notebook's cells on a phone")
    assert page.evaluate("() => document.documentElement.scrollWidth") <= width, "the live notebook scrolls sideways"
    assert page.locator(".jp-FileBrowser:visible").count() == 0, "a file browser takes the phone's width"
    state = page.locator(f"#{lite.STATE_MARK}")
    _poll(page, f"() => /Python (starting|idle|busy)$/.test(document.getElementById('{lite.STATE_MARK}')"
          ".textContent)", timeout_ms=30_000, what="the kernel's state on the phone")
    assert state.is_visible() and state.inner_text().startswith(Path(path).stem + " · Python "), state.inner_text()
    box = state.bounding_box()
    assert 0 <= box["x"] and box["x"] + box["width"] <= width and box["y"] + box["height"] <= height, box
    left, cells = page.evaluate(f"""() => {{ const r = {PANEL}.querySelector('.jp-Cell .jp-InputArea')
        .getBoundingClientRect(); return [r.left, r.width]; }}""")
    assert left >= 0 and cells >= 0.8 * width - 40, f"the cells are {cells:.0f} px wide at {left:.0f} px"


def test_chapter_6s_live_link_says_at_once_on_a_phone_what_it_loads(phone, served):
    """At 390 x 844 Chapter 6's live link says within 3 s, in the page, what it is loading and how long it takes
    (the notebook itself is checked on 06b's page, :func:`_readable`)."""
    seen = len(phone.outside)
    page = phone.new_page()
    try:
        page.goto(served + "chapters/06_pole_placement.html")
        t0 = time.monotonic()
        page.get_by_role("link", name="▶ Run this chapter in your browser").click()
        _waiting_said(page, t0, "Starting Python in your browser")
        page.wait_for_url("**/lite/notebooks/index.html?path=chapters/06_pole_placement.ipynb")
    finally:
        page.close()
    assert not phone.outside[seen:], f"the live book asked another host: {phone.outside[seen:][:5]}"
