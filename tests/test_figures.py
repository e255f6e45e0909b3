"""Figures and tables: thesis-numbered names, byte-identical re-runs, units in column names."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from rgo.workbook import figures


def _figure():
    fig, ax = plt.subplots()
    x = np.linspace(0, 1, 50)
    ax.plot(x, np.sin(6 * x), label="a")
    ax.legend()
    ax.set(title="t", xlabel="x [s]")
    return fig


@pytest.mark.parametrize("svg", ["", "1"])
def test_figures_are_byte_identical_on_rerun(tmp_path, monkeypatch, svg):
    monkeypatch.setenv("RGO_SVG", svg)
    a = figures.save_figure(_figure(), "4.27b", tmp_path / "a")
    b = figures.save_figure(_figure(), "4.27b", tmp_path / "b")
    assert [p.name for p in a] == ["fig_4_27b.png"] + ["fig_4_27b.svg"] * (svg == "1") + ["fig_4_27b.json"]
    for pa, pb in zip(a, b):
        assert pa.read_bytes() == pb.read_bytes(), pa.name
    plt.close("all")


@pytest.mark.parametrize("bad", ["3", "fig 3.1", "3.1.2", "", 3.1])
def test_bad_figure_number_refused(tmp_path, bad):
    with pytest.raises(ValueError, match="number must look like"):
        figures.save_figure(_figure(), bad, tmp_path)
    plt.close("all")


def test_table_written_with_units(tmp_path):
    df = pd.DataFrame({"lever radius [mm]": [50.0, 60.0], "hip torque [N m]": [28.7384328, 34.486]})
    p = figures.save_table(df, "3.2", tmp_path)
    assert p.name == "table_3_2.csv"
    assert p.read_text().splitlines()[0] == "lever radius [mm],hip torque [N m]"
    assert figures.save_table(df, "3.2", tmp_path).read_bytes() == p.read_bytes()


def test_table_column_without_unit_refused(tmp_path):
    with pytest.raises(ValueError, match="column 'torque' has no unit"):
        figures.save_table(pd.DataFrame({"radius [mm]": [1], "torque": [2]}), "3.2", tmp_path)


def test_save_figure_records_what_the_gallery_says(tmp_path):
    import json
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1], label="closed loop (simulation)")
    ax.set_title("Fig 6.x9: a simulated step")
    paths = figures.save_figure(fig, "6.x9", tmp_path)
    info = json.loads(paths[-1].read_text())
    assert info["number"] == "6.x9" and info["kind"] == "SIMULATION" and info["in_thesis"] is False
    assert info["title"] == "Fig 6.x9: a simulated step"
    plt.close("all")


def test_a_variant_banner_wraps_and_keeps_every_change(tmp_path, monkeypatch):
    """A variant run's banner names every change, however long: wrapped across lines, never cut at '...'."""
    from rgo import data
    note = "; ".join(f"setting_{k} = {k} instead of {k + 1}" for k in range(12)) + "; max_np = 3 instead of 7"
    monkeypatch.setitem(data.RUN, "variant", note)
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    figures.save_figure(fig, "3.x9", tmp_path)
    banner = next(t.get_text() for t in fig.texts if t.get_text().startswith("VARIANT run"))
    assert "..." not in banner and banner.replace("\n", " ") == f"VARIANT run: {note}"
    assert "max_np = 3 instead of 7" in banner and max(len(line) for line in banner.splitlines()) <= 110
    plt.close(fig)
