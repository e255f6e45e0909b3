"""The claims ledger: statuses, refusals, and a deterministic gather."""
import csv

import numpy as np
import pytest

from rgo import data
from rgo.workbook import ledger
from rgo.workbook.ledger import ClaimError, Ledger


@pytest.fixture
def L(tmp_path):
    return Ledger("99_test", chapter=3, output_dir=tmp_path)


def test_reproduced_within_printed_precision(L):
    c = L.claim("3.13-mechanical-ratio", reproduced=278.125)
    assert c.status == "reproduced" and c.thesis_value == 278 and c.source.startswith("§3.13")


def test_expected_reproduction_that_fails_raises(L):
    with pytest.raises(ClaimError, match="expected to reproduce"):
        L.claim("3.13-mechanical-ratio", reproduced=281.25)


def test_discrepancy_needs_a_note_and_must_really_differ(L):
    with pytest.raises(ClaimError, match="needs a note"):
        L.claim("3.13-buckling-safety-factor", reproduced=12.5, expect="discrepancy")
    with pytest.raises(ClaimError, match="needs its cause category"):
        L.claim("3.13-buckling-safety-factor", reproduced=12.5, expect="discrepancy", note="keying slip")
    with pytest.raises(ClaimError, match="cause must be one of"):
        L.claim("3.13-buckling-safety-factor", reproduced=12.5, expect="discrepancy", note="x", cause="typo")
    with pytest.raises(ClaimError, match="expected a discrepancy, but it reproduces"):
        L.claim("3.13-buckling-safety-factor", reproduced=41.2, expect="discrepancy", note="x", cause="unknown")
    c = L.claim("3.13-buckling-safety-factor", reproduced=12.5, expect="discrepancy", note="keying slip",
                cause="arithmetic")
    assert c.status == "discrepancy" and c.rel_error == pytest.approx(1 - 12.5 / 41) and c.cause == "arithmetic"
    # a cause belongs to a discrepancy only; a variant run names none
    assert L.claim("3.13-mechanical-ratio", reproduced=278.1, cause="unknown").cause == ""
    V = Ledger("demo", chapter=3, output_dir="unused", variant={"x": {"thesis": 1, "given": 2}})
    c = V.claim("3.13-buckling-safety-factor", reproduced=12.5, expect="discrepancy", note="x", cause="arithmetic")
    assert (c.status, c.cause) == ("differs", "")     # the run's values differ; no cause of the thesis's is claimed


def test_unverifiable_needs_no_value_but_a_note(L):
    with pytest.raises(ClaimError, match="needs a note"):
        L.claim("6.7-bandwidth", expect="unverifiable")
    assert L.claim("6.7-bandwidth", expect="unverifiable", note="a choice").status == "unverifiable"


@pytest.mark.parametrize("bad", ["12", None, float("nan"), np.inf, [1.0], True])
def test_non_numeric_reproduced_value_refused(L, bad):
    with pytest.raises(ClaimError, match="reproduced value|no reproduced value"):
        L.claim("3.13-mechanical-ratio", reproduced=bad)


def test_claim_without_source_refused(L):
    with pytest.raises(ClaimError, match="needs a source"):
        L.claim("my-own", thesis=3.0, reproduced=3.0, rel_tol=1e-3)
    with pytest.raises(ClaimError, match="needs a source"):
        L.claim("my-own", thesis=3.0, reproduced=3.0, rel_tol=1e-3, source="  ")
    # a plain number has no printed digits: agreeing within a stated tolerance is all it can do
    assert L.claim("my-own", thesis=3.0, reproduced=3.0, rel_tol=1e-3, source="eq 9.9",
                   note="my own number").status == "approximate"


def test_non_numeric_thesis_value_refused(L):
    with pytest.raises(ClaimError, match="thesis value must be a real number"):
        L.claim("x", thesis="574.5", reproduced=574.5, rel_tol=1e-3, source="§3.13")


