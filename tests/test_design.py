"""The design toolkit: the Diophantine solver, Youla's parameterisation, and their refusals (with hypothesis)."""
import control
import numpy as np
import pytest
from conftest import examples
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from rgo import design

# derandomized by the stable profile (tests/conftest.py): the same examples on every run, so CI cannot turn red by
# chance; make test-deep draws afresh. max_examples counts passing
# examples only: a draw filtered by assume() is discarded and another drawn, so each test runs this many real cases
SETTINGS = settings(max_examples=examples(60), suppress_health_check=[HealthCheck.too_slow])
SOLVER = settings(SETTINGS, max_examples=examples(300))
YOULA = settings(SETTINGS, max_examples=examples(150))
ROOT = st.floats(-1.5, 1.5).filter(lambda r: abs(r) > 0.05)   # a root near 0 only lowers the degree in z^-1


@st.composite
def plants(draw):
    """Random coprime A (monic, stable or not) and strictly proper B, and a random stable T of admissible degree."""
    na = draw(st.integers(1, 5))
    nb = draw(st.integers(1, 5))
    delay = draw(st.integers(1, 3))
    ra = draw(st.lists(ROOT, min_size=na, max_size=na))
    rb = draw(st.lists(ROOT, min_size=max(nb - delay, 0), max_size=max(nb - delay, 0)))
    gain = draw(st.floats(0.1, 5.0))
    A = design.poly_from_roots(ra)
    B = np.concatenate([np.zeros(delay), gain * design.poly_from_roots(rb)]) if rb else np.r_[np.zeros(delay), gain]
    nt_max = max(design.degree(A) + design.degree(B) - 1, design.degree(B))
    nt = draw(st.integers(1, nt_max))
    rt = draw(st.lists(st.floats(-0.9, 0.9), min_size=nt, max_size=nt))
    T = design.poly_from_roots(rt)
    # keep well-conditioned, coprime draws only
    gap = min((abs(a - b) for a in design.roots_z(A) for b in design.roots_z(B)), default=1.0)
    return A, B, T, gap


def _AF_BG(A, B, F, G):
    """A F + B G multiplied out here, coefficient by coefficient (not design.characteristic, which is under test)."""
    n = max(len(A) + len(F), len(B) + len(G)) - 1
    out = np.zeros(n)
    for i, a in enumerate(A):
        for j, f in enumerate(F):
            out[i + j] += a * f
    for i, b in enumerate(B):
        for j, g in enumerate(G):
            out[i + j] += b * g
    return out


@SOLVER
@pytest.mark.filterwarnings("ignore::rgo.design.NearCommonRootWarning")   # a close pole and zero: designed, and said
@given(plants())
def test_diophantine_solves_the_equation(p):
    A, B, T, gap = p
    assume(gap >= 0.05)
    F, G = design.diophantine(A, B, T)
    lhs = _AF_BG(A, B, F, G)
    T_pad = np.pad(T, (0, lhs.size - T.size))
    assert F[0] == 1 and design.degree(F) <= design.degree(B) - 1 and design.degree(G) <= max(design.degree(A) - 1, 0)
    assert np.allclose(lhs, T_pad, rtol=1e-9, atol=1e-9 * np.abs(T).max())


@YOULA
@given(plants(), st.integers(0, 6))
def test_every_youla_controller_gives_the_same_closed_loop_and_the_norm_never_grows(p, max_np):
    A, B, T, gap = p
    assume(gap >= 0.05)
    F0, G0 = design.diophantine(A, B, T)
    norms = [float(np.sqrt(np.sum(np.square(G0))))]           # ||G||_2, summed here
    for n_p in range(max_np + 1):
        F, G, P = design.youla(A, B, F0, G0, n_p)
        lhs = _AF_BG(A, B, F, G)
        assert np.allclose(lhs, np.pad(T, (0, lhs.size - T.size)), rtol=1e-9, atol=1e-8 * max(1.0, np.abs(F).max()))
        norms.append(float(np.sqrt(np.sum(np.square(G)))))
    assert all(a >= b - 1e-9 * max(1.0, a) for a, b in zip(norms, norms[1:]))


@SETTINGS
@given(st.lists(st.floats(-0.95, 0.95), min_size=1, max_size=3), st.floats(-0.95, 0.95), st.lists(st.floats(-0.9, 0.9), min_size=0, max_size=2))
def test_a_planted_common_root_is_refused_and_named(ra, shared, rb):
    # a "root" at z = 0 only lowers a polynomial's degree in z^-1
    assume(min((abs(shared - r) for r in ra), default=1) >= 1e-3 and abs(shared) >= 0.05 and min(abs(r) for r in ra) >= 0.05)
    A = design.poly_from_roots(ra + [shared])
    B = np.r_[0, design.poly_from_roots(rb + [shared])]
    T = np.r_[1.0, -0.5]
    with pytest.raises(ValueError, match="common root at z = |share a root"):
        design.diophantine(A, B, T)


