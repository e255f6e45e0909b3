"""The HTML book as readers and reviewers use it: `make html`'s output, served over HTTP and driven by Playwright.

``make test`` builds the book (``make html``, which reuses the executed notebooks of ``make figures``) and points
``RGO_BUILD`` at the build folder.  Checked here: every link and image of the book resolves (file and anchor);
every figure is drawn in its chapter page under its anchor; in Chromium, the index loads without a console error,
a search for "Youla" finds Chapter 6, filtering the ledger to ``discrepancy`` shows as many rows as the ledger has
discrepancies, a claim's link lands on the cell that records it and a gallery thumbnail opens its chapter at the
figure.  Without a built book or without Chromium the tests are skipped and say why (``RGO_REQUIRE_BROWSER=1``,
set by ``.ci/run``, makes a missing book or browser a failure).
"""
import functools
import html
import html.parser
import http.server
import json
import os
import re
import threading
from pathlib import Path
from urllib.parse import unquote, urlparse

import pytest
from conftest import REQUIRED

BUILD = Path(os.environ["RGO_BUILD"]) if os.environ.get("RGO_BUILD") else None
BOOK = BUILD / "html" if BUILD else None
if REQUIRED and BUILD and not (BOOK / "index.html").is_file():
    raise RuntimeError("RGO_REQUIRE_BROWSER=1 but there is no built book: run make test (it runs make html)")
pytestmark = [pytest.mark.skipif(not (BOOK and (BOOK / "index.html").is_file()),
                                 reason="book tests skipped: no $RGO_BUILD/html (make test builds it with make html)"),
              pytest.mark.book, pytest.mark.xdist_group("browser")]
# a test of the book in Chromium (conftest's ``chromium`` skips it, saying why, where Chromium is missing)
needs_browser = pytest.mark.browser


class _Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs, self.ids = [], set()

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "a" and a.get("name"):
            self.ids.add(a["name"])
        for key in ("href", "src"):
            if a.get(key) and not (tag == "link" and a.get("rel") in ("preconnect", "dns-prefetch")):
                self.refs.append((tag, a[key]))


@functools.lru_cache(maxsize=None)
def _parse(page: Path) -> _Links:
    p = _Links()
    p.feed(page.read_text(encoding="utf-8"))
    return p


def _pages():
    # the pages of the book (the theme also ships Jinja macro files named .html under _static/: not pages)
    return sorted(p for p in BOOK.rglob("*.html") if "_static" not in p.relative_to(BOOK).parts)


def test_every_link_and_image_of_the_book_resolves():
    broken, checked = [], 0
    for page in _pages():
        for tag, ref in _parse(page).refs:
            url = urlparse(ref)
            if url.scheme in ("http", "https", "mailto", "javascript", "data") or ref.startswith("#") and not url.fragment:
                continue
            target = (page.parent / unquote(url.path)).resolve() if url.path else page
            checked += 1
            if not target.is_file():
                broken.append(f"{page.relative_to(BOOK)}: <{tag}> {ref} -> no file")
            elif url.fragment and target.suffix == ".html" and unquote(url.fragment) not in _parse(target).ids:
                broken.append(f"{page.relative_to(BOOK)}: <{tag}> {ref} -> no id {url.fragment!r} in {target.name}")
    assert checked > 1000, f"only {checked} links checked: is the book complete?"
    assert not broken, f"{len(broken)} broken links, e.g.\n" + "\n".join(broken[:20])


def test_every_anchor_the_readme_names_exists():
    """The README names pages of the book and anchors in them (``chapters/06_pole_placement.html#claim-...``): each
    resolves in the built book."""
    import re

    from conftest import ROOT
    named = re.findall(r"`([\w./-]+\.html)(#[^`\s]+)?`", (ROOT / "README.md").read_text(encoding="utf-8"))
    assert len(named) >= 2, "the README names no page of the book"
    for page, anchor in named:
        target = BOOK / page
        assert target.is_file(), f"README names {page}, which the book does not have"
        if anchor:
            assert anchor[1:] in _parse(target).ids, f"README names {page}{anchor}: no such anchor"