def test_plain_thesis_number_needs_a_tolerance(L):
    with pytest.raises(ClaimError, match="give rel_tol or abs_tol"):
        L.claim("x", thesis=1.0, reproduced=1.0, source="s")


def test_unknown_id_and_duplicates_and_bad_expect(L):
    with pytest.raises(ClaimError, match="no printed value with id 'nope'"):
        L.claim("nope", reproduced=1.0)
    L.claim("3.13-screw-speed-limit", reproduced=6000.0)
    with pytest.raises(ClaimError, match="recorded twice"):
        L.claim("3.13-screw-speed-limit", reproduced=6000.0)
    with pytest.raises(ClaimError, match="expect must be one of"):
        L.claim("3.13-rho", reproduced=1.0, expect="ok")
    with pytest.raises(ClaimError, match="rel_tol must be a positive number"):
        L.claim("3.13-theoretical-efficiency", reproduced=0.91, rel_tol=-1)


def test_table_cell_as_thesis_value(L):
    v = data.cell("table_3_2", "hip_torque_Nm", lever_radius_mm=50)
    c = L.claim("t32", thesis=v, reproduced=31.24)
    assert c.status == "reproduced" and "Table 3.2" in c.source and c.unit == "N m"


def test_save_and_gather_are_order_independent(tmp_path):
    a = Ledger("03_a", chapter=3, output_dir=tmp_path)
    a.claim("3.13-mechanical-ratio", reproduced=278.1)
    b = Ledger("04a_b", chapter=4, output_dir=tmp_path)
    b.claim("3.13-screw-speed-limit", reproduced=6000.0)
    pa, pb = a.save(), b.save()
    rows1 = ledger.gather([pa, pb], tmp_path / "l1.csv", tmp_path / "l1.md")
    rows2 = ledger.gather([pb, pa], tmp_path / "l2.csv", tmp_path / "l2.md")
    assert rows1 == rows2 and (tmp_path / "l1.csv").read_bytes() == (tmp_path / "l2.csv").read_bytes()
    header = next(csv.reader(open(tmp_path / "l1.csv")))
    assert header[:10] == ["id", "chapter", "source", "quantity", "unit", "thesis_value", "reproduced_value",
                           "rel_error", "tolerance", "status"]
    md = (tmp_path / "l1.md").read_text()
    assert "| chapter | reproduced | approximate | discrepancy | unverifiable | input | total |" in md
    assert "| 3 | 1 | 0 | 0 | 0 | 0 | 1 |" in md and "| **all** | 2 | 0 | 0 | 0 | 0 | 2 |" in md
    assert header[10:12] == ["basis", "cause"] and rows1[0]["basis"] == "printed"


def test_gather_refuses_an_id_in_two_parts(tmp_path):
    for name in ("03_a", "03_b"):
        lg = Ledger(name, chapter=3, output_dir=tmp_path)
        lg.claim("3.13-mechanical-ratio", reproduced=278.1)
        lg.save()
    with pytest.raises(ClaimError, match="appears in both"):
        ledger.gather(sorted((tmp_path / "ledger.d").glob("*.csv")), tmp_path / "l.csv", tmp_path / "l.md")


def test_empty_ledger_not_saved(tmp_path):
    with pytest.raises(ClaimError, match="no claims"):
        Ledger("x", chapter=3, output_dir=tmp_path).save()


