"""rgo.recording and the identification a recording of one's own needs (issue 44, in part).

Expected values come from the test's own arithmetic: numpy's least squares, a straight line fitted here, the
chi-squared levels of the tests counted over seeds of a model whose truth is known.
"""
import numpy as np
import pytest
from scipy import signal

from rgo import ident, recording

GOOD = "t,u,y\n" + "".join(f"{0.1 * k:.1f},{(-1) ** (k // 3)},{0.5 + 0.01 * k}\n" for k in range(40))


def _rows(n=40, t=None, u=None, y=None):
    t = [f"{0.1 * k:.1f}" for k in range(n)] if t is None else t
    u = [str((-1) ** (k // 3)) for k in range(n)] if u is None else u
    y = [f"{0.5 + 0.01 * k:g}" for k in range(n)] if y is None else y
    return "t,u,y\n" + "".join(f"{a},{b},{c}\n" for a, b, c in zip(t, u, y))


def _with(i, col, value, n=40):
    cols = {"t": [f"{0.1 * k:.1f}" for k in range(n)], "u": [str((-1) ** (k // 3)) for k in range(n)],
            "y": [f"{0.5 + 0.01 * k:g}" for k in range(n)]}
    cols[col][i] = value
    return _rows(n, cols["t"], cols["u"], cols["y"])


MALFORMED = {
    "a NaN": (_with(5, "y", "nan"), r"row 7 \(the header is row 1\), column 'y': the value is not a number \('nan'\)|"
                                    r"row 7 .*column 'y'"),
    "a text cell": (_with(9, "u", "high"), r"row 11 \(the header is row 1\), column 'u': the value is not a number "
                                           r"\('high'\)"),
    "a repeated time": (_with(4, "t", "0.3"), r"column 't' does not increase: row 6 has t = 0.3 after t = 0.3 in row 5"),
    "a backwards time": (_with(4, "t", "0.1"), r"column 't' does not increase: row 6 has t = 0.1 after t = 0.3"),
    "uneven sampling": (_with(20, "t", "2.05"), r"column 't' is not uniformly sampled: the step from row 21 to row 22"),
    "a constant input": (_rows(u=["1"] * 40), r"the input column 'u' is constant \(1 throughout\)"),
    "a missing column": (GOOD.replace("t,u,y", "t,u,speed"), r"no column 'y' \(y\); the file's columns are 't', 'u', "
                                                             r"'speed'"),
    "too few rows": (_rows(10), r"10 samples are too few: a recording needs at least 20"),
    "an empty file": ("", r"the file is empty"),
    "a semicolon-separated file": (GOOD.replace(",", ";"), r"separated by ';': a comma-separated file was expected"),
    "a file of the wrong width": (GOOD + "4.0,1,2,3\n", r"a row of the wrong width: line 42"),
}


@pytest.mark.parametrize("name", list(MALFORMED))
def test_a_malformed_recording_is_refused_with_one_line_naming_the_problem(tmp_path, name):
    text, message = MALFORMED[name]
    p = tmp_path / "rig.csv"
    p.write_text(text)
    with pytest.raises(recording.RecordingError) as exc:
        recording.read(p, u="u", y="y", t="t")
    said = str(exc.value)
    assert "\n" not in said and said.startswith("rig.csv: ")
    import re
    assert re.search(message, said), said


def test_a_good_recording_has_its_sampling_time_offsets_and_parts(tmp_path):
    p = tmp_path / "rig.csv"
    p.write_text(GOOD)
    r = recording.read(p, u="u", y="y", t="t")
    y = np.array([0.5 + 0.01 * k for k in range(40)])
    assert r.Ts == pytest.approx(0.1) and r.n == 40 and r.columns == {"u": "u", "y": "y", "t": "t"}
    assert r.offsets["y"] == pytest.approx(y.mean()) and np.allclose(r.y, y - y.mean())
    lin = recording.read(p, u="u", y="y", t="t", detrend="linear")
    slope, intercept = np.polyfit(np.arange(40) * 0.1, y, 1)          # a straight line fitted here
    assert lin.slopes["y"] == pytest.approx(slope) and lin.offsets["y"] == pytest.approx(intercept)
    assert np.allclose(lin.y, 0, atol=1e-12)
    est, val = r.split(0.25)
    assert (est.n, val.n) == (30, 10) and np.array_equal(val.y, r.y[30:]) and val.offsets == r.offsets
    with pytest.raises(ValueError, match="give exactly one of t"):
        recording.read(p, u="u", y="y", t="t", Ts=0.1)
    with pytest.raises(ValueError, match="detrend"):
        recording.read(p, u="u", y="y", Ts=0.1, detrend="quadratic")
    with pytest.raises(ValueError, match="validation"):
        r.split(1.5)
    with pytest.raises(recording.RecordingError, match="too few for ARX"):
        r.check_structure(8, 8, 1)


def test_arx_equals_an_independent_least_squares_fit_and_its_covariance():
    rng = np.random.default_rng(4)
    u = np.sign(rng.standard_normal(3000))
    y = signal.lfilter([0, 0, 1.0, 0.5], [1, -1.5, 0.7], u) + 0.05 * rng.standard_normal(3000)
    m = ident.arx(u, y, 2, 2, 2, 0.1)
    t = np.arange(3, 3000)
    Phi = np.column_stack([-y[t - 1], -y[t - 2], u[t - 2], u[t - 3]])      # the regression written out here
    theta, *_ = np.linalg.lstsq(Phi, y[t], rcond=None)
    e = y[t] - Phi @ theta
    cov = (e @ e / (t.size - 4)) * np.linalg.inv(Phi.T @ Phi)
    assert np.allclose(m.theta, theta, rtol=1e-10) and np.allclose(m.cov, cov, rtol=1e-8)
    assert m.loss == pytest.approx(e @ e / t.size, rel=1e-12)
    with pytest.raises(TypeError, match="Ts"):
        ident.arx(u, y, 2, 2, 2)                             # a recording's own sampling time, always said


def test_over_200_seeds_the_residual_tests_accept_a_true_model_at_their_level_and_oe_covers_where_arx_does_not():
    A, B = np.array([1, -1.5, 0.7]), np.array([0, 0, 1.0, 0.5])
    true = np.array([-1.5, 0.7, 1.0, 0.5])
    white = independent = 0
    cover_arx = cover_oe = 0.0
    n = 200
    for seed in range(n):
        rng = np.random.default_rng(1000 + seed)
        u = np.sign(rng.standard_normal(1000))
        e = rng.standard_normal(1000)
        y0 = signal.lfilter(B, A, u)
        sig = np.std(y0) / 10                                # about 20 dB
        y_ee = y0 + signal.lfilter([1], A, 0.3 * sig * e)    # equation error: ARX is the true structure
        r = ident.residual_test(ident.arx(u, y_ee, 2, 2, 2, 1.0), u, y_ee, level=0.95)
        white += r.white
        independent += r.independent
        y_oe = y0 + sig * e                                  # output noise
        for model, acc in ((ident.arx(u, y_oe, 2, 2, 2, 1.0), "arx"), (ident.oe(u, y_oe, 2, 2, 2, 1.0), "oe")):
            inside = float(np.mean(np.abs(model.theta - true) < 1.96 * model.se))
            if acc == "arx":
                cover_arx += inside
            else:
                cover_oe += inside
    assert 0.91 <= white / n <= 0.99 and 0.91 <= independent / n <= 0.99, (white / n, independent / n)
    assert 0.91 <= cover_oe / n <= 0.99, cover_oe / n
    assert not 0.91 <= cover_arx / n <= 0.99, cover_arx / n      # ARX is biased under output noise
