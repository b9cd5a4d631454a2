import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import colourgym  # noqa: F401  (registers the environments)
from colourgym.envs import ENV_SPECS
from colourgym.utils import ColourGymError

# Today's default obs_mode and its FutureWarning are tests/test_deprecations.py's.
pytestmark = pytest.mark.filterwarnings("ignore:.*default obs_mode changes:FutureWarning")

MODES = {
    "colourgym/ColourQuery-v0": ("image", "features", "both"),
    "colourgym/ColourPool-v0": ("features", "image"),
    "colourgym/ColourPool-v1": ("features", "image"),
    "colourgym/ScanTheCode-v0": ("image", "features", "both"),
    "colourgym/Dock-v0": ("image", "features", "both"),
    "colourgym/DetectDeliver-v0": ("image", "features", "both"),
    "colourgym/Totems-v0": ("image", "features", "both"),
}
SMALL = {
    "colourgym/ColourPool-v0": {"n_pool": 20, "n_test": 20},
    "colourgym/ColourPool-v1": {"n_pool": 20, "n_test": 20},
}


def _make(env_id, mode):
    return gym.make(env_id, obs_mode=mode, **SMALL.get(env_id, {}))


def _param(env_id, mode):
    # The pool's image mode renders its whole pool at reset: in CI, not the quick run.
    slow = mode == "image" and env_id.startswith("colourgym/ColourPool")
    return pytest.param((env_id, mode), marks=pytest.mark.slow) if slow else (env_id, mode)


@pytest.fixture(params=[_param(e, m) for e in sorted(ENV_SPECS) for m in MODES[e]], ids=str)
def env_mode(request):
    return request.param


def test_every_id_has_modes_listed():
    assert set(MODES) == set(ENV_SPECS)


def test_check_env(env_mode):
    env = _make(*env_mode)
    check_env(env.unwrapped)
    env.close()


def _valid_action(env, obs):
    if "labelled" in obs:  # a pool: only unanswered objects
        return env.action_space.sample(mask=(1 - obs["labelled"]).astype(np.int8))
    return env.action_space.sample()


def _rollout(env_mode, seed, n=15):
    env = _make(*env_mode)
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    trace = [obs]
    for _ in range(n):
        obs, reward, term, trunc, info = env.step(_valid_action(env, obs))
        trace.append((obs, reward, info.get("answer")))
        if term or trunc:
            break
    env.close()
    return trace


def _same(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, tuple):
        return all(_same(x, y) for x, y in zip(a, b, strict=True))
    return bool(np.array_equal(a, b))


def test_same_seed_same_rollout_on_two_envs(env_mode):
    a, b, c = _rollout(env_mode, 3), _rollout(env_mode, 3), _rollout(env_mode, 4)
    assert len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    assert not all(_same(x, y) for x, y in zip(a, c, strict=False))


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