def test_a_wider_tolerance_makes_a_claim_approximate_and_needs_its_reason(L):
    """The printed precision is tried first: within it a claim is reproduced, whatever wider tolerance it was
    given; outside it and inside the wider one it is approximate, counted apart, and must say why."""
    v = data.Printed("47.7", source="Table 9.9", unit="deg")          # printed to 0.1: half a unit 0.05
    assert L.claim("a", thesis=v, reproduced=47.74, abs_tol=0.5).status == "reproduced"
    with pytest.raises(ClaimError, match="give the reason in a note"):
        L.claim("b", thesis=v, reproduced=47.9, abs_tol=0.5)
    c = L.claim("c", thesis=v, reproduced=47.9, abs_tol=0.5, note="read off a plot")
    assert c.status == "approximate" and "wider" in c.tolerance
    assert L.claim("d", thesis=v, reproduced=48.5, abs_tol=0.5, expect="discrepancy", note="x",
                   cause="unknown").status == "discrepancy"
    with pytest.raises(ClaimError, match="expected to reproduce"):
        L.claim("e", thesis=v, reproduced=48.5, abs_tol=0.5, note="read off a plot")


def test_the_rounding_of_the_inputs_widens_what_reproduces(L):
    """A value whose printed inputs are rounded carries their spread: it reproduces when its interval overlaps the
    printed value's, and is a discrepancy only outside both."""
    v = data.Printed("0.7906", source="Table 9.9")                    # half a unit: 0.00005
    assert L.claim("z1", thesis=v, reproduced=0.7912, spread=0.001).status == "reproduced"
    assert "0.001 (rounding of the printed inputs)" in L.claims[-1].tolerance
    with pytest.raises(ClaimError, match="expected to reproduce"):
        L.claim("z2", thesis=v, reproduced=0.7912, spread=0.0005)
    with pytest.raises(ClaimError, match="spread must be a finite number >= 0"):
        L.claim("z3", thesis=v, reproduced=0.79, spread=-1.0)
    # the same test for a notebook that writes its expectation from the numbers: by hand, 0.7906 +- 0.00005
    assert [ledger.outside(x, v, w) for x, w in ((0.79065, 0.0), (0.7907, 0.0), (0.7912, 0.00055), (0.7912, 0.0005))] \
        == [False, True, False, True]
    # a spread of 0 says the inputs are exact; none given claims nothing about them
    assert L.claim("z4", thesis=v, reproduced=0.79058, spread=0.0).tolerance == "5e-05 (printed precision) (inputs exact)"
    assert L.claim("z5", thesis=v, reproduced=0.79058).tolerance == "5e-05 (printed precision)"


def test_an_input_is_listed_with_what_uses_it_and_every_claim_names_its_basis(L):
    v = data.Printed("2.1293", source="Table 9.9")
    with pytest.raises(ClaimError, match="needs a note"):
        L.claim("i1", thesis=v, reproduced=2.1293, expect="input")
    c = L.claim("i2", thesis=v, reproduced=2.1293, expect="input", note="the reconstruction is fitted to it",
                basis="reconstruction: a model refitted to it")
    assert (c.status, c.reproduced_value, c.basis) == ("input", 2.1293, "reconstruction: a model refitted to it")
    for bad in ("synthetic", "measured: x", "reconstruction:  ", 3):
        with pytest.raises(ClaimError, match="basis must be"):
            L.claim("i3", thesis=v, reproduced=2.1293, basis=bad)
    L.basis = "synthetic: data/synthetic/x.csv"
    assert L.claim("i4", thesis=v, reproduced=2.1293).basis == "synthetic: data/synthetic/x.csv"