def test_every_saved_table_is_shown_on_its_page_and_no_injected_cell():
    """Every table a chapter saves (Tables 6.1-6.3 with P, F and G, Table 7.1, ...) is shown on its chapter's page
    under its number, with its anchor and the table itself; Chapter 5b shows the printed Table 5.3; papermill's
    injected parameters cell is on no page."""
    import re

    from conftest import NOTEBOOK_DIR
    pages = {p.stem: p.read_text(encoding="utf-8") for p in (BOOK / "chapters").glob("*.html")}
    for stem, page in pages.items():
        assert "tag_injected-parameters" not in page, f"{stem}: papermill's injected cell is shown"
        # a chapter's second run on other data (08_your_recording-exchanger) is its chapter's notebook
        source = (NOTEBOOK_DIR / f"{stem.split('-')[0]}.ipynb").read_text(encoding="utf-8")
        for number in re.findall(r'save_table\([^"]*"(\d\.[\dx]+)"', source):
            anchor = "table-" + number.replace(".", "-")
            assert f'id="{anchor}"' in page, f"{stem}: Table {number} is not shown"
            after = page.split(f'id="{anchor}"', 1)[1][:20000]
            assert "<table" in after.split('class="rgo-figure"', 1)[0], f"{stem}: no table under Table {number}"
    six = pages["06_pole_placement"]
    assert all(f'id="table-6-{k}"' in six for k in (1, 2, 3)) and "F [-]" in six and "P [-]" in six
    assert "a2" in pages["05b_orthosis_identification"].split("Table 5.3", 2)[-1][:20000]


def test_no_page_points_outside_the_book():
    outside = [f"{p.relative_to(BOOK)}: {ref}" for p in _pages() for _, ref in _parse(p).refs
               if not urlparse(ref).scheme and (p.parent / unquote(urlparse(ref).path)).resolve() != BOOK
               and BOOK not in (p.parent / unquote(urlparse(ref).path)).resolve().parents]
    assert not outside, "links leaving the book folder:\n" + "\n".join(outside[:20])


def test_every_assignment_page_offers_the_students_notebook_and_no_solutions():
    """Each assignment's page (and the explorer's) links its students' version for download; the download holds
    no solution and no hidden test, and neither does the page (the API page quotes "### BEGIN SOLUTION" in a
    docstring's example: not a solution)."""
    pages = sorted((BOOK / "exercises").glob("*.html"))
    assert len(pages) >= 8, f"{len(pages)} assignment pages"
    for page in pages:
        links = [ref for tag, ref in _parse(page).refs if tag == "a" and ref.endswith(f"/{page.stem}.ipynb")]
        assert links, f"{page.name}: no download of its students' notebook"
        text = (page.parent / unquote(links[0])).resolve().read_text(encoding="utf-8")
        assert json.loads(text)["cells"] and "BEGIN SOLUTION" not in text and "BEGIN HIDDEN TESTS" not in text
    solutions = [p.name for p in pages if "BEGIN SOLUTION" in p.read_text(encoding="utf-8")]
    assert not solutions, f"pages holding a solution block: {solutions}"


def test_every_figure_is_drawn_in_its_chapter_page_under_its_number():
    figs = sorted((BUILD / "figures").glob("fig_*.json"))
    assert len(figs) >= 90
    missing = []
    for meta in figs:
        info = json.loads(meta.read_text(encoding="utf-8"))
        page = BOOK / "chapters" / f"{info['notebook']}.html"
        text = page.read_text(encoding="utf-8")
        anchor = "fig-" + meta.stem[4:].replace("_", "-")
        at = text.find(f'id="{anchor}"')
        if at < 0 or "<img" not in text[at:at + 3000]:
            missing.append(f"{meta.stem} in {page.name}")
    assert not missing, "figures not drawn where their chapter makes them: " + ", ".join(missing)


# ------------------------------------------------------------------------------------------------ in the browser
@pytest.fixture(scope="module")
def site():
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(BOOK)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()


@pytest.fixture
def page(chromium):
    pg = chromium.new_page(viewport={"width": 1280, "height": 900})
    pg.errors = []
    pg.on("console", lambda m: pg.errors.append(m.text) if m.type == "error" else None)
    pg.on("pageerror", lambda e: pg.errors.append(str(e)))
    yield pg
    pg.close()


def _in_view(page, element_id):
    return page.evaluate("""id => { const el = document.getElementById(id); if (!el) return null;
        const r = el.getBoundingClientRect(); return r.bottom > 0 && r.top < window.innerHeight; }""", element_id)


