"""Assignment 07b, a tracking run through the real-time loop (§7.4–7.6, Appendix A): its graders and its
registry entry.

The notebook is ``notebooks/exercises/07b_realtime_replay.ipynb``; :data:`ASSIGNMENT` is what :data:`rgo.course.grade.ASSIGNMENTS` lists for it.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from ... import data, robust, sim
from ..grading import AnswerError, Assignment, Feedback, Part, choice, dict_answer, hashable, no_answer, numeric, pick

# ---------------------------------------------------------------- replays of the real-time loop (07b)
_REPLAY = {"kind": "square", "f_Hz": 0.13, "amplitude": 4.0, "seconds": 60.0}


def _replay_run(order, replay=None):
    """Model 1 with friction (``sim.FrictionLeg`` at its defaults) replayed under a Tables 6.1-6.3 controller
    ``order`` (``"min"``, ``"np0"``..``"np7"``) for ``replay`` (``kind``, ``f_Hz``, ``amplitude`` (V), ``seconds``)."""
    r = {**_REPLAY, **(replay or {})}
    Ai, B, T, C = robust.thesis_design()
    A1, B1 = data.orthosis_model(1)
    ref = sim.reference(int(r["seconds"] / sim.TS), r["kind"], r["f_Hz"], r["amplitude"])
    return sim.realtime_loop(sim.FrictionLeg(A1, B1), *C[order][:2], ref)


# ---------------------------------------------------------------- 07b: the real-time loop
FRICTION = {"worse-more": "the friction leg tracks worse than the linear loop, by more than 10 % (RMS error)",
            "worse": "the friction leg tracks worse, by 1 % to 10 %",
            "same": "they track alike (within 1 %)",
            "better": "the friction leg tracks better, by 1 % to 10 %",
            "better-more": "the friction leg tracks better, by more than 10 %"}


@lru_cache(maxsize=16)
def _run07b(order, replay):
    return _replay_run(order, dict(replay))


def _07b_graded(ans, replay, orders, *, attr, what, hint):
    """Grade one measure of the replays, controller by controller."""
    truth = [getattr(_run07b(k, hashable(replay)), attr) for k in sorted(orders)]
    return numeric(dict_answer(ans, orders), truth, what=what, rtol=0.01, hint=hint)


def _07b_a(ans, replay, orders):
    return _07b_graded(ans, replay, orders, attr="effort_total_variation", what="the total variations",
                       hint="sum |u(k) - u(k-1)| over the run (rgo.sim.Replay.effort_total_variation)")


def _07b_c(ans, replay, orders):
    return _07b_graded(ans, replay, orders, attr="tracking_rms", what="the RMS errors",
                       hint="sqrt(mean((y - ref)^2)) over the run (rgo.sim.Replay.tracking_rms)")


def _07b_b(ans, replay, orders):
    if ans is None:
        return no_answer()
    if (not isinstance(ans, (list, tuple)) or not all(isinstance(k, str) for k in ans)
            or sorted(k.strip() for k in ans) != sorted(orders)):
        raise AnswerError(f"answer must be a list of the controllers {list(orders)}, each once, smoothest first")
    tv = {k: _run07b(k, hashable(replay)).effort_total_variation for k in orders}
    right = sorted(orders, key=tv.get)
    fb = Feedback("", hint="the total variations of part (a): the smallest is the smoothest")
    for i, (k, r) in enumerate(zip((k.strip() for k in ans), right)):
        (fb.right if k == r else fb.wrong).append(f"place {i + 1} ({k}) is {'right' if k == r else 'wrong'}")
    return fb


def _friction_option(change):
    """The option of :data:`FRICTION` for the friction leg's RMS tracking error relative to the linear loop's minus
    one (``change``): beyond 10 % more, 1 % to 10 % more, within 1 %, 1 % to 10 % less, beyond 10 % less."""
    return ("worse-more" if change > 0.1 else "worse" if change > 0.01 else "same" if change >= -0.01
            else "better" if change >= -0.1 else "better-more")


def _07b_d(ans, replay, orders):
    order = orders[-1]
    run = _run07b(order, hashable(replay))
    Ai, B, T, C = robust.thesis_design()
    A1, B1 = data.orthosis_model(1)
    linear = float(np.sqrt(np.mean((sim.linear_response(A1, B1, *C[order][:2], run.ref) - run.ref) ** 2)))
    return choice(ans, FRICTION, _friction_option(run.tracking_rms / linear - 1),
                  hint="rgo.sim.linear_response gives the linear loop's y: compare the two RMS errors' ratio")


def _draw07b(rng):
    return {"replay": {"kind": pick(rng, ["square", "sine"]), "f_Hz": pick(rng, [0.1, 0.15, 0.2, 0.25]),
                       "amplitude": pick(rng, [2.0, 3.0, 4.0]), "seconds": 40.0},
            "orders": ("min", f"np{pick(rng, [1, 2, 3])}", f"np{pick(rng, [4, 5, 6, 7])}")}


ASSIGNMENT = Assignment(
    "07b_realtime_replay", "A tracking run through the real-time loop", "§7.4–7.6, Appendix A",
    "07b_closed_loop_replay", 40,
    ("run a controller in the sampled, quantised loop of Appendix A around a leg with friction",
     "measure tracking and control effort", "compare with the linear loop of Chapter 6"),
    {"replay": {"kind": "square", "f_Hz": 0.2, "amplitude": 3.0, "seconds": 40.0},
     "orders": ("min", "np3", "np6")},
    {"a": Part("the total variation of u for each controller", 2, "numeric", _07b_a),
     "b": Part("the controllers ranked by the smoothness of their effort", 1, "ranking", _07b_b),
     "c": Part("the RMS tracking error for each controller", 2, "numeric", _07b_c),
     "d": Part("friction leg against the linear loop (multiple choice)", 1, "choice", _07b_d, FRICTION)},
    _draw07b)
