"""Malformed input, everywhere in the methods: every public function of rgo.poly, rgo.design, rgo.robust, rgo.ident
and rgo.sim, called with one argument at a time replaced by something malformed for what it means (wrong shapes,
empty arrays, NaN and inf, complex where real is meant, strings, None, non-monic A, B without its delay, zero or
negative Ts, negative or fractional counts, ...), must answer with a ValueError or TypeError whose message names
that argument: never another exception (IndexError, LinAlgError, ZeroDivisionError, ...), a numpy warning, or a
result (a silent NaN or a wrong answer).

Each function has a valid call here (the test checks that it runs); the cases are generated from it, argument by
argument, from the malformed values of the argument's kind.
"""
import re
import tempfile
import warnings
from pathlib import Path

import control
import numpy as np
import pytest

from rgo import design, ident, poly, robust, rst, sim

nan, inf = float("nan"), float("inf")

# ---------------------------------------------------------------------------------------- malformed values by kind
ARRAY = [[], [[1.0, -0.5]], [1.0, nan], [1.0, inf], np.array([1.0, 0.5j]), [1.0, 0.5j], "abc", None, {"a": 1}]
KINDS = {
    "poly": ARRAY,                                                     # any polynomial in z^-1
    "monic": ARRAY + [[2.0, -0.5], [0.0, 1.0]],                       # A, T, F: A[0] == 1
    "proper": ARRAY + [[1.0, 0.5]],                                   # B: its delay as a leading zero
    "signal": [[], [[1.0, 2.0]], [1.0, nan, 2.0], [inf, 1.0, 2.0], np.array([1.0, 0.5j, 2.0]), "abc", None],
    "Ts": [0, -0.04, nan, inf, "0.04", None, 0.04j, [0.04]],
    "positive": [0, -1.0, nan, inf, "1", None, 1j, [1.0]],
    "count": [0, -1, 1.5, "3", None, True, nan],                      # a positive whole number
    "order": [-1, 1.5, "3", None, nan],                               # a non-negative whole number
    "real": [nan, inf, "x", None, 1j, [1.0]],
    "flag": ["yes", None, 2, 1.0],
    "reading": [nan, "x", None, 1j, [1.0, nan], np.array([1.0, 0.5j])],      # a converter's input: a number or array
    "loop": [1.0, "L", None, control.tf([1], [1, 1]), control.tf([0.5], [1, -0.5], True),
             control.tf([[[1]], [[1]]], [[[1, -0.5]], [[1, -0.5]]], 1.0)],
    "roots": [[[0.5, 0.2]], "abc", None, [nan, 0.5], [0.5 + 0.2j], [inf]],
    "matrix": [[], [1.0, 2.0], [[nan, 1.0], [1.0, 1.0]], "abc", None, [[1.0, 0.5j], [1.0, 1.0]]],
    "stack": [[], [[nan, 1.0]], "abc", None, [[[1.0]]], [[2.0, -0.5]]],       # rows of monic A (or of B)
    "rows": [[], [[nan, 1.0]], "abc", None, [[[1.0]]], [[0.0, 1.0]], [[1.0, 0.5j]]],   # rows c_0 + c_1 z^-1 ..., c_0 != 0
    "nonnegative": [-1.0, nan, inf, "1", None, 1j, [1.0]],
    "controllers": [None, "abc", {"c": "FG"}, {"c": ([1.0],)}, [([1.0], [0.5])], {"c": ([2.0], [0.5])}],
    "model": [None, "abc", 3, ident.ResidualTest],
    "plant": [None, "abc", 3],
    "anyplant": [None, "G", 3, ([1.0, -0.5],), ([2.0, -0.5], [0.0, 1.0]), ([1.0, nan], [0.0, 1.0]),
                 ([1.0, -0.5], "B"), control.tf([1, 2, 3], [1, 1], 0.1), control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]])],
    "prop_plant": [([1.0, -0.5], [1.0, 0.5])],                                 # a plant without delay: no design
    "freqs": [[], [[1.0, 2.0]], [1.0, nan], [-1.0, 1.0], [1.0, 99.0], "abc", None, np.array([1.0, 0.5j])],
    "names": [[], ["Q"], "abc", None],
    "tf": [1.0, "G", None, control.tf([1, 2, 3], [1, 1]), control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.0]]),
           control.tf([[[1]], [[1]]], [[[1, 1]], [[1, 1]]])],                 # a SISO proper TransferFunction
    "family": [None, "abc", {}, {"min": "FGP"}, [([1.0], [0.5], [])]],           # a controller_family dict
    "name": [None, 3, "", "zz"],                                                 # one of a few names
    "terms": [None, "abc", 3, [("np0",)], [("zz", "F", 0)], [("np0", "F", 99)]],  # (controller, term, index) triples
}