@needs_browser
def test_index_loads_without_console_errors(site, page):
    page.goto(site + "index.html")
    page.wait_for_load_state("load")
    assert "Powered RGO thesis workbook" in page.title()
    toc = page.locator("nav.bd-links a").all_inner_texts()
    assert any("Chapter 3" in t for t in toc) and any("Claims ledger" in t for t in toc), toc
    assert not page.errors, page.errors
    # one search box on a page, at a desktop's width and a phone's (the header bar held a second at 1400 px), the
    # ledger's too, which has no sidebar
    for name in ("index.html", "ledger.html"):
        page.goto(site + name)
        for width, height in ((1400, 900), (390, 844)):
            page.set_viewport_size({"width": width, "height": height})
            page.wait_for_timeout(100)
            shown = page.evaluate("""() => [...document.querySelectorAll('.search-button, .search-button-field')]
                .filter(e => { const r = e.getBoundingClientRect(); return r.width > 0 && r.height > 0; }).length""")
            assert shown == 1, f"{shown} search boxes on {name} at {width} px"


@needs_browser
def test_search_for_youla_finds_chapter_6(site, page):
    page.goto(site + "search.html?q=Youla")
    results = page.locator("#search-results a")
    results.first.wait_for(timeout=20_000)
    hrefs = [results.nth(i).get_attribute("href") for i in range(results.count())]
    assert any("06_pole_placement" in h for h in hrefs), hrefs
    page.locator("#search-results p.context").first.wait_for(timeout=20_000)
    snippets = page.locator("#search-results p.context").all_inner_texts()
    assert snippets and any("Youla" in t for t in snippets), snippets
    controls = [t for t in snippets if any(w in t.split() for w in ("Settings", "Light", "Dark"))]
    assert not controls, f"search snippets hold the theme's controls: {controls[0][:200]}"
    assert not page.errors, page.errors


def _ledger_counts():
    from rgo.workbook import ledger
    return ledger.read(BUILD / "ledger.csv")


def _redrawn(page, act):
    """Do ``act`` and return once DataTables has redrawn the ledger's rows for it.

    SearchPanes applies a pick in a ``setTimeout`` after the click, so rows counted straight after the click were, on
    a loaded machine, the unfiltered table's (a CI run counted 751 rows for 100 discrepancies). A draw replaces the
    body's rows in one task, so the first change an observer sees is a whole draw.
    """
    page.evaluate("""() => { window.rgoRedrawn = false;
        new MutationObserver((_, seen) => { window.rgoRedrawn = true; seen.disconnect(); })
            .observe(document.querySelector('table#ledger tbody'), {childList: true}); }""")
    act()
    page.wait_for_function("() => window.rgoRedrawn", timeout=30_000)


def _pane_pick(page, pane, value):
    """Pick ``value`` in the ledger's search pane for column ``pane`` (DataTables' SearchPanes, from itables)."""
    box = page.locator(".dtsp-searchPane", has=page.locator(f"input[placeholder='{pane}']"))
    row = box.locator("tr", has=page.locator("span.dtsp-name", has_text=value)).first
    _redrawn(page, row.click)


@needs_browser
def test_ledger_is_the_library_table_full_width_and_filters_to_its_discrepancies(site, page):
    rows = _ledger_counts()
    page.goto(site + "ledger.html")
    page.wait_for_selector("table#ledger.dataTable tbody tr")
    assert page.locator("table#ledger tbody tr").count() == len(rows), "every claim on one page"
    width = page.evaluate("() => [document.querySelector('table#ledger').getBoundingClientRect().width, innerWidth]")
    assert width[0] > 0.85 * width[1], f"the table is {width[0]:.0f} px wide in a {width[1]} px window"
    # every column on screen, none off to the right behind a sideways scrollbar below all the rows
    right = page.evaluate("""() => [Math.max(...[...document.querySelectorAll('table#ledger thead th')].map(
        th => th.getBoundingClientRect().right)), document.querySelector('table#ledger').parentElement
        .getBoundingClientRect().right]""")
    assert right[0] <= right[1] + 1, f"the ledger's last column ends at {right[0]:.0f} px, its box at {right[1]:.0f}"
    _pane_pick(page, "status", "discrepancy")
    shown = page.locator("table#ledger tbody tr").count()
    assert shown == sum(r["status"] == "discrepancy" for r in rows) > 0
    _pane_pick(page, "chapter", "6")
    both = page.locator("table#ledger tbody tr").count()
    assert both == sum(r["status"] == "discrepancy" and r["chapter"] == "6" for r in rows) > 0
    long = next(r for r in rows if r["chapter"] == "6" and r["status"] == "discrepancy" and len(r["note"]) > 90)
    row = page.locator("table#ledger tbody tr", has_text=long["id"])
    assert row.locator("details").count() == 1 and not row.locator("details").get_attribute("open"), "long notes fold"
    _redrawn(page, lambda: page.locator("div.dt-search input").fill(long["id"]))
    assert page.locator("table#ledger tbody tr").count() == 1
    assert not page.errors, page.errors


