"""The explorer's controls: redraws serialised, always ending on the design the sliders show, without pyplot.

In JupyterLab 4.6 with ipykernel 7 two slider moves can be handled in two kernel threads at once (a widget comm
subshell beside the main shell). Before the fix the explorer drew through pyplot, whose ``show()`` displayed and
closed every open figure (the other thread's too), and captured its output in an Output widget, which routes one
message at a time: under load a student saw margins and no plot. Here two threads move sliders at once, with a
drawing slowed down so that they overlap, and the explorer must end on the sliders' last values.
"""
import re
import threading

import matplotlib.pyplot as plt
import numpy as np
import pytest
from conftest import ROOT
from matplotlib.figure import Figure

from rgo import data
from rgo.course import explore
from rgo.workbook import figures

ROOTS = [0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j]      # §6.8's, as the explorer starts


def test_the_explorer_draws_at_once_names_what_it_drew_and_leaves_pyplot_alone():
    before = plt.get_fignums()
    explorer = explore.widget(ROOTS, n_p=1, model=1)
    assert plt.get_fignums() == before, "the explorer's figure entered pyplot's registry (plt.show would take it)"
    assert explorer.panels["y"].value[:8] == b"\x89PNG\r\n\x1a\n"
    assert explorer.drawn == explorer.design()
    assert explorer.line.value.startswith(explore._PRE + "margins: model 1, n_p = 1: gain margin ")
    assert explorer.line.value.count("gain margin") == 1 and "closed loop stable" in explorer.line.value
    assert "(roots 0.86, 0.77, -0.5, 0.6 ± 0.5j)" in explorer.line.value
    assert explorer.coefficients.value.startswith("<pre class='rgo-coefficients'>F = [1, ")


def _label(roots, n_p, model):
    """A small figure that says which design it is, and the metrics the line prints: a stand-in for draw."""
    fig = Figure(figsize=(1, 1))
    fig.text(0, 0.5, f"{roots[0].real:.2f} {n_p} {model}")
    return fig, {"||G||_2": 1.0 + n_p}


class _Labels:
    """A stand-in for the explorer's :class:`rgo.course.explore.Picture`: the picture is :func:`_label`'s."""

    def __init__(self, **kwargs):
        self.fig = None

    def show(self, roots, n_p, model):
        self.fig, metrics = _label(roots, n_p, model)
        return metrics

    def png(self):
        return figures.png_bytes(self.fig, dpi=80, crop=False)

    def panel_pngs(self):
        return {"y": self.png()}


@pytest.fixture
def explorer(monkeypatch):
    """An explorer whose picture is the stand-in :class:`_Labels` (the scheduling is under test, not the plots)."""
    monkeypatch.setattr(explore, "Picture", _Labels)
    return explore.widget(ROOTS, n_p=1, model=1)


class CountingLock:
    """The explorer's lock, counting the threads that have come to it (holding it or waiting for it), so that a test
    knows, without sleeping, when every move it made is at the lock."""

    def __init__(self):
        self._lock, self._arrived, self._cv = threading.Lock(), 0, threading.Condition()

    def __enter__(self):
        with self._cv:
            self._arrived += 1
            self._cv.notify_all()
        self._lock.acquire()
        return self

    def __exit__(self, *exc):
        self._lock.release()

    def wait_for(self, n, timeout=30):
        with self._cv:
            return self._cv.wait_for(lambda: self._arrived >= n, timeout)


def test_overlapping_slider_moves_end_on_the_last_design(explorer, monkeypatch):
    """The first move's drawing is held until two more moves have come to the explorer's lock (as on a loaded
    machine): without the lock the later moves draw meanwhile and the first, finishing last, leaves a stale plot and
    line. The moves are ordered by events, not by sleeping: the test proceeds only once each has happened."""
    calls, drawing, released = [], threading.Event(), threading.Event()
    show = explorer.picture.show
    lock = CountingLock()
    monkeypatch.setattr(explorer, "_lock", lock)

    def held(roots, n_p, model):
        calls.append((roots[0], n_p))
        if len(calls) == 1:
            drawing.set()
            assert released.wait(30), "the test never released the first drawing"
        return show(roots, n_p, model)

    monkeypatch.setattr(explorer.picture, "show", held)
    r1, n_p = explorer.sliders["r1"], explorer.sliders["n_p"]
    moves = [threading.Thread(target=setattr, args=(r1, "value", 0.8)),
             threading.Thread(target=setattr, args=(n_p, "value", 3)),
             threading.Thread(target=setattr, args=(r1, "value", 0.7))]
    moves[0].start()
    assert drawing.wait(30), "the first move never reached the explorer's picture"
    for t in moves[1:]:
        t.start()
    assert lock.wait_for(3), "the later moves never came to the explorer's lock"
    released.set()
    for t in moves:
        t.join()
    assert explorer.drawn == explorer.design()
    assert explorer.design()[1:] == (3, 1) and explorer.design()[0][0] == pytest.approx(0.7)
    assert "n_p = 3:" in explorer.line.value and "(roots 0.7, " in explorer.line.value
    assert explorer.panels["y"].value == figures.png_bytes(_label(*explorer.design())[0], dpi=80, crop=False), \
        "the plot is not the design the line names"
    assert len(calls) == 2, f"{calls}: the moves that arrived during a drawing must give one drawing, of the last"


