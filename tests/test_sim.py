"""The Appendix A loop port: it is the linear closed loop of Chapter 6 when nothing saturates."""
import numpy as np
import pytest
from conftest import examples
from hypothesis import given, settings
from hypothesis import strategies as st

from rgo import data, robust, sim


@pytest.fixture(scope="module")
def setup():
    Ai, B, T, C = robust.thesis_design()
    A1, B1 = data.orthosis_model(1)
    return A1, B1, C


@pytest.mark.parametrize("name", ["min", "np3", "np6"])
def test_port_agrees_with_the_linear_closed_loop(setup, name):
    A1, B1, C = setup
    F, G, _ = C[name]
    ref = sim.reference(1000, "sine", 0.13, 2.0)
    run = sim.realtime_loop(sim.ARXPlant(A1, B1), F, G, ref, adc_bits=None, dac_bits=None)
    assert run.saturated == 0
    assert np.allclose(run.y, sim.linear_response(A1, B1, F, G, ref), atol=1e-10)


def test_quantisation_and_clamp_are_what_the_c_program_does(setup):
    A1, B1, C = setup
    F, G, _ = C["np6"]
    run = sim.realtime_loop(sim.ARXPlant(A1, B1), F, G, sim.reference(500, "square", 0.13, 4.0))
    lsb = 20 / 4096
    assert np.allclose(np.round(run.y / lsb) * lsb, run.y)
    big = sim.realtime_loop(sim.ARXPlant(A1, B1), F, G, 50 * np.ones(200))
    assert big.saturated > 0 and np.abs(big.u).max() <= 10


@settings(max_examples=examples(200))
@given(st.floats(-30.0, 30.0), st.integers(2, 16))
def test_the_loops_scalar_converter_is_the_array_one_and_rounds_to_its_grid(v, bits):
    lsb = 2 * sim.FULL_SCALE_V / 2 ** bits
    q = sim._quantise_scalar(v, bits)
    assert q == float(sim.quantise(v, bits))                                # the loop's fast path, same number
    assert -sim.FULL_SCALE_V <= q <= sim.FULL_SCALE_V - lsb                 # C's codes 0 .. 2^bits - 1
    assert (q / lsb) == round(q / lsb)                                      # on the converter's grid
    if -sim.FULL_SCALE_V <= v <= sim.FULL_SCALE_V - lsb:
        assert abs(q - v) <= lsb / 2 + 1e-12                                # in range: the nearest level
    else:
        assert q == (-sim.FULL_SCALE_V if v < 0 else sim.FULL_SCALE_V - lsb)   # out of range: clipped
    assert sim._quantise_scalar(v + lsb, bits) >= q                         # monotone


def test_reference_generator():
    r = sim.reference(2000, "sine", 0.25, 2.0, filtered=False)
    assert r.max() == pytest.approx(2.0, abs=1e-3)
    # the 0.5/0.5 filter has unit DC gain
    assert sim.reference(200, "square", 0.01, 4.0)[-1] == pytest.approx(4.0)
    printed = sim.reference(400, "as_printed", 0.1, 2.0, filtered=False)
    assert set(np.round(printed[printed <= 0], 6)) == {-4.0}


def test_friction_leg_sticks_and_holds(setup):
    A1, B1, _ = setup
    leg = sim.FrictionLeg(A1, B1, stiction_V=0.5)
    y0 = leg.output()
    for _ in range(10):
        leg.step(0.3)                      # below the breakaway drive: the leg stays put
    assert leg.output() == y0 and leg.stuck_samples == 10
    leg.step(2.0)
    for _ in range(5):
        leg.step(2.0)
    assert leg.output() != y0


@pytest.mark.parametrize("call, message", [
    (lambda: sim.reference(0), "n must be"),
    (lambda: sim.reference(10, "triangle"), "kind must be"),
    (lambda: sim.reference(10, f_Hz=20.0), "f_Hz must be"),
    (lambda: sim.realtime_loop(sim.ARXPlant([1, -0.5], [0, 1]), [1], [1], [1.0]), "ref must be"),
    (lambda: sim.realtime_loop(sim.ARXPlant([1, -0.5], [0, 1]), [1], [1], [1.0, np.nan]), "ref must be"),
    (lambda: sim.FrictionLeg([1, -0.5], [0, 1], coulomb_V=-1), "coulomb_V must be"),
])
def test_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()
