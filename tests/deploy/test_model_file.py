import json
import zipfile

import numpy as np
import pytest

from colourgym.deploy import (
    FORMAT_VERSION,
    ColourModel,
    describe_model,
    load_model,
    pretrain,
    probe_grid,
    save_model,
)
from colourgym.names import make_vocabulary
from colourgym.utils import ColourGymError


def test_round_trip_keeps_samples_and_names(small_model, model_file):
    back = load_model(model_file)
    assert np.array_equal(back.X, small_model.X)
    assert np.array_equal(back.y, small_model.y)
    assert back.names == small_model.names
    assert back.learner == "paper-knn"
    probe = probe_grid()
    assert np.array_equal(back.estimator().predict(probe), small_model.estimator().predict(probe))


def test_file_holds_no_pickle_and_only_its_members(model_file):
    with zipfile.ZipFile(model_file) as z:
        names = set(z.namelist())
        assert names == {
            "model.json",
            "header.sha256",
            "X.npy",
            "y.npy",
            "real.npy",
            "group.npy",
            "probe.npy",
        }
        for n in names - {"model.json", "header.sha256"}:
            # Every array loads with pickles refused.
            import io

            np.lib.format.read_array(io.BytesIO(z.read(n)), allow_pickle=False)
        header = json.loads(z.read("model.json"))
    assert header["format_version"] == FORMAT_VERSION
    assert header["vocabulary"]["terms"][0] == "grey"
    assert header["features"]["camera"]["white_balance"] == "daylight"
    prov = header["provenance"]
    assert prov["scenarios"] == ["totems"] and prov["regimes"] == ["noon", "dusk"]
    assert prov["oracle"] == "population" and prov["seed"] == 3
    assert "scikit-learn" in prov["versions"] and prov["date"].startswith("20")


def test_same_seed_same_samples_other_seed_others():
    a = pretrain(["buoys"], ["noon"], n=60, people=3, seed=1)
    b = pretrain(["buoys"], ["noon"], n=60, people=3, seed=1)
    c = pretrain(["buoys"], ["noon"], n=60, people=3, seed=2)
    assert np.array_equal(a.X, b.X) and np.array_equal(a.y, b.y)
    assert not np.array_equal(a.X, c.X)


def test_same_model_same_file_bytes(small_model, tmp_path):
    """The date is the pre-training's, and ZIP entries carry a fixed time: same bytes."""
    p1 = save_model(small_model, tmp_path / "a.cgm")
    p2 = save_model(small_model, tmp_path / "b.cgm")
    assert p1.read_bytes() == p2.read_bytes()


def test_cells_share_out_n_and_are_recorded():
    m = pretrain(["totems", "dock"], ["noon", "dusk", "fog"], n=61, people=2, seed=0)
    assert len(m) == 61
    counts = np.bincount(m.group)
    assert counts.max() - counts.min() <= 1 and len(counts) == 6
    assert {(g["scenario"], g["regime"]) for g in m.groups} == {
        (s, r) for s in ("totems", "dock") for r in ("noon", "dusk", "fog")
    }


def test_by_default_pretraining_draws_over_the_whole_day_and_records_what_it_drew():
    from colourgym.deploy._pretrain import describe_drawn
    from colourgym.scene._lighting import DAY_REGIMES

    m = pretrain(["buoys", "webcam"], n=100, people=2, seed=0)
    assert [(g["scenario"], g["regime"]) for g in m.groups] == [
        *(("buoys", r) for r in DAY_REGIMES),
        ("webcam", "indoor"),
    ]
    cct = [g["white_balance_cct"] for g in m.groups]
    assert all(4500 <= c <= 6500 for c in cct) and len(set(cct)) == len(cct)
    assert m.features["camera"]["white_balance_cct"] == [4500.0, 6500.0]
    assert m.provenance["drawn"]["regimes"]["sunset"]["sun_elevation_deg"] == [0.0, 5.0]
    lines = describe_drawn(m)
    assert any(line.startswith("fog: sun 20 to 60 deg up, all around the camera")
               and "fog 0.03-0.15/m" in line for line in lines)  # fmt: skip
    assert any(line.startswith("glare: sun 8 to 25 deg up, behind the camera") for line in lines)
    assert lines[-1].startswith("camera: fixed white balance drawn per cell from 4500-6500 K")
    # The camera's draw has a stream of its own: without it the scenes are those of before.
    fixed = pretrain(["buoys", "webcam"], n=100, people=2, seed=0, white_balance_cct=None)
    assert "white_balance_cct" not in fixed.groups[0]
    assert fixed.features["camera"]["white_balance_cct"] == 5500.0
    again = pretrain(["buoys", "webcam"], n=100, people=2, seed=0)
    np.testing.assert_array_equal(again.X, m.X)
    assert not np.array_equal(fixed.X, m.X)
    with pytest.raises(ColourGymError, match="white_balance_cct must be a range within 2500-25000"):
        pretrain(["buoys"], n=10, white_balance_cct=(7000, 6000))


def test_prior_learner_uses_simulation_as_prior_and_answers_on_top(small_model):
    prior = ColourModel(
        "prior",
        {},
        small_model.vocabulary,
        small_model.X,
        small_model.y,
        small_model.real,
        small_model.group,
        small_model.groups,
    )
    est = prior.estimator()
    assert est.n_prior_ == len(small_model)
    topped = prior.with_samples([[250, 250, 250]] * 3, ["red"] * 3)
    est2 = topped.estimator()
    assert est2.n_prior_ == len(small_model)
    assert est2.predict([[250, 250, 250]])[0] == "red"