def test_a_refused_design_is_said_in_the_line(explorer, monkeypatch):
    def refuse(*args):
        raise ValueError("A and B have a common root")
    monkeypatch.setattr(explorer.picture, "show", refuse)
    explorer.sliders["model"].value = 2
    assert explorer.line.value == explore._PRE + "no design for these roots: A and B have a common root</pre>"


PLANT = explore.Plant([1, -2.5, 1.2], [0, 1, 0.5], Ts=0.1)     # open-loop unstable: a pole at z = 1.85
PLANT_ROOTS = [0.7, 0.6, 0.4 + 0.3j, 0.4 - 0.3j]


def test_a_plant_of_ones_own_is_offered_beside_the_models_and_judged_by_the_nyquist_count():
    explorer = explore.widget(PLANT_ROOTS, n_p=-1, model=PLANT)
    assert [label for label, _ in explorer.sliders["model"].options] == ["your plant"] + [f"model {k}" for k in range(1, 6)]
    line = explorer.line.value
    # open-loop unstable: both gain changes that destabilise, the increase and the reduction
    assert line.startswith(explore._PRE + "margins: your plant, minimal order: gain margins +")
    assert "dB (an increase) and -3.8 dB (a reduction) destabilise" in line
    assert "open-loop unstable (1 pole outside the unit circle, encircled 1 time counter-clockwise)" in line
    explorer.sliders["model"].value = 1          # a Table 5.3 model, the same four roots
    assert explorer.line.value.startswith(explore._PRE + "margins: model 1, minimal order:")


def test_the_own_plants_sampling_time_sets_the_frequencies():
    fig, metrics = explore.draw(PLANT_ROOTS, -1, PLANT)
    mag = fig.axes[3]
    assert mag.lines[0].get_xdata().max() == pytest.approx(0.5 / 0.1 * 0.999)        # up to its Nyquist frequency
    m = metrics["margins"]
    assert m["closed_loop_stable"] and m["open_loop_unstable_poles"] == 1


def test_the_nyquist_axes_fit_the_curve_and_show_the_modulus_circle():
    """Model 3 with n_p = 2 peaks far from -1 (the issue's 33 dB): the axes hold -1, the circle and the curve above a
    quarter of the gain crossing frequency."""
    fig, metrics = explore.draw([0.86, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j], 2, 3)
    ny = fig.axes[5]
    (x0, x1), (y0, y1) = ny.get_xlim(), ny.get_ylim()
    m = metrics["margins"]
    assert x0 < -1 - m["modulus_margin"] and x1 > 0 and y0 < -m["modulus_margin"] and y1 > m["modulus_margin"]
    f = fig.axes[3].lines[0].get_xdata()                     # the Bode plot's frequencies, the Nyquist plot's too
    resp = ny.lines[0].get_xdata() + 1j * ny.lines[0].get_ydata()
    keep = f >= min(m["pm_f_Hz"]) / 4
    assert resp[keep].real.min() >= x0 and resp[keep].real.max() <= x1
    assert any(abs(p.get_radius() - m["modulus_margin"]) < 1e-12 for p in ny.patches)


