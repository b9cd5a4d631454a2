import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import colourgym  # noqa: F401  (registers the environments)
from colourgym.envs import ENV_SPECS
from colourgym.utils import ColourGymError


@pytest.fixture(params=sorted(ENV_SPECS))
def env_id(request):
    return request.param


def test_check_env(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped)
    env.close()


def _rollout(env_id, seed, n=25):
    env = gym.make(env_id)
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    trace = [obs["mean_rgb"].copy()]
    for _ in range(n):
        obs, reward, term, trunc, info = env.step(env.action_space.sample())
        trace.append((obs["mean_rgb"].copy(), reward, info.get("answer")))
    env.close()
    return trace


def test_same_seed_same_rollout_on_two_envs(env_id):
    a, b, c = _rollout(env_id, 3), _rollout(env_id, 3), _rollout(env_id, 4)
    for x, y in zip(a[1:], b[1:], strict=True):
        np.testing.assert_array_equal(x[0], y[0])
        assert x[1:] == y[1:]
    assert any((x[0] != y[0]).any() for x, y in zip(a[1:], c[1:], strict=True))


def test_asking_returns_a_name_of_the_vocabulary_at_a_cost():
    env = gym.make("colourgym/ColourQuery-v0", query_cost=0.25)
    env.reset(seed=0)
    ask = env.unwrapped.ask_action
    _, reward, _, _, info = env.step(ask)
    assert reward == -0.25 and info["asked"] and info["n_answers"] == 1
    assert info["answer"] in env.unwrapped.names
    assert env.unwrapped.names[info["answer_index"]] == info["answer"]
    env.close()


def test_naming_is_scored_against_the_persons_name():
    env = gym.make("colourgym/ColourQuery-v0", oracle="noiseless")
    env.reset(seed=1)
    ask = env.unwrapped.ask_action
    for _ in range(10):
        # Ask, then (the next object being a different one) check a named guess is scored.
        _, _, _, _, info = env.step(ask)
        assert info["answer"] in env.unwrapped.names
    names = env.unwrapped.names
    rewards = {env.step(i)[1] for i in range(len(names))}
    assert rewards <= {1.0, -1.0}
    env.close()


def test_truncates_after_episode_length():
    env = gym.make("colourgym/ColourQuery-v0", episode_length=3)
    env.reset(seed=0)
    flags = [env.step(0)[3] for _ in range(3)]
    assert flags == [False, False, True]
    env.close()


@pytest.mark.parametrize("action", [10, -1, "red", 1.5, None])
def test_invalid_action_raises_a_clear_error(action):
    env = gym.make("colourgym/ColourQuery-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ColourGymError, match="9 to ask the person"):
        env.step(action)
    env.close()


def test_step_before_reset_and_bad_options_fail_clearly():
    env = gym.make("colourgym/ColourQuery-v0").unwrapped
    with pytest.raises(ColourGymError, match="reset"):
        env.step(0)
    with pytest.raises(ColourGymError, match="valid scenarios"):
        gym.make("colourgym/ColourQuery-v0", scenario="harbour")
    from colourgym.envs import ColourQueryEnv

    with pytest.raises(ColourGymError, match="render_mode"):
        ColourQueryEnv(render_mode="human")
    with pytest.raises(ColourGymError, match="episode_length"):
        ColourQueryEnv(episode_length=0)


def test_render_returns_the_camera_image():
    env = gym.make("colourgym/ColourQuery-v0", render_mode="rgb_array")
    obs, _ = env.reset(seed=0)
    np.testing.assert_array_equal(env.render(), obs["image"])
    env.close()


def test_registration_is_idempotent():
    from colourgym.envs import register_envs

    register_envs()
    register_envs()
    assert "colourgym/ColourQuery-v0" in gym.registry
