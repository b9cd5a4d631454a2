"""
A Gymnasium rollout: name each object, or ask the person
========================================================

``colourgym/ColourQuery-v0`` shows one object at a time. An agent either says a colour name,
scored against what the simulated person would call the object, or asks the person, whose
answer arrives in the next observation. Here an agent asks about the first objects it sees,
learns the seed paper's k-NN from the answers, and then names what it sees.
"""

# %%
# The environment: features mode draws each object's colour from the patch sampler (no GL),
# which is the fastest way to try an agent; ``obs_mode="image"`` renders with pyrender.
import gymnasium as gym
import numpy as np

import colourgym  # noqa: F401  (registers the environments)
from colourgym.learners import make_learner

env = gym.make("colourgym/ColourQuery-v0", obs_mode="features", episode_length=60)
names = env.unwrapped.names
ask = env.unwrapped.ask_action
print(f"{len(names)} names: {', '.join(names)}; action {ask} asks the person")

# %%
# The agent: ask about the first 20 objects, then name with the paper's k-NN.
obs, info = env.reset(seed=0)
X, y, rewards = [], [], []
model, last_rgb = None, None
for step in range(60):
    if obs["answer"] < len(names):  # the person's answer to the previous question
        X.append(last_rgb)
        y.append(names[obs["answer"]])
    if len(y) < 20:
        action = ask
    else:
        if model is None:  # fitted once, on the 20 answers
            model = make_learner("paper-knn", random_state=0).fit(np.array(X), np.array(y))
        action = names.index(model.predict(obs["mean_rgb"][None].astype(float))[0])
    last_rgb = obs["mean_rgb"].astype(float)
    obs, reward, terminated, truncated, info = env.step(action)
    rewards.append(reward)
    if terminated or truncated:
        break
said = [r for r in rewards if r != -0.1]
print(f"{len(y)} answers; then {len(said)} names, {sum(r > 0 for r in said)} of them right")
env.close()
