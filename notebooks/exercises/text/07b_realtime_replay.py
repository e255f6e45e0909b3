# %% [markdown]
# # Exercise 6 — replay a tracking run through the real-time loop
#
# After §7.4–7.6 and Appendix A of the thesis. Replay the filtered 0.13 Hz square wave of amplitude 4 V for 60 s (`sim.reference`) through the Appendix A loop (`sim.realtime_loop`) around the friction leg `sim.FrictionLeg(A1, B1)` (defaults), once with the minimal-order controller and once with n_p = 6. Report the total variation Σ|Δu| of the control effort for each and which one is smoother: a dict `{'min': ..., 'np6': ..., 'smoother': 'min' or 'np6'}`. Then explain, in a sentence, where the effort goes.
#
# Write your answer in the cell marked **answer**, then run the grader cell. The grader says what is right, what is wrong, and gives a hint; it never shows the answer.

# %% tags=["parameters"]
output_dir = "../../build"
strict = False

# %%

import rgo
from rgo import grade, robust, sim

run = rgo.notebook.start("exercises/07b_realtime_replay", globals())   # checks every parameter
Ai, B, T, C = robust.thesis_design()
A1, B1 = rgo.data.orthosis_model(1)
ref = sim.reference(int(60 / sim.TS), 'square', 0.13, 4.0)

# %%
# answer
answer = None   # {'min': ..., 'np6': ..., 'smoother': ...}

# %% tags=["solution"]
tv = {k: sim.realtime_loop(sim.FrictionLeg(A1, B1), *C[k][:2], ref).effort_total_variation for k in ('min', 'np6')}
answer = {**tv, 'smoother': min(tv, key=tv.get)}
answer

# %%
feedback = grade.replay_effort(answer)
print(feedback)
if strict:
    feedback.require()
