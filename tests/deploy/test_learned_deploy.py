"""A model whose pipeline estimates the light by the learned estimator: file, namer, table."""

from __future__ import annotations

import hashlib
import io
import json
import zipfile

import numpy as np
import pytest

from colourgym.deploy import ColourNamer, load_model, pretrain, save_model
from colourgym.deploy._model import ILLUMINANT_MEMBERS, pack
from colourgym.learners import FeaturePipeline, LearnedIlluminant, learned_illuminant, mean_rgb
from colourgym.utils import ColourGymError


@pytest.fixture(scope="module")
def learned_model():
    return pretrain(
        ["buoys"], ["noon", "sunset"], learner="knn", n=120, people=5, seed=4,
        features="learned+lab", white_balance_cct=None, obs_mode="image",
    )  # fmt: skip


@pytest.fixture(scope="module")
def learned_file(learned_model, tmp_path_factory):
    return save_model(learned_model, tmp_path_factory.mktemp("m") / "learned.cgm")


def _other_estimator() -> LearnedIlluminant:
    """An estimator fitted on other statistics: it gives other lights than the shipped one."""
    shipped = learned_illuminant()
    rng = np.random.default_rng(0)
    X = shipped.model_.X_fit_[:200] * shipped.scale_ + shipped.mean_
    X = X + rng.normal(0, 0.2, X.shape)
    lights = np.exp(rng.normal(0, 0.2, (len(X), 3)))
    return LearnedIlluminant().fit_statistics(X, lights)


def test_the_file_holds_the_estimator_and_names_frames_with_it(learned_file, sunset_frame):
    with zipfile.ZipFile(learned_file) as z:
        names = set(z.namelist())
        header = json.loads(z.read("model.json"))
    assert ILLUMINANT_MEMBERS <= names
    feats = header["features"]
    assert feats["constancy"] == "learned" and feats["space"] == "lab"
    assert feats["estimator"]["frames"] == learned_illuminant().model_.X_fit_.shape[0]
    namer = ColourNamer.load(learned_file, lut_cells=64)
    assert namer.pipeline == FeaturePipeline("learned", "lab")
    image = sunset_frame.image
    light = namer.light(image)
    np.testing.assert_array_equal(light, learned_illuminant().predict([image])[0])
    # A region's colour is its mean with that light divided out; the frame's pixels meet
    # the table after the same correction.
    mask = next(m for m in sunset_frame.named_masks if m.sum() >= 30)
    want = FeaturePipeline("grey-world").correct(mean_rgb(image, mask), light)
    np.testing.assert_allclose(namer.name(image, mask).rgb, want)
    labels, _ = namer.label(image)
    corrected = FeaturePipeline("learned").correct_frame(image, light)
    assert np.array_equal(labels, namer.lut.lookup(corrected)[0])


def test_a_model_keeps_its_own_estimator_not_the_installed_one(learned_model, tmp_path,
                                                               sunset_frame):  # fmt: skip
    from dataclasses import replace

    other = _other_estimator()
    arrays = {f"illuminant_{k}": v for k, v in other.to_arrays().items()}
    features = {k: v for k, v in learned_model.features.items() if k != "estimator"}
    model = replace(learned_model, features=features, illuminant=arrays)
    loaded = load_model(save_model(model, tmp_path / "other.cgm"))
    image = sunset_frame.image
    got = loaded.pipeline.estimate(image)
    np.testing.assert_array_equal(got, other.predict([image])[0])
    assert not np.allclose(got, learned_illuminant().predict([image])[0])
    # A header that names one estimator while the model holds another is refused.
    with pytest.raises(ColourGymError, match="other than the one it holds"):
        replace(learned_model, illuminant=arrays)


def _rewrite(path, edit):
    with zipfile.ZipFile(path) as z:
        parts = {n: z.read(n) for n in z.namelist()}
    header = json.loads(parts["model.json"])
    edit(header, parts)
    parts["model.json"] = json.dumps(header).encode()
    parts["header.sha256"] = hashlib.sha256(parts["model.json"]).hexdigest().encode()
    path.write_bytes(pack(parts))