# ---------------------------------------------------------------------------------------- a valid call of each
A, B, T = [1.0, -0.5], [0.0, 1.0], [1.0, -0.2]
Ai = design.with_integrator(A)
F, G = design.diophantine(Ai, B, [1.0, -0.6, 0.08])
L = robust.loop(Ai, B, F, G, 0.1)
U = ident.prbs(60, seed=1)
Y = ident.simulate(A, B, U)
MODEL = ident.arx(U, Y, 1, 1, 1, 0.04)
OE_Y = ident.simulate([1.0, -0.5], [0.0, 1.0], U)
CL = design.closed_loop(Ai, B, F, G, 1.0, 0.1, integral=True)["r->y"]
FAMILY = design.controller_family(A, B, T, max_np=1)
K = rst.rst_design((A, B), [0.5, 0.3], Ts=0.1, integral=True)

#: function -> (positional arguments with their kinds, keyword arguments with their kinds); a kind None is not varied
CALLS = {
    poly.check: ([("name", "p", None), ("p", A, "poly")], []),
    poly.on_unit_circle: ([("p", A, "poly"), ("w", [0.1, 0.2], "signal")], []),
    poly.to_tf: ([("num", B, "poly"), ("den", A, "poly"), ("Ts", 0.1, "Ts")], []),
    poly.vanishes_at_one: ([("p", A, "poly")], []),
    poly.from_tf: ([("sys", control.tf([12.0], [0.25, 1.0, 0.0]), "tf")], [("Ts", 0.04, "Ts")]),
    design.degree: ([("p", A, "poly")], []),
    design.roots_z: ([("p", A, "poly")], []),
    design.poly_from_roots: ([("roots", [0.5, 0.2], "roots")], []),
    design.check_roots: ([("name", "roots", None), ("roots", [0.5, 0.2], "roots")], []),
    design.common_roots: ([("A", A, "monic"), ("B", B, "poly")], [("tol", 1e-4, "positive")]),
    design.solution_case: ([("na", 1, "order"), ("nb", 1, "order"), ("nt", 1, "order")], []),
    design.sylvester: ([("A", A, "monic"), ("B", B, "proper")], [("nf", 0, "order"), ("ng", 0, "order")]),
    design.sylvester_condition: ([("A", A, "monic"), ("B", B, "proper")], []),
    design.check_stable_roots: ([("T", T, "monic")], [("allow_unstable", False, "flag")]),
    design.diophantine: ([("A", A, "monic"), ("B", B, "proper"), ("T", T, "monic")],
                         [("tol", 1e-12, "positive"), ("allow_unstable", False, "flag")]),
    design.youla: ([("A", Ai, "monic"), ("B", B, "proper"), ("F0", F, "monic"), ("G0", G, "poly"), ("n_p", 1, "order")], []),
    design.padd: ([("p", A, "poly"), ("q", B, "poly")], []),
    design.controller_family: ([("A", A, "monic"), ("B", B, "proper"), ("T", T, "monic")],
                               [("max_np", 1, "order"), ("allow_unstable", False, "flag"), ("tol", 1e-12, "positive")]),
    design.family_term: ([("family", FAMILY, "family"), ("controller", "np0", "name"), ("term", "F", "name"),
                          ("index", 0, "order")], []),
    design.family_terms: ([("A", A, "monic"), ("B", B, "proper"), ("T", T, "monic"), ("terms", [("np0", "F", 0)], "terms")],
                          [("max_np", 1, "order")]),
    design.with_integrator: ([("A", A, "monic")], []),
    design.without_integrator: ([("Ai", Ai, "monic")], []),
    design.characteristic: ([("A", Ai, "poly"), ("B", B, "poly"), ("F", F, "poly"), ("G", G, "poly")], []),
    design.characteristic_roots: ([("A", Ai, "poly"), ("B", B, "poly"), ("F", F, "poly"), ("G", G, "poly")],
                                  [("tol", 1e-10, "positive")]),
    design.precompensator: ([("B", B, "poly"), ("T", T, "poly")], []),
    design.integrator_precompensator: ([("G", G, "poly")], []),
    design.l2_norm: ([("p", G, "poly")], []),
    design.loop_polynomials: ([("A", Ai, "monic"), ("B", B, "poly"), ("F", F, "monic"), ("G", G, "poly")],
                              [("integral", True, "flag")]),
    design.closed_loop: ([("A", Ai, "monic"), ("B", B, "poly"), ("F", F, "monic"), ("G", G, "poly"), ("H", 1.0, "real")],
                         [("Ts", 0.1, "Ts"), ("integral", True, "flag")]),
    design.settling_time: ([("t", [0.0, 1.0, 2.0], "signal"), ("y", [0.5, 0.9, 1.0], "signal")],
                           [("band", 0.02, "positive"), ("final", 1.0, "real")]),
    design.bandwidth_Hz: ([("G", CL, "loop"), ("Ts", 0.1, "Ts")], []),
    design.around: ([("roots", [0.5, 0.4], "roots")], [("faster", 0.87, "positive"), ("slower", 0.58, "positive")]),
    design.comparison: ([("roots", [0.5, 0.4], "roots")], []),
    design.comparison_responses: ([("designs", {"a": [0.5]}, None), ("A", Ai, "monic"), ("B", B, "proper"), ("Ts", 0.1, "Ts")],
                                  [("n", 5, "count")]),
    design.roots_text: ([("roots", [0.5, 0.4], "roots")], []),
    design.reconstruct_plant: ([("A", A, "monic"), ("B", B, "proper"), ("T", T, "monic"), ("F_printed", [1.0], "monic"),
                                ("G_printed", [0.5, -0.2], "poly")], []),
    design.export_controller: ([("F", [1.0, 0.2], "monic"), ("G", G, "poly"),
                                ("path", Path(tempfile.gettempdir()) / "rgo-bad-input" / "c.json", None)], []),
    design.mismatch_condition: ([("A_hat", A, "monic"), ("B_hat", B, "proper"), ("A", A, "monic"), ("B", B, "proper"),
                                 ("G", G, "poly"), ("T", T, "monic")], [("n", 16, "count")]),
    robust.controller: ([("order", 6, None)], []),
    rst.as_plant: ([("plant", (A, B), "anyplant")], [("Ts", 0.1, "Ts")]),
    rst.most_roots: ([("plant", (A, B), "anyplant")], [("Ts", 0.1, "Ts"), ("integral", True, "flag")]),
    rst.rst_design: ([("plant", (A, B), "anyplant"), ("roots", [0.5, 0.3], "roots")],
                [("Ts", 0.1, "Ts"), ("n_p", 1, "order"), ("integral", True, "flag"), ("allow_unstable", False, "flag"),
                 ("tol", 1e-12, "positive"), ("reference", "gain", "name")]),
    rst.frequency_grid: ([("Ts", 0.1, "Ts")], [("n", 10, "count")]),
    rst.horizon: ([("roots", [0.5, 0.3], "roots"), ("Ts", 0.1, "Ts")], []),
    rst.templates: ([("f_Hz", [0.1, 1.0], "freqs"), ("Ts", 0.1, "Ts")],
                    [("modulus_margin", 0.5, "positive"), ("delay_margin_s", 0.1, "positive")]),
    rst.thesis_controller: ([("order", 6, None)], []),
    rst.from_fg: ([("Ai", Ai, "monic"), ("B", B, "poly"), ("F", F, "monic"), ("G", G, "poly"), ("Ts", 0.1, "Ts")], []),
    rst.fit_roots: ([("roots", [0.5, 0.3], "roots"), ("most", 1, "order")], []),
    rst.sensitivity_figure: ([("controllers", K, None)], [("f_Hz", [0.1, 1.0], "freqs"), ("modulus_margin", 0.5, "positive"),
                                                          ("delay_margin_s", 0.1, "positive"), ("names", ["d->y"], "names")]),
    rst.Controller: ([("A", A, "monic"), ("B", B, "poly"), ("R", K.R, "monic"), ("S", K.S, "poly"), ("T", K.T, "poly"),
                      ("Ts", 0.1, "Ts")], [("integral", True, "flag"), ("P", [], None)]),
    robust.loop: ([("Ai", Ai, "monic"), ("B", B, "poly"), ("F", F, "monic"), ("G", G, "poly")], [("Ts", 0.1, "Ts")]),
    robust.frequency_response: ([("L", L, "loop"), ("f_Hz", [0.1, 1.0], "signal")], []),
    robust.crossings: ([("L", L, "loop")], []),
    robust.nyquist_count: ([("L", L, "loop")], []),
    robust.margins: ([("L", L, "loop")], []),
    robust.margin_summary: ([("Ai", Ai, "monic"), ("B", B, "poly"), ("controllers", {"c": (F, G)}, "controllers")],
                            [("Ts", 0.1, "Ts")]),
    robust.noise_responses: ([("Ai", Ai, "monic"), ("B", B, "poly"), ("F", F, "monic"), ("G", G, "poly"),
                              ("f_Hz", [0.1, 1.0], "signal")], [("Ts", 0.1, "Ts"), ("integral", True, "flag")]),
    robust.max_root_magnitude: ([("A", A, "monic"), ("B", B, "poly"), ("F", F, "poly"), ("G", G, "poly")], []),
    robust.schur_cohn_stable: ([("c", [[1.0, -0.5]], "rows")], []),
    robust.stacked_max_roots: ([("A_stack", [A, A], "stack"), ("B_stack", [B, B], "stack"), ("F", F, "monic"), ("G", G, "poly")], []),
    robust.stacked_stable: ([("A_stack", [A, A], "stack"), ("B_stack", [B, B], "stack"), ("F", F, "monic"), ("G", G, "poly")], []),
    robust.monte_carlo: ([("theta", [-0.5, 1.0], "signal"), ("cov", np.eye(2) * 1e-4, "matrix"),
                          ("controllers", {"c": (F, G)}, "controllers")],
                         [("n", 10, "count"), ("na", 1, "order"), ("nk", 1, "count"), ("integral", True, "flag")]),
    ident.prbs: ([("n", 20, "count")], [("amplitude", 1.0, "positive"), ("clock", 1, "count")]),
    ident.regressors: ([("u", U, "signal"), ("y", Y, "signal"), ("na", 1, "order"), ("nb", 1, "count"), ("nk", 1, "count")], []),
    ident.arx: ([("u", U, "signal"), ("y", Y, "signal"), ("na", 1, "order"), ("nb", 1, "count"), ("nk", 1, "count")],
                [("Ts", 0.04, "Ts")]),
    ident.oe: ([("u", U, "signal"), ("y", OE_Y, "signal"), ("nb", 1, "count"), ("nf", 1, "count"), ("nk", 1, "count")],
               [("Ts", 0.04, "Ts")]),
    ident.inverse_gram: ([("Phi", [[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]], "matrix")], []),
    ident.simulate: ([("A", A, "monic"), ("B", B, "poly"), ("u", U, "signal")], []),
    ident.dc_gain: ([("A", A, "monic"), ("B", B, "poly")], []),
    ident.fit_percent: ([("y", Y, "signal"), ("yhat", Y * 0.9, "signal")], []),
    ident.compare: ([("A", A, "monic"), ("B", B, "poly"), ("u", U, "signal"), ("y", Y, "signal")],
                    [("initial", "estimate", "name")]),
    ident.gain_crossing: ([("A", A, "monic"), ("B", B, "poly"), ("Ts", 0.04, "Ts"), ("f_Hz", [0.1, 1.0, 5.0], "signal")], []),
    ident.order_scan: ([("u_est", U[:30], "signal"), ("y_est", Y[:30], "signal"), ("u_val", U[30:], "signal"),
                        ("y_val", Y[30:], "signal")],
                       [("na_range", range(1, 2), None), ("nb_range", range(1, 2), None), ("nk_range", range(1, 2), None),
                        ("Ts", 0.04, "Ts")]),
    ident.residual_test: ([("model", MODEL, "model"), ("u", U, "signal"), ("y", Y + 0.01 * np.sin(np.arange(60)), "signal")],
                          [("max_lag", 5, "count"), ("level", 0.95, "positive")]),
    ident.rounding_study: ([("A", A, "monic"), ("B", B, "poly")], [("n", 10, "count"), ("half_ulp", 5e-5, "positive")]),
    ident.typo_candidates: ([("A", A, "monic"), ("B", B, "poly"), ("pole_magnitudes", [0.5], "signal"),
                             ("dc_gain_printed", 2.0, "real")], [("top", 1, "count")]),
    sim.quantise: ([("v", 1.0, "reading")], [("bits", 12, "count"), ("full_scale", 10.0, "positive")]),
    sim.reference: ([("n", 10, "count")], [("f_Hz", 0.13, "positive"), ("amplitude", 2.0, "positive"), ("Ts", 0.04, "Ts")]),
    sim.ARXPlant: ([("A", A, "monic"), ("B", B, "proper")], [("y0", 0.0, "real")]),
    sim.FrictionLeg: ([("A", A, "monic"), ("B", B, "proper")], [("coulomb_V", 0.15, "nonnegative"), ("seed", 0, None)]),
    sim.realtime_loop: ([("plant", sim.ARXPlant(A, B), "plant"), ("F", F, "monic"), ("G", G, "poly"), ("ref", np.ones(5), "signal")],
                        [("u_limit", 10.0, "positive"), ("Ts", 0.04, "Ts")]),
    sim.linear_response: ([("A", A, "monic"), ("B", B, "poly"), ("F", F, "monic"), ("G", G, "poly"), ("ref", np.ones(5), "signal")], []),
}

