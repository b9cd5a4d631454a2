"""The sun table: one exported lookup table of a ``+sun`` model, a table for each grid sun."""

from __future__ import annotations

import json
import pickle
import zipfile

import numpy as np
import pytest

from colourgym.deploy import ColourNamer, export_lut, pretrain, save_model
from colourgym.deploy._lut import SunLookupTable, cell_centres, load_table, sun_grid
from colourgym.learners import mean_rgb
from colourgym.utils import ColourGymError

#: A small grid for the tests: 32 cells a channel, 7 x 8 suns.
CELLS, ELEVATION, STEP = 32, (-6.0, 30.0), (6.0, 45.0)


@pytest.fixture(scope="module")
def sun_file(tmp_path_factory):
    model = pretrain(
        ["buoys"], ["noon", "sunset"], learner="knn", n=300, people=5, seed=4,
        features="lab+sun", white_balance_cct=None,
    )  # fmt: skip
    return save_model(model, tmp_path_factory.mktemp("m") / "sun.cgm")


@pytest.fixture(scope="module")
def namer(sun_file):
    return ColourNamer.load(sun_file, lut_cells=64)


@pytest.fixture(scope="module")
def exported(namer, tmp_path_factory):
    out = tmp_path_factory.mktemp("t") / "sun-lut.npz"
    return export_lut(namer, out, cells=CELLS, elevation=ELEVATION, step=STEP)


@pytest.fixture(scope="module")
def table(exported):
    return SunLookupTable.load(exported["path"])


@pytest.fixture(scope="module")
def sunset(renderer):
    """A 160x120 frame of buoys at sunset and its scene's sun position."""
    from colourgym.scene import make_scenario
    from colourgym.utils import spawn_streams

    s = spawn_streams(11)
    scene = make_scenario("buoys", regime="sunset").sample(s.scene)
    return renderer.render(scene, s.render), np.array(scene.sun_position())


def test_the_file_holds_the_grid_it_states(exported, table, namer):
    el, az = sun_grid(ELEVATION, STEP)
    assert np.allclose(el, [-6, 0, 6, 12, 18, 24, 30]) and np.allclose(az, np.arange(8) * 45)
    assert exported["kind"] == "sun" and exported["suns"] == (7, 8)
    assert table.labels.shape == table.confidence.shape == (7, 8, CELLS, CELLS, CELLS)
    assert table.names == namer.names and table.cells == CELLS
    assert table.meta["elevation_deg"] == [-6.0, 30.0, 6.0]
    assert table.meta["azimuth_deg"] == [0.0, 360.0, 45.0]
    assert table.meta["agreement"]["share"] == exported["agreement"]
    assert table.meta["model"]["features"]["sun_feature"] is True
    assert type(load_table(exported["path"])) is SunLookupTable
    # the nearest grid sun: elevation clipped to the grid, azimuth around the circle
    assert np.allclose(table.grid_sun((-40.0, -170.0)), (-6.0, 180.0))
    assert np.allclose(table.grid_sun((13.0, -30.0)), (12.0, -45.0))
    assert np.allclose(table.grid_sun((80.0, 340.0)), (30.0, 0.0))
    assert table.at((13.0, -30.0)) is table.at((14.9, -67.0))


def test_each_cell_is_the_model_s_answer_at_its_grid_sun(table, namer):
    """At the grid suns, exactly the model's answers at the cell centres."""
    rng = np.random.default_rng(0)
    c = cell_centres(CELLS)
    for i, j in zip(rng.integers(0, 7, 12), rng.integers(0, 8, 12), strict=True):
        sun = (table.elevation[i], table.azimuth[j])
        cell = rng.integers(0, CELLS, (400, 3))
        p = namer.proba(c[cell], sun=sun)
        at = (i, j, cell[:, 0], cell[:, 1], cell[:, 2])
        assert np.array_equal(table.labels[at], namer.predict(c[cell], sun=sun))  # ties too
        assert np.array_equal(table.confidence[at], np.round(p.max(axis=1) * 255))
        # 8-bit colours at the grid sun: the model's answer for their cell's centre colour
        rgb = rng.integers(0, 256, (400, 3)).astype(np.uint8)
        labels, _ = table.lookup(rgb, sun)
        assert np.array_equal(labels, namer.predict(c[rgb >> 3], sun=sun))