def test_input_spread_is_the_first_order_bound_over_the_rounding_box():
    """Against the exact bound of a bilinear function (|y| hx + |x| hy + hx hy at a corner) and a brute-force search
    of the box's corners for a nonlinear one."""
    import itertools
    x, y = data.Printed("1.25", source="s"), data.Printed("-0.50", source="s")
    got = ledger.input_spread(lambda v: v[0] * v[1], [x, y])
    assert got == pytest.approx(0.5 * 0.005 + 1.25 * 0.005, rel=1e-9)   # one at a time: the hx*hy term is second order
    f = lambda v: np.array([v[0] / (v[1] + 2.0), np.exp(v[0] - v[1])])   # noqa: E731
    h = np.array([0.0005, 0.0005])
    got = ledger.input_spread(f, [0.3, 0.1], half_units=h)
    corners = [np.abs(f(np.array([0.3, 0.1]) + np.array(s) * h) - f(np.array([0.3, 0.1])))
               for s in itertools.product((-1, 1), repeat=2)]
    assert np.allclose(got, np.max(corners, axis=0), rtol=1e-3)
    # both moves count: a function that moves one way only (a kink at the printed value)
    assert ledger.input_spread(lambda v: min(v[0], 0.0), [0.0], half_units=[0.01]) == pytest.approx(0.01)
    assert ledger.input_spread(lambda v: max(v[0], 0.0), [0.0], half_units=[0.01]) == pytest.approx(0.01)
    with pytest.raises(ValueError, match="give half_units"):
        ledger.input_spread(f, [0.3, 0.1])
    with pytest.raises(ValueError, match="inputs\\[1\\] must be a finite number"):
        ledger.input_spread(f, [0.3, float("nan")], half_units=h)


def test_named_spread_moves_each_printed_input_by_its_own_half_unit():
    """By hand: d(k * sum(xs)) = sum(xs) hk + k sum(hx), each term from the input's own printed digits."""
    k = data.Printed("2.00", source="s")                          # half unit 0.005
    xs = [data.Printed("1.5", source="s"), data.Printed("30", source="s")]    # 0.05 and 0.5
    got = ledger.named_spread(lambda k, xs: k * xs.sum(), k=k, xs=xs)
    assert got == pytest.approx(31.5 * 0.005 + 2.0 * (0.05 + 0.5), rel=1e-9)
    seen = []
    ledger.named_spread(lambda k, xs: seen.append((type(k), xs.shape)) or 0.0, k=k, xs=xs)
    assert seen[0] == (float, (2,)), "a Printed arrives as a float, a column as an array"
    with pytest.raises(ValueError, match="xs must be printed numbers"):
        ledger.named_spread(lambda k, xs: k, k=k, xs=[1.5, 30.0])
    with pytest.raises(ValueError, match="xs must hold at least one"):
        ledger.named_spread(lambda k, xs: k, k=k, xs=[])
    with pytest.raises(ValueError, match="at least one printed input"):
        ledger.named_spread(lambda: 0.0)


def test_a_printed_column_keeps_each_cells_digits():
    """Table 4.4 as transcribed: 70.60 keeps its trailing zero (half unit 0.005), 143.6 has one decimal."""
    speeds = data.column("table_4_4", "speed_rad_s")
    assert [float(v) for v in speeds[:2]] == [70.6, 143.6]
    assert [v.half_ulp for v in speeds[:2]] == pytest.approx([0.005, 0.05])
    assert speeds[1].source == "Table 4.4 (OCR line 850)" and speeds[1].unit == "rad/s"
    with pytest.raises(KeyError, match="no column 'speed'"):
        data.column("table_4_4", "speed")


def test_the_report_lists_the_figures_on_synthetic_data_or_simulations_in_the_thesiss_order(tmp_path):
    import json

    from rgo.workbook import report
    figs = {"5.18": ("SYNTHETIC", "Fig 5.18: data against model 1\na consistency check, not a validation: SYNTHETIC x"),
            "5.2": ("SYNTHETIC", "Fig 5.2: PRBS input"), "7.x1": ("SIMULATION", "Fig 7.x1: legs"),
            "6.4": ("", "Fig 6.4: B H / T")}
    (tmp_path / "figures").mkdir()
    for n, (kind, title) in figs.items():
        stem = tmp_path / "figures" / f"fig_{n.replace('.', '_')}"
        stem.with_suffix(".json").write_text(json.dumps(
            {"number": n, "notebook": "nb", "title": title, "kind": kind}), encoding="utf-8")
        stem.with_suffix(".png").write_bytes(b"")
    items = report.figures_on_synthetic(tmp_path)
    assert items == ["- Fig 5.2 (nb, synthetic): PRBS input",
                     "- Fig 5.18 (nb, synthetic; **a consistency check**): data against model 1",
                     "- Fig 7.x1 (nb, simulation): legs"]
    row = {"id": "x", "chapter": "6", "source": "§6.7 (OCR line 1)", "unit": "-", "thesis_value": "3.37",
           "reproduced_value": "3.707", "tolerance": "0.005 (printed precision)", "status": "discrepancy",
           "basis": "printed", "cause": "arithmetic", "note": "n"}
    rows = [dict(row, id=c, finding=c) for c in {c for _, cs in report.FINDINGS for c in cs}]
    text = report.render(rows, items)
    assert "## Figures drawn from synthetic data or simulations" in text and items[1] in text
    assert "## Figures drawn" not in report.render(rows)


