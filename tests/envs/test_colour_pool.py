"""ColourPool-v1 as reinforcement- and active-learning libraries use it."""

import multiprocessing as mp

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import colourgym  # noqa: F401  (registers the environments)
from colourgym.utils import ColourGymError

POOL = "colourgym/ColourPool-v1"
SMALL = {"n_pool": 12, "n_test": 20}


def test_gymnasium_check_env_with_render():
    env = gym.make(POOL, render_mode="rgb_array", **SMALL)
    check_env(env.unwrapped)  # the render check included (skip_render_check=False)
    env.close()


def test_gymnasium_passive_checker_and_render_frames():
    # gym.make wraps the env in the passive env checker; a rollout goes through it.
    env = gym.make(POOL, render_mode="rgb_array", **SMALL)
    obs, info = env.reset(seed=0)
    assert env.metadata["render_fps"] > 0
    first = env.render()
    assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3
    obs, *_ = env.step(int(np.flatnonzero(info["action_mask"])[0]))
    second = env.render()
    assert first.shape == second.shape and not np.array_equal(first, second)
    env.close()
    plain = gym.make(POOL, **SMALL)
    plain.reset(seed=0)
    assert plain.render() is None  # no render mode: nothing


def test_an_unknown_render_mode_is_refused():
    with pytest.raises(ColourGymError, match="unknown render_mode 'ansi'; valid: None, rgb_array"):
        gym.make(POOL, render_mode="ansi")


def test_stable_baselines3_check_env():
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gym.make(POOL, **SMALL)
    sb3_check_env(env.unwrapped, warn=True)  # raises on what SB3 cannot use
    env.close()


def test_a_repeated_pick_spends_the_step_and_asks_nothing():
    env = gym.make(POOL, **SMALL)
    obs, info = env.reset(seed=2)
    assert info["action_mask"].dtype == np.int8 and info["action_mask"].all()
    obs, r1, _, _, info = env.step(3)
    assert not info["repeated"] and info["n_answers"] == 1 and "answer" in info
    assert info["action_mask"][3] == 0 and info["action_mask"].sum() == SMALL["n_pool"] - 1
    np.testing.assert_array_equal(env.unwrapped.action_masks(), info["action_mask"] == 1)
    again, r2, term, trunc, info2 = env.step(3)
    assert info2["repeated"] and info2["n_answers"] == 1 and "answer" not in info2
    assert r2 == 0.0 and info2["accuracy"] == info["accuracy"]
    for key in obs:
        np.testing.assert_array_equal(obs[key], again[key])
    env.close()


def test_repeated_picks_count_against_the_budget_and_the_cost():
    env = gym.make(POOL, question_budget=4, reward="cost", **SMALL)
    env.reset(seed=0)
    steps = [env.step(0) for _ in range(4)]
    assert [s[1] for s in steps] == [-1.0] * 4
    assert [s[3] for s in steps] == [False, False, False, True]  # truncated at the budget
    assert steps[-1][4]["n_answers"] == 1
    env.close()


def test_v0_still_refuses_a_repeated_pick():
    env = gym.make("colourgym/ColourPool-v0", **SMALL)
    env.reset(seed=0)
    env.step(1)
    with pytest.raises(ColourGymError, match="already answered"):
        env.unwrapped.step(1)
    with pytest.raises(ColourGymError, match="unknown on_repeat 'skip'; valid: wasted, error"):
        gym.make(POOL, on_repeat="skip")


def test_the_pool_and_held_out_set_are_public_after_reset():
    env = gym.make(POOL, **SMALL).unwrapped
    with pytest.raises(ColourGymError, match="call reset"):
        env.X_test  # noqa: B018
    obs, _ = env.reset(seed=4)
    assert env.X_test.shape == (SMALL["n_test"], 3) and len(env.y_test) == SMALL["n_test"]
    assert set(env.y_test) <= set(env.names)
    np.testing.assert_allclose(env.X_pool.astype(np.float32), obs["features"])
    # The reported accuracy is the evaluator's on exactly this held-out set.
    from sklearn.base import clone

    _, _, _, _, info = env.step(0)
    env.step(1)
    _, _, _, _, info = env.step(2)
    model = clone(env.evaluator).set_params(random_state=env._learner_seed)
    lab = env.action_masks() == 0
    model.fit(env.X_pool[lab], np.array(env.names)[obs_answers(env)[lab]])
    assert info["accuracy"] == pytest.approx(np.mean(model.predict(env.X_test) == env.y_test))
    env.X_test[:] = 0  # a copy: the env's own set is untouched
    assert env.X_test.any()


def obs_answers(env):
    return env._obs()["answers"]


def test_oracle_options_reach_the_oracle():
    from colourgym.oracle import make_oracle

    env = gym.make(POOL, oracle="person", oracle_options={"lapse": 0.5}, **SMALL).unwrapped
    assert env.person.lapse == 0.5 != make_oracle("person").lapse
    with pytest.raises(ColourGymError, match="unknown"):
        gym.make(POOL, oracle_options={"no_such_option": 1})


@pytest.mark.slow
def test_maskable_ppo_learns_on_the_pool_for_a_few_steps(tmp_path):
    from sb3_contrib import MaskablePPO
    from sb3_contrib.common.maskable.utils import get_action_masks
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.logger import configure

    vec = make_vec_env(POOL, n_envs=1, seed=0, env_kwargs=dict(question_budget=6, **SMALL))
    model = MaskablePPO("MultiInputPolicy", vec, n_steps=16, batch_size=8, n_epochs=1, seed=0)
    model.set_logger(configure(str(tmp_path), []))  # not a folder of its own under /tmp
    model.learn(total_timesteps=32)
    obs = vec.reset()
    picked = set()
    for _ in range(6):
        masks = get_action_masks(vec)
        action, _ = model.predict(obs, action_masks=masks, deterministic=True)
        assert masks[0, action[0]]  # never an object already answered
        picked.add(int(action[0]))
        obs, _, done, infos = vec.step(action)
        assert not infos[0]["repeated"]
        if done[0]:
            break
    assert len(picked) == 6
    vec.close()


def test_async_vector_envs_do_not_hang_after_the_parent_used_openmp():
    # The parent fits and scores k-NN (OpenMP) first; then forked workers do the same.
    parent = gym.make(POOL, **SMALL)
    parent.reset(seed=0)
    for i in range(3):
        parent.step(i)
    envs = gym.make_vec(POOL, num_envs=2, vectorization_mode="async",
                        vector_kwargs={"context": "fork"}, **SMALL)  # fmt: skip
    try:
        envs.reset_async(seed=0)
        envs.reset_wait(timeout=60)
        for i in range(3):
            envs.step_async(np.array([i, i]))
            _, _, _, _, info = envs.step_wait(timeout=60)
        assert (info["n_answers"] == 3).all()
    except mp.TimeoutError:  # pragma: no cover - what this test guards against
        envs.close(terminate=True)
        pytest.fail("an async worker hung scoring the evaluator")
    envs.close()
    parent.close()
