"""``make html``: the index page of the HTML book, built from the notebooks' file names.

No list of chapters is kept by hand: the chapter-ordered notebook names
(``03_mechanics.ipynb``, ``04a_...``) give the order, each notebook's first
heading gives its title, and the figures and tables are found in the build
folder by their thesis numbers.
"""

from __future__ import annotations

import argparse
import html
import re
import sys
from pathlib import Path

_NB = re.compile(r"^(\d\d)([a-z]?)_(.+)\.ipynb$")


def chapters(notebook_dir) -> list[dict]:
    """List the chapter notebooks in order with their titles.

    Examples
    --------
    >>> from rgo import data
    >>> [c["stem"] for c in chapters(data.root().parent / "notebooks")][:1]
    ['03_mechanics']
    """
    import nbformat
    out = []
    for p in sorted(Path(notebook_dir).glob("*.ipynb")):
        m = _NB.match(p.name)
        if not m:
            continue
        nb = nbformat.read(p, as_version=4)
        first = next((c.source for c in nb.cells if c.cell_type == "markdown"), "")
        title = next((l.lstrip("# ").strip() for l in first.splitlines() if l.startswith("#")), p.stem)
        out.append({"stem": p.stem, "chapter": int(m.group(1)), "title": title})
    return out


def _key(name: str):
    parts = re.split(r"[_.]", name)
    return [(0, int(x), "") if x.isdigit() else (1, 0, x) for x in parts]


def index_html(build) -> str:
    build = Path(build)
    from . import data
    nb_dir = data.root().parent / "notebooks"
    e = html.escape
    li = []
    for c in chapters(nb_dir):
        li.append(f'<li><a href="{e(c["stem"])}.html">{e(c["title"])}</a> <small>({e(c["stem"])}.ipynb)</small></li>')
    figs = sorted((build / "figures").glob("*.png"), key=lambda p: _key(p.stem))
    tabs = sorted((build / "tables").glob("*.csv"), key=lambda p: _key(p.stem))
    kit_li = ""
    for c in chapters(nb_dir / "exercises"):
        what = "explorer" if "explorer" in c["stem"] else "exercise"
        kit_li += f'<li><a href="exercises/{e(c["stem"])}.html">{e(c["title"])}</a> <small>({what}; student version)</small></li>'
    fig_li = "".join(f'<li><a href="../figures/{e(p.name)}">{e(p.stem)}</a>'
                     + (f' (<a href="../figures/{e(p.stem)}.svg">svg</a>)' if p.with_suffix(".svg").is_file() else "")
                     + "</li>" for p in figs)
    tab_li = "".join(f'<li><a href="../tables/{e(p.name)}">{e(p.stem)}</a></li>' for p in tabs)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>Powered RGO thesis workbook</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}} table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:2px 6px;font-size:90%}}</style></head><body>
<h1>Powered RGO thesis workbook</h1>
<p>A chapter-by-chapter reproduction of <em>Design and implementation of a control system for a powered reciprocating
gait orthosis</em> (PhD thesis, University of Salford, 1997).</p>
<h2>Chapters</h2><ol>{''.join(li)}</ol>
<h2>Claims ledger and reviewer's report</h2><p><a href="ledger.html">ledger (table)</a> · <a href="../ledger.csv">ledger.csv</a> ·
<a href="../ledger.md">ledger.md</a> · <a href="reproducing.html">the reviewer's report</a> (<a href="../REPRODUCING.md">REPRODUCING.md</a>)</p>
<h2>Course kit</h2><ul>{kit_li}</ul>
<h2>API reference</h2><p><a href="api.html">the rgo package, from its docstrings</a></p>
<h2>Figures</h2><ul>{fig_li}</ul>
<h2>Tables</h2><ul>{tab_li}</ul>
</body></html>
"""


def write(build) -> Path:
    """Write ``<build>/html/index.html`` and ``<build>/html/ledger.html``."""
    import pandas as pd
    build = Path(build)
    out = build / "html"
    out.mkdir(parents=True, exist_ok=True)
    (out / "index.html").write_text(index_html(build), encoding="utf-8")
    ledger = build / "ledger.csv"
    if ledger.is_file():
        df = pd.read_csv(ledger, dtype=str, keep_default_na=False)
        (out / "ledger.html").write_text(
            "<!DOCTYPE html><html><head><meta charset='utf-8'><title>Claims ledger</title></head><body>"
            "<h1>Claims ledger</h1>" + df.to_html(index=False, escape=True) + "</body></html>", encoding="utf-8")
    (out / "api.html").write_text(api_html(), encoding="utf-8")
    report = build / "REPRODUCING.md"
    if report.is_file():
        (out / "reproducing.html").write_text(
            "<!DOCTYPE html><html><head><meta charset='utf-8'><title>REPRODUCING</title></head><body><pre style='white-space:pre-wrap'>"
            + html.escape(report.read_text(encoding="utf-8")) + "</pre></body></html>", encoding="utf-8")
    return out / "index.html"


def api_html() -> str:
    """An API reference of rgo's public modules and functions, from their docstrings."""
    import importlib
    import inspect
    e = html.escape
    mods = ["data", "ledger", "figures", "notebook", "mechanics", "motor", "driver", "pendulum", "ident", "design",
            "robust", "sim", "sampling", "synthetic", "grade", "explore", "kit", "report", "bench", "book"]
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>rgo API</title>"
             "<style>body{font-family:sans-serif;max-width:60em;margin:2em auto} pre{background:#f6f6f6;padding:6px}</style>"
             "</head><body><h1>rgo API reference</h1><ul>"]
    parts += [f"<li><a href='#{m}'>rgo.{m}</a></li>" for m in mods]
    parts.append("</ul>")
    for m in mods:
        mod = importlib.import_module(f"rgo.{m}")
        parts.append(f"<h2 id='{m}'>rgo.{m}</h2><pre>{e(inspect.getdoc(mod) or '')}</pre>")
        for name, obj in inspect.getmembers(mod):
            if name.startswith("_") or getattr(obj, "__module__", None) != mod.__name__:
                continue
            if inspect.isfunction(obj) or inspect.isclass(obj):
                try:
                    sig = str(inspect.signature(obj))
                except (TypeError, ValueError):
                    sig = ""
                parts.append(f"<h3>{e(name)}{e(sig)}</h3><pre>{e(inspect.getdoc(obj) or '')}</pre>")
    parts.append("</body></html>")
    return "\n".join(parts)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m rgo.book", description=__doc__.splitlines()[0])
    p.add_argument("build", nargs="?", default="build")
    a = p.parse_args(argv)
    print(f"-> {write(a.build)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