#: values of a kind that are fine for a particular argument (it means more than its kind says)
ALLOWED = {
    (design.sylvester, "nf", "None"), (design.sylvester, "ng", "None"),        # None: the minimal order
    (design.bandwidth_Hz, "Ts", "None"),                                         # None: G's own Ts
    (rst.rst_design, "n_p", "None"),                                             # None: the minimal order
    (rst.templates, "delay_margin_s", "None"), (rst.sensitivity_figure, "delay_margin_s", "None"),   # one sample
    (rst.sensitivity_figure, "f_Hz", "None"),                                    # the default grid
}


def _fresh(v):
    """A new copy of a valid argument (a call must not see what an earlier one did to it)."""
    if isinstance(v, np.ndarray):
        return v.copy()
    if isinstance(v, sim.ARXPlant):
        return sim.ARXPlant(v.A, v.B)
    return v


def _cases(f):
    """(where, index, name, bad value) for every malformed value of every argument of ``f``."""
    args, kwargs = CALLS[f]
    return [(where, i, name, bad) for where, items in (("arg", args), ("kw", kwargs))
            for i, (name, _, kind) in enumerate(items) for bad in KINDS.get(kind, [])
            if (f, name, repr(bad)) not in ALLOWED]


def _call(f, where=None, i=None, bad=None):
    args, kwargs = CALLS[f]
    a = [_fresh(v) for _, v, _ in args]
    k = {n: _fresh(v) for n, v, _ in kwargs}
    if where == "arg":
        a[i] = bad
    elif where == "kw":
        k[kwargs[i][0]] = bad
    return f(*a, **k)