def test_between_grid_suns_it_agrees_as_the_file_states(table, namer):
    """Random colours under random suns in the grid's range, against the model's predict."""
    rng = np.random.default_rng(7)
    n = 20_000
    rgb = rng.integers(0, 256, (n, 3)).astype(np.uint8)
    suns = np.column_stack([rng.uniform(-6, 30, n), rng.uniform(-180, 180, n)])
    got = table.lookup_each(rgb, suns)[0]
    agreement = np.mean(got == namer.predict(np.hstack([rgb, suns]).astype(float)))
    stated = table.meta["agreement"]["share"]
    assert 0.9 < stated and abs(agreement - stated) < 0.01
    # the disagreement is the grid's: under the nearest grid sun, at the cell's centre, none
    grid = np.array([table.grid_sun(s) for s in suns[:2000]])
    want = namer.predict(np.hstack([cell_centres(CELLS)[rgb[:2000] >> 3], grid]))
    assert np.array_equal(got[:2000], want)


def test_the_namer_names_a_rendered_frame_by_it_as_the_model_does(sun_file, exported, sunset):
    frame, sun = sunset
    image = frame.image
    namer = ColourNamer.load(sun_file, lut=exported["path"])
    assert namer.sun_lut is not None and namer.lut_cells == CELLS
    assert "7 x 8 suns" in namer.info()["sun_lut"]
    at = namer.table_sun(sun)  # the grid's sun nearest the frame's
    assert np.all(np.abs(at - sun) <= np.array(STEP) / 2 + 1e-9)
    labels, conf = namer.label(image, sun=sun)
    colours, inverse = np.unique(image.reshape(-1, 3), axis=0, return_inverse=True)
    want = namer.predict(cell_centres(CELLS)[colours >> 3], sun=at)[inverse.ravel()]
    assert np.array_equal(labels.ravel(), want) and conf.min() > 0
    exact = namer.predict(image.reshape(-1, 3).astype(float), sun=sun)
    assert np.mean(labels.ravel() == exact) > 0.85  # the model itself, at a sunset's low sun
    shown = [m for m in frame.named_masks if m.sum() >= 30]
    assert shown
    for mask in shown:
        got = namer.name(image, mask, sun=sun)
        rgb = np.clip(np.rint(mean_rgb(image, mask)), 0, 255).astype(int)
        assert got.name == namer.names[namer.predict(cell_centres(CELLS)[rgb >> 3][None],
                                                     sun=at)[0]]  # fmt: skip
    regions = namer.find_regions(image, min_area=20, sun=sun)
    assert regions and all(namer.name(image, r.mask, sun=sun).name == r.name for r in regions)
    with pytest.raises(ColourGymError, match="sun="):
        namer.label(image)
    # a retrain makes another model: the table is dropped, frames fill their own again
    namer.add(image, shown[0], "red", sun=sun)
    namer.retrain()
    assert namer.sun_lut is None and namer.label(image, sun=sun)[0].shape == image.shape[:2]


def test_tables_of_other_models_are_refused(sun_file, exported, model_file, tmp_path):
    with pytest.raises(ColourGymError, match="does not see the sun's position"):
        ColourNamer.load(model_file, lut=exported["path"])
    plain = export_lut(ColourNamer.load(model_file, lut_cells=16), tmp_path / "p.npz", cells=16)
    with pytest.raises(ColourGymError, match="is a colourgym lookup table, not a sun lookup"):
        SunLookupTable.load(plain["path"])
    with pytest.raises(ColourGymError, match="has no one lookup table.*its sun table"):
        ColourNamer.load(sun_file, lut=plain["path"])
    other = pretrain(["buoys"], ["noon"], learner="knn", n=60, people=2, seed=5,
                     features="lab+sun", white_balance_cct=None)  # fmt: skip
    with pytest.raises(ColourGymError, match="exported from another model.*samples"):
        ColourNamer(other, lut=SunLookupTable.load(exported["path"]))