def test_describe_counts_names_and_groups(model_file, small_model):
    info = describe_model(model_file)
    assert sum(info["samples"]["per_name"].values()) == len(small_model)
    assert [g["n"] for g in info["samples"]["per_group"]] == np.bincount(small_model.group).tolist()


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"learner": "knnn"}, "unknown learner 'knnn'"),
        ({"params": {"n_neighbors": [1, 2]}}, "JSON|numbers, strings"),
        ({"X": np.full((2, 3), 300.0)}, "within 0-255"),
        ({"X": np.full((2, 3), np.nan)}, "finite"),
        ({"y": np.array([0, 99])}, "class indices 0-8"),
        ({"y": np.array([0])}, "one label"),
    ],
)
def test_bad_models_refused(kwargs, match):
    base = {
        "learner": "knn",
        "params": {},
        "vocabulary": make_vocabulary("paper9"),
        "X": np.zeros((2, 3)),
        "y": np.array([0, 1]),
        "real": np.zeros(2, bool),
        "group": np.zeros(2, int),
        "groups": ({"source": "x"},),
    }
    with pytest.raises(ColourGymError, match=match):
        ColourModel(**{**base, **kwargs})


def test_learner_options_refused_before_work():
    with pytest.raises(ColourGymError, match="n_neighbours"):
        pretrain(["totems"], n=10, learner="knn", learner_options={"n_neighbours": 3})
    with pytest.raises(ColourGymError, match="unknown regime 'noonish'"):
        pretrain(["totems"], ["noonish"], n=10)
    with pytest.raises(ColourGymError, match="n must be an integer"):
        pretrain(["totems"], n=0)


def test_verify_refuses_a_model_that_refits_differently(small_model, tmp_path):
    """A file whose probe disagrees with its refit (as another library would) is refused."""
    import hashlib

    p = save_model(small_model, tmp_path / "m.cgm")
    with zipfile.ZipFile(p) as z:
        parts = {n: z.read(n) for n in z.namelist()}
    import io

    probe = np.lib.format.read_array(io.BytesIO(parts["probe.npy"]))
    probe[:10] = (probe[:10] + 1) % 9
    buf = io.BytesIO()
    np.lib.format.write_array(buf, probe)
    parts["probe.npy"] = buf.getvalue()
    header = json.loads(parts["model.json"])
    header["arrays"]["probe"]["sha256"] = hashlib.sha256(parts["probe.npy"]).hexdigest()
    parts["model.json"] = json.dumps(header).encode()
    parts["header.sha256"] = hashlib.sha256(parts["model.json"]).hexdigest().encode()
    from colourgym.deploy._model import pack

    p.write_bytes(pack(parts))
    with pytest.raises(ColourGymError, match="refits to other names here for 10 of 512"):
        load_model(p)
    assert len(load_model(p, verify=False)) == len(small_model)


def test_options_refused_at_fit_fail_before_any_scene():
    """n_neighbors=0 builds, and is refused only by fit: the check fits once, first."""
    with pytest.raises(ColourGymError, match="the learner refuses them"):
        pretrain(["totems"], n=10, learner="knn", learner_options={"n_neighbors": 0})
    with pytest.raises(ColourGymError, match="do not pass prior_X"):
        pretrain(["totems"], n=10, learner="prior", learner_options={"prior_X": 1})


def test_a_prior_file_names_its_width_and_one_that_does_not_is_of_the_fixed_width(tmp_path):
    """Files name the prior's kernel width; one without it was written when it was 10."""
    import dataclasses
    import hashlib

    from colourgym.deploy import pretrain
    from colourgym.deploy._model import pack

    model = pretrain(["totems"], ["noon", "sunset"], learner="prior", n=300, people=5, seed=1)
    p = save_model(model, tmp_path / "new.cgm")
    with zipfile.ZipFile(p) as z:
        assert json.loads(z.read("model.json"))["learner"]["params"] == {"bandwidth": "auto"}
    assert load_model(p).estimator().bandwidth_ == model.estimator().bandwidth_
    # `model info` says which width "auto" chose.
    from colourgym.deploy._model import format_model_info

    info, width = describe_model(p), model.estimator().bandwidth_
    assert info["learner"]["chosen"] == {"bandwidth": width}
    assert f"bandwidth='auto' ({width:g} chosen)" in format_model_info(info, p)
    # A file of the fixed width, as written before the width was named: no bandwidth.
    fixed = dataclasses.replace(model, params={"bandwidth": 10.0})
    assert fixed.estimator().bandwidth_ == 10.0 != model.estimator().bandwidth_
    old = save_model(fixed, tmp_path / "old.cgm")
    with zipfile.ZipFile(old) as z:
        parts = {n: z.read(n) for n in z.namelist()}
    header = json.loads(parts["model.json"])
    header["learner"]["params"] = {}
    parts["model.json"] = json.dumps(header).encode()
    parts["header.sha256"] = hashlib.sha256(parts["model.json"]).hexdigest().encode()
    old.write_bytes(pack(parts))
    loaded = load_model(old)  # refitted at 10 units, so its probe agrees
    assert loaded.params == {"bandwidth": 10.0}
    assert loaded.estimator().bandwidth_ == 10.0
