import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import colourgym  # noqa: F401  (registers the environments)
from colourgym.envs import TASK_ENV_IDS, InvalidAction
from colourgym.scene import REGIMES, light_state
from colourgym.utils import ColourGymError

# Today's default obs_mode and its FutureWarning are tests/test_deprecations.py's.
pytestmark = pytest.mark.filterwarnings("ignore:.*default obs_mode changes:FutureWarning")

SECTIONS = ("Description", "Action Space", "Observation Space", "Rewards", "Starting State",
            "Episode End", "Arguments", "Version History")  # fmt: skip


def _make(env_id, mode="features", **kwargs):
    return gym.make(env_id, obs_mode=mode, **kwargs)


def _same(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, tuple | list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return bool(np.array_equal(a, b))


def test_every_task_is_registered_with_gymnasiums_sections():
    for env_id in TASK_ENV_IDS:
        assert env_id in gym.registry
        doc = gym.make(env_id, obs_mode="features").unwrapped.__doc__
        missing = [s for s in SECTIONS if f"## {s}" not in doc]
        assert not missing, (env_id, missing)


# -- ScanTheCode-v0 -------------------------------------------------------------------------


def _watch(env, frames):
    trace = []
    for _ in range(frames):
        obs, reward, term, trunc, _ = env.step(0)
        trace.append((obs, reward, term, trunc))
    return trace


@pytest.mark.parametrize("mode", ["features", "image", "both"])
def test_scan_the_code_watched_twice_is_the_same_buoy(mode):
    runs = []
    for seed in (3, 3, 4):
        env = _make("colourgym/ScanTheCode-v0", mode, max_frames=8)
        obs, _ = env.reset(seed=seed)
        runs.append([obs, *_watch(env, 7)])
        env.close()
    assert _same(runs[0], runs[1])
    assert not _same(runs[0], runs[2])


def test_scan_the_code_frames_follow_the_buoys_cycle():
    env = _make("colourgym/ScanTheCode-v0", frames_per_s=2.0, max_frames=12)
    obs, _ = env.reset(seed=11)
    u = env.unwrapped
    seq, t0 = u._sequence, u._t0
    frames = [obs] + [t[0] for t in _watch(env, 11)]
    assert [int(o["frame"]) for o in frames] == list(range(12))
    lit = [bool(o["lit"]) for o in frames]
    assert lit == [light_state(seq, t0 + k / 2.0) != "off" for k in range(12)]
    dark = np.array([o["mean_rgb"] for o, on in zip(frames, lit, strict=True) if not on])
    bright = np.array([o["mean_rgb"] for o, on in zip(frames, lit, strict=True) if on])
    assert dark.max(axis=1).mean() < bright.max(axis=1).mean()  # a lit panel glows
    assert np.ptp(dark, axis=0).max() < 8  # the same dark panel, with sensor noise
    env.close()


def test_scan_the_code_scores_one_report():
    env = _make("colourgym/ScanTheCode-v0")
    env.reset(seed=5)
    u = env.unwrapped
    right = u.report_action(u._sequence)
    _, reward, term, trunc, info = env.step(right)
    assert (reward, term, trunc, info["correct"]) == (10.0, True, False, True)
    assert info["sequence"] == u._sequence
    with pytest.raises(ColourGymError, match="episode has ended"):
        u.step(0)
    env.reset(seed=5)
    wrong = next(a for a in range(1, u.action_space.n) if a != right)
    _, reward, term, _, info = env.step(wrong)
    assert (reward, term, info["correct"]) == (0.0, True, False)
    assert len(u.sequences) == 36 and u.action_space.n == 37


def test_scan_the_code_truncates_after_its_frames():
    env = _make("colourgym/ScanTheCode-v0", max_frames=3)
    obs, _ = env.reset(seed=0)
    trace = _watch(env, 3)
    assert [t[3] for t in trace] == [False, False, True]
    assert sum(t[1] for t in trace) == 0.0
    assert int(trace[-1][0]["frame"]) == 2  # the last frame, shown again
    with pytest.raises(ColourGymError, match="sequence"):
        env.unwrapped.report_action(("red", "red", "blue"))
    env.close()


# -- Dock-v0 --------------------------------------------------------------------------------


def test_dock_announces_a_symbol_in_view_and_scores_as_vrx():
    env = _make("colourgym/Dock-v0")
    u = env.unwrapped
    for seed in range(15):
        obs, info = env.reset(seed=seed)
        colour, shape = u.colours[obs["target_colour"]], u.shapes[obs["target_shape"]]
        assert info["target"] == (colour, shape)
        objects = u._view.scene.objects
        symbols = [(o.attributes["paint"], o.attributes["shape"]) for o in objects]
        bays = [b for b in range(3) if symbols[b] == (colour, shape)]
        assert any(obs["visible"][b] for b in bays)  # the announced symbol is in view
        for b in range(3):
            shown = obs["shapes"][b]
            assert shown == (u.shapes.index(objects[b].attributes["shape"])
                             if obs["visible"][b] else len(u.shapes))  # fmt: skip
        env.reset(seed=seed)
        _, reward, term, _, info = env.step(bays[0])
        assert (reward, term, info["correct"]) == (20.0, True, True)
        wrong = [b for b in range(3) if b not in bays]
        if wrong:
            env.reset(seed=seed)
            assert env.step(wrong[0])[1] == 10.0  # docked, but in the wrong bay
    env.close()


def test_dock_rewards_are_arguments():
    env = _make("colourgym/Dock-v0", dock_reward=0.0, correct_dock_reward=1.0)
    env.reset(seed=0)
    assert env.step(env.unwrapped._correct[0])[1] == 1.0
    env.close()


# -- DetectDeliver-v0 -----------------------------------------------------------------------


def test_deliver_announces_a_face_turned_to_the_camera():
    from colourgym.envs._deliver import facing_camera

    env = _make("colourgym/DetectDeliver-v0")
    u = env.unwrapped
    for seed in range(15):
        obs, info = env.reset(seed=seed)
        facing = facing_camera(u._view.scene)
        assert 1 <= facing.sum() <= 2  # a box shows one or two of its sides
        assert not np.any(obs["visible"].astype(bool) & ~facing)
        colour = u.colours[obs["target_colour"]]
        face = [o.attributes["paint"] for o in u._view.scene.objects].index(colour)
        assert obs["visible"][face]
        _, reward, term, _, info = env.step(face)
        assert (reward, term, info["correct"], info["correct_face"]) == (10.0, True, True, face)
        env.reset(seed=seed)
        assert env.step((face + 1) % 4)[1] == 0.0
    env.close()


def test_deliver_image_mode_shows_only_faces_turned_to_the_camera():
    env = _make("colourgym/DetectDeliver-v0", "image")
    obs, _ = env.reset(seed=2)
    vis = obs["visible"].astype(bool)
    assert np.all(obs["masks"][~vis] == 0) and np.all(obs["masks"][vis].reshape(vis.sum(), -1)
                                                       .sum(axis=1) >= 20)  # fmt: skip
    env.close()


# -- Totems-v0 ------------------------------------------------------------------------------


def test_totems_reward_counts_the_right_names():
    env = _make("colourgym/Totems-v0")
    u = env.unwrapped
    obs, info = env.reset(seed=4)
    n = info["n_objects"]
    assert obs["visible"].tolist() == [1] * n + [0] * (u.max_objects - n)
    truth = [u.truth_of[u._view.scene.objects[int(k)].attributes["paint"]]
             for k in u._view.visible[:n]]  # fmt: skip
    action = np.zeros(u.max_objects, dtype=np.int64)
    action[:n] = [u.names.index(t) for t in truth]
    action[n:] = 3  # padding is ignored
    _, reward, term, _, info = env.step(action)
    assert (reward, term, info["n_right"], info["truth"]) == (float(n), True, n, truth)
    env.reset(seed=4)
    action[0] = (action[0] + 1) % len(u.names)
    assert env.step(action)[1] == n - 1
    assert u.truth_of["black"] == "grey"  # paper9 names black "grey"
    env.close()


def test_totems_takes_buoys_and_other_vocabularies():
    env = _make("colourgym/Totems-v0", scenario="buoys", vocabulary="robotx")
    u = env.unwrapped
    assert u.max_objects == 6 and u.names == ("red", "green", "blue", "yellow", "black", "white")
    assert u.truth_of["orange"] == "red"
    obs, _ = env.reset(seed=0)
    assert obs["mean_rgb"].shape == (6, 3)
    env.step(np.zeros(6, dtype=np.int64))
    env.close()
    with pytest.raises(ColourGymError, match="takes scenario"):
        gym.make("colourgym/Totems-v0", scenario="dock")
    with pytest.raises(ColourGymError, match="max_objects"):
        gym.make("colourgym/Totems-v0", max_objects=0)
    small = _make("colourgym/Totems-v0", max_objects=2, scenario_options={"n_totems": (5, 6)})
    obs, info = small.reset(seed=0)
    assert obs["mean_rgb"].shape == (2, 3) and info["n_objects"] <= 2
    small.close()


# -- all tasks ------------------------------------------------------------------------------

BAD_ACTIONS = {
    "colourgym/ScanTheCode-v0": [37, -1, "red", 1.5, None, True, np.array([1, 2])],
    "colourgym/Dock-v0": [3, -1, "0", 0.0, None, False],
    "colourgym/DetectDeliver-v0": [4, -1, "blue", 2.0, None, True],
    "colourgym/Totems-v0": [np.zeros(5, int), np.full(6, 9), [0.0] * 6, [True] * 6, "red", None,
                            np.full(6, -1), 3],
}  # fmt: skip


CASES = [(e, a) for e, acts in BAD_ACTIONS.items() for a in acts]


@pytest.mark.parametrize(("env_id", "action"), CASES, ids=str)
def test_invalid_actions_raise_invalid_action(env_id, action):
    env = _make(env_id).unwrapped
    env.reset(seed=0)
    with pytest.raises(InvalidAction, match="invalid action"):
        env.step(action)
    with pytest.raises(AssertionError):  # as Gymnasium's own environments fail
        env.step(action)
    env.close()


@pytest.mark.parametrize("env_id", TASK_ENV_IDS)
def test_bad_options_fail_clearly(env_id):
    env = _make(env_id).unwrapped
    with pytest.raises(ColourGymError, match="reset"):
        env.step(0)
    with pytest.raises(ColourGymError, match="unknown regime 'harbour'.*valid: daylight, noon"):
        env.reset(seed=0, options={"regime": "harbour"})
    with pytest.raises(ColourGymError, match="unknown reset option.*valid: regime"):
        env.reset(seed=0, options={"budget": 3})
    with pytest.raises(ColourGymError, match="regime"):
        gym.make(env_id, scenario_options={"regime": "midnight"})
    with pytest.raises(ColourGymError, match="valid options"):
        gym.make(env_id, scenario_options={"n_lights": 3})
    with pytest.raises(ColourGymError, match="obs_mode"):
        gym.make(env_id, obs_mode="pixels")
    with pytest.raises(ColourGymError, match="render_mode"):
        type(env)(render_mode="human")  # gym.make would wrap it in HumanRendering
    with pytest.raises(ColourGymError, match="min_pixels"):
        gym.make(env_id, min_pixels=0)
    env.close()


def test_scan_the_code_bad_settings_fail_clearly():
    for kwargs, match in [({"max_frames": 0}, "max_frames"), ({"max_frames": 2.5}, "max_frames"),
                          ({"frames_per_s": 0.0}, "frames_per_s")]:  # fmt: skip
        with pytest.raises(ColourGymError, match=match):
            gym.make("colourgym/ScanTheCode-v0", **kwargs)


@pytest.mark.parametrize("env_id", TASK_ENV_IDS)
def test_every_regime_by_option(env_id):
    env = _make(env_id).unwrapped
    assert env.regimes == tuple(REGIMES)
    for regime in env.regimes:
        _, info = env.reset(seed=1, options={"regime": regime})
        assert info["regime"] == regime == env._view.scene.conditions["regime"]
    # The option lasts one episode; the constructor's regime is the default.
    _, info = env.reset(seed=1)
    assert info["regime"] == "daylight"
    dusk = _make(env_id, scenario_options={"regime": "dusk"})
    assert dusk.reset(seed=1)[1]["regime"] == "dusk"
    dusk.close()
    env.close()


@pytest.mark.parametrize("env_id", TASK_ENV_IDS)
def test_render_returns_the_camera_image(env_id):
    env = _make(env_id, "image", render_mode="rgb_array")
    check_env(env.unwrapped, skip_render_check=False)
    obs, _ = env.reset(seed=0)
    np.testing.assert_array_equal(env.render(), obs["image"])
    env.close()
    feats = _make(env_id, "features", render_mode="rgb_array")
    feats.reset(seed=0)
    assert feats.render().shape == (120, 160, 3)  # features mode renders when asked
    feats.close()


@pytest.mark.parametrize("env_id", TASK_ENV_IDS)
def test_vector_envs_sync_and_async(env_id):
    for mode in ("sync", "async"):
        envs = gym.make_vec(env_id, num_envs=2, vectorization_mode=mode,
                            obs_mode="features")  # fmt: skip
        obs, _ = envs.reset(seed=0)
        assert obs["mean_rgb"].shape[0] == 2
        envs.action_space.seed(0)
        for _ in range(3):
            obs, rewards, term, trunc, _ = envs.step(envs.action_space.sample())
            assert rewards.shape == (2,)
        envs.close()


def _rollout_digest(env_id, regimes=None, reseed_at=None, episodes=150, **kwargs):
    """A digest of ``episodes`` episodes: observations, rewards and infos, with options."""
    import hashlib

    env = gym.make(env_id, obs_mode="features", **kwargs)
    env.action_space.seed(4)
    h = hashlib.sha256()
    obs, info = env.reset(seed=11)
    for k in range(episodes):
        done = False
        while not done:
            obs, reward, term, trunc, info = env.step(env.action_space.sample())
            for key in sorted(obs):
                h.update(np.asarray(obs[key]).tobytes())
            h.update(repr((reward, sorted(info.items()))).encode())
            done = term or trunc
        # Where the episode left its scene and render streams: as far as its draws took them.
        streams = env.unwrapped._streams
        h.update(
            repr((streams.scene.bit_generator.state, streams.render.bit_generator.state)).encode()
        )
        options = None if regimes is None else {"regime": regimes[k % len(regimes)]}
        obs, info = env.reset(seed=k if k == reseed_at else None, options=options)
        h.update(repr(sorted(info.items())).encode())
    frames = env.unwrapped._source.frames
    env.close()
    return h.hexdigest(), frames


#: A named surface's pixels that about half of each task's scenes fall short of.
_MEDIAN_PIXELS = {"colourgym/Dock-v0": 85, "colourgym/DetectDeliver-v0": 550,
                  "colourgym/Totems-v0": 250}  # fmt: skip


@pytest.mark.slow  # episodes twice over; in CI
@pytest.mark.parametrize("env_id", ["colourgym/Dock-v0", "colourgym/DetectDeliver-v0",
                                    "colourgym/Totems-v0"])  # fmt: skip
@pytest.mark.parametrize(
    ("regimes", "reseed_at", "retries"),
    [
        (None, None, False),
        (["noon"] * 5 + ["dusk"] * 3 + ["fog"], 70, False),
        (["noon", "dusk"], None, False),
        (None, None, True),  # half the first scenes show too little: the episode draws on
    ],
)
def test_first_scenes_drawn_ahead_change_no_episode(
    monkeypatch, env_id, regimes, reseed_at, retries
):
    from colourgym.envs._task_base import TaskEnv

    min_pixels = _MEDIAN_PIXELS[env_id] if retries else 20
    ahead, _ = _rollout_digest(env_id, regimes, reseed_at, min_pixels=min_pixels)
    monkeypatch.setattr(TaskEnv, "draws_first_view", False)  # every scene drawn in its turn
    alone, frames = _rollout_digest(env_id, regimes, reseed_at, min_pixels=min_pixels)
    assert ahead == alone
    if retries:  # the streams after a view drawn ahead were drawn on
        assert frames > 200