def _rezip(src, dst, change):
    """``src``'s members, ``change(name, data)`` of each, written to ``dst``."""
    with zipfile.ZipFile(src) as z, zipfile.ZipFile(dst, "w") as out:
        for name in z.namelist():
            data = change(name, z.read(name))
            if data is not None:
                out.writestr(name, data)
    return dst


def _npy(array) -> bytes:
    import io

    buf = io.BytesIO()
    np.save(buf, array, allow_pickle=False)
    return buf.getvalue()


def test_damaged_cut_foreign_and_edited_files_are_refused_in_one_line(exported, tmp_path):
    src = exported["path"]
    good = open(src, "rb").read()
    table = SunLookupTable.load(src)
    edited = table.labels.copy()
    edited[0, 0, 0, 0, 0] ^= 1
    flipped = bytearray(good)
    flipped[len(good) // 2] ^= 0xFF

    def member(name, value):  # the file with one member replaced (None: left out)
        data = None if value is None else _npy(value)
        return lambda p: _rezip(src, p, lambda n, d: data if n == f"{name}.npy" else d)

    def meta(**changes):
        return member("meta", np.array(json.dumps({**table.meta, **changes})))

    cases = {
        "cut": (lambda p: p.write_bytes(good[: len(good) // 3]), "not a readable"),
        "flipped": (lambda p: p.write_bytes(bytes(flipped)), "not a readable"),
        "empty": (lambda p: p.write_bytes(b""), "not a readable"),
        "pickle": (lambda p: p.write_bytes(pickle.dumps({"labels": 1})), "pickled data, which"),
        "npy": (lambda p: p.write_bytes(_npy(np.zeros(3))), r"a \.npy array"),
        "edited": (member("labels", edited), "checksum"),
        "missing": (member("azimuth", None), "not a colourgym sun"),
        "bytes": (member("names", np.array(["a", "b"]).astype("S")), "names must be"),
        "shape": (member("labels", table.labels[:, :, :5]), "not one grid"),
        "grid": (meta(elevation_deg=[-6, 30, 5]), "elevation_deg"),
        "newer": (meta(format_version=9), "format 9, from a newer colourgym"),
        "folder": (lambda p: p.mkdir(), "is not a file"),
    }
    for what, (make, match) in cases.items():
        path = tmp_path / f"{what}.npz"
        make(path)
        for load in (SunLookupTable.load, load_table):
            with pytest.raises(ColourGymError, match=match) as e:
                load(path)
            assert "\n" not in str(e.value), what


def test_the_command_exports_it_and_refuses_bad_grids(sun_file, model_file, tmp_path, capsys):
    from colourgym.cli import main

    out = tmp_path / "sun-lut.npz"
    args = ["export", "--model", str(sun_file), "--format", "lut", "--out", str(out)]
    assert main([*args, "--cells", "16", "--sun-elevation=-6,54", "--sun-step", "30,90"]) == 0
    said = capsys.readouterr().out
    assert "a sun lookup table, 16^3 cells at 3 x 4 suns" in said and "random colours" in said
    assert SunLookupTable.load(out).labels.shape == (3, 4, 16, 16, 16)
    for bad, match in (
        (["--sun-step", "7,15"], "whole number"),
        (["--sun-step", "3,0"], "must be positive"),
        (["--sun-elevation", "10,-5"], "min < max"),
        (["--sun-elevation=-100,0"], "from -90 to 90"),
        (["--cells", "256"], "for a sun table"),
        (["--sun-step", "3"], "expected ELEVATION,AZIMUTH"),
    ):
        assert main([*args, *bad]) == 2, bad
        err = capsys.readouterr().err
        assert match in err and len(err.strip().splitlines()) == 1, (bad, err)
    plain = ["export", "--model", str(model_file), "--format", "lut", "--out", str(out)]
    assert main([*plain, "--sun-step", "3,15"]) == 2
    assert "for a model that sees the sun's position" in capsys.readouterr().err
