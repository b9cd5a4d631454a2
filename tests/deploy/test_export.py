import numpy as np
import pytest

from colourgym.deploy import (
    ColourNamer,
    LookupTable,
    export_lut,
    export_onnx,
    onnx_learners,
    pretrain,
)
from colourgym.utils import ColourGymError


@pytest.fixture(scope="module")
def namer(model_file):
    return ColourNamer.load(model_file, lut_cells=64)


def test_lut_export_reads_back_and_names_as_the_namer(namer, tmp_path):
    r = export_lut(namer, tmp_path / "t.npz", cells=64)
    assert r["cells"] == 64
    table = LookupTable.load(r["path"])
    img = np.random.default_rng(3).integers(0, 256, (30, 30, 3), dtype=np.uint8)
    assert np.array_equal(table.lookup(img)[0], namer.label(img)[0])
    with np.load(r["path"], allow_pickle=False) as z:
        assert z["labels"].shape == (64, 64, 64) and z["labels"].dtype == np.uint8
        assert list(z["names"]) == list(namer.names)


@pytest.mark.parametrize("learner", onnx_learners())
def test_onnx_names_as_the_model(learner, tmp_path):
    """Every learner the export says it converts (rf and mlp fit through subclasses)."""
    ort = pytest.importorskip("onnxruntime")
    model = pretrain(["totems"], ["noon"], learner=learner, n=150, people=3, seed=0)
    namer = ColourNamer(model)
    r = export_onnx(namer, tmp_path / "m.onnx", check_n=3000)
    assert r["agreement"] >= 0.99
    sess = ort.InferenceSession(r["path"], providers=["CPUExecutionProvider"])
    import json

    classes = json.loads(sess.get_modelmeta().custom_metadata_map["colourgym_names"])
    X = np.random.default_rng(9).uniform(0, 255, (500, 3)).astype(np.float32)
    raw = sess.run(None, {"input": X})[0]
    got = [str(v) if raw.dtype.kind not in "iu" else classes[int(v)] for v in raw]
    want = list(np.asarray(namer.names)[namer.predict(X.astype(np.float64))])
    assert np.mean(np.array(got) == np.array(want)) >= 0.99


def test_onnx_refused_for_learners_it_cannot_express(tmp_path):
    model = pretrain(["totems"], ["noon"], learner="parzen", n=50, people=2, seed=0)
    with pytest.raises(ColourGymError, match="--format lut works for every learner"):
        export_onnx(ColourNamer(model), tmp_path / "m.onnx")


def test_bad_outputs_and_sizes(namer, tmp_path):
    with pytest.raises(ColourGymError, match="is a folder"):
        export_lut(namer, tmp_path)
    with pytest.raises(ColourGymError, match="does not exist"):
        export_lut(namer, tmp_path / "no" / "t.npz")
    with pytest.raises(ColourGymError, match="--cells must be one of"):
        export_lut(namer, tmp_path / "t.npz", cells=50)
    (tmp_path / "junk.npz").write_bytes(b"junk")
    with pytest.raises(ColourGymError, match="not a readable lookup table"):
        LookupTable.load(tmp_path / "junk.npz")
