"""
Active learning as an environment: MaskablePPO on ColourPool
============================================================

``colourgym/ColourPool-v1`` makes the choice of *which object to ask about* the action: the
observation is a pool of objects, the action picks one, the person names it, and the reward
is the held-out accuracy an evaluator learner gains from the answer. Its action masks mark
the objects not yet asked about, so sb3-contrib's ``MaskablePPO`` never wastes a question.
Needs ``pip install stable-baselines3 sb3-contrib`` (the ``test`` extra has them).
"""

# %%
import tempfile

import gymnasium as gym
from sb3_contrib import MaskablePPO
from sb3_contrib.common.maskable.utils import get_action_masks
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.logger import configure

import colourgym  # noqa: F401  (registers the environments)

options = dict(n_pool=16, n_test=40, question_budget=8)
env = gym.make("colourgym/ColourPool-v1", **options)
obs, info = env.reset(seed=0)
print({k: v.shape for k, v in obs.items()}, env.action_space)

# %%
# A few hundred steps of PPO: far too few to learn a good policy, enough to see the loop.
vec = make_vec_env("colourgym/ColourPool-v1", n_envs=1, seed=0, env_kwargs=options)
model = MaskablePPO("MultiInputPolicy", vec, n_steps=32, batch_size=16, n_epochs=2, seed=0)
model.set_logger(configure(tempfile.mkdtemp(), []))
model.learn(total_timesteps=128)

# %%
# One episode with the learned policy: eight questions, none repeated.
obs = vec.reset()
total, picked = 0.0, []
for _ in range(options["question_budget"]):
    action, _ = model.predict(obs, action_masks=get_action_masks(vec), deterministic=True)
    obs, reward, done, infos = vec.step(action)
    total += float(reward[0])
    picked.append(int(action[0]))
    if done[0]:
        break
repeats = len(picked) - len(set(picked))
print(f"asked about objects {picked}; reward {total:.3f}; repeats: {repeats}")
vec.close()
env.close()