@needs_browser
def test_ledger_sorts_by_a_column(site, page):
    page.goto(site + "ledger.html")
    page.wait_for_selector("table#ledger.dataTable tbody tr")      # DataTables has taken the table over
    header = page.locator("table#ledger th", has_text="error [%]")
    # each click is waited for until the header says it is sorted that way: on a loaded machine a second click
    # sent before the first had been handled left the table ascending (an empty error first)
    for way in ("ascending", "descending"):
        header.click()
        page.wait_for_function(f"""() => [...document.querySelectorAll('table#ledger th')].some(
            th => th.innerText.includes('error [%]') && th.getAttribute('aria-sort') === '{way}')""", timeout=30_000)
    first = page.locator("table#ledger tbody tr").first.locator("td").nth(7).inner_text()
    errors = [float(r["rel_error"]) * 100 for r in _ledger_counts() if r["rel_error"]]
    assert float(first) == pytest.approx(max(errors), rel=1e-2)


@needs_browser
def test_a_claim_link_lands_on_the_cell_that_records_it(site, page):
    claim = next(r for r in _ledger_counts() if r["chapter"] == "6" and r["status"] == "discrepancy")
    page.goto(site + "ledger.html")
    page.locator("table#ledger a", has_text=claim["id"]).first.click()
    page.wait_for_url("**/chapters/*.html#claim-*")      # the new page, loaded (its own load, not the ledger's)
    assert "/chapters/06_pole_placement.html#claim-" in page.url, page.url
    anchor = f"claim-{claim['id']}"
    assert _in_view(page, anchor), f"{anchor} is not on screen at {page.url}"
    code = page.evaluate("""id => { const cell = document.getElementById(id).closest('.cell');
        return cell ? cell.querySelector('.cell_input').innerText : null; }""", anchor)
    assert code and "claim" in code, "the anchor is not under a code cell that records claims"
    row = page.locator(f"[id='{anchor}']")
    assert row.evaluate("e => e.tagName") == "TR" and row.is_visible(), "the claim's row must show, its fold open"
    assert claim["id"] in row.inner_text() and "rgo-target" in row.get_attribute("class"), "and be highlighted"
    assert not page.errors, page.errors


@needs_browser
def test_a_gallery_thumbnail_opens_its_chapter_at_the_figure(site, page):
    page.goto(site + "gallery.html")
    link = page.locator("figure.rgo-thumb a[href*='#fig-4-26']").first
    link.click()
    page.wait_for_url("**/chapters/*.html#fig-*")
    assert page.url.endswith("chapters/04c_leg_pendulum.html#fig-4-26"), page.url
    assert _in_view(page, "fig-4-26")
    assert page.evaluate("""() => { const p = document.getElementById('fig-4-26');
        const img = p.closest('.cell_output').querySelector('img'); return img && img.naturalWidth > 100; }""")
    assert not page.errors, page.errors


@pytest.fixture
def phone(chromium):
    """A phone's page (390 x 844 CSS pixels, touch, the mobile viewport)."""
    ctx = chromium.new_context(viewport={"width": 390, "height": 844}, is_mobile=True, has_touch=True)
    pg = ctx.new_page()
    yield pg
    ctx.close()


#: the key columns' headers, left to right, with their edges (the ones shown)
SHOWN_HEADERS = """() => [...document.querySelectorAll('#ledger thead th')].filter(th => th.offsetParent !== null)
    .map(th => { const r = th.getBoundingClientRect(); return [th.innerText.trim(), r.left, r.right]; })"""