def test_a_finding_cannot_outlive_its_evidence_and_chapters_come_from_the_sources():
    """The report's key findings name discrepancies: a finding whose claim reproduces (or is gone) stops the report;
    claims are counted by the thesis chapter their source cites, not by the notebook that records them."""
    from rgo.workbook import report
    row = {"id": "x", "source": "§6.7 (OCR line 1)", "unit": "-", "thesis_value": "3.37", "reproduced_value": "3.707",
           "status": "discrepancy"}
    ids = {c for _, cs in report.FINDINGS for c in cs}
    rows = [dict(row, id=c) for c in ids]
    assert len(report.findings(rows)) == len(report.FINDINGS)
    first = report.FINDINGS[0][1][0]
    with pytest.raises(ValueError, match=f"not discrepancies in the ledger: \\['{first}'\\]"):
        report.findings([dict(r, status="reproduced") if r["id"] == first else r for r in rows])
    with pytest.raises(ValueError, match="not discrepancies"):
        report.findings(rows[1:])                  # every row is a finding's: one gone stops the report
    table = report.per_chapter([dict(row, source="Table 3.1 row 3"), dict(row, source="eq 4.33", status="input"),
                                dict(row, source="a data sheet")])
    assert table[2].startswith("| 3 | 0 | 0 | 1 | 0 | 0 | 1 |") and table[3].startswith("| 4 | 0 | 0 | 0 | 0 | 1 | 1 |")
    assert table[4].startswith("| other |")


def test_a_discrepancy_names_its_finding_and_nothing_else_does(tmp_path):
    """A discrepancy's finding is its own id unless it names the claim where its error starts; a claim that is not
    expected to differ cannot name one; gathering refuses a finding that names no discrepancy starting one."""
    L = ledger.Ledger("demo", chapter=3, output_dir=tmp_path)
    a = L.claim("3.13-screw-speed-limit", reproduced=5000.0, expect="discrepancy", cause="unknown", note="n")
    b = L.claim("3.13-mechanical-ratio", reproduced=300.0, expect="discrepancy", cause="unknown", note="n",
                finding="3.13-screw-speed-limit")
    assert (a.finding, b.finding) == ("3.13-screw-speed-limit", "3.13-screw-speed-limit")
    assert a.row()["finding"] == "3.13-screw-speed-limit" and ledger.COLUMNS[-1] == "finding"
    with pytest.raises(ledger.ClaimError, match="only a discrepancy belongs to a finding"):
        L.claim("3.13-nut-stroke", reproduced=43.0, finding="3.13-screw-speed-limit")
    with pytest.raises(ledger.ClaimError, match="finding must be the id"):
        L.claim("3.13-nut-stroke", reproduced=40.0, expect="discrepancy", cause="unknown", note="n", finding="a b")
    part = L.save()
    ledger.gather([part], tmp_path / "l.csv", tmp_path / "l.md")
    rows = ledger.read(part)
    rows[0]["finding"] = "3.13-mechanical-ratio"          # a points at b, which points back at a
    with pytest.raises(ledger.ClaimError, match="is not a discrepancy that starts a finding"):
        ledger.check_findings(rows)