def test_worked_example_of_section_6_5():
    A, B = [1, -1.065, 0.0833], [0, 1, -0.1]
    T = design.poly_from_roots([0.8, 0.6 + 0.4j, 0.6 - 0.4j])
    F0, G0 = design.diophantine(A, B, T)
    assert F0[1] == pytest.approx(21.6424, abs=1e-4) and G0 == pytest.approx([-22.5774, 22.1881], abs=1e-4)
    H = design.precompensator(B, T)
    y = np.zeros(300)                                    # the loop F u = H r - G y around A y = B u, stepped by hand
    u = np.zeros(300)
    for k in range(300):
        y[k] = 1.065 * (y[k - 1] if k >= 1 else 0) - 0.0833 * (y[k - 2] if k >= 2 else 0) \
            + (u[k - 1] if k >= 1 else 0) - 0.1 * (u[k - 2] if k >= 2 else 0)
        u[k] = H - G0[0] * y[k] - G0[1] * (y[k - 1] if k >= 1 else 0) - F0[1] * (u[k - 1] if k >= 1 else 0)
    assert y[-1] == pytest.approx(1.0, abs=1e-9), "the precompensator must give unit DC gain from r to y"
    cl = design.closed_loop(A, B, F0, G0, H, 1.0, integral=False)
    t = np.arange(300.0)
    assert np.ravel(control.step_response(cl["r->y"], T=t).outputs) == pytest.approx(y, abs=1e-9)
    assert np.ravel(control.step_response(cl["r->u"], T=t).outputs) == pytest.approx(u, abs=1e-9)


def test_solution_cases_and_sylvester_shape():
    assert design.solution_case(2, 2, 3)["case"] == "unique"
    A, B, T = [1, -1.065, 0.0833], np.array([0, 1, -0.1]), design.poly_from_roots([0.8, 0.6 + 0.4j, 0.6 - 0.4j])
    assert design.solution_case(A, B, T) == design.solution_case(2, 2, 3)         # polynomials or their degrees
    assert design.solution_case(A, B, T, nf=[1, 0.5, 0.2], ng=3)["case"] == "infinitely many"
    assert design.sylvester([1, -2.5757, 2.5753, -1.2444, 0.2446], [0, 0, 0, 0, 1.177e-3, 1.5332e-3]).shape == (8, 8)


def test_integrator_precompensator_and_export(tmp_path):
    G = np.array([2.0, -1.0, 0.5])
    assert design.integrator_precompensator(G) == 1.5
    rec = design.export_controller([1, 0.3], G, tmp_path / "c.json")
    assert rec["h"] == 1.5 and (tmp_path / "c.json").read_text().startswith("{")
    design.export_controller([1, 0.3], G, tmp_path / "c.csv")
    assert (tmp_path / "c.csv").read_text().splitlines()[0] == "index,F,G"


@pytest.mark.parametrize("args, message", [
    (([2, -1], [0, 1], [1, -0.5]), "A must be monic"),
    (([1, -1], [0, 1], [2, -0.5]), "T must be monic"),
    (([1, -1], [1, 1], [1, -0.5]), "B must be strictly proper"),
    (([1, -0.5], [0, 1], [1, -0.5, 0.1, 0.2]), "T has degree 3, more than na \\+ nb - 1 = 1"),
    (([], [0, 1], [1]), "A must be a non-empty"),
    (([1, np.nan], [0, 1], [1]), "A holds NaN or inf"),
    (([1, -0.5], [0, np.inf], [1]), "B holds NaN or inf"),
])
def test_diophantine_refuses_bad_input(args, message):
    with pytest.raises(ValueError, match=message):
        design.diophantine(*args)


def test_a_closed_loop_root_outside_the_unit_circle_is_refused_unless_asked():
    A, B = [1, -1.065, 0.0833], [0, 1, -0.1]
    T = design.poly_from_roots([1.2, 0.6 + 0.4j, 0.6 - 0.4j])
    with pytest.raises(ValueError, match=r"T has a root at z = 1.2 .*allow_unstable=True"):
        design.diophantine(A, B, T)
    with pytest.raises(ValueError, match="on or outside the unit circle"):
        design.controller_family(A, B, design.poly_from_roots([1.0, 0.5, 0.2]), max_np=1)
    with pytest.warns(UserWarning, match="would be unstable"):
        F, G = design.diophantine(A, B, T, allow_unstable=True)
    assert np.allclose(_AF_BG(A, B, F, G)[: T.size], T)


@pytest.mark.parametrize("args, message", [
    ((2.5, 2, 3), "na must be a non-negative integer or the polynomial A"),
    ((2, "B", 3), "nb must be a non-negative integer or the polynomial B"),
    (([1, -0.5], [[0, 1]], 3), "B must be a non-empty 1-D array"),
    ((2, 0, 1), "nb must be at least 1"),
])
def test_solution_case_refuses_by_name(args, message):
    with pytest.raises(ValueError, match=message):
        design.solution_case(*args)


def test_youla_refuses_bad_order():
    with pytest.raises(ValueError, match="n_p must be a non-negative integer"):
        design.youla([1, -0.5], [0, 1], [1], [0.5], -1)
