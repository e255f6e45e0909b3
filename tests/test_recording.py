"""rgo.recording and the identification a recording of one's own needs (issue 44, in part).

Expected values come from the test's own arithmetic: numpy's least squares, a straight line fitted here, the
chi-squared levels of the tests counted over seeds of a model whose truth is known.
"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import compare_by_state_space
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


# ---------------------------------------------------------------- the command on the shipped recording (issue 44)
ARM = Path(__file__).resolve().parent.parent / "data" / "recordings" / "robot-arm.csv"


@pytest.fixture(scope="module")
def arm_run(tmp_path_factory):
    """``python -m rgo recording`` on the shipped robot-arm file, as a user runs it: its folder and exit status."""
    out = tmp_path_factory.mktemp("arm")
    done = subprocess.run([sys.executable, "-m", "rgo", "recording", str(ARM), "--u", "u", "--y", "y", "--Ts", "1",
                           "--out", str(out)], capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"})
    return out, done


@pytest.mark.notebook
def test_the_command_on_the_robot_arm_gives_the_model_an_independent_fit_gives(arm_run):
    """model.json's A and B are the least squares of the estimation part solved here (numpy's lstsq on a regression
    built here), its fit is MATLAB's formula on compare's default simulation (its initial state estimated) computed
    by a state-space least squares (python-control, conftest.compare_by_state_space), and its verdict follows from its
    own thresholds; the executed notebook and its figures are in the folder."""
    out, done = arm_run
    assert done.returncode == 0, done.stderr[-2000:]
    m = json.loads((out / "model.json").read_text())
    data = np.loadtxt(ARM, delimiter=",", skiprows=1)
    u, y = data[:, 0] - data[:, 0].mean(), data[:, 1] - data[:, 1].mean()
    n_val = int(round(m["validation_fraction"] * u.size))
    k = u.size - n_val
    na, nb, nk = m["na"], m["nb"], m["nk"]
    start = max(na, nk + nb - 1)
    rows = range(start, k)
    Phi = np.array([[-y[t - i] for i in range(1, na + 1)] + [u[t - nk - j] for j in range(nb)] for t in rows])
    theta = np.linalg.lstsq(Phi, y[start:k], rcond=None)[0]
    assert np.allclose(m["A"], np.r_[1.0, theta[:na]], rtol=1e-9, atol=1e-12)
    assert np.allclose(m["B"], np.r_[np.zeros(nk), theta[na:]], rtol=1e-9, atol=1e-12)
    _, fit = compare_by_state_space(np.array(m["A"]), np.array(m["B"]), u[k:], y[k:])
    assert m["fit_percent"] == pytest.approx(fit, rel=1e-9)
    r = m["residuals"]
    assert m["validated"] == (fit >= m["fit_min_percent"] and r["whiteness_p"] >= 0.05 and r["independence_p"] >= 0.05)
    assert {"A", "B", "Ts", "na", "nb", "nk", "method", "detrend", "offsets", "cov", "fit_percent",
            "validation_fraction", "residuals", "validated"} <= set(m) and m["Ts"] == 1.0
    assert (out / "08_your_recording.ipynb").is_file() and len(list((out / "figures").glob("fig_8_*.png"))) == 3


@pytest.mark.notebook
@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler on this machine")
def test_the_exported_header_compiles_in_two_units_and_replays_the_identified_loop(arm_run, tmp_path):
    """controller.h in a C program of two translation units (-Wall -Werror) closing the loop around the model of
    model.json, stepped in C: its output is B T / P of the reference (scipy's lfilter) to 1e-9."""
    out, done = arm_run
    assert done.returncode == 0, done.stderr[-2000:]
    m, c = (json.loads((out / f).read_text()) for f in ("model.json", "controller.json"))
    A, B, n = m["A"], m["B"], 300
    ref = np.repeat([1.0, -1.0, 0.5], 100)
    arr = lambda v: ", ".join(repr(float(x)) for x in v)
    main = ['#include <stdio.h>', '#include "controller.h"', "int other(void);", "int main(void) {",
            f"  double A[{len(A)}] = {{{arr(A)}}}, B[{len(B)}] = {{{arr(B)}}}, r[{n}] = {{{arr(ref)}}};",
            f"  double y[{n}] = {{0}}, u[{n}] = {{0}}; int k, i; controller_state s;",
            "  controller_init(&s, 0.0, 0.0, 0.0);",
            f"  for (k = 0; k < {n}; k++) {{",
            "    double acc = 0.0;",
            f"    for (i = 1; i < {len(A)}; i++) if (k - i >= 0) acc -= A[i] * y[k - i];",
            f"    for (i = 0; i < {len(B)}; i++) if (k - i >= 0) acc += B[i] * u[k - i];",
            "    y[k] = acc; u[k] = controller_step(&s, r[k], y[k]);",
            '    printf("%.17g\\n", y[k]); }', "  return other(); }"]
    (tmp_path / "main.c").write_text("\n".join(main) + "\n")
    (tmp_path / "other.c").write_text('#include "controller.h"\nint other(void) { return 0; }\n')
    shutil.copy(out / "controller.h", tmp_path / "controller.h")
    subprocess.run(["cc", "-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-o", "loop", "main.c", "other.c"],
                   check=True, cwd=tmp_path)
    y = np.array(subprocess.run(["./loop"], cwd=tmp_path, capture_output=True, text=True, check=True).stdout.split(),
                 dtype=float)
    P = np.polyadd(np.convolve(A, c["R"])[::-1], np.convolve(B, c["S"])[::-1])[::-1]
    assert np.max(np.abs(y - signal.lfilter(np.convolve(B, c["T"]), P, ref))) < 1e-9


@pytest.mark.parametrize("args, says", [
    (["--u", "torque", "--y", "y", "--Ts", "1"], "no column 'torque' (u); the file's columns are 'u', 'y'"),
    (["--u", "u", "--y", "y", "--Ts", "-1"], "Ts"),
])
def test_the_command_refuses_a_bad_recording_in_one_line(args, says, tmp_path):
    done = subprocess.run([sys.executable, "-m", "rgo", "recording", str(ARM), *args, "--out", str(tmp_path)],
                          capture_output=True, text=True)
    assert done.returncode == 2 and says in done.stderr and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert "Traceback" not in done.stderr and not any(tmp_path.iterdir())