def test_there_are_a_thousand_cases_and_every_public_method_has_a_valid_call():
    import inspect
    assert sum(len(_cases(f)) for f in CALLS) >= 1000
    public = {f for mod in (poly, design, robust, rst, ident, sim) for name, f in vars(mod).items()
              if not name.startswith("_") and (inspect.isfunction(f) or (inspect.isclass(f) and not issubclass(f, Warning)))
              and f.__module__ == mod.__name__ and "__mutmut" not in name}    # not a mutation tester's copies
    skipped = {robust.thesis_design, ident.select_structure, ident.ARXModel, ident.ResidualTest,
               sim.Replay}   # no argument to malform; a frame; records
    assert public - skipped - set(CALLS) == set(), "a public function with no valid call here"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for f in CALLS:
            _call(f)


def _problem(f, where, i, name, bad):
    """What is wrong with f's answer to one malformed argument, or None where it is refused by name."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")                  # a numpy warning is a failure, not an answer
        try:
            result = _call(f, where, i, bad)
        except (ValueError, TypeError) as exc:
            if re.search(rf"(?<!\w){re.escape(name)}(?!\w)", str(exc)):   # the name as a word, as spelt
                return None
            return f"{name}={bad!r}: the message does not name {name}: {exc}"
        except Exception as exc:                        # an IndexError, LinAlgError, a warning raised as an error ...
            return f"{name}={bad!r}: {type(exc).__name__}: {exc}"
    return f"{name}={bad!r}: accepted, returned {result!r:.120}"


@pytest.mark.parametrize("f", list(CALLS), ids=lambda f: f"{f.__module__[4:]}.{f.__name__}")
def test_malformed_input_is_refused_by_name(f):
    problems = [p for case in _cases(f) if (p := _problem(f, *case))]
    assert not problems, f"{f.__name__}: " + "; ".join(problems)