@pytest.mark.parametrize("action", [10, -1, "red", 1.5, None, True])
def test_invalid_action_raises_a_clear_error(action):
    env = gym.make("colourgym/ColourQuery-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(ColourGymError, match="9 to ask the person"):
        env.step(action)
    with pytest.raises(AssertionError):  # as Gymnasium's own environments fail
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


def test_the_answer_arrives_in_the_next_observation():
    env = gym.make("colourgym/ColourQuery-v0", obs_mode="features")
    obs, _ = env.reset(seed=0)
    ask = env.unwrapped.ask_action
    assert obs["answer"] == ask  # no answer yet
    obs, _, _, _, info = env.step(ask)
    assert obs["answer"] == info["answer_index"] < ask
    obs, _, _, _, _ = env.step(0)
    assert obs["answer"] == ask
    env.close()


def test_the_question_budget_ends_the_episode():
    env = gym.make("colourgym/ColourQuery-v0", obs_mode="features", question_budget=2)
    env.reset(seed=0)
    ask = env.unwrapped.ask_action
    assert env.step(ask)[2] is False
    assert env.step(ask)[2] is True  # terminated: the budget is spent
    env.reset(seed=0, options={"question_budget": 1})
    assert env.step(ask)[2] is True
    from colourgym.envs import InvalidAction

    with pytest.raises(InvalidAction, match="budget of 1 is spent"):
        env.unwrapped.step(ask)
    with pytest.raises(ColourGymError, match="valid: question_budget"):
        env.reset(options={"budget": 3})
    env.close()


def test_features_mode_needs_no_renderer_and_matches_images_closely():
    feats = gym.make("colourgym/ColourQuery-v0", obs_mode="features").unwrapped
    imgs = gym.make("colourgym/ColourQuery-v0", obs_mode="image").unwrapped
    f, _ = feats.reset(seed=5)
    i, _ = imgs.reset(seed=5)
    assert feats._source._renderer is None
    assert set(f) == {"mean_rgb", "answer"} and {"image", "mask"} <= set(i)
    # The same first scene in both modes; the objects both show have close mean colours.
    fv, iv = feats._current[0], imgs._current[0]
    assert [o.position for o in fv.scene.objects] == [o.position for o in iv.scene.objects]
    both = sorted(set(fv.visible.tolist()) & set(iv.visible.tolist()))
    assert both
    fmean = {int(k): fv.features[n] for n, k in enumerate(fv.visible)}
    imean = {int(k): iv.features[n] for n, k in enumerate(iv.visible)}
    diffs = [np.abs(fmean[k] - imean[k]).max() for k in both]
    assert np.median(diffs) < 15  # 8-bit levels, with shadows and noise not modelled alike
    feats.close()
    imgs.close()


def test_scenario_options_pick_the_regime():
    env = gym.make("colourgym/ColourQuery-v0", obs_mode="features",
                   scenario_options={"regime": "dusk"}).unwrapped  # fmt: skip
    env.reset(seed=0)
    # The old name dusk is the regime now called sunset.
    assert env._current[0].scene.conditions["regime"] == "sunset"
    env.close()


def test_pool_env_rewards_accuracy_gain_and_ends_at_the_target():
    env = gym.make("colourgym/ColourPool-v0", n_pool=30, n_test=30, target_accuracy=0.99)
    obs, info = env.reset(seed=1)
    total = 0.0
    for i in range(30):
        obs, reward, term, trunc, info = env.step(i)
        total += reward
        assert obs["labelled"][: i + 1].all() and obs["answers"][i] >= 0
        if term or trunc:
            break
    # The accuracy gains add up to the final accuracy.
    assert total == pytest.approx(info["accuracy"])
    assert term or trunc
    with pytest.raises(ColourGymError, match="already answered"):
        env.unwrapped.step(0)
    env.close()


def test_pool_env_cost_reward():
    env = gym.make("colourgym/ColourPool-v0", n_pool=10, n_test=10, reward="cost")
    env.reset(seed=0)
    assert env.step(3)[1] == -1.0
    env.close()


def test_vector_envs_sync_and_async():
    for mode in ("sync", "async"):
        envs = gym.make_vec("colourgym/ColourQuery-v0", num_envs=2, vectorization_mode=mode,
                            obs_mode="features")  # fmt: skip
        obs, _ = envs.reset(seed=0)
        assert obs["mean_rgb"].shape == (2, 3)
        obs, rewards, term, trunc, _ = envs.step(np.array([9, 0]))
        assert rewards.shape == (2,) and rewards[0] == pytest.approx(-0.1)
        envs.close()


def test_a_learner_policy_learns_from_the_answers_it_asks_for():
    from colourgym.envs import LearnerPolicy
    from colourgym.learners import make_learner

    env = gym.make("colourgym/ColourQuery-v0", obs_mode="features", episode_length=300,
                   oracle="noiseless")  # fmt: skip
    # k-NN with K = 3: the spheres' round classes no longer fit worn real paints under the
    # physical light (ceiling about 0.6), and the paper's k-NN, at K = 1 while it has few
    # answers, is sure of every name and stops asking after its warm-up.
    policy = LearnerPolicy(make_learner("knn"), env.unwrapped.names, confidence=0.9)
    obs, _ = env.reset(seed=0)
    asked, correct = [], []
    for _ in range(300):
        obs, reward, term, trunc, info = env.step(policy(obs))
        asked.append(info["asked"])
        if not info["asked"]:
            correct.append(info["correct"])
        if term or trunc:
            break
    assert all(asked[:5])  # the warm-up: it asks before it names anything
    # every answer it asked for was recorded, but one asked for at the last step, whose
    # answer comes with the observation after the episode's end
    assert len(policy.y) == sum(asked) - bool(asked[-1])
    assert np.mean(correct) > 0.8  # five totem colours: chance is 0.2 (measured 0.95)
    # A learner that grows confident asks less: fewer questions in the last hundred steps
    # than in the first (measured 55 and 20), and about fewer than half the objects (95).
    assert sum(asked[-100:]) < sum(asked[:100])
    assert sum(asked) < len(asked) / 2
    env.close()


def test_learner_policy_refuses_bad_settings():
    from colourgym.envs import LearnerPolicy
    from colourgym.learners import make_learner

    with pytest.raises(ColourGymError, match="confidence"):
        LearnerPolicy(make_learner("spheres"), ["red"], confidence=2.0)
    with pytest.raises(ColourGymError, match="warmup"):
        LearnerPolicy(make_learner("spheres"), ["red"], warmup=0)


def test_views_in_a_batch_are_the_scenes_of_one_at_a_time():
    from colourgym.envs._objects import ObjectSource
    from colourgym.scene import make_scenario
    from colourgym.utils._seeding import spawn_streams

    source = ObjectSource(make_scenario("totems"), "features")
    streams = spawn_streams(5)
    singles = [source.view(streams) for _ in range(6)]
    streams = spawn_streams(5)
    batch = source.views(streams, 6)
    for a, b in zip(singles, batch, strict=True):
        assert a.scene.conditions == b.scene.conditions
        np.testing.assert_array_equal(a.visible, b.visible)
        # Only the sensor noise is drawn in another order: the colours agree within it.
        np.testing.assert_allclose(a.features, b.features, atol=6)
    again = source.views(spawn_streams(5), 6)
    for a, b in zip(batch, again, strict=True):
        np.testing.assert_array_equal(a.features, b.features)


def test_how_many_scenes_are_drawn_at_once_changes_no_episode():
    import gymnasium as gym

    envs = [gym.make("colourgym/ColourQuery-v0", obs_mode="features") for _ in range(2)]
    envs[1].unwrapped._max_batch = 1  # one scene at a time
    rollouts = []
    for env in envs:
        obs, _ = env.reset(seed=21)
        env.action_space.seed(3)
        steps = [obs["mean_rgb"]]
        for _ in range(250):
            obs, reward, term, trunc, info = env.step(env.action_space.sample())
            steps.append((obs["mean_rgb"], obs["answer"], reward, info.get("answer")))
            if term or trunc:
                obs, _ = env.reset()
        rollouts.append(steps)
    for a, b in zip(*rollouts, strict=True):
        for x, y in zip(a, b, strict=True):
            np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize(
    "env_id", ["colourgym/ColourQuery-v0", "colourgym/ColourPool-v0", "colourgym/ColourPool-v1"]
)
def test_an_oracle_of_screen_pixels_is_refused_when_the_env_is_made(env_id):
    import gymnasium as gym

    from colourgym.utils import ColourGymError

    with pytest.raises(
        ColourGymError, match="names pixels shown on a screen.*use one of: .*person"
    ):
        gym.make(env_id, oracle="screen", obs_mode="features")