def test_a_file_with_part_of_an_estimator_or_a_bad_one_is_refused(learned_file, tmp_path):
    p = tmp_path / "m.cgm"
    p.write_bytes(learned_file.read_bytes())
    _rewrite(p, lambda h, parts: parts.pop("illuminant_dual_coef.npy"))
    with pytest.raises(ColourGymError, match="incomplete: no illuminant_dual_coef.npy"):
        load_model(p)

    def shorter(header, parts):
        a = np.lib.format.read_array(io.BytesIO(parts["illuminant_mean.npy"]))
        buf = io.BytesIO()
        np.lib.format.write_array(buf, a[:-1], allow_pickle=False)
        parts["illuminant_mean.npy"] = buf.getvalue()
        header["arrays"]["illuminant_mean"]["shape"] = [len(a) - 1]
        header["arrays"]["illuminant_mean"]["sha256"] = hashlib.sha256(buf.getvalue()).hexdigest()

    p.write_bytes(learned_file.read_bytes())
    _rewrite(p, shorter)
    with pytest.raises(ColourGymError, match="do not fit together"):
        load_model(p)


def test_a_grey_world_model_holds_no_estimator(tmp_path):
    from dataclasses import replace

    model = pretrain(["buoys"], ["noon"], learner="knn", n=60, people=3, seed=1,
                     features="grey-world+lab", white_balance_cct=None)  # fmt: skip
    with zipfile.ZipFile(save_model(model, tmp_path / "gw.cgm")) as z:
        assert not ILLUMINANT_MEMBERS & set(z.namelist())
    arrays = {f"illuminant_{k}": v for k, v in learned_illuminant().to_arrays().items()}
    with pytest.raises(ColourGymError, match="go with the 'learned' constancy"):
        replace(model, illuminant=arrays)


def test_features_mode_estimates_the_light_from_the_sampler_s_thumbnail(renderer):
    """The patch sampler's learned light (of the thumbnail it draws) against the frame's truth.

    Fitted on the thumbnails of the rendered training frames' scenes against those frames'
    light, it finds the light as the frame estimator does: far nearer than grey world from
    noon to sunset, on scenes it never saw (seeds below the training seeds).
    """
    from colourgym.envs._objects import ObjectSource
    from colourgym.learners import reproduction_error
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    for regime in ("noon", "golden-hour", "sunset"):
        learned, grey = [], []
        for name in ("buoys", "totems"):
            source = ObjectSource(make_scenario(name, regime=regime), "features",
                                  estimators=("learned", "grey-world"))  # fmt: skip
            views = source.views(spawn_streams(5), 6)
            again = source.views(spawn_streams(5), 6)
            for view, same in zip(views, again, strict=True):
                np.testing.assert_array_equal(view.lights["learned"], same.lights["learned"])
                _, light = renderer.render_with_light(view.scene, spawn_streams(0).render)
                truth = light[np.isfinite(light[..., 0])].mean(axis=0)
                learned.append(reproduction_error(view.lights["learned"], truth))
                grey.append(reproduction_error(view.lights["grey-world"], truth))
        # At 160x120 (the estimator was fitted at 640x480): 2.9, 1.3 and 1.8 degrees.
        assert np.median(learned) < 4.0, (regime, learned)
        assert np.median(learned) < np.median(grey) / 3, (regime, learned, grey)


def test_a_model_pretrained_in_features_mode_holds_the_frame_estimator(tmp_path):
    """Pre-trained on the sampler's light, the file carries the estimator of frames to the boat."""
    model = pretrain(["buoys"], ["noon", "sunset"], learner="knn", n=80, people=3, seed=2,
                     features="learned+lab", white_balance_cct=None)  # fmt: skip
    loaded = load_model(save_model(model, tmp_path / "f.cgm"))
    shipped = learned_illuminant().to_arrays()
    for k, v in loaded.pipeline.learned.to_arrays().items():
        np.testing.assert_array_equal(v, shipped[k])
    assert loaded.features["observed_with"] != "pyrender images"


def test_an_estimator_features_mode_cannot_give_is_refused_in_one_line():
    from colourgym.envs._objects import ObjectSource
    from colourgym.scene import make_scenario

    with pytest.raises(ColourGymError, match="use grey-world or learned, or obs_mode 'image'"):
        ObjectSource(make_scenario("buoys"), "features", estimators=("shades-of-grey",))
    with pytest.raises(ColourGymError, match="use grey-world or learned"):
        pretrain(["buoys"], ["noon"], n=10, features="grey-edge+lab")
