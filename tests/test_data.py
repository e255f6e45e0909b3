"""The transcribed thesis data: every file loads, and bad files are reported by name and line."""
import pytest

from rgo import data


def test_every_thesis_file_loads_and_names_its_source():
    files = sorted((data.root() / "thesis").glob("*.csv"))
    assert len(files) >= 15
    for f in files:
        df = data.read_csv(f)
        assert len(df) > 0
        assert df.attrs["comments"], f"{f.name} has no comment line saying what it is"


@pytest.mark.parametrize("stem", ["table_4_1", "table_4_2", "table_4_3", "table_4_4", "table_4_5", "table_4_7",
                                  "table_4_8", "table_4_9", "table_5_1", "table_5_3", "tables_6_1_to_6_3",
                                  "table_7_1", "table_3_2", "chapter3_inputs", "printed_values"])
def test_required_transcriptions_exist(stem):
    assert data.thesis_table(stem).shape[0] > 0


def test_data_readme_names_every_file():
    readme = (data.root() / "README.md").read_text()
    for f in (data.root() / "thesis").glob("*.csv"):
        assert f.name in readme, f"data/README.md does not describe {f.name}"


def test_table_5_3_rows_are_as_printed():
    t = data.thesis_table("table_5_3")
    assert t.exp.tolist() == [1, 2, 3, 4, 5]
    assert (t.a1 == 1).all()
    # model 1, the design plant of Chapters 6-7
    assert t.loc[0, ["b2", "b3", "b4", "b5"]].tolist() == [0.0743, 0.0285, 0.0291, 0.0432]


def test_missing_file_is_named():
    with pytest.raises(data.DataFileError, match="data/thesis/table_9_9.csv"):
        data.thesis_table("table_9_9")


@pytest.mark.parametrize("content, message", [
    ("# t\na,b\n1,2\n3\n", r"bad.csv line 4: 1 fields, the header has 2"),
    ("# t\na,b\n1,2\n3,x\n", r"bad.csv line 4: column 'b' holds 'x'"),
    ("# t\na,b\n1,\n", r"bad.csv line 3: column 'b' holds ''"),
    ("# t\na,b\n1,nan\n", r"bad.csv line 3: column 'b' holds 'nan', which is not a finite number"),
    ("# only a comment\n", r"bad.csv: no header line"),
    ("a,b\n", r"bad.csv: header but no data rows"),
    ("a,a\n1,2\n", r"bad.csv line 1: duplicated column name"),
])
def test_malformed_file_is_reported_by_name_and_line(tmp_path, content, message):
    f = tmp_path / "bad.csv"
    f.write_text(content)
    with pytest.raises(data.DataFileError, match=message):
        data.read_csv(f, display_name="bad.csv")


def test_malformed_printed_values_reported_by_line(tmp_path, monkeypatch):
    (tmp_path / "thesis").mkdir()
    (tmp_path / "thesis" / "printed_values.csv").write_text(
        "id,chapter,quantity,value,unit,source\nx,3,q,1.5,N,here\ny,3,q,abc,N,here\n")
    monkeypatch.setenv("RGO_DATA", str(tmp_path))
    data._printed_rows.cache_clear()
    try:
        with pytest.raises(data.DataFileError, match=r"printed_values.csv line 3: value 'abc'"):
            data.printed("x")
    finally:
        monkeypatch.delenv("RGO_DATA")
        data._printed_rows.cache_clear()


def test_printed_keeps_digits_for_the_tolerance():
    assert data.printed("3.13-axial-force").half_ulp == pytest.approx(0.05)
    assert data.printed("3.13-buckling-load").half_ulp == pytest.approx(0.5)
    assert data.Printed("85e-7", source="s").half_ulp == pytest.approx(0.5e-7)


def test_cell_needs_exactly_one_row():
    with pytest.raises(KeyError, match="selects 0 rows"):
        data.cell("table_3_2", "hip_torque_Nm", lever_radius_mm=55)
    with pytest.raises(KeyError, match="no column 'torque'"):
        data.cell("table_3_2", "torque", lever_radius_mm=50)


def test_no_data_file_points_outside_the_repository():
    from conftest import ROOT
    for f in sorted((ROOT / "data").rglob("*")):
        if f.is_file():
            text = f.read_text(encoding="utf-8")
            assert "../" not in text and "shared/thesis" not in text, f"{f.relative_to(ROOT)} points outside the repository"


def test_a_file_read_again_is_the_same_until_it_changes_and_a_caller_cannot_change_it(tmp_path):
    """read_csv keeps what it read (the graders read one recording many times): every call gets a frame of its own,
    and a file rewritten is read afresh."""
    import os
    f = tmp_path / "rec.csv"
    f.write_text("# a recording\nt_s,u_V\n0,1.5\n0.04,2.5\n", encoding="utf-8")
    first = data.read_csv(f)
    first.loc[0, "u_V"] = -99.0
    first.attrs["file"] = "changed"
    again = data.read_csv(f)
    assert again["u_V"].tolist() == [1.5, 2.5] and again.attrs["file"] == str(f)
    assert list(again.attrs["lines"]) == [3, 4] and list(again.attrs["comments"]) == ["a recording"]
    f.write_text("t_s,u_V\n0,7\n0.04,8\n0.08,9\n", encoding="utf-8")
    st = f.stat()
    os.utime(f, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))     # a later modification time, however coarse the clock
    assert data.read_csv(f)["u_V"].tolist() == [7.0, 8.0, 9.0]
    assert data.read_csv(f, display_name="mine").attrs["file"] == "mine"
