// The workbook's tables of claims (the ledger page and the reviewer's report): each table whose header has an
// "id" or "claim" column gets a search box, a chapter and a status filter (when it has those columns), sorting by
// any column (click its header), statuses in colour, and claim ids linked to the cell that records them
// (window.RGO_CLAIMS, written by rgo.workbook.book: claim id -> page#anchor, relative to the book's root).
(function () {
  "use strict";

  function cellText(row, i) {
    return row.cells[i] ? row.cells[i].textContent.trim() : "";
  }

  function asNumber(text) {
    var t = text.replace(/[%\s]/g, "").replace(/[^0-9eE+\-.].*$/, "");
    return t === "" || isNaN(Number(t)) ? null : Number(t);
  }

  function rootPrefix() {
    // the book's root relative to this page (Sphinx writes it on the html element)
    var root = document.documentElement.getAttribute("data-content_root");
    return root || "";
  }

  function enhance(table, n) {
    if (table.id === "ledger") return;      // the ledger page's table is itables' (DataTables): it does all this

    var head = table.tHead ? table.tHead.rows[0] : table.rows[0];
    if (!head) return;
    var names = Array.prototype.map.call(head.cells, function (c) { return c.textContent.trim().toLowerCase(); });
    var idCol = names.indexOf("id") >= 0 ? names.indexOf("id") : names.indexOf("claim");
    if (idCol < 0) return;
    var statusCol = names.indexOf("status");
    var chapterCol = names.indexOf("chapter");
    var body = table.tBodies[0];
    var rows = Array.prototype.filter.call(body.rows, function (r) { return r !== head; });
    var claims = window.RGO_CLAIMS || {};
    var root = rootPrefix();

    rows.forEach(function (r) {
      if (statusCol >= 0) r.classList.add("rgo-" + cellText(r, statusCol).trim().replace(/\s+/g, "-"));
      var idCell = r.cells[idCol];
      var id = cellText(r, idCol);
      if (idCell && claims[id] && !idCell.querySelector("a")) {
        var a = document.createElement("a");
        a.href = root + claims[id];
        a.textContent = id;
        a.className = "rgo-claim-link";
        idCell.textContent = "";
        idCell.appendChild(a);
      }
    });

    var bar = document.createElement("div");
    bar.className = "rgo-filters";
    var search = document.createElement("input");
    search.type = "search";
    search.placeholder = "search the claims";
    search.className = "rgo-search";
    search.setAttribute("aria-label", "search the claims");
    bar.appendChild(search);

    function select(label, col) {
      if (col < 0) return null;
      var values = [];
      rows.forEach(function (r) {
        var v = cellText(r, col);
        if (values.indexOf(v) < 0) values.push(v);
      });
      values.sort(function (a, b) { return a.localeCompare(b, undefined, { numeric: true }); });
      var s = document.createElement("select");
      s.className = "rgo-filter-" + label;
      s.setAttribute("aria-label", label);
      var all = document.createElement("option");
      all.value = "";
      all.textContent = "every " + label;
      s.appendChild(all);
      values.forEach(function (v) {
        var o = document.createElement("option");
        o.value = v;
        o.textContent = v;
        s.appendChild(o);
      });
      bar.appendChild(s);
      return s;
    }
    var chapterSel = select("chapter", chapterCol);
    var statusSel = select("status", statusCol);
    var count = document.createElement("span");
    count.className = "rgo-count";
    bar.appendChild(count);
    table.parentNode.insertBefore(bar, table);

    function apply() {
      var q = search.value.trim().toLowerCase();
      var shown = 0;
      rows.forEach(function (r) {
        var ok = (!q || r.textContent.toLowerCase().indexOf(q) >= 0) &&
          (!chapterSel || !chapterSel.value || cellText(r, chapterCol) === chapterSel.value) &&
          (!statusSel || !statusSel.value || cellText(r, statusCol) === statusSel.value);
        r.style.display = ok ? "" : "none";
        if (ok) shown += 1;
      });
      count.textContent = shown + " of " + rows.length + " claims";
      table.setAttribute("data-shown", String(shown));
    }
    [search, chapterSel, statusSel].forEach(function (el) {
      if (el) el.addEventListener("input", apply);
    });

    Array.prototype.forEach.call(head.cells, function (th, i) {
      th.classList.add("rgo-sortable");
      th.title = "sort by this column";
      th.addEventListener("click", function () {
        var dir = th.getAttribute("data-sort") === "asc" ? -1 : 1;
        Array.prototype.forEach.call(head.cells, function (o) { o.removeAttribute("data-sort"); });
        th.setAttribute("data-sort", dir === 1 ? "asc" : "desc");
        rows.sort(function (a, b) {
          var x = cellText(a, i), y = cellText(b, i);
          var nx = asNumber(x), ny = asNumber(y);
          if (nx !== null && ny !== null) return dir * (nx - ny);
          return dir * x.localeCompare(y, undefined, { numeric: true });
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
    table.classList.add("rgo-enhanced");
    table.setAttribute("data-rgo-table", String(n));
    apply();
  }

  // a link to a claim (#claim-<id>) names its row in the folded list under the cell that records it: open the
  // fold, highlight the row and bring it into view
  function showTarget() {
    var id = decodeURIComponent(window.location.hash.slice(1));
    var target = id && document.getElementById(id);
    if (!target) return;
    for (var d = target.closest("details"); d; d = d.parentElement && d.parentElement.closest("details")) d.open = true;
    var old = document.querySelectorAll(".rgo-target");
    Array.prototype.forEach.call(old, function (e) { e.classList.remove("rgo-target"); });
    target.classList.add("rgo-target");
    target.scrollIntoView({ block: "center" });
  }

  // Sphinx's search shows a snippet of each page found, taken from the page's [role=main], which in the book
  // theme also holds the theme's controls ("Settings", "Light", "Dark", the download and full-screen buttons):
  // take it from the article alone
  function searchArticlesOnly() {
    // searchtools.js declares it with const: a global binding, not a property of window
    var S = typeof Search !== "undefined" ? Search : null;   // eslint-disable-line no-undef
    if (!S || !S.htmlToText || S.htmlToText.rgo) return;
    var original = S.htmlToText;
    S.htmlToText = function (htmlString, anchor) {
      var doc = new DOMParser().parseFromString(htmlString, "text/html");
      var article = doc.querySelector("article.bd-article");
      if (!article) return original.call(S, htmlString, anchor);
      [".headerlink", "script", "style"].forEach(function (q) {
        Array.prototype.forEach.call(article.querySelectorAll(q), function (e) { e.remove(); });
      });
      var block = anchor ? article.querySelector(anchor) : null;
      return (block || article).textContent;
    };
    S.htmlToText.rgo = true;
  }
  searchArticlesOnly();

  function run() {
    searchArticlesOnly();
    Array.prototype.forEach.call(document.querySelectorAll("article table, main table"), enhance);
    showTarget();
  }
  window.addEventListener("hashchange", showTarget);
  if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", run);
  else run();
})();