@needs_browser
def test_a_phone_reads_a_chapter_and_the_ledgers_key_columns_without_sideways_scrolling(site, phone):
    """At 390 px: a chapter page does not scroll sideways; the ledger shows each claim's id, the thesis's and the
    reproduced value and the status inside the screen, and its button brings every other column."""
    phone.goto(site + "chapters/06_pole_placement.html")
    phone.wait_for_load_state("load")
    assert phone.evaluate("() => document.documentElement.scrollWidth") <= 390, "the chapter page scrolls sideways"
    phone.goto(site + "ledger.html")
    phone.wait_for_selector("#ledger tbody tr")
    assert phone.evaluate("() => document.documentElement.scrollWidth") <= 390, "the ledger page scrolls sideways"
    shown = phone.evaluate(SHOWN_HEADERS)
    assert [h[0] for h in shown] == ["claim", "thesis", "reproduced", "status"], shown
    assert shown[0][1] >= 0 and shown[-1][2] <= 390, f"a key column lies off the screen: {shown}"
    first = phone.locator("#ledger tbody tr").first
    assert first.locator("td a").first.is_visible() and first.locator("td:visible").count() == 4
    button = phone.get_by_role("button", name="All 14 columns")
    button.click()
    assert len(phone.evaluate(SHOWN_HEADERS)) == 14 and button.get_attribute("aria-pressed") == "true"
    assert phone.evaluate("() => document.documentElement.scrollWidth") <= 390, "the full table pushes the page"


def test_chapter_8_on_the_heat_exchanger_has_a_page_that_says_its_model_does_not_validate():
    """The book's second run of Chapter 8 (issue 44): a page of its own, titled as such, on the heat exchanger, saying
    plainly that its linear model is not validated and which tests fail; its live link opens the chapter itself."""
    page = BOOK / "chapters" / "08_your_recording-exchanger.html"
    text = re.sub(r"<[^>]+>", " ", page.read_text(encoding="utf-8"))
    assert "Chapter 8, run again" in text and "heat exchanger" in text and "exchanger.csv" in text
    assert "does not validate" in text and "is NOT validated" in text and "below 70 %" in text
    assert "lite/notebooks/index.html?path=chapters/08_your_recording.ipynb" in page.read_text(encoding="utf-8")
    arm = re.sub(r"<[^>]+>", " ", (BOOK / "chapters" / "08_your_recording.html").read_text(encoding="utf-8"))
    assert "robot-arm.csv" in arm and "exchanger.csv" not in arm


def test_the_ledger_table_is_built_without_a_warning():
    """``make html`` prints no warning of itables': the ledger table's row colours use a DataTables option
    (``createdRow``) that itables passes on without documenting, and warned about at every build."""
    import warnings

    from rgo.workbook import book
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert 'id="ledger"' in book.ledger_table(BUILD, {})


def test_the_ledger_page_and_the_report_define_every_status_and_basis_where_they_count_them():
    """The ledger's page and the reviewer's report say what each status and each basis means (``ledger``'s own
    definitions, the ones the verdicts are made by), beside the counts; and every status and basis the ledger
    uses is one of those defined."""
    from rgo.workbook import ledger
    page = re.sub(r"<[^>]+>", "", (BOOK / "ledger.html").read_text(encoding="utf-8"))
    page = " ".join(html.unescape(page).replace("\u2019", "'").replace("\u201c", '"').replace("\u201d", '"').split())
    report = " ".join((BUILD / "REPRODUCING.md").read_text(encoding="utf-8").replace("**", "").split())
    for name, meaning in {**ledger.STATUS_MEANINGS, **ledger.BASIS_MEANINGS}.items():
        said = " ".join(f"{name}: {meaning}".replace("`", "").split())
        assert said in page.replace("`", ""), f"the ledger page does not define {name!r}"
        assert said in report.replace("`", ""), f"REPRODUCING.md does not define {name!r}"
    rows = ledger.read(BUILD / "ledger.csv")
    assert {r["status"] for r in rows} <= set(ledger.STATUS_MEANINGS)
    assert {r["basis"].split(":")[0] for r in rows} <= set(ledger.BASIS_MEANINGS)
