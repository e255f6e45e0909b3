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
    with pytest.raises(ClaimError, match="expected a discrepancy, but it reproduces"):
        L.claim("3.13-buckling-safety-factor", reproduced=41.2, expect="discrepancy", note="x")
    c = L.claim("3.13-buckling-safety-factor", reproduced=12.5, expect="discrepancy", note="keying slip")
    assert c.status == "discrepancy" and c.rel_error == pytest.approx(1 - 12.5 / 41)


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
    assert L.claim("my-own", thesis=3.0, reproduced=3.0, rel_tol=1e-3, source="eq 9.9").status == "reproduced"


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
    assert "| 3 | 1 | 0 | 0 | 1 |" in md and "| **all** | 2 | 0 | 0 | 2 |" in md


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