@pytest.mark.parametrize("args, message", [
    (([1, -1.5], [1, 0.5], 0.1), "B must be strictly proper"),
    (([2, -1.5], [0, 1], 0.1), "A must be monic"),
    (([1, -1.5], [0, 0], 0.1), "^B must have a non-zero coefficient$"),
    (([1, -1.5], [0, 1], -0.1), "^Ts must be a positive number of seconds, got -0.1$"),
    (([1, -1.5], [0, 1], 0), "^Ts must be a positive number of seconds, got 0$"),
    (([1, -1.5], [0, 1], True), "^Ts must be a positive number of seconds, got True$"),
    (([1, -1.5], [0, 1], "0.1"), "^Ts must be a positive number of seconds, got '0.1'$"),
    (([1, -1.5], [0, 1], float("inf")), "^Ts must be a positive number of seconds, got inf$"),
    (([1, -1.5], [0, 1], float("nan")), "^Ts must be a positive number of seconds, got nan$"),
])
def test_a_bad_plant_is_refused_by_name(args, message):
    with pytest.raises(ValueError, match=message):
        explore.Plant(*args)


def test_a_plant_keeps_its_numbers_as_floats_under_their_own_names():
    p = explore.Plant([1, -1.5], [0, 2], 1)
    assert (p.A, p.B, p.Ts) == ((1.0, -1.5), (0.0, 2.0), 1.0) and type(p.Ts) is float
    assert all(type(x) is float for x in p.A + p.B)


def test_a_plant_of_ones_own_takes_no_sampling_time_from_the_thesis():
    with pytest.raises(TypeError, match="Ts"):
        explore.Plant([1, -1.5], [0, 1])
    with pytest.raises(ValueError, match="'Ts'"):
        explore.plant_of({"A": [1, -0.5], "B": [0, 1]})


def test_the_youla_order_is_the_one_asked_for_and_the_thesis_s_only_for_its_models():
    own = explore.Plant([1, -1.5, 0.7], [0, 1, 0.5], Ts=0.1)
    roots = [0.7, 0.6, 0.5]
    norm = lambda K: float(np.sqrt(np.sum(np.asarray(K.S) ** 2)))     # ||G||_2 of the design, summed here
    _, m_none = explore.draw(roots, None, own)
    _, m_min = explore.draw(roots, -1, own)
    _, m_zero = explore.draw(roots, 0, own)
    assert m_none["||G||_2"] == pytest.approx(m_min["||G||_2"], rel=1e-12)      # a plant of one's own: minimal
    assert m_zero["||G||_2"] == pytest.approx(norm(explore.rst.rst_design((own.A, own.B), roots, Ts=0.1,
                                                                          integral=True, n_p=0)), rel=1e-12)
    assert abs(m_zero["||G||_2"] - m_min["||G||_2"]) > 1e-3                    # n_p = 0 is not the minimal order
    _, m_thesis = explore.draw(ROOTS, None, 1)
    _, m_six = explore.draw(ROOTS, 6, 1)
    assert m_thesis["||G||_2"] == pytest.approx(m_six["||G||_2"], rel=1e-12)   # a Table 5.3 model: the thesis's 6
    _, m0 = explore.draw(ROOTS, 0, 1)
    _, mm = explore.draw(ROOTS, -1, 1)
    assert m0["||G||_2"] != pytest.approx(mm["||G||_2"], rel=1e-3)


def test_a_bad_model_is_refused_by_name():
    with pytest.raises(ValueError, match="model must be one of 1-5 .* or an explore.Plant"):
        explore.widget(ROOTS, n_p=1, model=7)


def _pixels(png):
    import io

    from PIL import Image
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


def test_a_small_step_redraws_only_the_curves_and_the_picture_is_the_full_drawing():
    """The explorer's picture keeps its frame on a slider's small step and draws only the curves again; what it
    shows is then the figure as a full drawing of it shows it (up to the few pixels where a curve crosses a spine or
    the legend, which the curves now cover), and its metrics are :func:`draw`'s."""
    pic = explore.Picture(sticky=True)
    pic.show(ROOTS, 6, 1)
    pic.png()
    assert pic.redrawn
    step = [0.85, *ROOTS[1:]]
    metrics = pic.show(step, 6, 1)
    fast = pic.png()
    assert not pic.redrawn, "a small step drew the frame again"
    for artist in pic._moving:
        artist.set_animated(False)
    full = figures.png_bytes(pic.fig, dpi=80, crop=False)
    differ = np.any(_pixels(fast) != _pixels(full), axis=2)
    assert differ.mean() < 0.002, f"{differ.mean():.1%} of the pixels differ from the full drawing"
    ref = explore.draw(step, 6, 1)[1]
    assert metrics["margins"] == ref["margins"] and np.allclose(metrics["G"], ref["G"])


def test_a_change_the_axes_cannot_hold_draws_the_frame_again_with_limits_that_fit():
    """Another plant (another sampling time, other magnitudes): the frame is drawn again and every curve lies
    within its axes."""
    pic = explore.Picture(sticky=True)
    pic.show(ROOTS, 6, 1)
    pic.png()
    pic.show(PLANT_ROOTS, -1, PLANT)
    pic.png()
    assert pic.redrawn
    for key in ("y", "u", "mag", "ph"):
        line, ax = pic.lines[key], pic.axes[key]
        (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
        x, y = line.get_xdata(), line.get_ydata()
        assert x0 <= x.min() and x.max() <= x1 and y0 <= y.min() and y.max() <= y1, key
    assert pic.axes["mag"].get_xlim()[1] == pytest.approx(0.5 / 0.1 * 0.999)


# ------------------------------------------------------------------------------ a plant of any order (issue 33)
SECOND = explore.Plant([1, -1.5, 0.7], [0, 1, 0.5], Ts=0.1, name="second order")     # na + nb - 1 = 4 with the integrator


def test_a_second_order_plant_takes_the_roots_it_can_and_says_which_went_to_the_origin():
    explorer = explore.widget(ROOTS, n_p=6, model=SECOND)
    assert explorer.panels["y"].value[:4] == b"\x89PNG", "no plot for a second-order plant"
    line = explorer.line.value
    assert "this plant places at most 4 roots" in line and "-0.5 left at the origin" in line, line
    assert explorer.sliders["r3"].disabled and not explorer.sliders["r1"].disabled
    assert not explorer.sliders["mag1"].disabled
    # the design drawn: the four dominant roots placed, checked on the closed loop itself
    metrics = explorer.picture.show(explorer.design()[0], 6, SECOND)
    Ai, B, _, F, G = explore.design_for(metrics["roots"], 6, SECOND)
    c = np.polyadd(np.convolve(Ai, F)[::-1], np.convolve(B, G)[::-1])[::-1]        # A F + B G, ascending in z^-1
    placed = np.roots(np.where(np.abs(c) < 1e-10, 0.0, c))                          # its roots in z
    nonzero = np.sort_complex(placed[np.abs(placed) > 1e-6])
    assert np.allclose(nonzero, np.sort_complex(np.array([0.86, 0.77, 0.6 + 0.5j, 0.6 - 0.5j])), atol=1e-6)
    explorer.sliders["model"].value = 1          # back to a model of the thesis: all five roots again
    assert "left at the origin" not in explorer.line.value and not explorer.sliders["r3"].disabled


def test_the_first_design_is_the_given_one_exactly_and_a_slider_moves_from_it():
    given = [0.853, 0.77, 0.85 + 0.1j, 0.85 - 0.1j]              # between the sliders' steps
    explorer = explore.widget(given, n_p=6, model=1)
    roots = explorer.design()[0]
    assert list(roots) == [complex(z) for z in given], roots
    static = explore.draw(given, 6, 1)[1]
    drawn = explorer.picture.show(roots, 6, 1)
    assert drawn["margins"]["phase_margin_deg"] == static["margins"]["phase_margin_deg"]
    assert np.array_equal(drawn["G"], static["G"])
    explorer.sliders["r1"].value = 0.9                          # moved: the slider's value, the others as given
    assert explorer.design()[0][:2] == (0.9 + 0j, 0.77 + 0j) and explorer.design()[0][2] == 0.85 + 0.1j


def test_real_roots_reach_099_and_the_step_horizon_follows_the_slowest_root():
    explorer = explore.widget(ROOTS, n_p=6, model=1)
    assert explorer.sliders["r1"].max == 0.99 and explorer.sliders["mag1"].max == 0.99
    pic = explore.Picture()
    pic.show([0.97, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j], 6, 1)
    t, y = pic.lines["y"].get_data()
    # settled on screen: the last tenth of the plot within 1 % of the reference (0.97^n falls to 1 % in 151 samples)
    assert t[-1] > 151 * 0.04 and np.all(np.abs(y[int(0.9 * len(y)):] - 1) < 0.01), t[-1]
    pic.show(ROOTS, 6, 1)
    assert pic.lines["y"].get_data()[0][-1] < 10, "a fast design keeps a short horizon"


def test_the_sensitivity_panel_is_the_controllers_own_and_its_templates():
    from rgo import rst
    pic = explore.Picture()
    metrics = pic.show(ROOTS, 6, 1)
    f, S_dB = pic.lines["sens_d->y"].get_data()
    K = explore.controller_for(ROOTS, 6, 1)
    # |A R / P| from the controller's polynomials, evaluated here at z^-1 = e^(-j w Ts)
    z1 = np.exp(-1j * 2 * np.pi * f * 0.04)
    ev = lambda p: np.polyval(np.asarray(p, float)[::-1], z1)
    AR, BS = ev(np.convolve(K.A, K.R)), ev(np.convolve(K.B, K.S))
    assert np.allclose(S_dB, 20 * np.log10(np.abs(AR / (AR + BS))))
    assert np.allclose(pic.lines["sens_n->y"].get_data()[1], 20 * np.log10(np.abs(BS / (AR + BS))))
    assert np.allclose(pic.lines["sens_mm"].get_data()[1], 20 * np.log10(2.0))       # |d->y| <= 1 / 0.5
    assert max(S_dB) == pytest.approx(metrics["peaks_dB"]["d->y"])
    assert max(S_dB) <= -20 * np.log10(metrics["margins"]["modulus_margin"]) + 1e-9
    x = np.minimum(2 * np.pi * f * 0.04, np.pi)                  # one sample's delay template, in closed form
    assert np.allclose(pic.lines["sens_dm"].get_data()[1], 20 * np.log10(1 / (2 * np.sin(x / 2))))
    assert "output sensitivity" in pic.lines["sens_d->y"].get_label()
    del rst


@pytest.mark.parametrize("text, A, B, Ts", [
    ("A=[1, -1.5, 0.7]; B=[0, 1, 0.5]; Ts=0.1", [1, -1.5, 0.7], [0, 1, 0.5], 0.1),
    ("tf([0.5, 1], [1, -1.6, 0.64], 0.1)", [1, -1.6, 0.64], [0, 0.5, 1], 0.1),
    ("tf([1], [1, 1]); Ts=0.1", [1, -np.exp(-0.1)], [0, 1 - np.exp(-0.1)], 0.1),       # 1/(s + 1), zero-order hold
    ("  A=[1, -0.5]\nB=[0, 2]\n  Ts=0.2 ;", [1, -0.5], [0, 2], 0.2),                    # a line each, spaces around
    ("Ts=0.1; tf([1], [1, -0.5], 0.1)", [1, -0.5], [0, 1], 0.1),                       # Ts given twice, alike
])
def test_a_plant_typed_in_is_read_without_running_code(text, A, B, Ts):
    """Typed as the explorer's box takes it (one setting per line or separated by ';'), the plant is read and named
    after what was typed, without the spaces around it."""
    p = explore.parse_plant(text)
    assert np.allclose(p.A, A) and np.allclose(p.B, B) and p.Ts == Ts and p.name == text.strip()


@pytest.mark.parametrize("text, message", [
    ("A=[1, -0.5]; B=[0, 1]", "got no Ts"),
    ("__import__('os').system('true')", "is not A="),
    ("A=[1, -0.5]; B=os.getcwd(); Ts=0.1", "B = 'os.getcwd()' is not a number"),
    ("tf([1, 2, 3], [1, 1]); Ts=0.1", "sys must be proper"),
    ("A=[1, -0.5]; B=[1, 1]; Ts=0.1", "B must be strictly proper"),
    ("tf([1], [1, 1)", "your plant: 'tf([1], [1, 1)' is not tf(num, den) or tf(num, den, Ts) with numbers"),
    ("a=[1, -0.5]; B=[0, 1]; Ts=0.1", "your plant: 'a=[1, -0.5]' is not A=[...], B=[...], Ts=... or tf(...)"),
    ("A [1, -0.5]; B=[0, 1]; Ts=0.1", "your plant: 'A [1, -0.5]' is not A=[...], B=[...], Ts=... or tf(...)"),
    ("Ts=0.1=0.2; A=[1]; B=[0, 1]", "your plant: Ts = '0.1=0.2' is not a number or a list of numbers"),
    ("tf([1], [1, 1]); A=[1, -0.5]; Ts=0.1", "your plant: give tf(num, den); Ts=... or tf(num, den, Ts), without A or B"),
    ("tf([1], [1, 1], 0.1, 2)", "your plant: give tf(num, den); Ts=... or tf(num, den, Ts), without A or B"),
    ("tf([1])", "your plant: give tf(num, den); Ts=... or tf(num, den, Ts), without A or B"),
])
def test_a_bad_plant_typed_in_is_named(text, message):
    """Each refusal says, in the words the student reads under the box, what was typed and what is taken."""
    with pytest.raises(ValueError, match=re.escape(message)):
        explore.parse_plant(text)


def test_a_plant_that_is_not_text_is_refused_by_its_type():
    with pytest.raises(TypeError, match=re.escape("text must be a string, got list")):
        explore.parse_plant(["A=[1, -0.5]"])


def test_typing_a_plant_offers_it_and_draws_it_or_says_why_not():
    explorer = explore.widget(ROOTS, n_p=6, model=1)
    explorer.own.value = "A=[1, -1.5, 0.7]; B=[0, 1, 0.5]; Ts=0.1"
    assert isinstance(explorer.sliders["model"].value, explore.Plant)
    assert explorer.line.value.startswith(explore._PRE + "margins: A=[1, -1.5, 0.7]; B=[0, 1, 0.5]; Ts=0.1, n_p = 6:")
    assert explorer.drawn[2] == explorer.sliders["model"].value
    explorer.own.value = "A=[1, -1.5, 0.7]; B=[1, 0.5]; Ts=0.1"
    assert "your plant: B must be strictly proper" in explorer.line.value


# ---------------------------------------------------------------- the margins line a student reads, as reviewed
RECORDED_LINES = ROOT / "tests" / "recorded_explorer_lines.txt"


def _line_cases():
    """Designs whose margins lines between them say every kind of thing the line says: the thesis's, a plant of
    one's own with one and two gain margins, open-loop unstable with one and two poles outside, the delay margin
    set at the Nyquist frequency, roots the plant cannot place; loops given directly with both margins infinite
    and an unstable closed loop; metrics without margins."""
    import control

    from rgo import robust
    own = explore.Plant((1, -0.5), (0, 1), 0.1)
    designs = [(data.closed_loop_roots(), 6, 1), (data.closed_loop_roots(), -1, 1), ([0.5, 0.4], -1, own),
               ([0.7, 0.6, 0.5], -1, explore.Plant((1, -1.5), (0, 1, -1.2), 0.1)),
               ([0.3, 0.2, 0.1], -1, explore.Plant((1, 0.966), (0, -0.214), 1.0)),
               ([0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3], -1, own),
               ([0.95, 0.9], -1, explore.Plant((1, -2.5, 1.2), (0, 1, 0.5), 0.1))]
    out = [explore.margins_line(explore.draw(r, n_p, plant)[1], n_p, plant) for r, n_p, plant in designs]
    for L in (control.tf([0.3, 0], [1, -0.5], 1), control.tf([3], [1, -0.5], 1)):
        out.append(explore.margins_line({"margins": robust.margins(L), "||G||_2": 1.0}, 2, explore.Plant(
            (1, -0.5), (0, 1), 1.0)))
    out.append(explore.margins_line({"||G||_2": 4.5171, "peak": 2.0}, 0, 1))
    return "\n".join(out) + "\n"


def record_lines():
    """Write :data:`RECORDED_LINES` again after a reviewed change of the line (a maintainer's step, as
    ``test_kit.record_feedback``)."""
    RECORDED_LINES.write_text(_line_cases(), encoding="utf-8")


def test_the_margins_line_a_student_reads_is_the_reviewed_text():
    """The explorer's line under its plots, for designs that between them make it say every kind of thing it says,
    exactly as reviewed in ``tests/recorded_explorer_lines.txt`` (its numbers are python-control's margins, checked
    against an independent computation in test_margins and test_rst; here, its words)."""
    import difflib
    want, got = RECORDED_LINES.read_text(encoding="utf-8"), _line_cases()
    assert got == want, "".join(difflib.unified_diff(want.splitlines(True), got.splitlines(True), "recorded", "now"))


def test_the_browser_rounding_the_given_roots_to_the_sliders_steps_redraws_nothing():
    """The browser's slider holds a value on its step and sends it back when it is drawn (0.6 + 0.5j's 39.8056
    degrees comes back as 39.8, its |z| 0.78102 as 0.781): the design stays the given one, and nothing is redrawn;
    a move by one step is a move."""
    explorer = explore.widget(ROOTS, n_p=6, model=1)
    drawn, png = explorer.drawn, explorer.panels["y"].value
    for s in explorer.sliders.values():
        if isinstance(s, explore.W.FloatSlider):
            s.value = round(s.value / s.step) * s.step          # what the browser sends back
    assert explorer.design() == drawn and explorer.panels["y"].value is png
    assert list(explorer.design()[0]) == [complex(z) for z in ROOTS]
    explorer.sliders["ang1"].value = explorer.sliders["ang1"].value + explorer.sliders["ang1"].step
    assert explorer.design() != drawn and explorer.drawn == explorer.design()


def test_after_a_faster_design_the_curves_still_reach_the_end_of_the_time_axis_that_stays():
    """A root dragged from 0.96 to 0.91 halves the horizon the step needs (20 s to 10 s), but the time axis keeps
    its limits (so the frame holds still): the step and effort curves then run to the axis's end, not half-way."""
    explorer = explore.widget([0.96, 0.77, -0.5, 0.6 + 0.5j, 0.6 - 0.5j], n_p=6, model=1)
    end = explorer.picture.axes["y"].get_xlim()[1]
    explorer.sliders["r1"].value = 0.91
    assert explorer.picture.axes["y"].get_xlim()[1] == end
    for key in ("y", "u"):
        t = explorer.picture.lines[key].get_data()[0]
        assert t[-1] >= end - 0.04 - 1e-9, (key, t[-1], end)


def test_the_sliders_span_the_area_name_their_unit_and_take_a_typed_value():
    """A slider's track spans the explorer's width (at its old 124 px, 3 px moved a root by 0.05), its name is
    shown in full beside it, the angle says it is in degrees, and its number is one a student can type into
    (ipywidgets' readout)."""
    e = explore.Explorer(data.closed_loop_roots(), 6, 1)
    sliders = [s for k, s in e.sliders.items() if k != "model"]
    assert all(s.layout.width == "95%" and s.style.description_width == "8em" and s.readout for s in sliders)
    assert [s.description for k, s in e.sliders.items() if k.startswith("ang")] == ["pair 1 angle (°)"]
    e.sliders["r1"].value = 0.905                      # a typed value is the design's
    assert e.drawn[0][0] == pytest.approx(0.905)


def test_the_plots_are_the_picture_cut_into_its_panels_which_a_phone_stacks():
    """The explorer shows the picture as its seven plots, each an image, a row of the picture side by side: each
    image is the picture's pixels inside that plot's tile (decoded here from the whole picture's PNG), the tiles
    covering the picture once, and each holding its whole plot frame; on a narrow screen the rows wrap, so the
    plots stack, and the sensitivities' (the picture's width) scroll sideways in a box of their own. The line stays
    the explorer's first HTML widget and the controls keep within the screen (95 %)."""
    import io

    from PIL import Image
    e = explore.Explorer(data.closed_loop_roots(), 6, 1)
    rows = e.plot.children
    assert [[c for c in row.children] for row in rows] == [[e.panels[k] for k in r] for r in explore.PANELS]
    assert all("rgo-plots-row" in row._dom_classes for row in rows) and "rgo-plots-wide" in rows[-1]._dom_classes
    whole = np.asarray(Image.open(io.BytesIO(e.picture.png())).convert("RGB"))
    tiles = e.picture.tiles()
    covered = np.zeros(whole.shape[:2], dtype=int)
    renderer = e.picture.fig.canvas.get_renderer()
    for key, (top, bottom, left, right) in tiles.items():
        panel = np.asarray(Image.open(io.BytesIO(e.panels[key].value)).convert("RGB"))
        assert np.array_equal(panel, whole[top:bottom, left:right]), key
        covered[top:bottom, left:right] += 1
        frame = e.picture.axes[key].get_window_extent(renderer)
        assert left <= frame.x0 and frame.x1 <= right and top <= whole.shape[0] - frame.y1 \
            and whole.shape[0] - frame.y0 <= bottom, key
    assert (covered == 1).all(), "the tiles do not cover the picture once"
    css = e.children[-1].value
    assert css == explore.LAYOUT_CSS and "flex-flow: row wrap" in css and "@media (max-width: 700px)" in css
    assert ".rgo-plots-wide { overflow-x: auto; }" in css
    assert [c for c in e.children if type(c).__name__ == "HTML"][0] is e.line
    assert e.sliders["model"].layout.width == "95%" and e.own.layout.width == "95%"


